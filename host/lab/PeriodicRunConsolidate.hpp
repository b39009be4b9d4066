/// \file PeriodicRunConsolidate.hpp
/// \brief Isotropic consolidation of a periodic cell, the `consolidate` stage of periodic
///        runs (docs/lab-periodic.md "Recipes"): consolidation to the stage's pressure,
///        held to its equilibrium criteria; and, with `target_void_ratio`, the friction
///        search of VoidRatioSearch.hpp over trial consolidations, each from the stage's
///        start state (cell and grains). The function templates are compiled once per
///        enabled backend in host/lab/PeriodicRunConsolidate.cpp (explicit instantiation;
///        `extern template` below).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/lab/Equilibrium.hpp"
#include "host/lab/LabStages.hpp"
#include "host/lab/PeriodicLab.hpp"
#include "host/lab/VoidRatioSearch.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace lab {

/// \brief Outcome of a periodic consolidation stage.
struct PeriodicConsolidation {
  bool met = false;              ///< equilibrium criteria met at the end (and the void ratio, with a target)
  EquilibriumState equilibrium;  ///< measures of the last equilibrium check
  double max_inertial_number = 0;  ///< largest I of the stage's paths at the servo's own pressure floor
  PeriodicSample last;             ///< state at the end
  int64_t steps = 0;               ///< engine steps of the (final) consolidation
  std::string search;              ///< void_ratio_search_summary() with a target, else ""
};

/// \brief Equilibrium measures of the cell against `con.equilibrium`: unbalanced-force and
///        kinetic-energy ratios, and the largest deviation of the Love-Weber stress from
///        the isotropic target (normal components from -pressure, shear ones from 0),
///        relative to the pressure.
template <class ExecSpace>
EquilibriumState periodic_consolidation_equilibrium(const PeriodicLab<ExecSpace>& lab,
                                                    const dem::DemEngine<ExecSpace>& engine,
                                                    const ConsolidateStage& con);

/// \brief Isotropic consolidation of the periodic specimen 0 of `engine` to
///        `con.pressure` (first with the rate cap's pressure floor at the target when the
///        cell carries less than half of it: a loose start has no pressure to scale the cap
///        with), then held until `con.equilibrium` is met or its max_time has run.
///        `friction` >= 0: the consolidation runs at this inter-particle friction and the
///        material's `material_mu` is restored after it; with `rehold` and a restored
///        friction below the consolidation's, the cell is then held to equilibrium again
///        (a search trial: a structure built at a higher friction may collapse when it is
///        lowered; a raised friction leaves every contact force inside its Coulomb cone, so
///        the state stays as it is and the measures of the last check stand). `label`: progress lines;
///        `observer`: every sample (every check_every steps).
template <class ExecSpace>
PeriodicConsolidation consolidate_periodic(dem::DemEngine<ExecSpace>& engine, const PeriodicLabSettings& base,
                                           const ConsolidateStage& con,
                                           double friction, double material_mu, bool rehold,
                                           const std::string& label, const PeriodicObserver& observer);

/// \brief `con.target_void_ratio` > 0 on a periodic cell: the friction search
///        (search_consolidation_friction) over trial consolidations (consolidate_periodic
///        with the trial friction, the material's restored and held again), each trial
///        after the first from the stage's start state (the engine rebuilt from its saved
///        state: cell and grains exactly; the engine object is kept). The trials are not
///        observed; the closest trial is run again from the start state as the stage's
///        result, observed. `met` also needs the target reached; `search` reports the trials.
template <class ExecSpace>
PeriodicConsolidation consolidate_periodic_to_void_ratio(
    dem::DemEngine<ExecSpace>& engine, const std::vector<morphology::LevelSetGrain>& morphologies,
    const PeriodicLabSettings& base, const ConsolidateStage& con,
    double material_mu, const std::string& name, const PeriodicObserver& observer);

#define GRAINLAB_PERIODIC_CONSOLIDATION_EXTERN(Space)                                                     \
  extern template EquilibriumState periodic_consolidation_equilibrium<Space>(                             \
      const PeriodicLab<Space>&, const dem::DemEngine<Space>&, const ConsolidateStage&);                                                                           \
  extern template PeriodicConsolidation consolidate_periodic<Space>(                                      \
      dem::DemEngine<Space>&, const PeriodicLabSettings&, const ConsolidateStage&, \
      double, double, bool, const std::string&, const PeriodicObserver&);                                 \
  extern template PeriodicConsolidation consolidate_periodic_to_void_ratio<Space>(                        \
      dem::DemEngine<Space>&, const std::vector<morphology::LevelSetGrain>&, const PeriodicLabSettings&,                   \
      const ConsolidateStage&, double, const std::string&,                    \
      const PeriodicObserver&);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_PERIODIC_CONSOLIDATION_EXTERN)
#undef GRAINLAB_PERIODIC_CONSOLIDATION_EXTERN

}  // namespace lab
}  // namespace grainlab
