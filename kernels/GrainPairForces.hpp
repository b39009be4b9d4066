/// \file GrainPairForces.hpp
/// \brief LS-DEM narrow phase and contact forces for candidate grain pairs (Kawamoto et
///        al. 2016): one team per pair; the node grain's surface-node clusters and nodes
///        that survive the cheap culls are compacted in team scratch and each thread of the
///        team evaluates one survivor (for_candidate_nodes, kernels/TeamNodeCandidates.hpp).
///
/// For a pair (a, b) with a supplying the nodes, one relative transform
/// y = R_b^T R_a p + R_b^T (x_a - x_b) maps a's body-frame node p into b's body frame.
/// Culling, cheapest first: the pair's bounding spheres; each cluster's bounding sphere
/// against b's bounding sphere and b's body box; each node against b's bounding sphere,
/// b's body box and b's coarse grid of block minima (small, cache resident); the grid
/// probe's nearest-corner early exit. A node with interpolated phi_b(y) < 0 is a contact point
/// with penetration -phi_b, normal R_b grad(phi_b) / |grad(phi_b)| and the law's force.
///
/// Accumulation (ForceAccumulationTraits::pair_sums_in_scratch): host backends sum the
/// nodes' terms over the candidate list in a fixed order (bitwise reproducible). On
/// devices the pair's PairContactSums and the direction's constants (DirectionFrame) live
/// in team scratch and each contacting node adds its terms with shared-memory atomics,
/// so that no thread holds the reduction values and the constants in registers
/// (docs/cuda.md, "Kernel design").
///
/// Which grain supplies the nodes: the one with the smaller volume (ties: the pair's
/// first grain); in Symmetric mode both do, each direction weighted 1/2 (validation).
///
/// Interpolation of the level set at the nodes (ContactInterpolation, a template
/// parameter): Cubic (default) probes the trilinear value first (cheap exits) and, for
/// nodes within h/2 of the surface, takes value and gradient from the C1 tricubic
/// (LevelSetCubic): the normal force k_n delta grad(phi) is the exact derivative of
/// k_n delta^2 / 2 of a C1 potential (energy conserved) and the normal is second-order
/// accurate. Trilinear uses the trilinear value and its exact gradient (conservative,
/// cheaper, but normals off by up to ~h/(2R) radians, which e.g. deflects a head-on
/// sphere collision by ~1% of its energy at 40 cells per diameter).
/// TrilinearSmoothGradient pairs the trilinear value with the smooth gradient of
/// LevelSetInterp (accurate normals, not conservative).
#pragma once

#include "kernels/ContactLaw.hpp"
#include "kernels/ContactLists.hpp"
#include "kernels/DeviceMorphology.hpp"
#include "kernels/ForceAccumulationTraits.hpp"
#include "kernels/GrainState.hpp"
#include "kernels/LevelSetCubic.hpp"
#include "kernels/PairContactSums.hpp"
#include "kernels/PeriodicCell.hpp"
#include "kernels/Quaternion.hpp"
#include "kernels/TeamNodeCandidates.hpp"

