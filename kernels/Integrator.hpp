/// \file Integrator.hpp
/// \brief Time integration of the grains: velocity Verlet (kick-drift-kick) for
///        translation, NO_SQUISH for rotation (kicks of the body-frame angular momentum
///        by the torque, symplectic free rotation in between), exact exponential
///        background damping, gravity; plus the deterministic per-grain force gather.
///
/// One step: first_half() = half kick with the last forces, drift, free rotation;
/// then the contact kernels evaluate forces at the new configuration (with half-step
/// velocities for damping and friction); then second_half() = gather + half kick.
#pragma once

#include "kernels/ContactLists.hpp"
#include "kernels/ForceAccumulationTraits.hpp"
#include "kernels/GrainState.hpp"
#include "kernels/RigidBodyRotation.hpp"

namespace grainlab {

/// \brief Per-specimen body force and background damping, indexed by specimen id.
template <class MemorySpace>
struct SpecimenLoads {
  Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace> gravity;  ///< [m/s^2]
  Kokkos::View<double*, MemorySpace>
      global_damping;  ///< gamma [1/s]: dv/dt = ... - gamma v, d(pi)/dt = ... - gamma pi
};

/// \brief Half kick of one free grain: translational and body-frame angular momentum
///        updated by dt/2 of force and torque, and background damping over dt/2
///        applied exactly (factor exp(-gamma dt/2)) on the side of the kick that faces
///        the drift (K D | drift | D K): then the kinetic energy the kicks add matches
///        the work of the forces over the drift to second order in gamma dt, and the
///        energy the damping removes is its exact dissipation.
struct HalfKick {
  KOKKOS_INLINE_FUNCTION static double kinetic(double mass, const Vec3& inertia, const Vec3& v,
                                               const Vec3& pi) {
    return 0.5 * mass * norm2(v) +
           0.5 * (pi.x * pi.x / inertia.x + pi.y * pi.y / inertia.y + pi.z * pi.z / inertia.z);
  }
  /// \brief Damping over time t; returns the kinetic energy removed.
  KOKKOS_INLINE_FUNCTION static double damp(double t, double gamma, double mass, const Vec3& inertia, Vec3& v,
                                            Vec3& pi) {
    if (gamma == 0.0) return 0.0;
    const double fac = kmath::exp(-gamma * t);
    const double removed = kinetic(mass, inertia, v, pi) * (1.0 - fac * fac);
    v = fac * v;
    pi = fac * pi;
    return removed;
  }
  /// \brief Kick by dt/2 = half_dt; damping after it (damp_after) or before it.
  KOKKOS_INLINE_FUNCTION static double apply(double half_dt, double mass, const Vec3& inertia, const Mat3& R,
                                             const Vec3& force, const Vec3& torque, const Vec3& gravity,
                                             double gamma, bool damp_after, Vec3& v, Vec3& pi) {
    double removed = damp_after ? 0.0 : damp(half_dt, gamma, mass, inertia, v, pi);
    v += half_dt * ((1.0 / mass) * force + gravity);
    pi += half_dt * transpose_times(R, torque);
    if (damp_after) removed += damp(half_dt, gamma, mass, inertia, v, pi);
    return removed;
  }
};

/// \brief Step kernels on ExecSpace.
template <class ExecSpace>
struct VerletNoSquish {
  using memory_space = typename ExecSpace::memory_space;
  static_assert(Kokkos::SpaceAccessibility<ExecSpace, memory_space>::accessible,
                "grainlab::VerletNoSquish: execution space cannot access its memory space");
  using Traits = ForceAccumulationTraits<ExecSpace>;

