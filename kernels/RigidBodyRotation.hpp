/// \file RigidBodyRotation.hpp
/// \brief Symplectic free rotation of a rigid body in its principal frame: the
///        NO_SQUISH splitting of Miller, Eleftheriou, Pattnaik, Ndirango, Newns and
///        Martyna, J. Chem. Phys. 116, 8649 (2002).
///
/// The free-rotor Hamiltonian T = sum_k pi_k^2 / (2 I_k) (pi = body-frame angular
/// momentum) is split into three exactly solvable parts, one per principal axis, and
/// composed symmetrically (x dt/2, y dt/2, z dt, y dt/2, x dt/2): second order, time
/// reversible, symplectic. Each sub-step rotates the body about one of its axes and the
/// body-frame momentum backwards about the same axis, so the world-frame angular
/// momentum L = R(q) pi is conserved to round-off and the kinetic energy error stays
/// bounded (O(dt^2), no drift).
#pragma once

#include "kernels/Quaternion.hpp"

namespace grainlab {

/// \brief NO_SQUISH free-rotation sub-steps (POD, static members only).
struct NoSquishRotation {
  /// \brief Exact free rotation for time t under T_k = pi_k^2 / (2 I_k) alone.
  /// \param axis principal axis k in {0,1,2}
  /// \param inertia principal moments (I_x, I_y, I_z) [kg m^2]
  KOKKOS_INLINE_FUNCTION static void rotate_about_axis(int axis, double t, const Vec3& inertia, Quat& q,
                                                       Vec3& pi) {
    const double Ik = axis == 0 ? inertia.x : (axis == 1 ? inertia.y : inertia.z);
    const double pk = axis == 0 ? pi.x : (axis == 1 ? pi.y : pi.z);
    const double phi = t * pk / Ik;
    const double c = kmath::cos(phi), s = kmath::sin(phi);
    const double ch = kmath::cos(0.5 * phi), sh = kmath::sin(0.5 * phi);
    // Body rotates by +phi about its own axis k: q <- q * (cos(phi/2), sin(phi/2) e_k).
    const Quat r{ch, axis == 0 ? sh : 0.0, axis == 1 ? sh : 0.0, axis == 2 ? sh : 0.0};
    q = q * r;
    // Body-frame momentum rotates by -phi about e_k so that R(q) pi is unchanged.
    if (axis == 0) {
      const double py = c * pi.y + s * pi.z, pz = -s * pi.y + c * pi.z;
      pi.y = py;
      pi.z = pz;
    } else if (axis == 1) {
      const double pz = c * pi.z + s * pi.x, px = -s * pi.z + c * pi.x;
      pi.z = pz;
      pi.x = px;
    } else {
      const double px = c * pi.x + s * pi.y, py = -s * pi.x + c * pi.y;
      pi.x = px;
      pi.y = py;
    }
  }

  /// \brief Symmetric composition over one time step dt; q is re-normalised at the end.
  KOKKOS_INLINE_FUNCTION static void free_rotation(double dt, const Vec3& inertia, Quat& q, Vec3& pi) {
    rotate_about_axis(0, 0.5 * dt, inertia, q, pi);
    rotate_about_axis(1, 0.5 * dt, inertia, q, pi);
    rotate_about_axis(2, dt, inertia, q, pi);
    rotate_about_axis(1, 0.5 * dt, inertia, q, pi);
    rotate_about_axis(0, 0.5 * dt, inertia, q, pi);
    q = normalized(q);
  }
};

}  // namespace grainlab
