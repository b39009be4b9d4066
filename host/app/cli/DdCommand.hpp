/// \file DdCommand.hpp
/// \brief Registration of `grainlab dd ...` (data-driven mechanics): solve a recipe,
///        generate synthetic data sets, drive a material point, inspect data sets, and
///        build/inspect closest-point index files.
#pragma once

#include <CLI/CLI.hpp>

namespace grainlab {
namespace cli {

/// \brief Add the `dd` sub-command group to the app.
void add_dd_commands(CLI::App& app);

}  // namespace cli
}  // namespace grainlab
