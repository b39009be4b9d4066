/// \file HomogenizationNodes.hpp
/// \brief Per-node contact records of the grain pairs of a DEM state (issue #6: node
///        contacts kept per node as well as aggregated per pair). The engine keeps only
///        per-pair sums, so this pass re-evaluates the contacting nodes of every pair in
///        contact at the current configuration with the engine's own narrow-phase test
///        (contact_sample) and contact law (Law::node, dt = 0, the stored tangential
///        history of the node): the elastic + frictional force of each node, exactly what
///        the last force evaluation summed. The pair's viscous damping is a pair-level term
///        (it used the half-step velocities of that evaluation) and is not split per node.
///        Two passes over the pairs (count, then fill at scanned offsets), one thread per
///        pair, nodes in morphology order: deterministic. Periodic pairs use the engine's
///        per-pair world shift of the second grain. Layout: docs/homogenization.md.
#pragma once

#include <cstdint>

#include "kernels/ContactLists.hpp"
#include "kernels/DeviceMorphology.hpp"
#include "kernels/GrainPairForces.hpp"
#include "kernels/GrainState.hpp"
#include "kernels/KokkosCompat.hpp"
#include "kernels/Quaternion.hpp"

namespace grainlab {

/// \brief Per-node records (SoA, one entry per contacting node). Vectors act on / point
///        into the pair's first grain.
template <class MemorySpace>
struct NodeContactRecords {
  using Vec3View = Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace>;
  Kokkos::View<int32_t*, MemorySpace> pair;  ///< candidate pair index
  Kokkos::View<int32_t*, MemorySpace> node;  ///< node id (history id: node grain's morphology; symmetric
                                             ///< mode: + n_nodes(first) for the second grain's nodes)
  Kokkos::View<uint8_t*, MemorySpace> node_first;  ///< 1: the node belongs to the first grain
  Vec3View point;                                  ///< node position (world) [m]
  Vec3View normal;                                 ///< unit normal acting on the first grain
  Vec3View force;  ///< elastic + frictional force on the first grain [N] (weighted 1/2 in symmetric mode)
  Kokkos::View<double*, MemorySpace> normal_force;  ///< f . n [N] (compression positive)
  Vec3View tangential_force;                        ///< f - (f . n) n [N]
  Kokkos::View<uint8_t*, MemorySpace> sliding;      ///< 1: tangential force at the Coulomb cap (within 1e-9)
  Kokkos::View<double*, MemorySpace> mobilized;     ///< |f_t| / (mu f_n) (0 when mu = 0)
  int count = 0;
};

/// \brief Node re-evaluation of the pairs in contact (count when `records.pair` is
///        empty, else fill at `offset`).
template <class MemorySpace, class Law, ContactInterpolation Interp>
struct HomogNodeContacts {
  GrainState<MemorySpace> grains;
  DeviceMorphology<MemorySpace> morph;
  PairList<MemorySpace> pairs;
  ContactHistory<MemorySpace> history;  ///< the engine's current (post-evaluation) history
  PairResults<MemorySpace> results;
  Kokkos::View<typename Law::Params*, MemorySpace> law_table;
  int n_materials;
  bool symmetric;
  Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace> pair_shift;  ///< h n of the second grain
  bool periodic;
  Kokkos::View<int32_t*, MemorySpace> counts;
  Kokkos::View<int64_t*, MemorySpace> offset;
  NodeContactRecords<MemorySpace> out;
  bool fill;

  KOKKOS_INLINE_FUNCTION Vec3 position(int g) const {
    return Vec3{grains.position(g, 0), grains.position(g, 1), grains.position(g, 2)};
  }
  KOKKOS_INLINE_FUNCTION Quat orientation(int g) const {
    return Quat{grains.orientation(g, 0), grains.orientation(g, 1), grains.orientation(g, 2),
                grains.orientation(g, 3)};
  }