  /// \brief Half kick, drift, free rotation. Returns the largest squared displacement of
  ///        any grain since the candidate lists were built.
  static double first_half(const GrainState<memory_space>& s, const SpecimenLoads<memory_space>& loads,
                           double dt) {
    const int n = s.size();
    double max_d2 = 0.0;
    if (n == 0) return 0.0;
    auto st = s;
    auto grav = loads.gravity;
    auto gam = loads.global_damping;
    Kokkos::parallel_reduce(
        "grainlab::Integrator::first_half", Kokkos::RangePolicy<ExecSpace>(0, n),
        KOKKOS_LAMBDA(const int g, double& md2) {
          if (st.flags(g) & kGrainFrozen) return;
          Vec3 x{st.position(g, 0), st.position(g, 1), st.position(g, 2)};
          Vec3 v{st.velocity(g, 0), st.velocity(g, 1), st.velocity(g, 2)};
          Vec3 om{st.angular_velocity(g, 0), st.angular_velocity(g, 1), st.angular_velocity(g, 2)};
          Quat q{st.orientation(g, 0), st.orientation(g, 1), st.orientation(g, 2), st.orientation(g, 3)};
          if (st.flags(g) & kGrainFixed) {
            x += dt * v;
            q = normalized(quat_from_rotation_vector(dt * om) * q);
          } else {
            const int sp = st.specimen(g);
            const Vec3 gv{grav(sp, 0), grav(sp, 1), grav(sp, 2)};
            const Vec3 I{st.inertia(g, 0), st.inertia(g, 1), st.inertia(g, 2)};
            const Vec3 F{st.force(g, 0), st.force(g, 1), st.force(g, 2)};
            const Vec3 T{st.torque(g, 0), st.torque(g, 1), st.torque(g, 2)};
            const double m = st.mass(g);
            Mat3 R = rotation_matrix(q);
            const Vec3 wb = transpose_times(R, om);
            Vec3 pi{I.x * wb.x, I.y * wb.y, I.z * wb.z};
            st.dissipated_global_damping(g) +=
                HalfKick::apply(0.5 * dt, m, I, R, F, T, gv, gam(sp), true, v, pi);
            const Vec3 dx = dt * v;
            x += dx;
            st.work_body(g) += m * dot(gv, dx);
            NoSquishRotation::free_rotation(dt, I, q, pi);
            R = rotation_matrix(q);
            om = R * Vec3{pi.x / I.x, pi.y / I.y, pi.z / I.z};
          }
          for (int d = 0; d < 3; ++d) {
            st.position(g, d) = d == 0 ? x.x : (d == 1 ? x.y : x.z);
            st.velocity(g, d) = d == 0 ? v.x : (d == 1 ? v.y : v.z);
            st.angular_velocity(g, d) = d == 0 ? om.x : (d == 1 ? om.y : om.z);
          }
          st.orientation(g, 0) = q.w;
          st.orientation(g, 1) = q.x;
          st.orientation(g, 2) = q.y;
          st.orientation(g, 3) = q.z;
          const double ex = x.x - st.position_at_build(g, 0), ey = x.y - st.position_at_build(g, 1),
                       ez = x.z - st.position_at_build(g, 2);
          const double d2 = ex * ex + ey * ey + ez * ez;
          if (d2 > md2) md2 = d2;
        },
        Kokkos::Max<double>(max_d2));
    return max_d2;
  }

