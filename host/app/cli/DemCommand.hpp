/// \file DemCommand.hpp
/// \brief Registration of `grainlab dem ...`: pack a first state from a morphology library,
///        continue a run from a checkpoint, clone a checkpointed specimen into a batch,
///        and summarise a checkpoint.
#pragma once

#include <CLI/CLI.hpp>

namespace grainlab {
namespace cli {

/// \brief Add the `dem` sub-command group (pack, continue, clone, info) to the app.
void add_dem_commands(CLI::App& app);

}  // namespace cli
}  // namespace grainlab
