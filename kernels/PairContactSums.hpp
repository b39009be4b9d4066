/// \file PairContactSums.hpp
/// \brief Team-reduction value of one contact pair: elastic force and torques, the
///        pair's damping sums (scaled once the pair's stiffness is known), mean contact
///        point and normal, energies.
#pragma once

#include "kernels/Vec3.hpp"

namespace grainlab {

/// \brief Terms of one contacting node of grain a (the node grain) against grain b or
///        a wall, as PairContactSums adds them.
struct NodeTerms {
  Vec3 force;        ///< force on a (weighted) [N]
  Vec3 r_a, r_b;     ///< contact point relative to a's and b's centroids (world) [m]
  Vec3 normal;       ///< unit normal acting on a
  double vn;         ///< v_rel . normal [m/s]
  double stiffness;  ///< weighted normal stiffness [N/m]
  double energy;     ///< weighted elastic energy [J]
  double slip;       ///< weighted slip dissipation [J]
  double depth;      ///< penetration depth (enters max_depth) [m]
  bool a_is_first;   ///< whether the node grain is the pair's first grain
};

/// \brief Sums over the contacting nodes of one pair, expressed on the pair's first
///        grain (or the grain of a grain-wall pair).
///
/// The viscous force of node k is -F k_k (v_rel,k . n_k) n_k with a pair factor F that
/// depends on sum_k k_k, so the node loop accumulates the unscaled sums damp_* and the
/// pair applies -F damp_* afterwards.
struct PairContactSums {
  double force[3];          ///< elastic + frictional force on first [N]
  double torque_first[3];   ///< [N m]
  double torque_second[3];  ///< [N m]
  double damp_force[3];     ///< sum k (v.n) n, on first
  double damp_torque_first[3];
  double damp_torque_second[3];
  double stiffness;       ///< sum of nodes' normal stiffness [N/m]
  double damp_power;      ///< sum k (v.n)^2
  double point[3];        ///< sum of contact points relative to first's centroid [m]
  double normal[3];       ///< sum of unit normals acting on first
  double elastic_energy;  ///< [J]
  double friction;        ///< slip dissipation [J]
  double max_depth;       ///< largest node penetration depth [m] (joined by max, not summed)
  int count;              ///< contacting nodes

  KOKKOS_INLINE_FUNCTION PairContactSums() { clear(); }
  KOKKOS_INLINE_FUNCTION void clear() {
    for (int d = 0; d < 3; ++d) {
      force[d] = torque_first[d] = torque_second[d] = 0.0;
      damp_force[d] = damp_torque_first[d] = damp_torque_second[d] = 0.0;
      point[d] = normal[d] = 0.0;
    }
    stiffness = damp_power = elastic_energy = friction = max_depth = 0.0;
    count = 0;
  }
  KOKKOS_INLINE_FUNCTION PairContactSums& operator+=(const PairContactSums& o) {
    add_into(*this, o);
    return *this;
  }
  /// Kokkos 3.4 team reductions join through volatile references.
  KOKKOS_INLINE_FUNCTION void operator+=(const volatile PairContactSums& o) volatile { add_into(*this, o); }

