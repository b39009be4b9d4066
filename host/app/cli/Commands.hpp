/// \file Commands.hpp
/// \brief Registration of the `grainlab` sub-commands. Each group lives in its own
///        file and adds itself to the CLI11 app; handlers throw grainlab::Error.
#pragma once

#include <CLI/CLI.hpp>

namespace grainlab {
namespace cli {
/// \brief `grainlab grains ...`: generate, import, info, export morphology libraries.
void add_grains_commands(CLI::App& app);
/// \brief `grainlab sample`: homogenized material data from stored DEM states.
void add_sample_command(CLI::App& app);
/// \brief `grainlab info`: build and backend information.
void add_info_command(CLI::App& app);
}  // namespace cli
}  // namespace grainlab
