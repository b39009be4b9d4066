/// \file BenchGroup.hpp
/// \brief The `grainlab bench` sub-command group shared by the benchmark commands.
#pragma once

#include <CLI/CLI.hpp>

namespace grainlab {
namespace cli {

/// \brief The app's `bench` sub-command, created (requiring one sub-command) when absent.
inline CLI::App* bench_group(CLI::App& app) {
  for (CLI::App* s : app.get_subcommands({}))
    if (s->get_name() == "bench") return s;
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks (machine-readable figures with --json)");
  bench->require_subcommand(1);
  return bench;
}

}  // namespace cli
}  // namespace grainlab
