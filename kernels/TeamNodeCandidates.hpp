/// \file TeamNodeCandidates.hpp
/// \brief Compaction of a grain's surface nodes inside one team of a contact kernel:
///        the clusters that pass a cluster test, then their nodes that pass a cheap node
///        test, are gathered in team scratch, and every thread of the team then
///        evaluates one surviving node (the level-set samples and the contact law).
///        On devices one team takes several pairs at once (ForceAccumulationTraits::
///        pairs_per_team), so that their survivors together fill the team's threads.
///
/// Without it the lanes of a team would follow the clusters, most of them idle beside the
/// few nodes of a cluster that reach the grid probe. With it the expensive stage runs on
/// a dense list (about 14 probed nodes per touching pair of 500-node sand grains, against
/// 83 nodes in clusters that survive): 14 of a warp's 32 threads for one pair per team,
/// hence the several pairs per team on devices (docs/cuda.md, "Kernel design").
///
/// Order: host backends run one thread per team (ForceAccumulationTraits::team_size), so
/// the lists hold the nodes in cluster order and node order, and the nodes' terms are
/// summed per cluster and then over the clusters in that order: a fixed association, so
/// host results are bitwise reproducible. On devices the list order varies
/// with the atomics that fill it; the pair sums are atomic there anyway.
#pragma once

#include "kernels/DeviceMorphology.hpp"
#include "kernels/ForceAccumulationTraits.hpp"
#include "kernels/PairContactSums.hpp"

namespace grainlab {

/// \brief Clusters per compaction round and pair: one round for a 500-node grain (32
///        clusters of at most kMaxClusterNodes nodes).
constexpr int kCandidateClusters = 32;

/// \brief `bytes` rounded up to a multiple of 16 (scratch layout of the contact kernels).
KOKKOS_INLINE_FUNCTION constexpr size_t align_scratch(size_t bytes) { return (bytes + 15) / 16 * 16; }

/// \brief Clusters [begin, end) of the node grain of one of the team's pairs.
struct ClusterSpan {
  int begin, end;
};

/// \brief Team-scratch lists of one compaction round of a team's pairs: each entry names
///        a cluster or node and the pair (0 .. team pairs - 1) it belongs to.
struct TeamNodeCandidates {
  int* counts;                  ///< [0] surviving clusters, [1] surviving nodes of the round
  int* cluster;                 ///< their cluster indices (pairs x kCandidateClusters)
  int* node;                    ///< their global node indices (x kMaxClusterNodes more)
  unsigned char* cluster_pair;  ///< each surviving cluster's pair in the team
  unsigned char* node_pair;     ///< each surviving node's pair in the team

