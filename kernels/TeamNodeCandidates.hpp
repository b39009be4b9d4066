/// \file TeamNodeCandidates.hpp
/// \brief Compaction of a grain's surface nodes inside one team of a contact kernel:
///        the clusters that pass a cluster test, then their nodes that pass a cheap node
///        test, are gathered in team scratch, and every thread of the team then
///        evaluates one surviving node (the level-set samples and the contact law).
///
/// Without it the lanes of a team follow the clusters: on an H100 the pair kernel kept
/// 6.35 of 32 threads of a warp active, most of them idle beside the few nodes of a
/// cluster that reach the grid probe (docs/performance.md). With it the expensive
/// stage runs on a dense list (about 14 probed nodes per touching pair of 500-node
/// sand grains, against 83 nodes in clusters that survive).
///
/// Order: host backends run one thread per team (ForceAccumulationTraits::team_size), so
/// the lists hold the nodes in cluster order and node order, and the nodes' terms are
/// summed per cluster and then over the clusters in that order: the same association as
/// the nested team and vector reductions the kernels used before, so host results are
/// bitwise those of that version (and reproducible). On devices the list order varies
/// with the atomics that fill it; the pair sums are atomic there anyway.
#pragma once

#include "kernels/DeviceMorphology.hpp"
#include "kernels/ForceAccumulationTraits.hpp"
#include "kernels/PairContactSums.hpp"

namespace grainlab {

/// \brief Clusters per compaction round: one round for a 500-node grain (32 clusters of
///        at most kMaxClusterNodes nodes), one warp-wide cluster test per round.
constexpr int kCandidateClusters = 32;

/// \brief Team-scratch lists of one compaction round.
struct TeamNodeCandidates {
  int n_clusters;                                   ///< surviving clusters of the round
  int n_nodes;                                      ///< surviving nodes of the round
  int cluster[kCandidateClusters];                  ///< their cluster indices
  int node[kCandidateClusters * kMaxClusterNodes];  ///< their global node indices
};

/// \brief Team-scratch pointers of a contact kernel (one pair per team).
struct ContactTeamScratch {
  PairContactSums* sums;           ///< the pair's shared sums (devices; nullptr on host backends)
  TeamNodeCandidates* candidates;  ///< the compaction lists
};

/// \brief `bytes` rounded up to a multiple of 16 (scratch layout of the contact kernels).
KOKKOS_INLINE_FUNCTION constexpr size_t align_scratch(size_t bytes) { return (bytes + 15) / 16 * 16; }

/// \brief The team's scratch of a contact kernel (`bytes` in all, the pair's sums first on
///        devices, the candidate lists at `candidates_offset`); one thread zeroes the shared
///        sums and the pair's count of new history slots, then the team meets at a barrier.
template <class ExecSpace, class Member>
KOKKOS_INLINE_FUNCTION ContactTeamScratch open_contact_scratch(const Member& team, size_t bytes,
                                                               size_t candidates_offset,
                                                               int* new_history_count) {
  char* base = static_cast<char*>(team.team_scratch(0).get_shmem(bytes));
  ContactTeamScratch s{nullptr, reinterpret_cast<TeamNodeCandidates*>(base + candidates_offset)};
  if constexpr (ForceAccumulationTraits<ExecSpace>::pair_sums_in_scratch)
    s.sums = reinterpret_cast<PairContactSums*>(base);
  Kokkos::single(Kokkos::PerTeam(team), [&]() {
    *new_history_count = 0;
    if (s.sums) s.sums->clear();
  });
  team.team_barrier();
  return s;
}

/// \brief For the clusters [c0, c1) of DeviceMorphology m: every node k of a cluster c
///        with cluster_ok(c) and node_ok(k) is evaluated by eval(k, sink), which hands a
///        contacting node's NodeTerms to sink. Host backends reduce into `sums`; devices
///        (ForceAccumulationTraits::pair_sums_in_scratch) add atomically to `*shared`.
///        `list` is the team's TeamNodeCandidates in scratch. Collective: every thread of
///        the team calls it; it ends with a team barrier.
template <class ExecSpace, class Member, class Morphology, class ClusterOk, class NodeOk, class Eval>
KOKKOS_INLINE_FUNCTION void for_candidate_nodes(const Member& team, TeamNodeCandidates* list,
                                                const Morphology& m, int c0, int c1,
                                                const ClusterOk& cluster_ok, const NodeOk& node_ok,
                                                const Eval& eval, PairContactSums& sums,
                                                PairContactSums* shared) {
  constexpr bool atomic_sums = ForceAccumulationTraits<ExecSpace>::pair_sums_in_scratch;
  PairContactSums part;  // host: the direction's sums over its clusters, in cluster order
  for (int cb = c0; cb < c1; cb += kCandidateClusters) {
    const int ce = cb + kCandidateClusters < c1 ? cb + kCandidateClusters : c1;
    Kokkos::single(Kokkos::PerTeam(team), [&]() {
      list->n_clusters = 0;
      list->n_nodes = 0;
    });
    team.team_barrier();
    Kokkos::parallel_for(Kokkos::TeamVectorRange(team, cb, ce), [&](const int c) {
      if (cluster_ok(c)) list->cluster[Kokkos::atomic_fetch_add(&list->n_clusters, 1)] = c;
    });
    team.team_barrier();
    // Slot t of the flattened survivors: node t % kMaxClusterNodes of cluster t / kMaxClusterNodes.
    const int slots = list->n_clusters * kMaxClusterNodes;
    Kokkos::parallel_for(Kokkos::TeamVectorRange(team, 0, slots), [&](const int t) {
      const int c = list->cluster[t / kMaxClusterNodes];
      const int k = m.cluster_node_offset(c) + t % kMaxClusterNodes;
      if (k < m.cluster_node_offset(c + 1) && node_ok(k))
        list->node[Kokkos::atomic_fetch_add(&list->n_nodes, 1)] = k;
    });
    team.team_barrier();
    const int n = list->n_nodes;
    if constexpr (atomic_sums) {
      const NodeSumSink<true> sink{shared};
      Kokkos::parallel_for(Kokkos::TeamVectorRange(team, 0, n),
                           [&](const int t) { eval(list->node[t], sink); });
    } else {
      // One thread per team (host): the list is in cluster order and node order. The
      // terms are summed per cluster, then over the clusters, as nested team and vector
      // reductions would: the association (and so every bit) does not depend on the
      // compaction.
      Kokkos::single(Kokkos::PerTeam(team), [&]() {
        PairContactSums cluster_sums;
        int ci = 0;
        for (int t = 0; t < n; ++t) {
          const int k = list->node[t];
          while (k >= m.cluster_node_offset(list->cluster[ci] + 1)) {
            part += cluster_sums;
            cluster_sums.clear();
            ++ci;
          }
          eval(k, NodeSumSink<false>{&cluster_sums});
        }
        part += cluster_sums;
      });
    }
    team.team_barrier();  // the lists are reset by the next round
  }
  if constexpr (atomic_sums) {
    (void)sums;
    (void)part;
  } else {
    (void)shared;
    sums += part;
  }
}

}  // namespace grainlab
