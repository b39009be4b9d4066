/// \file bench_campaign.cpp
/// \brief Throughput of a campaign of strain paths of periodic unit cells (issue #25,
///        acceptance (b)): --paths cells, each on its own strain path, stepped together
///        in one engine by lab::PathBatch (controlled: the velocity gradient changes
///        at segment ends, a batched homogenization every --sample-every steps), against
///        the same paths run one after another (sequential, the baseline) and against the
///        same batch stepped without control or samples (uncontrolled: the physics alone,
///        as bench_cells), all in the same run, on every requested backend.
///
/// The driver and the JSON it prints: bench/support/CampaignBench.hpp (shared with
/// `grainlab bench campaign`). The cell (bench/support/CellBench.hpp) is prepared once on
/// Kokkos' default execution space.
///
/// Usage: bench_campaign [--paths 64] [--grains 2000] [--nodes-per-grain 500] [--cells 30]
///                       [--morphologies 16] [--fraction 0.55] [--compress-steps 4000]
///                       [--steps 200] [--strain 1e-3] [--sample-every 50] [--length-spread 0]
///                       [--control strain] [--boundary periodic] [--probe-fraction 0.1]
///                       [--backends host,device] [--seed 1]
///        host threads: OMP_NUM_THREADS.
#include <Kokkos_Core.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "bench/support/BenchArgs.hpp"
#include "bench/support/CampaignBench.hpp"
#include "host/common/Error.hpp"
#include "host/common/ThreadBinding.hpp"

namespace {

using namespace grainlab;

/// False on an unknown option or a missing value; a bad value throws grainlab::Error
/// naming the option (bench/support/BenchArgs.hpp).
bool parse(int argc, char** argv, bench::CampaignBenchOptions& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json") continue;
    if (i + 1 >= argc) return false;
    const std::string v = argv[++i];
    if (a == "--paths")
      o.paths = bench::int_arg(a, v, 1, 1000000);
    else if (a == "--steps")
      o.steps = bench::int_arg(a, v);
    else if (a == "--strain")
      o.strain = bench::number_arg(a, v, 1e-9, 0.1);
    else if (a == "--sample-every")
      o.sample_every = bench::int_arg(a, v);
    else if (a == "--length-spread")
      o.length_spread = bench::number_arg(a, v, 0, 100);
    else if (a == "--control") {
      if (v != "strain" && v != "mixed") throw Error(cat("--control must be strain or mixed, got '", v, "'"));
      o.control = v;
    } else if (a == "--boundary") {
      if (v != "periodic" && v != "walls") throw Error(cat("--boundary must be periodic or walls, got '", v, "'"));
      o.boundary = v;
    } else if (a == "--probe-fraction")
      o.probe_fraction = bench::number_arg(a, v, 1e-4, 0.9);
    else if (!bench::parse_cell_bench_option(a, v, o.cell))
      return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  bench::CampaignBenchOptions o;
  try {
    if (!parse(argc, argv, o)) {
      std::cerr << "usage: bench_campaign [--paths 64] [--grains 2000] [--nodes-per-grain 500] [--cells 30]\n"
                   "                      [--morphologies 16] [--fraction 0.55] [--compress-steps 4000]\n"
                   "                      [--steps 200] [--strain 1e-3] [--sample-every 50] [--length-spread 0]\n"
                   "                      [--control strain] [--boundary periodic] [--probe-fraction 0.1]\n"
                   "                      [--backends host,device] [--seed 1]\n";
      return grainlab::bench::kUsageExit;
    }
    grainlab::default_thread_binding();
    Kokkos::ScopeGuard kokkos(argc, argv);
    const nlohmann::json all = bench::run_campaign_bench(o);
    std::cout << all.dump(2) << std::endl;
  } catch (const std::exception& ex) {
    return grainlab::bench::bench_failure("bench_campaign", ex);
  }
  return 0;
}
