/// \file ForceAccumulationTraits.hpp
/// \brief The one switch between atomic force accumulation and deterministic gathers,
///        plus the team shape of the contact kernels, per execution space; and the same
///        choice for the per-region homogenization reductions.
///
/// Host backends (Serial, OpenMP) never use atomics for forces: each contact pair
/// writes its own force/torque, then each grain sums its pairs in a fixed order
/// (grain -> pairs CRS), so results are bitwise reproducible for a fixed thread count.
/// GPU backends add pair forces to the grains with atomics (faster, order varies).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "kernels/KokkosCompat.hpp"

namespace grainlab {

/// \brief Most pairs one team of a contact kernel evaluates together.
constexpr int kMaxTeamPairs = 4;

/// \brief Launch shape of the team-per-pair contact kernels.
struct ContactLaunchShape {
  int team_size = 0;       ///< threads per team; 0: Kokkos::AUTO
  int vector_length = 1;   ///< vector lanes per thread (power of two, at most 32)
  int pairs_per_team = 1;  ///< grain pairs one team evaluates together (1 .. kMaxTeamPairs)
};

/// \brief The device launch-shape override GRAINLAB_CONTACT_LAUNCH="T,V" or "T,V,P" (team
///        size, 0 for Kokkos::AUTO; vector length; pairs per team of the pair kernel,
///        default as without the override), read once per process; vector_length 0 when
///        unset. A tuning knob for benchmarks (docs/performance.md); host backends ignore it.
inline ContactLaunchShape contact_launch_override() {
  static const ContactLaunchShape shape = [] {
    ContactLaunchShape s;
    s.vector_length = 0;
    s.pairs_per_team = 0;
    const char* v = std::getenv("GRAINLAB_CONTACT_LAUNCH");
    if (!v || !*v) return s;
    // "T,V" or "T,V,P" and nothing after it (%n: characters read).
    int two = -1, three = -1;
    std::sscanf(v, "%d,%d%n,%d%n", &s.team_size, &s.vector_length, &two, &s.pairs_per_team, &three);
    const bool has_p = three >= 0 && v[three] == '\0';
    if (!((two >= 0 && v[two] == '\0') || has_p) || s.team_size < 0 || s.vector_length < 1 ||
        s.vector_length > 32 || (s.vector_length & (s.vector_length - 1)) != 0 ||
        s.team_size * s.vector_length > 128 ||
        (has_p && (s.pairs_per_team < 1 || s.pairs_per_team > kMaxTeamPairs)))
      throw std::invalid_argument(std::string("GRAINLAB_CONTACT_LAUNCH='") + v +
                                  "': expected 'T,V' or 'T,V,P' with team size T >= 0 (0: automatic), vector "
                                  "length V a power of two in [1, 32], T x V <= 128 (the contact kernels' "
                                  "launch bound) and pairs per team P in [1, " +
                                  std::to_string(kMaxTeamPairs) + "]");
    return s;
  }();
  return shape;
}

/// \brief Force accumulation and launch shape for ExecSpace.
template <class ExecSpace>
struct ForceAccumulationTraits {
  /// \brief true: pair forces are atomically added to grains; false: gathered per grain.
  static constexpr bool use_atomics = IsDeviceBackend<ExecSpace>::value;
  /// \brief Default threads per team of the team-per-pair kernels (0: Kokkos::AUTO). CUDA:
  ///        1 x 32 lanes, one warp per team. Every stage of the kernels runs over the team's
  ///        threads and lanes together (TeamVectorRange), so only T x V matters; a fixed
  ///        shape, since AUTO's choice would follow the launch bounds below.
  static constexpr int team_size = 1;
  /// \brief Default vector lanes per thread (CUDA 32, above; host 1).
  static constexpr int vector_length = IsDeviceBackend<ExecSpace>::value ? 32 : 1;

  /// \brief true: the contact kernels add each contacting node's terms atomically to the
  ///        pair's sums in team scratch (order varies); false: nested team and vector
  ///        reductions (fixed order). Nested reductions would hold the reduction values
  ///        (32 doubles per lane and level) in every thread's registers.
  static constexpr bool pair_sums_in_scratch = IsDeviceBackend<ExecSpace>::value;