  /// \brief Gather the pair results into grain forces and energy tallies (on GPUs they
  ///        were scattered atomically by ForceScatter instead), then, if `kick`, the
  ///        second half kick.
  static void second_half(const GrainState<memory_space>& s, const SpecimenLoads<memory_space>& loads,
                          const PairList<memory_space>& pairs, const PairResults<memory_space>& pr,
                          const WallPairList<memory_space>& wpairs, const PairResults<memory_space>& wr,
                          double dt, bool kick) {
    const int n = s.size();
    if (n == 0) return;
    auto st = s;
    auto grav = loads.gravity;
    auto gam = loads.global_damping;
    auto row = pairs.row_offset;
    auto col = pairs.col_offset;
    auto colp = pairs.col_pair;
    auto woff = wpairs.grain_offset;
    auto wpair = wpairs.grain_pair;
    auto pf = pr.force;
    auto ptf = pr.torque_first;
    auto pts = pr.torque_second;
    auto pfr = pr.friction_increment;
    auto pdm = pr.damping_increment;
    auto wf = wr.force;
    auto wt = wr.torque_first;
    auto wfr = wr.friction_increment;
    auto wdm = wr.damping_increment;
    auto wpw = wr.boundary_power;
    const bool have_pairs = pairs.count > 0;
    const bool have_walls = wpairs.count > 0;
    constexpr bool gather = !Traits::use_atomics;
    Kokkos::parallel_for(
        "grainlab::Integrator::second_half", Kokkos::RangePolicy<ExecSpace>(0, n),
        KOKKOS_LAMBDA(const int g) {
          if (st.flags(g) & kGrainFrozen) return;
          Vec3 F{0.0, 0.0, 0.0}, T{0.0, 0.0, 0.0};
          if (gather) {
            double fric = 0.0, damp = 0.0, work = 0.0;
            if (have_pairs) {
              for (int p = row(g); p < row(g + 1); ++p) {
                F += Vec3{pf(p, 0), pf(p, 1), pf(p, 2)};
                T += Vec3{ptf(p, 0), ptf(p, 1), ptf(p, 2)};
                fric += 0.5 * pfr(p);
                damp += 0.5 * pdm(p);
              }
              for (int k = col(g); k < col(g + 1); ++k) {
                const int p = colp(k);
                F -= Vec3{pf(p, 0), pf(p, 1), pf(p, 2)};
                T += Vec3{pts(p, 0), pts(p, 1), pts(p, 2)};
                fric += 0.5 * pfr(p);
                damp += 0.5 * pdm(p);
              }
            }
            if (have_walls) {
              for (int k = woff(g); k < woff(g + 1); ++k) {
                const int p = wpair(k);
                F += Vec3{wf(p, 0), wf(p, 1), wf(p, 2)};
                T += Vec3{wt(p, 0), wt(p, 1), wt(p, 2)};
                fric += wfr(p);
                damp += wdm(p);
                work += wpw(p) * dt;
              }
            }
            st.dissipated_friction(g) += fric;
            st.dissipated_contact_damping(g) += damp;
            st.work_boundary(g) += work;
            st.force(g, 0) = F.x;
            st.force(g, 1) = F.y;
            st.force(g, 2) = F.z;
            st.torque(g, 0) = T.x;
            st.torque(g, 1) = T.y;
            st.torque(g, 2) = T.z;
          } else {
            F = Vec3{st.force(g, 0), st.force(g, 1), st.force(g, 2)};
            T = Vec3{st.torque(g, 0), st.torque(g, 1), st.torque(g, 2)};
          }
          if (!kick) return;
          const Vec3 v0{st.velocity(g, 0), st.velocity(g, 1), st.velocity(g, 2)};
          const Vec3 om0{st.angular_velocity(g, 0), st.angular_velocity(g, 1), st.angular_velocity(g, 2)};
          if (st.flags(g) & kGrainFixed) {
            // Power the prescribed motion puts into the specimen through this grain.
            st.work_boundary(g) -= (dot(F, v0) + dot(T, om0)) * dt;
            return;
          }
          const int sp = st.specimen(g);
          const Vec3 gv{grav(sp, 0), grav(sp, 1), grav(sp, 2)};
          const Vec3 I{st.inertia(g, 0), st.inertia(g, 1), st.inertia(g, 2)};
          const Quat q{st.orientation(g, 0), st.orientation(g, 1), st.orientation(g, 2),
                       st.orientation(g, 3)};
          const Mat3 R = rotation_matrix(q);
          Vec3 v = v0;
          const Vec3 wb = transpose_times(R, om0);
          Vec3 pi{I.x * wb.x, I.y * wb.y, I.z * wb.z};
          st.dissipated_global_damping(g) +=
              HalfKick::apply(0.5 * dt, st.mass(g), I, R, F, T, gv, gam(sp), false, v, pi);
          const Vec3 om = R * Vec3{pi.x / I.x, pi.y / I.y, pi.z / I.z};
          st.velocity(g, 0) = v.x;
          st.velocity(g, 1) = v.y;
          st.velocity(g, 2) = v.z;
          st.angular_velocity(g, 0) = om.x;
          st.angular_velocity(g, 1) = om.y;
          st.angular_velocity(g, 2) = om.z;
        });
  }
};

}  // namespace grainlab
