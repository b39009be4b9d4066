/// \file HomogenizationKinematics.hpp
/// \brief Per-region kinematic sums for the micropolar strain and curvature of
///        boundary-particle form (thesis 6.5.1, Eqs. 6.35-6.36): grain displacements
///        u = x - X since a reference state (periodic specimens: unwrapped by the cell
///        image that keeps the grain's fractional coordinates nearest their reference
///        values), microrotations theta = rotation vector of q q_ref^-1, and the sums
///        sum u (x) b, sum theta (x) b, sum theta V_g, sum V_g per region, where b is the
///        grain's outward boundary area vector n A (zero for interior grains). One
///        runtime-size array reduction over the grains, no atomics.
///        Formulas and conventions: docs/homogenization.md ("Kinematic strain and curvature").
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/HomogContact.hpp"
#include "kernels/KokkosCompat.hpp"
#include "kernels/PeriodicCell.hpp"
#include "kernels/Quaternion.hpp"
#include "kernels/RegionReduction.hpp"
#include "kernels/Vec3.hpp"

namespace grainlab {
namespace homog {

/// \brief Offsets of the per-region fields of the kinematic pass.
enum KinematicField : int {
  kKinDisplacement = 0,  ///< 9: sum u (x) b, row-major [m^3]
  kKinRotationArea = 9,  ///< 9: sum theta (x) b, row-major [m^2]
  kKinRotation = 18,     ///< 3: sum theta V_g [m^3]
  kKinVolume = 21,       ///< sum V_g of the region's grains [m^3]
  kKinFields = 22
};

/// \brief Rotation vector (axis times angle in [0, pi]) of a unit quaternion: the
///        microrotation theta of a grain is that of q q_ref^-1 (exact for one finite
///        rotation; used as the micropolar small-rotation measure).
KOKKOS_INLINE_FUNCTION Vec3 rotation_vector(const Quat& q) {
  const double s = q.w < 0.0 ? -1.0 : 1.0;  // q and -q are the same rotation: take w >= 0
  const Vec3 v{s * q.x, s * q.y, s * q.z};
  const double vn = norm(v), w = s * q.w;
  if (!(vn > 0.0)) return Vec3{0.0, 0.0, 0.0};
  return (2.0 * kmath::atan2(vn, w) / vn) * v;
}

}  // namespace homog

/// \brief Device inputs of the kinematic pass: the current grain state and the
///        reference state (Homogenizer::set_reference).
template <class MemorySpace>
struct HomogKinematicInputs {
  using Vec3View = Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace>;
  using Vec4View = Kokkos::View<double* [4], Kokkos::LayoutRight, MemorySpace>;
  Vec3View position;                               ///< current centroids [m]
  Vec4View orientation;                            ///< current orientations (w, x, y, z)
  Kokkos::View<int32_t*, MemorySpace> specimen;    ///< grain -> specimen
  Kokkos::View<PeriodicCell*, MemorySpace> cells;  ///< current cells, per specimen
  Kokkos::View<int32_t*, MemorySpace> region;      ///< grain -> region, -1 none
  Vec3View ref_position;                           ///< X [m]
  Vec3View ref_fraction;     ///< fractional coordinates in the reference cell (periodic)
  Vec4View ref_orientation;  ///< q_ref
  Vec3View boundary_area;    ///< b = n A [m^2] (0 for interior grains)
  Kokkos::View<double*, MemorySpace> grain_volume;  ///< V_g [m^3]
  int n_grains = 0;
};

/// \brief The kinematic reduction: per grain its region's sums (homog::KinematicField).
template <class MemorySpace>
struct HomogKinematicPass : homog::RegionArrayReduction {
  static constexpr int kFields = homog::kKinFields;
  HomogKinematicInputs<MemorySpace> in;

  /// \brief Displacement x - X of grain g, unwrapped in a periodic cell: the image h n
  ///        with n = -round(s - S) (s, S current and reference fractional coordinates).
  KOKKOS_INLINE_FUNCTION Vec3 displacement(const int g) const {
    Vec3 x{in.position(g, 0), in.position(g, 1), in.position(g, 2)};
    const PeriodicCell& c = in.cells(in.specimen(g));
    if (c.periodic) {
      const Vec3 s = c.fractional(x);
      x += c.shift(-static_cast<int>(kmath::floor(s.x - in.ref_fraction(g, 0) + 0.5)),
                   -static_cast<int>(kmath::floor(s.y - in.ref_fraction(g, 1) + 0.5)),
                   -static_cast<int>(kmath::floor(s.z - in.ref_fraction(g, 2) + 0.5)));
    }
    return x - Vec3{in.ref_position(g, 0), in.ref_position(g, 1), in.ref_position(g, 2)};
  }
  KOKKOS_INLINE_FUNCTION int regions_of(const int g, int* rg) const {
    return distinct_regions(in.region(g), -1, rg);
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int g, double* acc) const { contribute(g, acc, -1); }
  KOKKOS_INLINE_FUNCTION void contribute(const int g, double* acc, const int only) const {
    double* a = slot(acc, in.region(g), only, kFields);
    if (!a) return;
    const Quat q{in.orientation(g, 0), in.orientation(g, 1), in.orientation(g, 2), in.orientation(g, 3)};
    const Quat q0_inv{in.ref_orientation(g, 0), -in.ref_orientation(g, 1), -in.ref_orientation(g, 2),
                      -in.ref_orientation(g, 3)};
    const Vec3 theta = homog::rotation_vector(q * q0_inv);
    const double vg = in.grain_volume(g);
    a[homog::kKinRotation + 0] += vg * theta.x;
    a[homog::kKinRotation + 1] += vg * theta.y;
    a[homog::kKinRotation + 2] += vg * theta.z;
    a[homog::kKinVolume] += vg;
    const Vec3 b{in.boundary_area(g, 0), in.boundary_area(g, 1), in.boundary_area(g, 2)};
    if (b.x == 0.0 && b.y == 0.0 && b.z == 0.0) return;  // interior grain
    const Vec3 u = displacement(g);
    const double uv[3] = {u.x, u.y, u.z}, tv[3] = {theta.x, theta.y, theta.z}, bv[3] = {b.x, b.y, b.z};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        a[homog::kKinDisplacement + 3 * i + j] += uv[i] * bv[j];
        a[homog::kKinRotationArea + 3 * i + j] += tv[i] * bv[j];
      }
  }
};

/// \brief Launch code of the kinematic pass on ExecSpace.
template <class ExecSpace>
struct HomogKinematics {
  using memory_space = typename ExecSpace::memory_space;
  /// \brief Sums (R x kKinFields, region-major) into `out` (host, resized).
  static void sums(const HomogKinematicInputs<memory_space>& in, const int n_regions,
                   std::vector<double>& out,
                   const RegionReductionMethod method = RegionReductionMethod::automatic) {
    RegionReduction<ExecSpace>::run(
        "grainlab::Homogenization::kinematics", method, in.n_grains, n_regions,
        [&](const int r0, const int rn) {
          return HomogKinematicPass<memory_space>{{r0, rn, rn * homog::kKinFields}, in};
        },
        out);
  }
};

}  // namespace grainlab
