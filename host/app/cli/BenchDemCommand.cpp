/// \file BenchDemCommand.cpp
/// \brief `grainlab bench dem [--grains N[,N..]] [--nodes-per-grain M] [--threads T[,T..]]
///        [--steps S] [--json]`: every (grains, threads) case runs in a child process of
///        this executable (/proc/self/exe with OMP_NUM_THREADS=T), all in the same run, so
///        the 1-thread baseline is measured next to the multi-thread figures.
#include "host/app/cli/BenchDemCommand.hpp"

#include <iostream>
#include <memory>

#include "bench/support/DemBench.hpp"
#include "host/app/cli/BenchGroup.hpp"
#include "host/app/cli/Run.hpp"
#include "host/common/ExitCodes.hpp"
#include "host/common/Error.hpp"

namespace grainlab {
namespace cli {

void add_bench_dem_command(CLI::App& app) {
  CLI::App* bench = bench_group(app);
  auto o = std::make_shared<bench::DemBenchOptions>();
  auto json = std::make_shared<bool>(false);
  auto child = std::make_shared<bool>(false);
  auto* sub = bench->add_subcommand(
      "dem", "LS-DEM engine: dense packings of sand-like grains, every thread count in the same run");
  sub->add_option("--grains", o->grains, "grain counts, comma separated (one case each)")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--nodes-per-grain", o->nodes, "surface nodes per grain")->capture_default_str();
  sub->add_option("--threads", o->threads, "OpenMP thread counts, comma separated (1 = baseline)")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--backends", o->backends,
                  "host (one case per thread count) and/or device (Kokkos' default execution space: the GPU "
                  "in a CUDA build), comma separated")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--steps", o->steps, "timed steps")->capture_default_str();
  sub->add_option("--cells", o->cells, "level-set cells per equivalent diameter")->capture_default_str();
  sub->add_option("--morphologies", o->morphologies, "distinct sand-like shapes")->capture_default_str();
  sub->add_option("--fraction", o->fraction, "solid fraction of the initial lattice")->capture_default_str();
  sub->add_option("--relax-steps", o->relax_steps, "overdamped relaxation steps before timing")
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "random seed (shapes, orientations, velocities)")->capture_default_str();
  sub->add_flag("--json", *json, "print the figures as JSON (an array, one object per case)");
  sub->add_flag("--child", *child, "internal: run one case in this process")->group("");
  sub->callback([o, json, child] {
    if (*child) {
      run_in_kokkos([&] {
        std::cout << bench::run_dem_bench_child(*o).dump() << std::endl;
        return 0;
      });
    }
    try {
      const std::string self = bench::shell_quote(bench::self_executable()) + " bench dem";
      const nlohmann::json cases = bench::run_dem_bench_children(*o, self);
      if (*json)
        std::cout << cases.dump(2) << std::endl;
      else
        bench::print_dem_bench_table(std::cout, cases);
    } catch (const Error& e) {
      std::cerr << "grainlab: error: " << e.what() << "\n";
      std::exit(exit_status(exit_code_of(e)));
    }
  });
}

}  // namespace cli
}  // namespace grainlab
