/// \file PeriodicRun.hpp
/// \brief `grainlab run` of a recipe with `[run] boundary = "periodic"`
///        (docs/formats/lab-recipe.md, docs/lab-periodic.md "Recipes"): the stages drive a
///        PeriodicLab (host/lab/PeriodicLab.hpp) on one periodic specimen: random periodic
///        insertion, isotropic consolidation (also to a target void ratio,
///        host/lab/PeriodicRunConsolidate.hpp), drained triaxial compression at constant
///        lateral stress, simple shear at constant normal stress. Writes the run folder of
///        the wall-bounded runs (docs/formats/lab-run.md): manifest, time series (the
///        Love-Weber stress in place of the wall stress, the cell in place of the box),
///        material data, a checkpoint per stage, snapshots and plots. The runner is
///        compiled once per enabled backend in host/app/lab/PeriodicRun.cpp.
#pragma once

#include <string>
#include <vector>

#include "host/app/lab/LabRecipe.hpp"
#include "host/app/lab/LabRunRecord.hpp"
#include "host/dem/DemSetup.hpp"
#include "host/lab/Equilibrium.hpp"
#include "host/lab/LabStages.hpp"
#include "host/lab/PeriodicLab.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace lab {

/// \brief DemSetup of a periodic insert stage: periodic_random_setup with the recipe's
///        material, seed and engine settings; `max_attempts` spread over the grains.
dem::DemSetup periodic_recipe_setup(const LabRecipe& recipe, const StageRecipe& stage,
                               const std::vector<morphology::LevelSetGrain>& morphologies);

/// \brief The time-series sample of a periodic state: cell diagonal h_ii as the box,
///        strain diagonal (since the stage start), Love-Weber normal stresses as the
///        "wall" stresses, p and q of the Love-Weber stress, and the equilibrium ratios.
LabSample periodic_lab_sample(const PeriodicSample& p, const PeriodicCell& cell, const std::string& stage,
                              const EquilibriumState& equilibrium);

/// \brief Run a periodic recipe into `dir` (see the file comment); progress lines on
///        stderr when `progress`; `resume`: continue the run in `dir` from its resume
///        point (host/app/lab/ResumePoint.hpp), the start of the stage it stopped in.
///        Returns the record.
template <class ExecSpace = Kokkos::DefaultExecutionSpace>
LabRunRecord run_periodic_recipe(const LabRecipe& recipe, const std::string& dir, bool progress,
                                 bool resume = false);

#define GRAINLAB_PERIODIC_RUN_EXTERN(Space) \
  extern template LabRunRecord run_periodic_recipe<Space>(const LabRecipe&, const std::string&, bool, bool);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_PERIODIC_RUN_EXTERN)
#undef GRAINLAB_PERIODIC_RUN_EXTERN

}  // namespace lab
}  // namespace grainlab
