/// \file MicroState.hpp
/// \brief Homogenized micromechanical state of one region of a DEM specimen (stress,
///        couple stress, energy, dissipation, fabric, coordination, network statistics)
///        and its computation from the per-region sums of kernels/Homogenization.hpp.
///        Conventions and formulas: docs/homogenization.md.
#pragma once

#include <array>
#include <vector>

#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace homog {

/// \brief Full second-order tensor, row-major: t[3 i + j] = T_ij.
using Tensor9 = std::array<double, 9>;
/// \brief Symmetric second-order tensor, plain components in the order xx, yy, zz, yz,
///        xz, xy (NOT Mandel-scaled; see mandel()).
using Sym6 = std::array<double, 6>;

/// \brief Mandel vector (11, 22, 33, sqrt2 23, sqrt2 13, sqrt2 12) of a symmetric tensor.
std::array<double, 6> mandel(const Sym6& t);
/// \brief Symmetric part of a full tensor.
Sym6 symmetric_part(const Tensor9& t);

/// \brief Homogenized state of one region. Stress tension positive; sigma_ij =
///        (1/V) sum_g sum_{c of g} f_i (x_c - x_g)_j (force index first, branch second).
struct MicroState {
  int region = 0;
  double volume = 0;         ///< region volume V [m^3] (given by the region set)
  Vec3d centroid{0, 0, 0};   ///< region centroid c [m] (origin of the couple-stress moment arm)
  int grains = 0;            ///< grains assigned to the region
  double contacts = 0;       ///< grain-grain contacts, each counted half for each grain's region
  double wall_contacts = 0;  ///< grain-wall contacts of the region's grains
  double coordination = 0;   ///< Z = 2 contacts / grains (grain-grain contacts per grain)
  /// \brief Z_m: grain-grain contacts among non-rattlers per non-rattler (rattlers: grains
  ///        with fewer than HomogenizerOptions::rattler_min_contacts contacts with
  ///        non-rattlers or walls, removed iteratively).
  double mechanical_coordination = 0;
  double rattler_fraction = 0;  ///< rattlers / grains
  Tensor9 stress{};             ///< Love-Weber stress, full tensor [Pa]
  Sym6 stress_sym{};            ///< its symmetric part [Pa]
  double pressure = 0;          ///< p = -tr(sigma)/3 [Pa] (compression positive)
  double deviatoric = 0;        ///< q = sqrt(3/2 s:s), s = sym(sigma) + p I [Pa]
  Tensor9 strong_stress{};      ///< contribution of contacts with f_n > <f_n> (Radjai) [Pa]
  Tensor9 weak_stress{};        ///< stress - strong_stress [Pa]
  /// \brief Coarse-grained couple stress, body form Eq. 2.37: m_ij = (1/2V) sum eps_ikl
  ///        (x_c - c)_k f_l (x_c - x_g)_j, x measured from the region centroid [Pa m].
  Tensor9 couple_stress{};
  /// \brief Couple stress, boundary form Eq. 6.34 (Hashin's principle): mu_ij = (1/V) sum
  ///        over the region's boundary contacts (with grains outside the region or walls)
  ///        ((x_c - x_p) x f)_i (x_p - c)_j, x_p the centroid of the region's grain p [Pa m].
  Tensor9 couple_stress_boundary{};
  double free_energy = 0;            ///< A = (1/V) sum stored contact energy (Eq. 4.25) [Pa]
  double dissipation_increment = 0;  ///< dD = (1/V) sum slip dissipation of the last step (Eq. 4.24) [Pa]
  double dissipation = 0;            ///< D = (1/V) cumulative frictional dissipation of the grains [Pa]
  double solid_volume = 0;           ///< sum of grain volumes [m^3]
  double void_ratio = 0;             ///< e = V / V_solid - 1 (infinite without grains)
  double packing_fraction = 0;       ///< V_solid / V
  double sliding_fraction = 0;       ///< grain-grain contacts that slipped in the last step / contacts
  double mobilized_friction = 0;  ///< mean |f_t| / (mu f_n) over frictional grain-grain contacts with f_n > 0
  double strong_fraction = 0;     ///< grain-grain contacts with f_n > <f_n> / contacts
  double mean_normal_force = 0;   ///< <f_n> over grain-grain contacts [N]
  double force_scale = 0;         ///< <f> of the force fits (Eq. 4.27), tr chi^n [N]
  Sym6 fabric{};                  ///< F = <n (x) n> over grain-grain contacts
  Sym6 alpha_n{};                 ///< contact anisotropy (15/2) dev F (Eq. 4.26)
  Sym6 alpha_fn{};                ///< normal-force anisotropy (Eq. 4.27)
  Sym6 alpha_ft{};                ///< tangential-force anisotropy (Eq. 4.27)
  /// \brief Whether the kinematic fields below are set (the Homogenizer has a reference
  ///        state, Homogenizer::set_reference).
  bool kinematics = false;
  /// \brief Kinematic micropolar strain, boundary-particle form Eq. 6.35, full tensor:
  ///        eps_ij = (1/V0) sum_{p in dR} u_i b_j + e_ijk theta_k (Eq. 6.1 convention
  ///        eps_ij = u_i,j + e_ijk theta_k), b = n A the boundary area vectors, V0 the
  ///        region volume at the reference, theta the mean microrotation.
  Tensor9 kinematic_strain{};
  /// \brief Curvature, Eq. 6.36: kappa_ij = (1/V0) sum_{p in dR} theta_i b_j [1/m].
  Tensor9 curvature{};
  /// \brief Mean microrotation: sum theta V_g / sum V_g over the region's grains [rad]
  ///        (the term (1/V) sum theta^p V^p of Eq. 6.35 with V^p the grains' shares of V).
  Vec3d mean_rotation{0, 0, 0};
};

/// \brief Set the kinematic fields of `state` from its region's kinematic sums `kin`
///        (homog::kKinFields values, kernels/HomogenizationKinematics.hpp) and the region
///        volume at the reference `reference_volume`.
void finish_kinematics(MicroState& state, double reference_volume, const double* kin);

/// \brief Per-region reference values for the main pass from the pre-pass sums `pre`
///        (one region, kPreFields values): <f_n> and a^n (7 values).
std::array<double, 7> homog_reference(const double* pre);

/// \brief MicroState of one region from its pre-pass sums (kPreFields values) and
///        main-pass sums (kMainFields values).
MicroState finish_micro_state(int region, double volume, const Vec3d& centroid, const double* pre,
                              const double* main);

}  // namespace homog
}  // namespace grainlab
