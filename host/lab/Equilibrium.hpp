/// \file Equilibrium.hpp
/// \brief Static-equilibrium measures of a lab specimen (docs/lab.md, "Equilibrium"),
///        shared by the wall-box lab (LabSession) and the periodic runs:
///        the unbalanced-force ratio and the kinetic-energy ratio of every specimen of a
///        batch, and their one-line report.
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
  double rattler_fraction = 0;          ///< rattlers / grains (the rattler sweep of specimen_equilibrium)
  double stress_error = 0;              ///< max relative error of the stress-controlled axes (0: none)
  bool met = false;
};

/// \brief Equilibrium measures of every specimen of `engine` (index = specimen), from one
///        batched device reduction (kernels/EquilibriumMeasures.hpp) after the rattler
///        sweep of the homogenization (kernels/Homogenization.hpp: a grain with fewer than
///        `min_contacts` contacts with load-bearing grains or walls is a rattler, removed
///        until none is left). Per specimen: the unbalanced-force ratio (mean |contact
///        force + gravity m g| over its free grains, over the mean |contact force| of its
///        grain-pair contacts; infinite without contacts) and the kinetic-energy ratio:
///        the kinetic energy (translational + rotational) of its free load-bearing grains
///        over its stored elastic energy, infinite without elastic energy. Rattlers are
///        left out: a grain that touches nothing keeps its velocity and spin for ever in a
///        periodic cell without background damping, so an all-grain ratio can stay above
///        any bound while the skeleton is static (docs/lab.md, "Equilibrium criteria");
///        the all-grain ratio is kept in kinetic_energy_ratio_all. `stress_error` and `met`
///        are left for the caller. On Serial (and OpenMP with one thread) a specimen's
///        measures in a batch equal those of the same specimen alone, bitwise.
template <class ExecSpace>
std::vector<EquilibriumState> specimen_equilibrium(const dem::DemEngine<ExecSpace>& engine, int min_contacts = 2);

/// \brief specimen_equilibrium of specimen 0 (a lab specimen alone in its engine).
template <class ExecSpace>
EquilibriumState equilibrium_ratios(const dem::DemEngine<ExecSpace>& engine) {
  return specimen_equilibrium(engine).at(0);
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

#define GRAINLAB_LAB_EQUILIBRIUM_EXTERN(Space) \
  extern template std::vector<EquilibriumState> specimen_equilibrium<Space>(const dem::DemEngine<Space>&, int);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_LAB_EQUILIBRIUM_EXTERN)
#undef GRAINLAB_LAB_EQUILIBRIUM_EXTERN

}  // namespace lab
}  // namespace grainlab
