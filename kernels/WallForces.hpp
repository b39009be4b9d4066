/// \file WallForces.hpp
/// \brief Contact of grains' surface nodes with infinite planar walls: one team per
///        grain-wall candidate pair; the clusters that reach below the plane, then their
///        nodes below it, are compacted in team scratch (for_candidate_nodes) and each
///        thread of the team evaluates one contacting node. On devices the pair's sums
///        are in team scratch too (atomics, ForceAccumulationTraits::pair_sums_in_scratch).
///        A node at signed distance d = (x - point) . normal < 0 penetrates by -d along
///        the wall normal; the wall moves with its prescribed velocity.
#pragma once

#include "kernels/GrainPairForces.hpp"

namespace grainlab {

/// \brief Force evaluation of all grain-wall candidate pairs (TeamPolicy
///        parallel_reduce; Max value = largest history slot count asked for).
template <class ExecSpace, class Law>
struct WallForces {
  using memory_space = typename ExecSpace::memory_space;
  static_assert(Kokkos::SpaceAccessibility<ExecSpace, memory_space>::accessible,
                "grainlab::WallForces: execution space cannot access its memory space");
  using policy_type = typename ForceAccumulationTraits<ExecSpace>::team_policy_type;
  using member_type = typename policy_type::member_type;
  using Traits = ForceAccumulationTraits<ExecSpace>;

  GrainState<memory_space> grains;
  DeviceMorphology<memory_space> morph;
  WallSet<memory_space> walls;
  WallPairList<memory_space> pairs;
  ContactHistory<memory_space> history_in;
  ContactHistory<memory_space> history_out;
  PairResults<memory_space> results;
  Kokkos::View<typename Law::Params*, memory_space>
      law_table;  ///< n_mat x n_mat (grain material, wall material)
  int n_materials;
  double dt;

  /// \brief Launch over all wall pairs; returns the largest history-slot shortfall.
  int launch() const {
    int max_slots = 0;
    if (pairs.count == 0) return 0;
    auto policy = Traits::team_policy(pairs.count);
    policy.set_scratch_size(0, Kokkos::PerTeam(scratch_bytes()));
    Kokkos::parallel_reduce("grainlab::WallForces::evaluate", policy, *this, Kokkos::Max<int>(max_slots));
    return max_slots;
  }

  /// \brief Team-scratch layout per team (one grain-wall pair): on devices the pair's
  ///        sums; on every backend the node candidates (TeamNodeCandidates).
  KOKKOS_INLINE_FUNCTION static constexpr size_t scratch_candidates_offset() {
    return Traits::pair_sums_in_scratch ? align_scratch(sizeof(PairContactSums)) : 0;
  }
  KOKKOS_INLINE_FUNCTION static constexpr size_t scratch_bytes() {
    return scratch_candidates_offset() + TeamNodeCandidates::bytes(1);
  }

