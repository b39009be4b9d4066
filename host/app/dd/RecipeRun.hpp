/// \file RecipeRun.hpp
/// \brief Running a `dd solve` recipe: mesh, data, metric, index, solver and load
///        steps, with the outputs (ParaView fields per step, convergence history and
///        step table as CSV, summary JSON, PNG plots), and building/loading saved indices.
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "ddsolver/cauchy/DataAssigner.hpp"
#include "ddsolver/cauchy/FixedPointSolver.hpp"
#include "ddsolver/core/ErrorNorms.hpp"
#include "host/app/dd/Recipe.hpp"

namespace grainlab {
namespace dd {

/// \brief Outcome of a recipe run.
struct RecipeRunSummary {
  bool converged = false;            ///< every load step converged
  std::vector<StepResult> steps;     ///< steps run (stops at the first failure)
  std::vector<EnergyErrors> errors;  ///< per step against [reference] (empty without one)
  int64_t material_points = 0;
  int64_t data_points = 0;
  int search_dims = 0;
  std::string index;    ///< canonical index spec used
  double setup_ms = 0;  ///< assembly + factorization
  double index_ms = 0;  ///< index build (0 when loaded)
  std::string output_dir;
};

/// \brief Provenance string stored with saved indices: phase-space description plus
///        the data file's name and point count; a loaded index must match it.
std::string index_provenance(const PhaseSpace& space, const DataPoints& data, const std::string& data_file);

/// \brief The assigner of a recipe: loads [search] index_file when given (refusing one
///        built for other coordinates or data), else builds [search] index.
std::unique_ptr<DataAssigner> make_recipe_assigner(const DdRecipe& r, const DataPoints& data,
                                                   const Metric& metric);

/// \brief With [search] tracker, answer the assigner's unrestricted assignments through
///        the certified tracker with lists of [search] tracker_list candidates (both continua).
void apply_recipe_tracker(const DdRecipe& r, Assigner& assigner);

/// \brief Run the recipe, writing outputs to `output_dir` (empty: the recipe's); progress
///        lines go to `log` when given.
RecipeRunSummary run_dd_recipe(const DdRecipe& r, const std::string& output_dir = "",
                               std::ostream* log = nullptr);

}  // namespace dd
}  // namespace grainlab
