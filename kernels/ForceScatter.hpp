/// \file ForceScatter.hpp
/// \brief GPU path of force accumulation (ForceAccumulationTraits::use_atomics): pair
///        results are added to the (zeroed) grain forces, torques and energy tallies with
///        atomics. Host backends gather per grain in VerletNoSquish::second_half instead.
#pragma once

#include "kernels/ContactLists.hpp"
#include "kernels/GrainState.hpp"

namespace grainlab {

/// \brief Atomic scatter of pair results onto grains.
template <class ExecSpace>
struct ForceScatter {
  using memory_space = typename ExecSpace::memory_space;
  static_assert(Kokkos::SpaceAccessibility<ExecSpace, memory_space>::accessible,
                "grainlab::ForceScatter: execution space cannot access its memory space");

  /// \brief Add every grain pair's and wall pair's results to its grains.
  /// \param dt time of the step the results close (boundary work = power x dt)
  static void scatter(const GrainState<memory_space>& s, const PairList<memory_space>& pairs,
                      const PairResults<memory_space>& pr, const WallPairList<memory_space>& wpairs,
                      const PairResults<memory_space>& wr, double dt) {
    auto st = s;
    if (pairs.count > 0) {
      auto first = pairs.first;
      auto second = pairs.second;
      auto r = pr;
      Kokkos::parallel_for(
          "grainlab::ForceScatter::grain_pairs", Kokkos::RangePolicy<ExecSpace>(0, pairs.count),
          KOKKOS_LAMBDA(const int p) {
            if (r.node_count(p) == 0) return;
            const int i = first(p), j = second(p);
            for (int d = 0; d < 3; ++d) {
              Kokkos::atomic_add(&st.force(i, d), r.force(p, d));
              Kokkos::atomic_add(&st.force(j, d), -r.force(p, d));
              Kokkos::atomic_add(&st.torque(i, d), r.torque_first(p, d));
              Kokkos::atomic_add(&st.torque(j, d), r.torque_second(p, d));
            }
            Kokkos::atomic_add(&st.dissipated_friction(i), 0.5 * r.friction_increment(p));
            Kokkos::atomic_add(&st.dissipated_friction(j), 0.5 * r.friction_increment(p));
            Kokkos::atomic_add(&st.dissipated_contact_damping(i), 0.5 * r.damping_increment(p));
            Kokkos::atomic_add(&st.dissipated_contact_damping(j), 0.5 * r.damping_increment(p));
          });
    }
    if (wpairs.count > 0) {
      auto grain = wpairs.grain;
      auto r = wr;
      Kokkos::parallel_for(
          "grainlab::ForceScatter::wall_pairs", Kokkos::RangePolicy<ExecSpace>(0, wpairs.count),
          KOKKOS_LAMBDA(const int p) {
            if (r.node_count(p) == 0) return;
            const int g = grain(p);
            for (int d = 0; d < 3; ++d) {
              Kokkos::atomic_add(&st.force(g, d), r.force(p, d));
              Kokkos::atomic_add(&st.torque(g, d), r.torque_first(p, d));
            }
            Kokkos::atomic_add(&st.dissipated_friction(g), r.friction_increment(p));
            Kokkos::atomic_add(&st.dissipated_contact_damping(g), r.damping_increment(p));
            Kokkos::atomic_add(&st.work_boundary(g), r.boundary_power(p) * dt);
          });
    }
  }
};

}  // namespace grainlab
