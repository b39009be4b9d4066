/// \file DemCommand.hpp
/// \brief Registration of `grainlab dem ...`: continue a run from a checkpoint, clone a
///        checkpointed specimen into a batch, and summarise a checkpoint.
#pragma once

#include <CLI/CLI.hpp>

namespace grainlab {
namespace cli {

/// \brief Add the `dem` sub-command group (continue, clone, info) to the app.
void add_dem_commands(CLI::App& app);

}  // namespace cli
}  // namespace grainlab
