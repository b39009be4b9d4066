/// \file Equilibrium.hpp
/// \brief Static-equilibrium measures of a lab specimen (docs/lab.md, "Equilibrium"),
///        shared by the wall-box session (LabSession) and the periodic runs (PeriodicRun):
///        the unbalanced-force ratio and the kinetic-energy ratio, and their one-line report.
#pragma once

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/lab/LabStages.hpp"

namespace grainlab {
namespace lab {

/// \brief Equilibrium measures at one check.
struct EquilibriumState {
  double unbalanced_force_ratio = 0;  ///< mean |net force on a free grain| / mean |grain-pair contact force|
  double kinetic_energy_ratio = 0;    ///< kinetic / elastic energy
  double stress_error = 0;            ///< max relative error of the stress-controlled axes (0: none)
  bool met = false;
};

/// \brief Unbalanced-force ratio (mean |contact force + gravity m g| over the free grains,
///        over the mean |contact force| of the contacts; infinite without contacts) and
///        kinetic-energy ratio (kinetic over stored elastic energy; infinite without
///        elastic energy) of specimen 0; `mass`: per grain [kg]. `stress_error` and `met`
///        are left for the caller.
template <class ExecSpace>
EquilibriumState equilibrium_ratios(const DemEngine<ExecSpace>& engine, const std::vector<double>& mass) {
  EquilibriumState e;
  const DemHostGrains g = engine.grains_to_host();
  const Vec3d grav = engine.setup().specimens[0].gravity;
  double net = 0.0;
  int free = 0;
  for (size_t k = 0; k < g.position.size(); ++k) {
    if (g.flags[k] & kGrainFixed) continue;
    double f2 = 0.0;
    for (int d = 0; d < 3; ++d) {
      const double f = g.force[k][d] + mass[k] * grav[d];
      f2 += f * f;
    }
    net += std::sqrt(f2);
    ++free;
  }
  const DemHostContacts ct = engine.contacts_to_host();
  double fc = 0.0;
  for (const Vec3d& f : ct.force) fc += std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  const double inf = std::numeric_limits<double>::infinity();
  e.unbalanced_force_ratio =
      (ct.force.empty() || fc == 0.0) ? inf : (net / std::max(free, 1)) / (fc / ct.force.size());
  const DemEnergyReport en = engine.energies()[0];
  e.kinetic_energy_ratio = en.elastic > 0 ? en.kinetic() / en.elastic : inf;
  return e;
}

/// \brief Whether `e` meets the force and energy bounds of `c` and its stress error is
///        within c.stress_tolerance.
inline bool equilibrium_met(const EquilibriumState& e, const EquilibriumCriteria& c) {
  return e.unbalanced_force_ratio < c.unbalanced_force_ratio &&
         e.kinetic_energy_ratio < c.kinetic_energy_ratio && e.stress_error < c.stress_tolerance;
}

/// \brief "equilibrium met: unbalanced force ratio X (bound B), kinetic energy ratio ...,
///        stress error ... (tolerance ...)".
inline std::string equilibrium_summary(const EquilibriumState& e, const EquilibriumCriteria& c) {
  char b[300];
  std::snprintf(
      b, sizeof b,
      "equilibrium %s: unbalanced force ratio %.3g (bound %.3g), kinetic energy ratio %.3g (bound %.3g), "
      "stress error %.3g (tolerance %.3g)",
      e.met ? "met" : "NOT met", e.unbalanced_force_ratio, c.unbalanced_force_ratio, e.kinetic_energy_ratio,
      c.kinetic_energy_ratio, e.stress_error, c.stress_tolerance);
  return b;
}

}  // namespace lab
}  // namespace grainlab
