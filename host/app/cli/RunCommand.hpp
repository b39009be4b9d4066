/// \file RunCommand.hpp
/// \brief Registration of `grainlab run RECIPE`: the in-silico lab driven by a recipe.
#pragma once

#include <CLI/CLI.hpp>

namespace grainlab {
namespace cli {

/// \brief Add the `run` sub-command to the app.
void add_run_command(CLI::App& app);

}  // namespace cli
}  // namespace grainlab
