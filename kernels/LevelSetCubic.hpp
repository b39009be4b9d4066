/// \file LevelSetCubic.hpp
/// \brief C1 tricubic (Catmull-Rom) interpolation of a level-set grid with its exact
///        gradient: the contact potential of LS-DEM when both energy conservation and
///        accurate normals are wanted.
///
/// The tensor product of 1D Catmull-Rom splines interpolates the grid values, is
/// continuous with a continuous gradient across cells (unlike trilinear interpolation,
/// whose gradient jumps at cell faces and is only first-order accurate: ~h/(2R) radians
/// of normal error on a sphere), and is third-order accurate in the value, second in
/// the gradient. Returning the exact derivative of the interpolated value makes a node
/// force k_n delta grad(phi) conservative. Cost: a 4x4x4 stencil (64 reads), so the
/// contact kernels use it only for nodes that the cheap trilinear probe finds near the
/// surface.
#pragma once

#include "kernels/LevelSetInterp.hpp"

namespace grainlab {

/// \brief Catmull-Rom tricubic value and gradient.
struct LevelSetCubic {
  /// \brief Weights of the samples at -1, 0, 1, 2 for t in [0, 1], and their derivatives.
  KOKKOS_INLINE_FUNCTION static void weights(double t, double w[4], double dw[4]) {
    const double t2 = t * t, t3 = t2 * t;
    w[0] = 0.5 * (-t3 + 2.0 * t2 - t);
    w[1] = 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0);
    w[2] = 0.5 * (-3.0 * t3 + 4.0 * t2 + t);
    w[3] = 0.5 * (t3 - t2);
    dw[0] = 0.5 * (-3.0 * t2 + 4.0 * t - 1.0);
    dw[1] = 0.5 * (9.0 * t2 - 10.0 * t);
    dw[2] = 0.5 * (-9.0 * t2 + 8.0 * t + 1.0);
    dw[3] = 0.5 * (3.0 * t2 - 2.0 * t);
  }

  /// \brief Value and exact gradient at (x, y, z); false (out untouched) when the 4x4x4
  ///        stencil leaves the grid (the point is then at least one cell from the grid
  ///        boundary's interior, far outside any grain built with >= 2 margin cells).
  template <class GridPtr>
  KOKKOS_INLINE_FUNCTION static bool sample(const GridPtr& phi, const LevelSetHeader& g, double x, double y,
                                            double z, LevelSetSample& out) {
    const double fx = (x - g.origin[0]) * g.inv_h;
    const double fy = (y - g.origin[1]) * g.inv_h;
    const double fz = (z - g.origin[2]) * g.inv_h;
    if (!(fx >= 1.0 && fy >= 1.0 && fz >= 1.0 && fx < g.dims[0] - 2 && fy < g.dims[1] - 2 &&
          fz < g.dims[2] - 2))
      return false;
    const int i = static_cast<int>(fx), j = static_cast<int>(fy), k = static_cast<int>(fz);
    double wx[4], wy[4], wz[4], dwx[4], dwy[4], dwz[4];
    weights(fx - i, wx, dwx);
    weights(fy - j, wy, dwy);
    weights(fz - k, wz, dwz);
    const int64_t sy = g.dims[0], sz = int64_t(g.dims[0]) * g.dims[1];
    const int64_t base = g.offset + (i - 1) + sy * (j - 1) + sz * (k - 1);
    double v = 0.0, gx = 0.0, gy = 0.0, gz = 0.0;
    for (int c = 0; c < 4; ++c) {
      double pv = 0.0, px = 0.0, py = 0.0;  // this z-plane: value, d/dx, d/dy
      for (int b = 0; b < 4; ++b) {
        const int64_t r = base + sy * b + sz * c;
        const double p0 = phi[r], p1 = phi[r + 1], p2 = phi[r + 2], p3 = phi[r + 3];
        const double sx = wx[0] * p0 + wx[1] * p1 + wx[2] * p2 + wx[3] * p3;
        const double dsx = dwx[0] * p0 + dwx[1] * p1 + dwx[2] * p2 + dwx[3] * p3;
        pv += wy[b] * sx;
        px += wy[b] * dsx;
        py += dwy[b] * sx;
      }
      v += wz[c] * pv;
      gx += wz[c] * px;
      gy += wz[c] * py;
      gz += dwz[c] * pv;
    }
    out.value = v;
    out.grad[0] = gx * g.inv_h;
    out.grad[1] = gy * g.inv_h;
    out.grad[2] = gz * g.inv_h;
    return true;
  }
};

}  // namespace grainlab
