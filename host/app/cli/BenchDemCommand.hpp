/// \file BenchDemCommand.hpp
/// \brief Registration of `grainlab bench dem` (the LS-DEM engine benchmark, the same as
///        bench/bench_dem; logic in bench/support/DemBench.hpp).
#pragma once

#include <CLI/CLI.hpp>

namespace grainlab {
namespace cli {

/// \brief Add `dem` under the app's `bench` sub-command, creating `bench` when absent.
void add_bench_dem_command(CLI::App& app);

}  // namespace cli
}  // namespace grainlab
