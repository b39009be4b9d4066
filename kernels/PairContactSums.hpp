/// \file PairContactSums.hpp
/// \brief Team-reduction value of one contact pair: elastic force and first moment of
///        force (which holds the torque), the pair's damping sums (scaled once the pair's
///        stiffness is known), mean contact point and normal, energies.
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
///
/// The first moment w = sum_k f_k (x) r_k (row-major, f on first, r from first's centroid)
/// holds the torque on first, t = r x f summed: t_x = w_zy - w_yz, t_y = w_xz - w_zx,
/// t_z = w_yx - w_xy (axial()); the second grain's torque follows as -t + l x f with
/// l = x_second - x_first (its image), since its arms are r - l.
struct PairContactSums {
  double force[3];        ///< elastic + frictional force on first [N]
  double damp_force[3];   ///< sum k (v.n) n, on first
  double moment[9];       ///< sum f (x) r on first, row-major [N m]
  double damp_moment[9];  ///< sum k (v.n) n (x) r, on first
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
    for (int d = 0; d < 3; ++d) force[d] = damp_force[d] = point[d] = normal[d] = 0.0;
    for (int k = 0; k < 9; ++k) moment[k] = damp_moment[k] = 0.0;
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
    const Vec3 &f = t.force, &n = t.normal;
    const double dv = t.stiffness * t.vn;
    const bool a_is_first = t.a_is_first;
    const double s = a_is_first ? 1.0 : -1.0;
    const Vec3& rf = a_is_first ? t.r_a : t.r_b;
    const double fv[3] = {s * f.x, s * f.y, s * f.z}, nv[3] = {s * n.x, s * n.y, s * n.z},
                 rfv[3] = {rf.x, rf.y, rf.z};
    for (int d = 0; d < 3; ++d) {
      accumulate<Atomic>(force[d], fv[d]);
      accumulate<Atomic>(damp_force[d], dv * nv[d]);
      accumulate<Atomic>(point[d], rfv[d]);
      accumulate<Atomic>(normal[d], nv[d]);
    }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        accumulate<Atomic>(moment[3 * i + j], fv[i] * rfv[j]);
        accumulate<Atomic>(damp_moment[3 * i + j], dv * nv[i] * rfv[j]);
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

  /// \brief The pair's first moment on first with its damping, w = moment - F damp_moment.
  KOKKOS_INLINE_FUNCTION void first_moment(const double F, double* w) const {
    for (int k = 0; k < 9; ++k) w[k] = moment[k] - F * damp_moment[k];
  }
  /// \brief The torque sum r x f held in a first moment w (row-major).
  KOKKOS_INLINE_FUNCTION static Vec3 axial(const double* w) {
    return Vec3{w[7] - w[5], w[2] - w[6], w[3] - w[1]};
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
      a.damp_force[d] += o.damp_force[d];
      a.point[d] += o.point[d];
      a.normal[d] += o.normal[d];
    }
    for (int k = 0; k < 9; ++k) {
      a.moment[k] += o.moment[k];
      a.damp_moment[k] += o.damp_moment[k];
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
  ///        node count, the symmetric part of the first moment w (first_moment), elastic
  ///        energy, slip dissipation, the damping dissipation F * damp_power * dt of this
  ///        step and the largest node penetration.
  template <class Results>
  KOKKOS_INLINE_FUNCTION void write_summary(const Results& results, int p, const Vec3& x, double F, double dt,
                                            const double* w) const {
    const double nn = kmath::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
    const double inv_c = count > 0 ? 1.0 / count : 0.0;
    const double xc[3] = {x.x, x.y, x.z};
    for (int d = 0; d < 3; ++d) {
      results.point(p, d) = xc[d] + point[d] * inv_c;
      results.normal(p, d) = nn > 0.0 ? normal[d] / nn : 0.0;
    }
    results.moment_first(p, 0) = w[0];
    results.moment_first(p, 1) = w[4];
    results.moment_first(p, 2) = w[8];
    results.moment_first(p, 3) = 0.5 * (w[5] + w[7]);
    results.moment_first(p, 4) = 0.5 * (w[2] + w[6]);
    results.moment_first(p, 5) = 0.5 * (w[1] + w[3]);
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
