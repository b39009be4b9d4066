/// \file DemSetup.hpp
/// \brief Validation of a DemSetup, contact-parameter mixing, the automatic time step
///        and the energy report.
#pragma once

#include <vector>

#include "host/dem/DemTypes.hpp"
#include "kernels/ContactLaw.hpp"
#include "kernels/EnergyTally.hpp"

namespace grainlab {
namespace dem {

/// \brief Damping ratio zeta of a linear spring-dashpot whose coefficient of
///        restitution is e: e = exp(-pi zeta / sqrt(1 - zeta^2)), 0 < e <= 1.
double damping_ratio_from_restitution(double e);

/// \brief Contact parameters of materials a and b by the mixing rules: k_n and k_t in
///        series (harmonic mean, = k for equal materials), mu = min(mu_a, mu_b) and 0 when
///        either material has friction off, restitution = min(e_a, e_b).
HookeanCoulomb::Params dem_pair_law(const DemMaterial& a, const DemMaterial& b);

/// \brief n_mat x n_mat table (row-major, symmetric) of the pair laws: mixing rules,
///        overridden by setup.pair_laws.
std::vector<HookeanCoulomb::Params> dem_law_table(const DemSetup& setup);

/// \brief Throw grainlab::Error naming the offending grain, wall, material or specimen
///        (index and key) when the setup is inconsistent with itself or with the
///        morphology library.
void validate_dem_setup(const DemSetup& setup, const std::vector<morphology::LevelSetGrain>& morphologies);

/// \brief Automatic time step dt_safety * sqrt(m_min / k_max): m_min the lightest free
///        grain, k_max the largest node stiffness of any material pair in use.
double dem_time_step(const DemSetup& setup, const std::vector<morphology::LevelSetGrain>& morphologies);

/// \brief Energy report from the reduced sums and the balance and scale at t = 0.
DemEnergyReport make_energy_report(const SpecimenEnergySums& sums, double initial_balance,
                                   double initial_scale);

}  // namespace dem
}  // namespace grainlab