namespace grainlab {

/// \brief How the contact kernels interpolate a level set at a node (see above).
enum class ContactInterpolation { Cubic, Trilinear, TrilinearSmoothGradient };

/// \brief Level-set sample at body-frame point y for a contact test: false when the
///        point is certainly not inside (grid probe exits, or value >= 0).
template <ContactInterpolation Interp, class GridPtr>
KOKKOS_INLINE_FUNCTION bool contact_sample(const GridPtr& phi, const LevelSetHeader& g, const Vec3& y,
                                           LevelSetSample& s) {
  // Nearest-corner exit: the interpolant is a convex combination of the corner values,
  // each at least (nearest value - its distance to the nearest corner) for a signed
  // distance; the weighted distance is at most 1.12 h (point at the cell centre). 1.3 h
  // leaves room for a gradient norm up to ~1.15 in the sampled field.
  const double threshold = 1.3 * g.h;
  constexpr LevelSetGradient scheme = Interp == ContactInterpolation::TrilinearSmoothGradient
                                          ? LevelSetGradient::Smooth
                                          : LevelSetGradient::Trilinear;
  if (!LevelSetInterp::probe<scheme>(phi, g, y.x, y.y, y.z, threshold, s)) return false;
  if (Interp == ContactInterpolation::Cubic) {
    // Tricubic and trilinear values differ by the trilinear error (~h^2 / (8 r) for a
    // surface curvature radius r): h/2 is a safe margin.
    if (!(s.value < 0.5 * g.h)) return false;
    LevelSetSample c;
    if (LevelSetCubic::sample(phi, g, y.x, y.y, y.z, c)) s = c;
  }
  return s.value < 0.0;
}

/// \brief Look up node `id` in the `n` old slots starting at `base`; returns its shear
///        history or zero.
template <class History>
KOKKOS_INLINE_FUNCTION Vec3 find_shear(const History& h, int64_t base, int n, int id) {
  for (int s = 0; s < n; ++s)
    if (h.node(base + s) == id) return Vec3{h.shear(base + s, 0), h.shear(base + s, 1), h.shear(base + s, 2)};
  return Vec3{0.0, 0.0, 0.0};
}

/// \brief Store node `id`'s new shear history in the next free slot of pair p.
template <class History>
KOKKOS_INLINE_FUNCTION void store_shear(const History& h, int p, int id, const Vec3& s) {
  const int slot = Kokkos::atomic_fetch_add(&h.count(p), 1);
  if (slot < h.capacity(p)) {
    const int64_t k = h.offset(p) + slot;
    h.node(k) = id;
    h.shear(k, 0) = s.x;
    h.shear(k, 1) = s.y;
    h.shear(k, 2) = s.z;
  }
}

/// \brief Force evaluation of all candidate grain pairs (functor of a TeamPolicy
///        parallel_reduce whose Max value is the largest history-slot shortfall).
///
/// Periodic (template): the second grain of pair p is taken at its image x + h n with
/// velocity v + L h n (n = pairs.image(p), h and L the cell of the pair's specimen,
/// `cells`), so a pair across the boundary sees exactly what it would see inside the
/// cell. Periodic = false is the wall-bounded kernel without any periodic code.
template <class ExecSpace, class Law, bool Symmetric,
          ContactInterpolation Interp = ContactInterpolation::Cubic, bool Periodic = false>
struct GrainPairForces {
  using memory_space = typename ExecSpace::memory_space;
  static_assert(Kokkos::SpaceAccessibility<ExecSpace, memory_space>::accessible,
                "grainlab::GrainPairForces: execution space cannot access its memory space");
  using policy_type = typename ForceAccumulationTraits<ExecSpace>::team_policy_type;
  using member_type = typename policy_type::member_type;
  using Traits = ForceAccumulationTraits<ExecSpace>;

  GrainState<memory_space> grains;
  DeviceMorphology<memory_space> morph;
  PairList<memory_space> pairs;
  ContactHistory<memory_space> history_in;
  ContactHistory<memory_space> history_out;
  PairResults<memory_space> results;
  Kokkos::View<typename Law::Params*, memory_space> law_table;  ///< n_mat x n_mat
  int n_materials;
  double dt;  ///< time over which relative velocities act (0: no history/dissipation increments)
  Kokkos::View<PeriodicCell*, memory_space> cells;  ///< per specimen (read when Periodic)

  /// \brief World-frame position and velocity offsets of the second grain's image.
  struct ImageOffset {
    Vec3 x, v;
  };
  KOKKOS_INLINE_FUNCTION ImageOffset image_offset(int p, int i) const {
    ImageOffset o{Vec3{0.0, 0.0, 0.0}, Vec3{0.0, 0.0, 0.0}};
    if constexpr (Periodic) {
      const PeriodicCell& c = cells(grains.specimen(i));
      o.x = c.shift(pairs.image(p, 0), pairs.image(p, 1), pairs.image(p, 2));
      o.v = c.gradient_times(o.x);
    }
    return o;
  }

  int team_pairs = 1;  ///< pairs per team (set by launch: ForceAccumulationTraits::launch_shape)

  /// \brief Launch over all pairs; returns the largest shortfall of history slots of any
  ///        pair (0: no overflow).
  int launch() const {
    int max_slots = 0;
    if (pairs.count == 0) return 0;
    GrainPairForces k = *this;
    k.team_pairs = Traits::launch_shape().pairs_per_team;
    auto policy = Traits::team_policy((pairs.count + k.team_pairs - 1) / k.team_pairs);
    policy.set_scratch_size(0, Kokkos::PerTeam(k.scratch_bytes()));
    Kokkos::parallel_reduce("grainlab::GrainPairForces::evaluate", policy, k, Kokkos::Max<int>(max_slots));
    return max_slots;
  }

