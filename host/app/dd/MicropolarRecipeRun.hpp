/// \file MicropolarRecipeRun.hpp
/// \brief Running a micropolar `dd solve` recipe ([solver] continuum = "micropolar"):
///        mesh, micropolar data (couple-stress and curvature columns), fixed or
///        parameter-free metric, Algorithm 5 (MicropolarSolver) over the load steps, the
///        classical micropolar reference, and the outputs of the Cauchy run (ParaView
///        fields, convergence and step tables, summary JSON, PNG plots).
#pragma once

#include <ostream>
#include <string>

#include "host/app/dd/Recipe.hpp"
#include "host/app/dd/RecipeRun.hpp"

namespace grainlab {
namespace dd {

/// \brief Run a micropolar recipe, writing outputs to `output_dir` (empty: the recipe's);
///        progress lines go to `log` when given. Errors (grainlab::Error) name the recipe
///        and, for data without the micropolar columns, the file and the missing column.
///        In the summary, errors[k] holds RMS_W (strain) and RMS_W* (stress) of Eqs. 6.24-6.25.
RecipeRunSummary run_micropolar_recipe(const DdRecipe& r, const std::string& output_dir = "",
                                       std::ostream* log = nullptr);

}  // namespace dd
}  // namespace grainlab
