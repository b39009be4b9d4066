/// \file Equilibrium.hpp
/// \brief Static-equilibrium measures of a lab specimen (docs/lab.md, "Equilibrium"),
///        shared by the wall-box session (LabSession) and the periodic runs:
///        the unbalanced-force ratio and the kinetic-energy ratio, and their one-line report.
///        The function templates are compiled once per enabled backend in
///        host/lab/Equilibrium.cpp (explicit instantiation; `extern template` below).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/lab/LabStages.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace lab {

/// \brief Equilibrium measures at one check.
struct EquilibriumState {
  double unbalanced_force_ratio = 0;  ///< mean |net force on a free grain| / mean |grain-pair contact force|
  double kinetic_energy_ratio = 0;    ///< kinetic energy of the non-rattlers / elastic energy
  double kinetic_energy_ratio_all = 0;  ///< kinetic energy of all grains / elastic energy (reported only)
  double rattler_fraction = 0;          ///< rattlers / grains (see skeleton_grains)
  double stress_error = 0;              ///< max relative error of the stress-controlled axes (0: none)
  bool met = false;
};

/// \brief The load-bearing grains of `engine` at its last force evaluation: 1 for a grain
///        with at least `min_contacts` contacts with other load-bearing grains or walls,
///        found by removing rattlers until none is left (the Homogenizer's convention,
///        docs/homogenization.md; min_contacts = 2). Fixed grains count as load-bearing.
template <class ExecSpace>
std::vector<uint8_t> skeleton_grains(const dem::DemEngine<ExecSpace>& engine, const dem::DemHostGrains& g,
                                     const dem::DemHostContacts& ct, int min_contacts = 2);

/// \brief Kinetic energy 1/2 m v.v + 1/2 w_b . I w_b (w_b = R^T w, body frame; I the
///        principal moments) of the free grains of specimen 0 with include[g] = 1 [J].
template <class ExecSpace>
double kinetic_energy_of(const dem::DemEngine<ExecSpace>& engine, const dem::DemHostGrains& g,
                         const std::vector<double>& mass, const std::vector<uint8_t>& include);

/// \brief Unbalanced-force ratio (mean |contact force + gravity m g| over the free grains,
///        over the mean |contact force| of the contacts; infinite without contacts) and
///        kinetic-energy ratio of specimen 0: the kinetic energy (translational +
///        rotational) of the load-bearing grains (skeleton_grains) over the stored elastic
///        energy, infinite without elastic energy. Rattlers are left out: a grain that
///        touches nothing keeps its velocity and spin for ever in a periodic cell without
///        background damping, so an all-grain ratio can stay above any bound while the
///        skeleton is static (docs/lab.md, "Equilibrium criteria"); the all-grain ratio is
///        kept in kinetic_energy_ratio_all. `mass`: per grain [kg]. `stress_error` and
///        `met` are left for the caller.
template <class ExecSpace>
EquilibriumState equilibrium_ratios(const dem::DemEngine<ExecSpace>& engine, const std::vector<double>& mass);

/// \brief Whether `e` meets the force and energy bounds of `c` and its stress error is
///        within c.stress_tolerance.
inline bool equilibrium_met(const EquilibriumState& e, const EquilibriumCriteria& c) {
  return e.unbalanced_force_ratio < c.unbalanced_force_ratio &&
         e.kinetic_energy_ratio < c.kinetic_energy_ratio && e.stress_error < c.stress_tolerance;
}

/// \brief "equilibrium met: unbalanced force ratio X (bound B), kinetic energy ratio ...,
///        stress error ... (tolerance ...)".
inline std::string equilibrium_summary(const EquilibriumState& e, const EquilibriumCriteria& c) {
  char b[400];
  std::snprintf(
      b, sizeof b,
      "equilibrium %s: unbalanced force ratio %.3g (bound %.3g), kinetic energy ratio %.3g (bound %.3g; "
      "all grains %.3g, rattlers %.1f%%), stress error %.3g (tolerance %.3g)",
      e.met ? "met" : "NOT met", e.unbalanced_force_ratio, c.unbalanced_force_ratio, e.kinetic_energy_ratio,
      c.kinetic_energy_ratio, e.kinetic_energy_ratio_all, 100.0 * e.rattler_fraction, e.stress_error,
      c.stress_tolerance);
  return b;
}

#define GRAINLAB_LAB_EQUILIBRIUM_EXTERN(Space)                                                               \
  extern template std::vector<uint8_t> skeleton_grains<Space>(const dem::DemEngine<Space>&, const dem::DemHostGrains&, \
                                                              const dem::DemHostContacts&, int);                  \
  extern template double kinetic_energy_of<Space>(const dem::DemEngine<Space>&, const dem::DemHostGrains&,             \
                                                  const std::vector<double>&, const std::vector<uint8_t>&);  \
  extern template EquilibriumState equilibrium_ratios<Space>(const dem::DemEngine<Space>&,                        \
                                                             const std::vector<double>&);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_LAB_EQUILIBRIUM_EXTERN)
#undef GRAINLAB_LAB_EQUILIBRIUM_EXTERN

}  // namespace lab
}  // namespace grainlab