  /// \brief The team's pairs order(first .. first + n - 1) (one on host backends).
  KOKKOS_INLINE_FUNCTION void operator()(const member_type& team, int& max_slots) const {
    const int first = team.league_rank() * team_pairs;
    // Host backends: one pair per team (team_pairs is 1), known at compile time.
    const int n = !Traits::pair_sums_in_scratch      ? 1
                  : pairs.count - first < team_pairs ? pairs.count - first
                                                     : team_pairs;
    const ContactTeamScratch scratch =
        open_contact_scratch<ExecSpace>(team, scratch_bytes(), scratch_candidates_offset(), team_pairs, n,
                                        [&](const int q) { history_out.count(pairs.order(first + q)) = 0; });
    if constexpr (!Traits::pair_sums_in_scratch) {
      // Host backends, one pair: a frozen specimen's pair has no contact (no frame, no
      // node tests; on devices its frame has no clusters, make_frame).
      const int p = pairs.order(first);
      if (grains.flags(pairs.first(p)) & kGrainFrozen) {
        finish(p, PairContactSums{});
        return;
      }
    }
    DirectionFrame local_frame;  // host backends: the one pair's frame
    DirectionFrame* frames = &local_frame;
    if constexpr (Traits::pair_sums_in_scratch)
      frames = reinterpret_cast<DirectionFrame*>(scratch.base + scratch_frames_offset());
    PairContactSums sums;  // host backends: the one pair's sums
    // One call site, so the node loop is inlined once: a larger instruction footprint
    // stalls the kernel on instruction fetch.
    const int directions = Symmetric ? 2 : 1;
#pragma unroll 1
    for (int d = 0; d < directions; ++d)
      direction(team, first, n, d, frames, sums, scratch.sums, scratch.candidates);
    Kokkos::parallel_for(Kokkos::TeamVectorRange(team, 0, n), [&](const int q) {
      const int p = pairs.order(first + q);
      if constexpr (Traits::pair_sums_in_scratch)
        finish(p, scratch.sums[q]);
      else
        finish(p, sums);
    });
    team.team_barrier();
    for (int q = 0; q < n; ++q) {
      const int p = pairs.order(first + q);
      const int over = history_out.count(p) - history_out.capacity(p);
      if (over > max_slots) max_slots = over;
    }
  }

  /// \brief Constants of one direction of a pair (the nodes of grain a against grain b's
  ///        level set) that every node test reads: in team scratch on devices, where they
  ///        would otherwise take a large share of every thread's registers.
  struct DirectionFrame {
    Mat3 Ra;    ///< rotation of a (body to world)
    Mat3 Rb;    ///< rotation of b (body to world)
    Mat3 Rrel;  ///< R_b^T R_a: a's body frame to b's
    Vec3 trel;  ///< R_b^T (x_a - x_b)
    Vec3 dab;   ///< x_a - x_b (world; image offset included)
    Vec3 va, vb, wa, wb;
    LevelSetHeader hb;
    MorphologyCull cb;
    typename Law::Params prm;
    double reach2;  ///< (bounding radius of b + h)^2
    double reach;   ///< bounding radius of b + h
    double weight;
    int64_t hbase;  ///< first history slot of the pair
    int p;          ///< the pair
    int hcount;     ///< valid old history slots
    int node0;      ///< first node of a's morphology
    int id_base;    ///< history key of a's first node
    int c0, c1;     ///< a's clusters (c1 = c0 when the bounding spheres do not overlap)
    bool a_is_first;
  };

  /// \brief Team-scratch layout per team: on devices the pairs' sums, then their
  ///        direction frames; on every backend the node candidates (TeamNodeCandidates).
  KOKKOS_INLINE_FUNCTION size_t scratch_frames_offset() const {
    return team_pairs * align_scratch(sizeof(PairContactSums));
  }
  KOKKOS_INLINE_FUNCTION size_t scratch_candidates_offset() const {
    return Traits::pair_sums_in_scratch
               ? scratch_frames_offset() + team_pairs * align_scratch(sizeof(DirectionFrame))
               : 0;
  }
  KOKKOS_INLINE_FUNCTION size_t scratch_bytes() const {
    return scratch_candidates_offset() + TeamNodeCandidates::bytes(team_pairs);
  }

