/// \file EquilibriumMeasures.hpp
/// \brief Per-specimen sums of the static-equilibrium measures (POD pass of
///        RegionReduction, region = specimen; host/lab/Equilibrium.hpp, docs/lab.md
///        "Equilibrium criteria"). Items [0, n_grains) are grains: |net force + m g| of a
///        free grain, the kinetic energy of the free load-bearing grains (`active`, the
///        rattler sweep of kernels/Homogenization.hpp), grains and rattlers. Items
///        [n_grains, n_grains + n_pairs) are grain pairs in contact, summed on their first
///        grain's specimen: |contact force| and the contact count.
#pragma once

#include "kernels/ContactLists.hpp"
#include "kernels/GrainState.hpp"
#include "kernels/HomogContact.hpp"
#include "kernels/KokkosCompat.hpp"
#include "kernels/Quaternion.hpp"

namespace grainlab {

/// \brief Field layout of one specimen's EquilibriumPass sums.
struct EquilibriumFields {
  static constexpr int kNetForce = 0;       ///< sum over free grains of |f + m g| [N]
  static constexpr int kFreeGrains = 1;     ///< free (not fixed) grains
  static constexpr int kKineticActive = 2;  ///< kinetic energy of free non-rattlers [J]
  static constexpr int kGrains = 3;         ///< grains
  static constexpr int kRattlers = 4;       ///< rattlers (not `active`)
  static constexpr int kContactForce = 5;   ///< sum over grain-pair contacts of |f| [N]
  static constexpr int kContacts = 6;       ///< grain-pair contacts
  static constexpr int kCount = 7;
};

/// \brief The pass (see the file comment).
template <class MemorySpace>
struct EquilibriumPass : homog::RegionArrayReduction {
  using F = EquilibriumFields;
  static constexpr int kFields = F::kCount;
  GrainState<MemorySpace> grains;
  PairList<MemorySpace> pairs;
  PairResults<MemorySpace> results;
  Kokkos::View<const uint8_t*, MemorySpace> active;                        ///< per grain: 1 not a rattler
  Kokkos::View<const double* [3], Kokkos::LayoutRight, MemorySpace> gravity;  ///< per specimen [m/s^2]
  int n_grains = 0;

  KOKKOS_INLINE_FUNCTION int regions_of(const int item, int* rg) const {
    if (item < n_grains) {
      rg[0] = grains.specimen(item);
      return 1;
    }
    const int p = item - n_grains;
    if (results.node_count(p) <= 0) return 0;
    rg[0] = grains.specimen(pairs.first(p));
    return 1;
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int item, double* acc) const { contribute(item, acc, -1); }
  KOKKOS_INLINE_FUNCTION void contribute(const int item, double* acc, const int only) const {
    if (item >= n_grains) {
      const int p = item - n_grains;
      if (results.node_count(p) <= 0) return;
      double* dst = slot(acc, grains.specimen(pairs.first(p)), only, kFields);
      if (!dst) return;
      const double fx = results.force(p, 0), fy = results.force(p, 1), fz = results.force(p, 2);
      dst[F::kContactForce] += kmath::sqrt(fx * fx + fy * fy + fz * fz);
      dst[F::kContacts] += 1.0;
      return;
    }
    const int g = item, s = grains.specimen(g);
    double* dst = slot(acc, s, only, kFields);
    if (!dst) return;
    dst[F::kGrains] += 1.0;
    if (!active(g)) dst[F::kRattlers] += 1.0;
    if (grains.flags(g) & kGrainFixed) return;
    const double m = grains.mass(g);
    double f2 = 0.0;
    for (int d = 0; d < 3; ++d) {
      const double f = grains.force(g, d) + m * gravity(s, d);
      f2 += f * f;
    }
    dst[F::kNetForce] += kmath::sqrt(f2);
    dst[F::kFreeGrains] += 1.0;
    if (!active(g)) return;
    const Quat q{grains.orientation(g, 0), grains.orientation(g, 1), grains.orientation(g, 2),
                 grains.orientation(g, 3)};
    const Vec3 wb = rotate_inverse(
        q, Vec3{grains.angular_velocity(g, 0), grains.angular_velocity(g, 1), grains.angular_velocity(g, 2)});
    const double vx = grains.velocity(g, 0), vy = grains.velocity(g, 1), vz = grains.velocity(g, 2);
    dst[F::kKineticActive] += 0.5 * m * (vx * vx + vy * vy + vz * vz) +
                              0.5 * (grains.inertia(g, 0) * wb.x * wb.x + grains.inertia(g, 1) * wb.y * wb.y +
                                     grains.inertia(g, 2) * wb.z * wb.z);
  }
};

}  // namespace grainlab
