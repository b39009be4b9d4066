/// \file BenchDdCommand.hpp
/// \brief Registration of `grainlab bench dd` (the data-driven solver benchmark, the
///        same as bench/bench_dd).
#pragma once

#include <CLI/CLI.hpp>

namespace grainlab {
namespace cli {

/// \brief Add `dd` under the app's `bench` sub-command, creating `bench` when absent.
void add_bench_dd_command(CLI::App& app);

}  // namespace cli
}  // namespace grainlab