  /// \brief Scratch bytes of the lists for `pairs` pairs per team (a multiple of 16).
  KOKKOS_INLINE_FUNCTION static constexpr size_t bytes(int pairs) {
    return 16 +
           align_scratch(size_t(pairs) * kCandidateClusters * (1 + kMaxClusterNodes) * (sizeof(int) + 1));
  }
  /// \brief The lists laid out from `base` (16-byte aligned) for `pairs` pairs per team.
  KOKKOS_INLINE_FUNCTION static TeamNodeCandidates at(char* base, int pairs) {
    const int nc = pairs * kCandidateClusters, nn = nc * kMaxClusterNodes;
    TeamNodeCandidates l;
    l.counts = reinterpret_cast<int*>(base);
    l.cluster = reinterpret_cast<int*>(base + 16);
    l.node = l.cluster + nc;
    l.cluster_pair = reinterpret_cast<unsigned char*>(l.node + nn);
    l.node_pair = l.cluster_pair + nc;
    return l;
  }
};

/// \brief Team-scratch pointers of a contact kernel.
struct ContactTeamScratch {
  char* base;                     ///< start of the team's scratch
  PairContactSums* sums;          ///< the team's pairs' shared sums (devices; nullptr on host backends)
  TeamNodeCandidates candidates;  ///< the compaction lists
};

/// \brief The team's scratch of a contact kernel (`bytes` in all: on devices the shared
///        sums of `team_pairs` pairs first, the candidate lists for `team_pairs` pairs at
///        `candidates_offset`). For each of the team's `n_pairs` pairs q, clear_pair(q)
///        zeroes its count of new history slots and its shared sums are zeroed; then the
///        team meets at a barrier.
template <class ExecSpace, class Member, class ClearPair>
KOKKOS_INLINE_FUNCTION ContactTeamScratch open_contact_scratch(const Member& team, size_t bytes,
                                                               size_t candidates_offset, int team_pairs,
                                                               int n_pairs, const ClearPair& clear_pair) {
  char* base = static_cast<char*>(team.team_scratch(0).get_shmem(bytes));
  ContactTeamScratch s{base, nullptr, TeamNodeCandidates::at(base + candidates_offset, team_pairs)};
  if constexpr (ForceAccumulationTraits<ExecSpace>::pair_sums_in_scratch)
    s.sums = reinterpret_cast<PairContactSums*>(base);
  PairContactSums* sums = s.sums;
  Kokkos::parallel_for(Kokkos::TeamVectorRange(team, 0, n_pairs), [&](const int q) {
    clear_pair(q);
    if (sums) sums[q].clear();
  });
  team.team_barrier();
  return s;
}

/// \brief For each of the team's n_pairs pairs q and its node grain's clusters
///        clusters(q) of DeviceMorphology m: every node k of a cluster c with
///        cluster_ok(q, c) and node_ok(q, k) is evaluated by eval(q, k, sink), which hands
///        a contacting node's NodeTerms to sink. Host backends (one pair per team) reduce
///        into `sums`; devices (ForceAccumulationTraits::pair_sums_in_scratch) add
///        atomically to `shared[q]`. `list` is the team's TeamNodeCandidates in scratch.
///        Collective: every thread of the team calls it; it ends with a team barrier.
template <class ExecSpace, class Member, class Morphology, class Clusters, class ClusterOk, class NodeOk,
          class Eval>
KOKKOS_INLINE_FUNCTION void for_candidate_nodes(const Member& team, const TeamNodeCandidates& list,
                                                const Morphology& m, int n_pairs, const Clusters& clusters,
                                                const ClusterOk& cluster_ok, const NodeOk& node_ok,
                                                const Eval& eval, PairContactSums& sums,
                                                PairContactSums* shared) {
  constexpr bool atomic_sums = ForceAccumulationTraits<ExecSpace>::pair_sums_in_scratch;
  if constexpr (!atomic_sums) n_pairs = 1;  // host: one pair per team (no pair index kept)
  PairContactSums part;                     // host: the direction's sums over its clusters, in cluster order
  int rounds = 0;
  for (int q = 0; q < n_pairs; ++q) {
    const ClusterSpan span = clusters(q);
    const int r = (span.end - span.begin + kCandidateClusters - 1) / kCandidateClusters;
    if (r > rounds) rounds = r;
  }
  for (int round = 0; round < rounds; ++round) {
    Kokkos::single(Kokkos::PerTeam(team), [&]() { list.counts[0] = list.counts[1] = 0; });
    team.team_barrier();
    // Entry t: cluster t % kCandidateClusters of this round of pair t / kCandidateClusters.
    Kokkos::parallel_for(Kokkos::TeamVectorRange(team, 0, n_pairs * kCandidateClusters), [&](const int t) {
      const int q = atomic_sums ? t / kCandidateClusters : 0;
      const ClusterSpan span = clusters(q);
      const int c = span.begin + round * kCandidateClusters + t % kCandidateClusters;
      if (c < span.end && cluster_ok(q, c)) {
        const int e = Kokkos::atomic_fetch_add(&list.counts[0], 1);
        list.cluster[e] = c;
        if (atomic_sums) list.cluster_pair[e] = static_cast<unsigned char>(q);
      }
    });
    team.team_barrier();
    // Slot t of the flattened survivors: node t % kMaxClusterNodes of cluster t / kMaxClusterNodes.
    const int slots = list.counts[0] * kMaxClusterNodes;
    Kokkos::parallel_for(Kokkos::TeamVectorRange(team, 0, slots), [&](const int t) {
      const int e = t / kMaxClusterNodes;
      const int c = list.cluster[e], q = atomic_sums ? list.cluster_pair[e] : 0;
      const int k = m.cluster_node_offset(c) + t % kMaxClusterNodes;
      if (k < m.cluster_node_offset(c + 1) && node_ok(q, k)) {
        const int f = Kokkos::atomic_fetch_add(&list.counts[1], 1);
        list.node[f] = k;
        if (atomic_sums) list.node_pair[f] = static_cast<unsigned char>(q);
      }
    });
    team.team_barrier();
    const int n = list.counts[1];
    if constexpr (atomic_sums) {
      Kokkos::parallel_for(Kokkos::TeamVectorRange(team, 0, n), [&](const int t) {
        const int q = list.node_pair[t];
        eval(q, list.node[t], NodeSumSink<true>{shared + q});
      });
    } else {
      // One thread and one pair per team (host): the list is in cluster order and node
      // order. The terms are summed per cluster, then over the clusters, as nested team
      // and vector reductions would: the association (and so every bit) does not depend
      // on the compaction.
      Kokkos::single(Kokkos::PerTeam(team), [&]() {
        PairContactSums cluster_sums;
        int ci = 0;
        for (int t = 0; t < n; ++t) {
          const int k = list.node[t];
          while (k >= m.cluster_node_offset(list.cluster[ci] + 1)) {
            part += cluster_sums;
            cluster_sums.clear();
            ++ci;
          }
          eval(0, k, NodeSumSink<false>{&cluster_sums});
        }
        part += cluster_sums;
      });
    }
    team.team_barrier();  // the lists are reset by the next round
  }
  // Without rounds (no pair's bounding spheres overlap) the team still meets here, so that
  // the caller may rewrite what clusters() reads (the next direction's frames).
  if (rounds == 0) team.team_barrier();
  if constexpr (atomic_sums) {
    (void)sums;
    (void)part;
  } else {
    (void)shared;
    sums += part;
  }
}

}  // namespace grainlab
