/// \file bench_dem.cpp
/// \brief LS-DEM engine benchmark (also `grainlab bench dem`; the logic is in
///        bench/DemBench.hpp). Prints a JSON array with one object per (grains, threads)
///        case; the thread counts run as child processes of this binary in the same run.
///
/// Usage: bench_dem [--grains 1000,10000] [--threads 1,2] [--nodes-per-grain 500] [--cells 30]
///                  [--morphologies 32] [--steps 20] [--fraction 0.6] [--relax-steps 300] [--seed 1]
///        (--nodes is accepted for --nodes-per-grain; --json is accepted and ignored: the
///        output is always JSON)
#include <Kokkos_Core.hpp>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/DemBench.hpp"

namespace {

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::atoi(item.c_str()));
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  grainlab::bench::DemBenchOptions o;
  bool child = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "bench_dem: " << arg << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--grains")
      o.grains = parse_list(value());
    else if (arg == "--threads")
      o.threads = parse_list(value());
    else if (arg == "--nodes-per-grain" || arg == "--nodes")
      o.nodes = std::atoi(value().c_str());
    else if (arg == "--cells")
      o.cells = std::atof(value().c_str());
    else if (arg == "--morphologies")
      o.morphologies = std::atoi(value().c_str());
    else if (arg == "--steps")
      o.steps = std::atoi(value().c_str());
    else if (arg == "--fraction")
      o.fraction = std::atof(value().c_str());
    else if (arg == "--relax-steps")
      o.relax_steps = std::atoi(value().c_str());
    else if (arg == "--seed")
      o.seed = std::strtoull(value().c_str(), nullptr, 10);
    else if (arg == "--child")
      child = true;
    else if (arg == "--json") {
    } else {
      std::cerr
          << "usage: bench_dem [--grains 1000,10000] [--threads 1,2] [--nodes-per-grain 500] [--cells 30]\n"
             "                 [--morphologies 32] [--steps 20] [--fraction 0.6] [--relax-steps 300] [--seed "
             "1]\n";
      return 2;
    }
  }
  try {
    if (child) {
      int kargc = 1;  // threads come from OMP_NUM_THREADS, set by the parent
      Kokkos::ScopeGuard kokkos(kargc, argv);
      std::cout << grainlab::bench::run_dem_bench_child(o).dump() << std::endl;
      return 0;
    }
    const std::string self = grainlab::bench::shell_quote(grainlab::bench::self_executable());
    std::cout << grainlab::bench::run_dem_bench_children(o, self).dump(2) << std::endl;
  } catch (const std::exception& ex) {
    std::cerr << "bench_dem: " << ex.what() << "\n";
    return 1;
  }
  return 0;
}
