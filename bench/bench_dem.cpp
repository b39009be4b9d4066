/// \file bench_dem.cpp
/// \brief LS-DEM engine benchmark (also `grainlab bench dem`; the logic is in
///        bench/DemBench.hpp). Prints a JSON array with one object per (grains, threads)
///        case; the thread counts run as child processes of this binary in the same run.
///
/// Usage: bench_dem [--grains 1000,10000] [--threads 1,2] [--backends host,device] [--nodes-per-grain 500]
/// [--cells 30]
///                  [--morphologies 32] [--steps 20] [--fraction 0.6] [--relax-steps 300] [--seed 1]
///        (--nodes is accepted for --nodes-per-grain; --json is accepted and ignored: the
///        output is always JSON)
#include <Kokkos_Core.hpp>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/support/BenchArgs.hpp"
#include "bench/support/DemBench.hpp"
#include "host/common/ThreadBinding.hpp"

int main(int argc, char** argv) {
  grainlab::bench::DemBenchOptions o;
  bool child = false;
  const std::string usage =
      "usage: bench_dem [--grains 1000,10000] [--threads 1,2] [--backends host,device] [--nodes-per-grain "
      "500]\n"
      "                 [--cells 30] [--morphologies 32] [--steps 20] [--fraction 0.6] [--relax-steps 300]\n"
      "                 [--seed 1]\n";
  try {
    if (!grainlab::bench::parse_dem_bench_args(argc, argv, "bench_dem", usage, o, child))
      return grainlab::bench::kUsageExit;
    if (child) {
      int kargc = 1;  // threads come from OMP_NUM_THREADS, set by the parent
      grainlab::default_thread_binding();
      Kokkos::ScopeGuard kokkos(kargc, argv);
      std::cout << grainlab::bench::run_dem_bench_child(o).dump() << std::endl;
      return 0;
    }
    const std::string self = grainlab::bench::shell_quote(grainlab::bench::self_executable());
    std::cout << grainlab::bench::run_dem_bench_children(o, self).dump(2) << std::endl;
  } catch (const std::exception& ex) {
    return grainlab::bench::bench_failure("bench_dem", ex);
  }
  return 0;
}
