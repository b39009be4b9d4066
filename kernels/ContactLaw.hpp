/// \file ContactLaw.hpp
/// \brief Per-node contact laws of LS-DEM (thesis Appendix 3.A, Eqs. 3.13-3.14 and
///        4.18-4.20): a Hookean normal spring, a tangential spring with history capped
///        by Coulomb friction, and viscous normal damping set from a coefficient of
///        restitution.
///
/// A law is a small POD struct with a POD `Params` and two static members that the
/// contact kernels call (they know nothing else about the law):
///  - node(params, penetration, gradient, normal, v_rel, dt, shear) -> NodeContactResult:
///    the elastic force on the node-supplying grain for one contacting node, updating
///    that node's tangential history `shear` in place;
///  - pair_damping_factor(params, m_eff, stiffness_sum): scalar F such that every node
///    of the pair gets the viscous force -F k_node (v_rel . n) n (see below).
/// A new law (e.g. Hertz-Mindlin) is another struct with the same members; the kernels
/// take it as a template parameter.
#pragma once

#include "kernels/Vec3.hpp"

namespace grainlab {

/// \brief What a law returns for one contacting node.
struct NodeContactResult {
  Vec3 force;                   ///< elastic + frictional force on the node-supplying grain [N]
  double normal_stiffness;      ///< d|f_n|/d(penetration) of this node [N/m] (weights the damping)
  double elastic_energy;        ///< energy stored in the node's springs after the update [J] (Eq. 4.25)
  double friction_dissipation;  ///< energy dissipated by Coulomb slip during this update [J] (Eq. 4.24)
};

/// \brief Hookean normal spring + Coulomb-capped tangential spring + viscous normal
///        damping.
///
/// For a node with penetration delta = -phi > 0 into the other grain's level set,
/// with g the world-frame gradient of the interpolated level set and n = g / |g|:
///  - normal force f_n = k_n delta g. With |g| = 1 (a signed distance) this is Eq. 4.19;
///    using the exact gradient of the interpolant makes it the exact derivative of the
///    node potential k_n delta^2 / 2, so undamped, frictionless runs conserve energy.
///  - tangential history ds (world frame): rotated into the current tangent plane
///    (projected, magnitude kept), incremented by the tangential relative displacement
///    v_t dt, trial force -k_t ds, capped at mu |f_n| (Eq. 4.20); on slip ds is scaled
///    back to the cap and the slip work mu |f_n| |slip| is the frictional dissipation.
///  - damping: the pair's nodes share one dashpot 2 zeta sqrt(m_eff K) with K = sum of
///    the nodes' k_n (the pair's effective normal stiffness), split in proportion to
///    k_n: a contact with a constant number of nodes then has exactly the restitution
///    that zeta was computed from, whatever that number is.
struct HookeanCoulomb {
  /// \brief Parameters of one material pair.
  struct Params {
    double kn;             ///< normal stiffness per node [N/m]
    double kt;             ///< tangential stiffness per node [N/m]
    double mu;             ///< Coulomb friction coefficient (0: frictionless)
    double damping_ratio;  ///< zeta of the pair's normal dashpot (from the restitution)
  };

  /// \brief Elastic/frictional force of one node; updates `shear` (ds, world frame).
  /// \param delta penetration (> 0) [m]
  /// \param grad world-frame level-set gradient at the node (unit length for an exact SDF)
  /// \param n unit normal grad/|grad|, pointing from the level-set grain to the node grain
  /// \param v_rel velocity of the node-grain material point minus the other's [m/s]
  /// \param dt time over which v_rel acts [s] (0 for a force evaluation without motion)
  KOKKOS_INLINE_FUNCTION static NodeContactResult node(const Params& p, double delta, const Vec3& grad,
                                                       const Vec3& n, const Vec3& v_rel, double dt,
                                                       Vec3& shear) {
    NodeContactResult r;
    const Vec3 fn = (p.kn * delta) * grad;
    const double fn_mag = p.kn * delta * norm(grad);
    r.normal_stiffness = p.kn;
    r.friction_dissipation = 0.0;
    double elastic = 0.5 * p.kn * delta * delta;
    if (p.mu > 0.0 && p.kt > 0.0) {
      // Rotate the history into the new tangent plane, keeping its length.
      const double old_len2 = norm2(shear);
      Vec3 s = shear - dot(shear, n) * n;
      const double new_len2 = norm2(s);
      if (new_len2 > 0.0 && old_len2 > 0.0) s = kmath::sqrt(old_len2 / new_len2) * s;
      const Vec3 vt = v_rel - dot(v_rel, n) * n;
      s += dt * vt;
      Vec3 ft = (-p.kt) * s;
      const double ft_mag = norm(ft);
      const double cap = p.mu * fn_mag;
      if (ft_mag > cap) {
        const double scale = ft_mag > 0.0 ? cap / ft_mag : 0.0;
        const Vec3 s_capped = scale * s;
        // Slip = trial minus capped history (collinear); work = cap * |slip|.
        r.friction_dissipation = cap * norm(s - s_capped);
        s = s_capped;
        ft = scale * ft;
      }
      shear = s;
      elastic += 0.5 * p.kt * norm2(s);
      r.force = fn + ft;
    } else {
      shear = Vec3{0.0, 0.0, 0.0};
      r.force = fn;
    }
    r.elastic_energy = elastic;
    return r;
  }

  /// \brief Factor F of the pair's viscous force -F k_node (v_rel . n) n per node:
  ///        F = 2 zeta sqrt(m_eff / K), K = sum of the nodes' normal stiffness.
  KOKKOS_INLINE_FUNCTION static double pair_damping_factor(const Params& p, double m_eff,
                                                           double stiffness_sum) {
    if (!(stiffness_sum > 0.0) || p.damping_ratio == 0.0) return 0.0;
    return 2.0 * p.damping_ratio * kmath::sqrt(m_eff / stiffness_sum);
  }

  /// \brief Largest normal stiffness of one node (for the time step).
  KOKKOS_INLINE_FUNCTION static double max_stiffness(const Params& p) { return p.kn > p.kt ? p.kn : p.kt; }
};

/// \brief Reduced mass of a pair; a fixed grain counts as infinitely heavy.
KOKKOS_INLINE_FUNCTION double effective_mass(double m1, bool fixed1, double m2, bool fixed2) {
  if (fixed1 && !fixed2) return m2;
  if (fixed2 && !fixed1) return m1;
  return m1 * m2 / (m1 + m2);
}

}  // namespace grainlab