  /// \brief Frame of direction d of pair p: the nodes of the pair's first grain against
  ///        the second's level set, or the reverse (nodes_from_second, or d = 1 in
  ///        Symmetric mode, each direction weighted 1/2). The second grain is taken at its
  ///        image (Periodic).
  KOKKOS_INLINE_FUNCTION DirectionFrame make_frame(int p, int d) const {
    DirectionFrame f;
    const int i = pairs.first(p), j = pairs.second(p);
    const bool a_is_first = Symmetric ? d == 0 : !pairs.nodes_from_second(p);
    const int a = a_is_first ? i : j, b = a_is_first ? j : i;
    const int ma = grains.morphology(a), mb = grains.morphology(b);
    Vec3 xa{grains.position(a, 0), grains.position(a, 1), grains.position(a, 2)};
    Vec3 xb{grains.position(b, 0), grains.position(b, 1), grains.position(b, 2)};
    f.va = Vec3{grains.velocity(a, 0), grains.velocity(a, 1), grains.velocity(a, 2)};
    f.vb = Vec3{grains.velocity(b, 0), grains.velocity(b, 1), grains.velocity(b, 2)};
    if constexpr (Periodic) {
      const ImageOffset img = image_offset(p, i);
      if (a_is_first) {
        xb += img.x;
        f.vb += img.v;
      } else {
        xa += img.x;
        f.va += img.v;
      }
    }
    f.dab = xa - xb;
    f.p = p;
    const double ra = morph.bounding_radius(ma), rb = morph.bounding_radius(mb);
    // Every field is set either way: an early return with a partly set frame raises the
    // CUDA kernel's register count to the maximum (docs/cuda.md, "Kernel design").
    const bool spheres_overlap = norm2(f.dab) < (ra + rb) * (ra + rb);
    const Quat qa{grains.orientation(a, 0), grains.orientation(a, 1), grains.orientation(a, 2),
                  grains.orientation(a, 3)};
    const Quat qb{grains.orientation(b, 0), grains.orientation(b, 1), grains.orientation(b, 2),
                  grains.orientation(b, 3)};
    f.Ra = rotation_matrix(qa);
    f.Rb = rotation_matrix(qb);
    f.Rrel = transpose_times(f.Rb, f.Ra);
    f.trel = transpose_times(f.Rb, f.dab);
    f.wa = Vec3{grains.angular_velocity(a, 0), grains.angular_velocity(a, 1), grains.angular_velocity(a, 2)};
    f.wb = Vec3{grains.angular_velocity(b, 0), grains.angular_velocity(b, 1), grains.angular_velocity(b, 2)};
    f.hb = morph.grid(mb);
    f.cb = morph.cull(mb);
    f.prm = law_table(grains.material(i) * n_materials + grains.material(j));
    f.reach = rb + f.hb.h;
    f.reach2 = f.reach * f.reach;
    f.weight = Symmetric ? 0.5 : 1.0;
    f.hbase = history_in.offset(p);
    const int hcap = history_in.capacity(p);
    f.hcount = history_in.count(p) < hcap ? history_in.count(p) : hcap;
    f.node0 = morph.node_offset(ma);
    // History keys: a's nodes from 0, or in Symmetric mode j's nodes after i's.
    f.id_base =
        d == 0 ? 0 : morph.node_offset(grains.morphology(i) + 1) - morph.node_offset(grains.morphology(i));
    f.c0 = morph.cluster_offset(ma);
    // Devices: a frozen specimen's pairs (both grains frozen) have no clusters, no
    // contact (host backends return before the frame, operator()).
    const bool frozen = Traits::pair_sums_in_scratch && (grains.flags(i) & kGrainFrozen);
    f.c1 = spheres_overlap && !frozen ? morph.cluster_offset(ma + 1) : f.c0;
    f.a_is_first = a_is_first;
    return f;
  }