  /// \brief Add one contacting node: plain updates of a thread's own sums, or (Atomic)
  ///        atomic updates of every field, for the sums of one pair shared by all threads
  ///        of a team (device team scratch; ForceAccumulationTraits::pair_sums_in_scratch).
  template <bool Atomic = false>
  KOKKOS_INLINE_FUNCTION void add_node(const NodeTerms& t) {
    const Vec3 &f = t.force, &r_a = t.r_a, &r_b = t.r_b, &n = t.normal;
    const Vec3 ta = cross(r_a, f), tb = cross(r_b, -f);
    const double dv = t.stiffness * t.vn;
    const Vec3 dta = dv * cross(r_a, n), dtb = (-dv) * cross(r_b, n);
    const bool a_is_first = t.a_is_first;
    const double s = a_is_first ? 1.0 : -1.0;
    const Vec3& tf = a_is_first ? ta : tb;
    const Vec3& ts = a_is_first ? tb : ta;
    const Vec3& dtf = a_is_first ? dta : dtb;
    const Vec3& dts = a_is_first ? dtb : dta;
    const Vec3& rf = a_is_first ? r_a : r_b;
    const double fv[3] = {f.x, f.y, f.z}, nv[3] = {n.x, n.y, n.z};
    const double tfv[3] = {tf.x, tf.y, tf.z}, tsv[3] = {ts.x, ts.y, ts.z};
    const double dtfv[3] = {dtf.x, dtf.y, dtf.z}, dtsv[3] = {dts.x, dts.y, dts.z},
                 rfv[3] = {rf.x, rf.y, rf.z};
    for (int d = 0; d < 3; ++d) {
      accumulate<Atomic>(force[d], s * fv[d]);
      accumulate<Atomic>(torque_first[d], tfv[d]);
      accumulate<Atomic>(torque_second[d], tsv[d]);
      accumulate<Atomic>(damp_force[d], s * dv * nv[d]);
      accumulate<Atomic>(damp_torque_first[d], dtfv[d]);
      accumulate<Atomic>(damp_torque_second[d], dtsv[d]);
      accumulate<Atomic>(point[d], rfv[d]);
      accumulate<Atomic>(normal[d], s * nv[d]);
    }
    accumulate<Atomic>(stiffness, t.stiffness);
    accumulate<Atomic>(damp_power, t.stiffness * t.vn * t.vn);
    accumulate<Atomic>(elastic_energy, t.energy);
    accumulate<Atomic>(friction, t.slip);
    if constexpr (Atomic) {
      Kokkos::atomic_fetch_max(&max_depth, t.depth);
      Kokkos::atomic_add(&count, 1);
    } else {
      if (t.depth > max_depth) max_depth = t.depth;
      count += 1;
    }
  }

 private:
  template <bool Atomic>
  KOKKOS_INLINE_FUNCTION static void accumulate(double& target, double v) {
    if constexpr (Atomic)
      Kokkos::atomic_add(&target, v);
    else
      target += v;
  }

 public:
  /// \brief a += o field by field (shared by the plain and the volatile join).
  template <class A, class B>
  KOKKOS_INLINE_FUNCTION static void add_into(A& a, const B& o) {
    for (int d = 0; d < 3; ++d) {
      a.force[d] += o.force[d];
      a.torque_first[d] += o.torque_first[d];
      a.torque_second[d] += o.torque_second[d];
      a.damp_force[d] += o.damp_force[d];
      a.damp_torque_first[d] += o.damp_torque_first[d];
      a.damp_torque_second[d] += o.damp_torque_second[d];
      a.point[d] += o.point[d];
      a.normal[d] += o.normal[d];
    }
    a.stiffness += o.stiffness;
    a.damp_power += o.damp_power;
    a.elastic_energy += o.elastic_energy;
    a.friction += o.friction;
    if (o.max_depth > a.max_depth) a.max_depth = o.max_depth;
    a.count += o.count;
  }

  /// \brief Write the pair summary shared by grain-grain and grain-wall results: mean
  ///        contact point (world, from the first grain's centroid x), unit mean normal,
  ///        node count, elastic energy, slip dissipation, the damping dissipation
  ///        F * damp_power * dt of this step and the largest node penetration.
  template <class Results>
  KOKKOS_INLINE_FUNCTION void write_summary(const Results& results, int p, const Vec3& x, double F,
                                            double dt) const {
    const double nn = kmath::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
    const double inv_c = count > 0 ? 1.0 / count : 0.0;
    const double xc[3] = {x.x, x.y, x.z};
    for (int d = 0; d < 3; ++d) {
      results.point(p, d) = xc[d] + point[d] * inv_c;
      results.normal(p, d) = nn > 0.0 ? normal[d] / nn : 0.0;
    }
    results.node_count(p) = count;
    results.elastic_energy(p) = elastic_energy;
    results.friction_increment(p) = friction;
    results.damping_increment(p) = F * damp_power * dt;
    results.max_penetration(p) = max_depth;
  }
};

/// \brief Where a contacting node's terms go: a thread's own sums (Atomic = false) or the
///        team's shared sums in scratch (Atomic = true).
template <bool Atomic>
struct NodeSumSink {
  PairContactSums* sums;
  KOKKOS_INLINE_FUNCTION void operator()(const NodeTerms& t) const { sums->template add_node<Atomic>(t); }
};

}  // namespace grainlab

namespace Kokkos {
/// \brief Identity of the sum reduction over PairContactSums (all zero).
template <>
struct reduction_identity<grainlab::PairContactSums> {
  KOKKOS_FORCEINLINE_FUNCTION static grainlab::PairContactSums sum() { return grainlab::PairContactSums(); }
};

}  // namespace Kokkos
