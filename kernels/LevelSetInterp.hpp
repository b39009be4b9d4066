/// \file LevelSetInterp.hpp
/// \brief Device-side trilinear interpolation of a level-set grid (value and
///        gradient) with cheap early exits: the innermost operation of LS-DEM contact.
#pragma once

#include "kernels/KokkosCompat.hpp"

namespace grainlab {

/// \brief Geometry of one morphology's grid inside the concatenated float array.
///        POD, copied by value into kernels. Point (i,j,k) is at origin + h*(i,j,k);
///        values are x-fastest starting at `offset`.
struct LevelSetHeader {
  double origin[3];
  double inv_h;  ///< 1 / spacing
  double h;      ///< spacing
  int dims[3];
  int64_t offset;  ///< first value in the concatenated grid array
};

/// \brief Result of a level-set probe.
struct LevelSetSample {
  double value;    ///< interpolated signed distance [m]
  double grad[3];  ///< interpolated gradient (not normalised)
};

/// \brief How probe() computes the gradient.
enum class LevelSetGradient {
  /// Exact derivative of the trilinear interpolant (8 reads; the default). A contact
  /// force along it is the exact gradient of a potential of the interpolated value, so
  /// it conserves energy; but it is first-order accurate and jumps across cell faces:
  /// direction errors up to sqrt(2) h / (2 R) radians (about 2 degrees at 20 cells
  /// per radius).
  Trilinear,
  /// Trilinear interpolation of central-difference gradients at the eight cell corners
  /// (32 reads): continuous across cells and second-order accurate, so the normal is
  /// within a fraction of a degree at 40 cells per diameter (e.g. 0.03 degree on a
  /// sphere). Not the derivative of the interpolated value. Falls back to Trilinear in
  /// cells that touch the grid boundary.
  Smooth
};

/// \brief Trilinear level-set interpolation against one grid.
///
/// probe() returns false (and leaves `out` untouched) when the point is outside the
/// grid's box, or when the nearest-corner value exceeds `threshold` (the point is
/// certainly farther than threshold - sqrt(3) h from the surface, so it cannot be
/// in contact). Otherwise it fills the trilinear value and the gradient computed
/// by `Scheme` (default LevelSetGradient::Trilinear; probe<LevelSetGradient::Smooth>
/// for accurate normals).
struct LevelSetInterp {
  template <LevelSetGradient Scheme = LevelSetGradient::Trilinear, class GridPtr>
  KOKKOS_INLINE_FUNCTION static bool probe(const GridPtr& phi, const LevelSetHeader& g, double x, double y,
                                           double z, double threshold, LevelSetSample& out) {
    const double fx = (x - g.origin[0]) * g.inv_h;
    const double fy = (y - g.origin[1]) * g.inv_h;
    const double fz = (z - g.origin[2]) * g.inv_h;
    // Outside the box (cells are [0, dims-1) in each direction).
    if (!(fx >= 0.0 && fy >= 0.0 && fz >= 0.0 && fx < g.dims[0] - 1 && fy < g.dims[1] - 1 &&
          fz < g.dims[2] - 1))
      return false;
    const int i = static_cast<int>(fx);
    const int j = static_cast<int>(fy);
    const int k = static_cast<int>(fz);
    const double tx = fx - i, ty = fy - j, tz = fz - k;
    const int64_t sx = 1, sy = g.dims[0], sz = int64_t(g.dims[0]) * g.dims[1];
    const int64_t base = g.offset + i + sy * j + sz * k;
    // Early exit on the nearest corner before touching the other seven.
    const int64_t nearest = base + (tx > 0.5 ? sx : 0) + (ty > 0.5 ? sy : 0) + (tz > 0.5 ? sz : 0);
    if (static_cast<double>(phi[nearest]) > threshold) return false;
    const double c000 = phi[base], c100 = phi[base + sx], c010 = phi[base + sy], c110 = phi[base + sx + sy];
    const double c001 = phi[base + sz], c101 = phi[base + sx + sz], c011 = phi[base + sy + sz],
                 c111 = phi[base + sx + sy + sz];
    // Interpolate along x, then y, then z.
    const double c00 = c000 + tx * (c100 - c000), c10 = c010 + tx * (c110 - c010);
    const double c01 = c001 + tx * (c101 - c001), c11 = c011 + tx * (c111 - c011);
    const double c0 = c00 + ty * (c10 - c00), c1 = c01 + ty * (c11 - c01);
    out.value = c0 + tz * (c1 - c0);
    const bool interior =
        i >= 1 && j >= 1 && k >= 1 && i + 2 < g.dims[0] && j + 2 < g.dims[1] && k + 2 < g.dims[2];
    if (Scheme == LevelSetGradient::Smooth && interior) {
      // Central-difference gradients at the eight corners, blended with the trilinear
      // weights; the corner values are reused, so 24 more reads.
      const int64_t o00 = base, o10 = base + sy, o01 = base + sz, o11 = base + sy + sz;
      const double gx00 = blend(tx, c100 - phi[o00 - sx], phi[o00 + 2 * sx] - c000);
      const double gx10 = blend(tx, c110 - phi[o10 - sx], phi[o10 + 2 * sx] - c010);
      const double gx01 = blend(tx, c101 - phi[o01 - sx], phi[o01 + 2 * sx] - c001);
      const double gx11 = blend(tx, c111 - phi[o11 - sx], phi[o11 + 2 * sx] - c011);
      const int64_t p00 = base, p10 = base + sx, p01 = base + sz, p11 = base + sx + sz;
      const double gy00 = blend(ty, c010 - phi[p00 - sy], phi[p00 + 2 * sy] - c000);
      const double gy10 = blend(ty, c110 - phi[p10 - sy], phi[p10 + 2 * sy] - c100);
      const double gy01 = blend(ty, c011 - phi[p01 - sy], phi[p01 + 2 * sy] - c001);
      const double gy11 = blend(ty, c111 - phi[p11 - sy], phi[p11 + 2 * sy] - c101);
      const int64_t q00 = base, q10 = base + sx, q01 = base + sy, q11 = base + sx + sy;
      const double gz00 = blend(tz, c001 - phi[q00 - sz], phi[q00 + 2 * sz] - c000);
      const double gz10 = blend(tz, c101 - phi[q10 - sz], phi[q10 + 2 * sz] - c100);
      const double gz01 = blend(tz, c011 - phi[q01 - sz], phi[q01 + 2 * sz] - c010);
      const double gz11 = blend(tz, c111 - phi[q11 - sz], phi[q11 + 2 * sz] - c110);
      const double half = 0.5 * g.inv_h;
      out.grad[0] = half * blend(tz, blend(ty, gx00, gx10), blend(ty, gx01, gx11));
      out.grad[1] = half * blend(tz, blend(tx, gy00, gy10), blend(tx, gy01, gy11));
      out.grad[2] = half * blend(ty, blend(tx, gz00, gz10), blend(tx, gz01, gz11));
      return true;
    }
    // Derivatives of the trilinear polynomial.
    const double dx00 = c100 - c000, dx10 = c110 - c010, dx01 = c101 - c001, dx11 = c111 - c011;
    const double dx0 = dx00 + ty * (dx10 - dx00), dx1 = dx01 + ty * (dx11 - dx01);
    out.grad[0] = (dx0 + tz * (dx1 - dx0)) * g.inv_h;
    const double dy0 = c10 - c00, dy1 = c11 - c01;
    out.grad[1] = (dy0 + tz * (dy1 - dy0)) * g.inv_h;
    out.grad[2] = (c1 - c0) * g.inv_h;
    return true;
  }

 private:
  /// (1 - t) a + t b
  KOKKOS_INLINE_FUNCTION static double blend(double t, double a, double b) { return a + t * (b - a); }
};

}  // namespace grainlab