  /// \brief Direction d of the team's n pairs order(first ..): the nodes of each pair's
  ///        node grain a against the level set of b, accumulated into sums (host, one
  ///        pair), or atomically into the pairs' `shared` sums when
  ///        Traits::pair_sums_in_scratch. `frames` holds the pairs' DirectionFrame (team
  ///        scratch on devices), `list` the team's candidate scratch (for_candidate_nodes).
  KOKKOS_INLINE_FUNCTION void direction(const member_type& team, int first, int n, int d,
                                        DirectionFrame* frames, PairContactSums& sums,
                                        PairContactSums* shared, const TeamNodeCandidates& list) const {
    Kokkos::parallel_for(Kokkos::TeamVectorRange(team, 0, n),
                         [&](const int q) { frames[q] = make_frame(pairs.order(first + q), d); });
    team.team_barrier();
    const double step = dt;
    const auto& m = morph;
    const auto& hin = history_in;
    const auto& hout = history_out;
    auto clusters = [&](const int q) { return ClusterSpan{frames[q].c0, frames[q].c1}; };
    // Cluster culling: its bounding sphere against b's bounding sphere, then b's box.
    auto cluster_may_touch = [&](const int q, const int c) {
      const DirectionFrame& F = frames[q];
      const Vec3 cc{m.cluster_center(c, 0), m.cluster_center(c, 1), m.cluster_center(c, 2)};
      const Vec3 yc = F.Rrel * cc + F.trel;
      const double rcl = m.cluster_radius(c);
      const double rc = F.reach + rcl;
      if (norm2(yc) > rc * rc) return false;
      const double ex = kmath::fmax(kmath::fmax(F.cb.box_lo[0] - yc.x, yc.x - F.cb.box_hi[0]), 0.0);
      const double ey = kmath::fmax(kmath::fmax(F.cb.box_lo[1] - yc.y, yc.y - F.cb.box_hi[1]), 0.0);
      const double ez = kmath::fmax(kmath::fmax(F.cb.box_lo[2] - yc.z, yc.z - F.cb.box_hi[2]), 0.0);
      return ex * ex + ey * ey + ez * ez <= rcl * rcl;
    };
    auto node_body = [&](const int k) { return Vec3{m.node(k, 0), m.node(k, 1), m.node(k, 2)}; };
    // Node culling: b's bounding sphere, box and coarse grid.
    auto node_may_touch = [&](const int q, const int k) {
      const DirectionFrame& F = frames[q];
      const Vec3 y = F.Rrel * node_body(k) + F.trel;
      return !(norm2(y) > F.reach2 || m.certainly_outside(F.cb, F.hb, y.x, y.y, y.z));
    };
    // Node k of a against b's level set; a contacting node's terms go to sink.
    auto node_contact = [&](const int q, const int k, const auto& sink) {
      const DirectionFrame& F = frames[q];
      const Vec3 pk = node_body(k);
      const Vec3 y = F.Rrel * pk + F.trel;
      LevelSetSample s;
      if (!contact_sample<Interp>(m.phi, F.hb, y, s)) return;
      const Vec3 grad = F.Rb * Vec3{s.grad[0], s.grad[1], s.grad[2]};
      const double gl = norm(grad);
      if (!(gl > 0.0)) return;
      const Vec3 nrm = (1.0 / gl) * grad;
      const Vec3 r_a = F.Ra * pk;
      const Vec3 r_b = F.dab + r_a;
      const Vec3 v_rel = (F.va + cross(F.wa, r_a)) - (F.vb + cross(F.wb, r_b));
      const int id = F.id_base + (k - F.node0);
      Vec3 shear = find_shear(hin, F.hbase, F.hcount, id);
      const NodeContactResult res = Law::node(F.prm, -s.value, grad, nrm, v_rel, step, shear);
      if (F.prm.mu > 0.0) store_shear(hout, F.p, id, shear);
      const double w = F.weight;
      sink(NodeTerms{w * res.force, r_a, r_b, nrm, dot(v_rel, nrm), w * res.normal_stiffness,
                     w * res.elastic_energy, w * res.friction_dissipation, -s.value, F.a_is_first});
    };
    // Ends with a team barrier: the frames are rewritten by the next direction (Symmetric).
    for_candidate_nodes<ExecSpace>(team, list, m, n, clusters, cluster_may_touch, node_may_touch,
                                   node_contact, sums, shared);
  }

  /// \brief Apply the pair damping and write the pair's results.
  KOKKOS_INLINE_FUNCTION void finish(int p, const PairContactSums& s) const {
    const int i = pairs.first(p), j = pairs.second(p);
    const Vec3 xi{grains.position(i, 0), grains.position(i, 1), grains.position(i, 2)};
    const typename Law::Params prm = law_table(grains.material(i) * n_materials + grains.material(j));
    const double meff = effective_mass(grains.mass(i), grains.flags(i) & kGrainFixed, grains.mass(j),
                                       grains.flags(j) & kGrainFixed);
    const double F = Law::pair_damping_factor(prm, meff, s.stiffness);
    double w[9];
    s.first_moment(F, w);
    const Vec3 f{s.force[0] - F * s.damp_force[0], s.force[1] - F * s.damp_force[1], s.force[2] - F * s.damp_force[2]};
    // The second grain's arms are the first's less l = x_second (its image) - x_first.
    Vec3 l = Vec3{grains.position(j, 0), grains.position(j, 1), grains.position(j, 2)} - xi;
    if constexpr (Periodic) l += image_offset(p, i).x;
    const Vec3 ti = PairContactSums::axial(w), tj = cross(l, f) - ti;
    const double fv[3] = {f.x, f.y, f.z}, tiv[3] = {ti.x, ti.y, ti.z}, tjv[3] = {tj.x, tj.y, tj.z};
    for (int d = 0; d < 3; ++d) {
      results.force(p, d) = fv[d];
      results.torque_first(p, d) = tiv[d];
      results.torque_second(p, d) = tjv[d];
    }
    s.write_summary(results, p, xi, F, dt, w);
  }
};

}  // namespace grainlab
