/// \file LabRun.hpp
/// \brief `grainlab run RECIPE`: executes a lab recipe stage by stage and fills a run
///        folder (docs/formats/lab-run.md): manifest.json, recipe.toml, timeseries.csv/.h5,
///        a checkpoint at every stage end, ParaView snapshots with a series index,
///        material_data.h5 (homogenized states), PNG plots and summary.txt. The runner is
///        compiled once per enabled backend in host/app/lab/LabRun.cpp.
#pragma once

#include <string>

#include "host/app/lab/LabRecipe.hpp"
#include "host/app/lab/LabRunRecord.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace lab {

/// \brief Settings of run_lab_recipe() that are not part of the recipe.
struct LabRunOptions {
  std::string directory;  ///< run folder (created; locked and checked by the caller, RunFolder.hpp)
  bool progress = true;   ///< progress lines on stderr
  bool resume = false;    ///< continue from <directory>/checkpoints/resume.json
};

/// \brief Run `recipe` (see the file comment; `[run] boundary = "periodic"`:
///        run_periodic_recipe, host/app/lab/PeriodicRun.hpp). Outputs are written as the run
///        goes (the time series and manifest at every stage end), so a failure leaves every
///        completed stage's results, its checkpoint, and a diagnostic snapshot behind.
///        Returns the record.
template <class ExecSpace = Kokkos::DefaultExecutionSpace>
LabRunRecord run_lab_recipe(const LabRecipe& recipe, const LabRunOptions& options);

#define GRAINLAB_LAB_RUN_EXTERN(Space) \
  extern template LabRunRecord run_lab_recipe<Space>(const LabRecipe&, const LabRunOptions&);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_LAB_RUN_EXTERN)
#undef GRAINLAB_LAB_RUN_EXTERN

}  // namespace lab
}  // namespace grainlab