  KOKKOS_INLINE_FUNCTION void operator()(const member_type& team, int& max_slots) const {
    const int p = team.league_rank();
    const int w = pairs.wall(p), g = pairs.grain(p);
    const ContactTeamScratch scratch = open_contact_scratch<ExecSpace>(
        team, scratch_bytes(), scratch_candidates_offset(), 1, 1, [&](int) { history_out.count(p) = 0; });
    PairContactSums* shared = scratch.sums;
    const Vec3 x{grains.position(g, 0), grains.position(g, 1), grains.position(g, 2)};
    const Vec3 wp{walls.point(w, 0), walls.point(w, 1), walls.point(w, 2)};
    const Vec3 wn{walls.normal(w, 0), walls.normal(w, 1), walls.normal(w, 2)};
    const Vec3 wv{walls.velocity(w, 0), walls.velocity(w, 1), walls.velocity(w, 2)};
    const int mg = grains.morphology(g);
    const double dist = dot(x - wp, wn);
    const typename Law::Params prm = law_table(grains.material(g) * n_materials + walls.material(w));
    PairContactSums sums;
    if (dist < morph.bounding_radius(mg) && !(grains.flags(g) & kGrainFrozen)) {  // frozen: no contact
      const Quat q{grains.orientation(g, 0), grains.orientation(g, 1), grains.orientation(g, 2),
                   grains.orientation(g, 3)};
      const Mat3 R = rotation_matrix(q);
      const Vec3 nb = transpose_times(R, wn);  // wall normal in the body frame
      const Vec3 v{grains.velocity(g, 0), grains.velocity(g, 1), grains.velocity(g, 2)};
      const Vec3 om{grains.angular_velocity(g, 0), grains.angular_velocity(g, 1),
                    grains.angular_velocity(g, 2)};
      const int node0 = morph.node_offset(mg);
      const int c0 = morph.cluster_offset(mg), c1 = morph.cluster_offset(mg + 1);
      const int64_t hbase = history_in.offset(p);
      const int hcap = history_in.capacity(p);
      const int hcount = history_in.count(p) < hcap ? history_in.count(p) : hcap;
      const double step = dt;
      const auto& m = morph;
      const auto& hin = history_in;
      const auto& hout = history_out;
      // A node is a contact when it lies below the wall's plane.
      auto clusters = [&](int) { return ClusterSpan{c0, c1}; };
      auto cluster_may_touch = [&](int, const int c) {
        const Vec3 cc{m.cluster_center(c, 0), m.cluster_center(c, 1), m.cluster_center(c, 2)};
        return !(dist + dot(nb, cc) > m.cluster_radius(c));
      };
      auto node_depth = [&](const int k) {
        return dist + dot(nb, Vec3{m.node(k, 0), m.node(k, 1), m.node(k, 2)});
      };
      auto node_touches = [&](int, const int k) { return node_depth(k) < 0.0; };
      auto node_contact = [&](int, const int k, const auto& sink) {
        const double d = node_depth(k);
        const Vec3 r = R * Vec3{m.node(k, 0), m.node(k, 1), m.node(k, 2)};
        const Vec3 v_rel = (v + cross(om, r)) - wv;
        const int id = k - node0;
        Vec3 shear = find_shear(hin, hbase, hcount, id);
        const NodeContactResult res = Law::node(prm, -d, wn, wn, v_rel, step, shear);
        if (prm.mu > 0.0) store_shear(hout, p, id, shear);
        sink(NodeTerms{res.force, r, r, wn, dot(v_rel, wn), res.normal_stiffness, res.elastic_energy,
                       res.friction_dissipation, -d, true});
      };
      for_candidate_nodes<ExecSpace>(team, scratch.candidates, m, 1, clusters, cluster_may_touch,
                                     node_touches, node_contact, sums, shared);
    }
    team.team_barrier();
    Kokkos::single(Kokkos::PerTeam(team), [&]() {
      if constexpr (Traits::pair_sums_in_scratch) sums = *shared;
      finish(p, g, x, wv, prm, sums);
    });
    team.team_barrier();
    const int over = history_out.count(p) - history_out.capacity(p);
    if (over > max_slots) max_slots = over;
  }

  KOKKOS_INLINE_FUNCTION void finish(int p, int g, const Vec3& x, const Vec3& wv,
                                     const typename Law::Params& prm, const PairContactSums& s) const {
    const double F = Law::pair_damping_factor(prm, grains.mass(g), s.stiffness);
    double f[3], w[9];
    s.first_moment(F, w);
    const Vec3 t = PairContactSums::axial(w);
    const double tv[3] = {t.x, t.y, t.z};
    for (int d = 0; d < 3; ++d) {
      f[d] = s.force[d] - F * s.damp_force[d];
      results.force(p, d) = f[d];
      results.torque_first(p, d) = tv[d];
    }
    s.write_summary(results, p, x, F, dt, w);
    results.boundary_power(p) = f[0] * wv.x + f[1] * wv.y + f[2] * wv.z;
  }
};

}  // namespace grainlab