  /// \brief Most threads per team of the contact kernels on devices (0: no bound, host).
  static constexpr unsigned max_team_threads = IsDeviceBackend<ExecSpace>::value ? 128 : 0;
  /// \brief Teams of max_team_threads that must fit one multiprocessor at once (0: no
  ///        bound): 4 x 128 threads cap the CUDA contact kernels at 128 registers per
  ///        thread (65,536 per SM), at least 16 resident warps; the wall kernel needs the
  ///        cap (register counts per kernel: docs/cuda.md, "Kernel design").
  static constexpr unsigned min_teams_per_sm = IsDeviceBackend<ExecSpace>::value ? 4 : 0;

  /// \brief Policy type of the team-per-item contact kernels: dynamic scheduling (the
  ///        work per pair varies by orders of magnitude; results do not depend on it) and
  ///        the launch bounds above.
  using team_policy_type = Kokkos::TeamPolicy<ExecSpace, Kokkos::Schedule<Kokkos::Dynamic>,
                                              Kokkos::LaunchBounds<max_team_threads, min_teams_per_sm>>;

  /// \brief Default grain pairs per team of the pair kernel. Host: 1 (one thread per team;
  ///        the fixed summation order). CUDA: kMaxTeamPairs = 4, since a touching pair of
  ///        500-node sand grains leaves about 14 nodes for the grid probe, under half of a
  ///        warp; the pairs' survivors share the team's threads (figures for 1, 2 and 4
  ///        pairs: docs/performance.md, "Pairs per team").
  static constexpr int pairs_per_team = IsDeviceBackend<ExecSpace>::value ? kMaxTeamPairs : 1;

  /// \brief The launch shape in use: the defaults above, or on device backends the
  ///        GRAINLAB_CONTACT_LAUNCH override.
  static ContactLaunchShape launch_shape() {
    ContactLaunchShape s{team_size, vector_length, pairs_per_team};
    if (IsDeviceBackend<ExecSpace>::value && contact_launch_override().vector_length > 0) {
      const ContactLaunchShape o = contact_launch_override();
      s.team_size = o.team_size;
      s.vector_length = o.vector_length;
      if (o.pairs_per_team > 0) s.pairs_per_team = o.pairs_per_team;
    }
    return s;
  }

  /// \brief The team policy of a team-per-item kernel with n items.
  static team_policy_type team_policy(int n) {
    const ContactLaunchShape s = launch_shape();
    if (s.team_size == 0) return team_policy_type(n, Kokkos::AUTO, s.vector_length);
    return team_policy_type(n, s.team_size, s.vector_length);
  }
};

/// \brief How the per-region homogenization sums are reduced on ExecSpace
///        (kernels/RegionReduction.hpp).
///
/// Host backends: Kokkos array reductions over a RangePolicy, bitwise reproducible, any
/// number of regions in one launch. CUDA: the same array reduction while regions x fields
/// <= range_values; beyond, a shared-memory block per team with atomics (order varies).
template <class ExecSpace>
struct RegionReductionTraits {
  /// \brief Whether the team-scratch way is used at all.
  static constexpr bool has_team_scratch = IsDeviceBackend<ExecSpace>::value;
  /// \brief Most doubles per thread of one device array reduction (0: unbounded, host).
  ///        Kokkos 3.4's CUDA reduction keeps the array of every thread of a block in
  ///        shared memory: it halves the block from 256 threads until (threads + 2) x value
  ///        bytes fit the 48 KB per block, and below one warp (32 threads) its
  ///        __syncwarp(0xffffffff) names absent lanes, which is undefined (the device traps
  ///        with cudaErrorIllegalInstruction; e.g. 4 regions x 61 fields = 244 doubles give
  ///        16-thread blocks). (32 + 2) x 160 x 8 B = 43.5 KB keeps a full warp.
  static constexpr int range_values = IsDeviceBackend<ExecSpace>::value ? 160 : 0;
  /// \brief Most doubles of one team's shared-memory block: 44 KB of the 48 KB per block
  ///        (Kokkos 3.4 keeps (team_size + 2) doubles = 2 KB of a 256-thread team's shared
  ///        memory for its own team reductions).
  static constexpr int team_values = IsDeviceBackend<ExecSpace>::value ? 5632 : 0;
  /// \brief Threads per team of the team-scratch way.
  static constexpr int team_size = 256;
  /// \brief Items per team (the league is items / items_per_team, at most max_league).
  static constexpr int items_per_team = 2048;
  /// \brief Most teams (each writes its block once; a second kernel sums the blocks).
  static constexpr int max_league = 1024;
};

}  // namespace grainlab
