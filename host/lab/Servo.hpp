/// \file Servo.hpp
/// \brief Mixed stress / strain-rate control of a wall box (docs/lab.md, "Servo law").
///        Per axis a target stress, a prescribed strain rate, or constant volume (the
///        axes so marked share the volume change of the others); the two walls of an axis
///        move symmetrically. Host-side arithmetic only: the stage runner turns the strain
///        rates into wall velocities.
#pragma once

#include <array>
#include <vector>

#include "host/dem/DemSetup.hpp"
#include "host/dem/WallBox.hpp"
#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace lab {

/// \brief How one axis of the box is driven.
enum class AxisMode {
  Stress,         ///< servo to a compressive target stress `target` [Pa]
  StrainRate,     ///< prescribed strain rate `target` [1/s] (extension positive)
  ConstantVolume  ///< shares the volume change of the other axes so that the volume stays constant
};

/// \brief Control of one axis.
struct AxisControl {
  AxisMode mode = AxisMode::Stress;
  double target = 0;  ///< Stress: compressive pressure [Pa]; StrainRate: [1/s]; ConstantVolume: unused
};

/// \brief Servo parameters.
struct ServoSettings {
  double gain_factor = 0.5;  ///< alpha < 1: fraction of the force error removed per step by a stiff specimen
  double inertial_number = 1e-3;  ///< bound on I = |eps_dot| d sqrt(rho / p) for stress-controlled axes
  double pressure_floor = 1e3;    ///< [Pa] floor of p in the velocity cap (a loose start can move)
  double diameter = 1e-3;         ///< mean volume-equivalent diameter d [m]
  double density = 2500;          ///< grain density rho [kg/m^3]
  double kn = 3e4;                ///< node stiffness of the grain-wall law [N/m]
  double grain_mass = 1.3e-6;     ///< mean grain mass m [kg] (sets the response time)
  double damping_ratio = 0;       ///< zeta of the grain-wall normal dashpot (from the restitution)
};

/// \brief What the servo sees at one step.
struct ServoInput {
  dem::BoxState box;
  Vec3d wall_nodes{0, 0, 0};   ///< contacting nodes per wall, mean of the two walls of each axis
  Vec3d wall_grains{0, 0, 0};  ///< grains touching a wall, mean of the two walls of each axis
  Vec3d integral{
      0, 0, 0};   ///< integral velocity state of the stress axes (ServoCommand::integral of the last step)
  double dt = 0;  ///< time step [s]
  double reference_volume = 0;  ///< volume kept by ConstantVolume axes [m^3]
};

/// \brief Servo output: the strain rate of each axis for the next step.
struct ServoCommand {
  Vec3d strain_rate{0, 0, 0};  ///< [1/s], extension positive
  double rate_cap = 0;         ///< |eps_dot| bound of stress-controlled axes [1/s]
  bool capped = false;         ///< some stress-controlled axis hit the cap
  Vec3d integral{0, 0, 0};     ///< integral velocity state to pass to the next step [m/s]
};

/// \brief Servo settings of the wall box `box` from its specimen's grains (defaults
///        otherwise): density and node stiffness of the first grain's material, the
///        damping ratio of the grain-wall restitution (the smaller of the grain's and the
///        lo[0] wall's), the mean volume-equivalent diameter and the mean mass of the
///        specimen's grains.
ServoSettings wall_servo_settings(const dem::DemSetup& setup, const std::vector<morphology::LevelSetGrain>& morphologies,
                                  const dem::WallBox& box);

/// \brief Strain-rate bound I_max / (d sqrt(rho / max(p, p_floor))).
double inertial_rate_cap(const ServoSettings& s, double p);

/// \brief Inertial number |eps_dot| d sqrt(rho / p) (p floored at 1e-12 Pa).
double inertial_number(double strain_rate, double diameter, double density, double p);

/// \brief Response time of axis length L: the time a load change needs to cross the
///        specimen, (L / d) contact durations pi sqrt(m / k_n) (at least dt). The
///        integral action of the servo acts on this time scale.
double servo_response_time(const ServoSettings& s, double length, double dt);

/// \brief One servo update (proportional-integral on the wall force). Stress axes:
///        force error dF = (P_target - P) A; each wall moves inward by
///        dx = alpha dF / (K + C / dt) in this step plus the integral velocity, with
///        K = k_n max(n_nodes, 1) the stiffness of the grain-wall springs on the wall and
///        C = 2 zeta sqrt(m K n_grains) (an upper bound of) their dashpots: a wall step dx
///        changes the wall force at once by (K + C / dt) dx while the grains have not moved
///        yet, so the step removes the fraction alpha of the error of that instantaneous
///        response: no step-to-step oscillation for alpha < 1 (a gain from K alone, with
///        the dashpots C / dt ~ 5 K of a packing with e = 0.6, ends in a limit cycle at the
///        velocity cap). The integral velocity grows by the proportional one times
///        dt / tau (tau = servo_response_time(L)) and removes the steady error of a moving
///        target (lateral walls of a triaxial test following the dilatancy). Then
///        eps_dot = -2 v / L, capped at inertial_rate_cap(p) with p the current mean
///        pressure (the integral is clamped to the cap: no wind-up).
///        StrainRate axes: as prescribed. ConstantVolume axes: the common rate that makes
///        the volume after the step equal `reference_volume` exactly.
ServoCommand servo_command(const std::array<AxisControl, 3>& control, const ServoSettings& settings,
                           const ServoInput& in);

}  // namespace lab
}  // namespace grainlab
