/// \file PeriodicServo.hpp
/// \brief Mixed stress / strain-rate control of the nine components of the velocity
///        gradient L of a periodic cell (docs/lab-periodic.md, "Servo law"). Each
///        component L_ij is either prescribed or servoed to a target Cauchy stress
///        component sigma_ij (tension positive; the Love-Weber stress of the periodic
///        assembly). The gain comes from the affine (Voigt) stiffness and viscosity of the
///        current contact network, the rate is capped by an inertial-number bound.
///        Host-side arithmetic only: the caller passes L to
///        DemEngine::set_cell_velocity_gradient.
#pragma once

#include <array>
#include <vector>

#include "host/dem/DemTypes.hpp"
#include "kernels/ContactLaw.hpp"

namespace grainlab {
namespace dem {

/// \brief How one component of the cell velocity gradient is driven.
enum class CellControlMode {
  StrainRate,  ///< L_ij = target [1/s]
  Stress       ///< servo sym(sigma)_ij to target [Pa] (tension positive)
};

/// \brief Control of one component (row-major index 3 i + j).
struct CellComponentControl {
  CellControlMode mode = CellControlMode::StrainRate;
  double target = 0;  ///< StrainRate: L_ij [1/s]; Stress: sigma_ij [Pa], tension positive
};

/// \brief Control of the nine components of L, row-major (index 3 i + j).
using CellControl = std::array<CellComponentControl, 9>;

/// \brief All nine components prescribed: L as given.
CellControl cell_control_rates(const Mat3d& L);
/// \brief Isotropic control: sigma_xx = sigma_yy = sigma_zz = -pressure and the shear
///        stresses sigma_xy, sigma_xz, sigma_yz servoed to 0 through L_xy, L_xz, L_yz
///        (L_yx = L_zx = L_zy = 0): a stress state with q = 0, the cell shape free.
CellControl cell_control_isotropic(double pressure);
/// \brief Periodic drained triaxial: L_zz = axial_rate prescribed (< 0: compression),
///        sigma_xx = sigma_yy = -lateral_pressure, shear stresses servoed to 0 (as in
///        cell_control_isotropic).
CellControl cell_control_triaxial(double axial_rate, double lateral_pressure);
/// \brief Simple shear in the x-y plane at constant normal stress: L_xy = shear_rate,
///        sigma_yy = -normal_pressure, every other component of L zero (plane strain).
CellControl cell_control_simple_shear(double shear_rate, double normal_pressure);

/// \brief Servo parameters.
struct PeriodicServoSettings {
  double gain_factor =
      0.5;  ///< alpha < 1: fraction of the stress error removed per step by the affine response
  double inertial_number = 1e-3;  ///< bound on I = |L_ij| d sqrt(rho / p) for every component
  double pressure_floor = 1e3;    ///< [Pa] floor of p in the rate cap (a loose start can move)
  double diameter = 1e-3;         ///< mean volume-equivalent grain diameter d [m]
  double density = 2500;          ///< grain density rho [kg/m^3]
  /// \brief Scale the prescribed components down together (keeping the direction of L)
  ///        so that none exceeds the rate cap.
  bool cap_prescribed = true;
};

/// \brief Affine (Voigt) response of a contact network to a homogeneous deformation
///        rate: d sigma_ij = E_ijkl d eps_kl + C_ijkl d L_kl, with
///        E_ijkl = (1/V) sum_c l_j l_l [K_t delta_ik + (K_n - K_t) n_i n_k] and
///        C_ijkl = (1/V) sum_c c_n l_j l_l n_i n_k (K_n, K_t: the contact's node stiffness
///        sums, c_n its normal dashpot, l the branch vector to the second grain's image,
///        n the contact normal). An upper bound of the actual stiffness (the grains'
///        non-affine relaxation only lowers it), so a gain from it does not overshoot.
///        Measured for every specimen of an engine at once by cell_response
///        (host/dem/CellResponse.hpp).
struct CellStiffness {
  std::array<double, 81> modulus{};    ///< E_ijkl, index 27 i + 9 j + 3 k + l [Pa]
  std::array<double, 81> viscosity{};  ///< C_ijkl [Pa s]
  int contacts = 0;                    ///< contacts summed
};

/// \brief What the servo sees at one step.
struct PeriodicServoInput {
  Mat3d stress{};  ///< Love-Weber stress [Pa], row-major, tension positive (its symmetric part is servoed)
  CellStiffness stiffness;
  double dt = 0;  ///< time step [s]
};

/// \brief Servo output: L for the next step.
struct PeriodicServoCommand {
  Mat3d rate{};         ///< L [1/s], row-major
  double rate_cap = 0;  ///< |L_ij| bound [1/s]
  bool capped = false;  ///< some component hit the cap
};

/// \brief Strain-rate bound I_max / (d sqrt(rho / max(p, p_floor))) [1/s].
double periodic_rate_cap(const PeriodicServoSettings& s, double pressure);

/// \brief One servo update (proportional). Stress components (set S): error
///        e_ij = target - sigma_ij, L_ij = alpha e_ij / (E'_ij dt + G_ij) with the
///        Gershgorin row sums over S of the affine response, E'_ij = sum_{kl in S} |E_ijkl|,
///        G_ij = sum_{kl in S} |C_ijkl|: a rate L changes the stress at once through the
///        dashpots (G L) and over the step through the springs (E' L dt), so the update
///        removes at most the fraction alpha of the error through that instantaneous
///        response, coupled components included (no overshoot for alpha < 1; the
///        relaxation of the dashpot stress of the previous rate adds a decaying
///        alternating mode, |lambda| < alpha). Without contacts (E' = G = 0) the
///        component moves at the cap towards the target. Then |L_ij| <=
///        periodic_rate_cap(p) (p = -tr sigma / 3). Prescribed components: as given,
///        scaled down together to the cap when cap_prescribed.
PeriodicServoCommand periodic_servo_command(const CellControl& control, const PeriodicServoSettings& settings,
                                            const PeriodicServoInput& in);

}  // namespace dem
}  // namespace grainlab