  /// \brief Nodes of a against b's level set; returns the next record index.
  KOKKOS_INLINE_FUNCTION int64_t direction(int p, int a, int b, int id_base, double weight, bool a_is_first,
                                           const Vec3& xa, const Vec3& xb, int64_t k_out) const {
    const typename Law::Params prm =
        law_table(grains.material(pairs.first(p)) * n_materials + grains.material(pairs.second(p)));
    const int ma = grains.morphology(a), mb = grains.morphology(b);
    const Mat3 Ra = rotation_matrix(orientation(a)), Rb = rotation_matrix(orientation(b));
    const Mat3 Rrel = transpose_times(Rb, Ra);
    const Vec3 trel = transpose_times(Rb, xa - xb);
    const LevelSetHeader hb = morph.grid(mb);
    const double reach = morph.bounding_radius(mb) + hb.h;
    const int node0 = morph.node_offset(ma), node1 = morph.node_offset(ma + 1);
    const int64_t hbase = history.offset(p);
    const int hcap = history.capacity(p);
    const int hcount = history.count(p) < hcap ? history.count(p) : hcap;
    const double s1 = a_is_first ? 1.0 : -1.0;
    for (int k = node0; k < node1; ++k) {
      const Vec3 pk{morph.node(k, 0), morph.node(k, 1), morph.node(k, 2)};
      const Vec3 y = Rrel * pk + trel;
      if (norm2(y) > reach * reach) continue;
      LevelSetSample s;
      if (!contact_sample<Interp>(morph.phi, hb, y, s)) continue;
      const Vec3 grad = Rb * Vec3{s.grad[0], s.grad[1], s.grad[2]};
      const double gl = norm(grad);
      if (!(gl > 0.0)) continue;
      if (fill) {
        const Vec3 n = (1.0 / gl) * grad;
        const int id = id_base + (k - node0);
        Vec3 shear = find_shear(history, hbase, hcount, id);
        const NodeContactResult res = Law::node(prm, -s.value, grad, n, Vec3{0.0, 0.0, 0.0}, 0.0, shear);
        const Vec3 f = (s1 * weight) * res.force, n1 = s1 * n, x = xa + Ra * pk;
        const double fn = dot(f, n1);
        const Vec3 ft = f - fn * n1;
        const double cap = prm.mu * kmath::fabs(fn);
        out.pair(k_out) = p;
        out.node(k_out) = id;
        out.node_first(k_out) = a_is_first ? 1 : 0;
        const double xv[3] = {x.x, x.y, x.z}, nv[3] = {n1.x, n1.y, n1.z}, fv[3] = {f.x, f.y, f.z},
                     tv[3] = {ft.x, ft.y, ft.z};
        for (int d = 0; d < 3; ++d) {
          out.point(k_out, d) = xv[d];
          out.normal(k_out, d) = nv[d];
          out.force(k_out, d) = fv[d];
          out.tangential_force(k_out, d) = tv[d];
        }
        out.normal_force(k_out) = fn;
        out.sliding(k_out) = (prm.mu > 0.0 && norm(ft) >= cap * (1.0 - 1e-9)) ? 1 : 0;
        out.mobilized(k_out) = (prm.mu > 0.0 && fn > 0.0) ? norm(ft) / cap : 0.0;
      }
      ++k_out;
    }
    return k_out;
  }

  KOKKOS_INLINE_FUNCTION void operator()(const int p) const {
    int64_t k = fill ? offset(p) : 0;
    const int64_t k0 = k;
    if (results.node_count(p) > 0) {
      const int i = pairs.first(p), j = pairs.second(p);
      const Vec3 xi = position(i);
      Vec3 xj = position(j);
      if (periodic) xj += Vec3{pair_shift(p, 0), pair_shift(p, 1), pair_shift(p, 2)};
      if (symmetric) {
        k = direction(p, i, j, 0, 0.5, true, xi, xj, k);
        const int ni = morph.node_offset(grains.morphology(i) + 1) - morph.node_offset(grains.morphology(i));
        k = direction(p, j, i, ni, 0.5, false, xj, xi, k);
      } else if (pairs.nodes_from_second(p)) {
        k = direction(p, j, i, 0, 1.0, false, xj, xi, k);
      } else {
        k = direction(p, i, j, 0, 1.0, true, xi, xj, k);
      }
    }
    if (!fill) counts(p) = static_cast<int32_t>(k - k0);
  }
};

/// \brief Exclusive scan of the per-pair node counts into offsets.
template <class MemorySpace>
struct NodeContactOffsets {
  Kokkos::View<int32_t*, MemorySpace> counts;
  Kokkos::View<int64_t*, MemorySpace> offset;
  KOKKOS_INLINE_FUNCTION void operator()(const int p, int64_t& sum, const bool final) const {
    if (final) offset(p) = sum;
    sum += counts(p);
  }
};

}  // namespace grainlab
