/// \file ForceAccumulationTraits.hpp
/// \brief The one switch between atomic force accumulation and deterministic gathers,
///        plus the team shape of the contact kernels, per execution space.
///
/// Host backends (Serial, OpenMP) never use atomics for forces: each contact pair
/// writes its own force/torque, then each grain sums its pairs in a fixed order
/// (grain -> pairs CRS), so results are bitwise reproducible for a fixed thread count.
/// GPU backends add pair forces to the grains with atomics (faster, order varies).
#pragma once

#include "kernels/KokkosCompat.hpp"

namespace grainlab {

/// \brief Force accumulation and launch shape for ExecSpace.
template <class ExecSpace>
struct ForceAccumulationTraits {
  /// \brief true: pair forces are atomically added to grains; false: gathered per grain.
  static constexpr bool use_atomics = IsDeviceBackend<ExecSpace>::value;
  /// \brief Threads per team of the team-per-pair kernels (0: Kokkos::AUTO).
  static constexpr int team_size = IsDeviceBackend<ExecSpace>::value ? 0 : 1;
  /// \brief Vector lanes per thread (threads over a cluster's nodes).
  static constexpr int vector_length = IsDeviceBackend<ExecSpace>::value ? 8 : 1;

  /// \brief Policy type of the team-per-item contact kernels: dynamic scheduling (the
  ///        work per pair varies by orders of magnitude; results do not depend on it).
  using team_policy_type = Kokkos::TeamPolicy<ExecSpace, Kokkos::Schedule<Kokkos::Dynamic>>;

  /// \brief The team policy of a team-per-item kernel with n items.
  static team_policy_type team_policy(int n) {
    if (team_size == 0) return team_policy_type(n, Kokkos::AUTO, vector_length);
    return team_policy_type(n, team_size, vector_length);
  }
};

}  // namespace grainlab
