/// \file bench_dd.cpp
/// \brief Data-driven solver benchmark (also `grainlab bench dd`): prints JSON with
///        data_points, material_points, dims, index, ms_per_iteration, search_ms,
///        solve_ms and agreement_with_exact (the exact search of the same queries is the
///        baseline, measured in the same run).
///        With --compare MODES (e.g. "flat,hnsw,tracker" or "kdtree,tracker-kdtree") every
///        mode runs on the same data and one JSON object per mode is printed, one per line.
///        Usage: bench_dd [--data-points N] [--material-points M] [--index NAME] [--compare MODES]
///               [--exact-sample S] [--validate-sample S] [--tracker-list K] [--max-iterations K] [--json]
#include <Kokkos_Core.hpp>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "bench/support/DdBench.hpp"
#include "host/common/ThreadBinding.hpp"

int main(int argc, char** argv) {
  grainlab::default_thread_binding();
  Kokkos::ScopeGuard kokkos(argc, argv);
  grainlab::dd::DdBenchOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "bench_dd: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--data-points")
      o.data_points = std::atoll(value().c_str());
    else if (a == "--material-points")
      o.material_points = std::atoll(value().c_str());
    else if (a == "--index")
      o.index = value();
    else if (a == "--compare")
      o.compare = value();
    else if (a == "--exact-sample")
      o.exact_sample = std::atoll(value().c_str());
    else if (a == "--validate-sample")
      o.validate_sample = std::atoll(value().c_str());
    else if (a == "--tracker-list")
      o.tracker_list = std::atoll(value().c_str());
    else if (a == "--max-iterations")
      o.max_iterations = std::atoi(value().c_str());
    else if (a == "--initial")
      o.initial = value();
    else if (a == "--json") {
    } else {
      std::cerr << "usage: bench_dd [--data-points N] [--material-points M] [--index NAME] [--compare MODES] "
                   "[--exact-sample S] [--validate-sample S] [--tracker-list K] [--max-iterations K]\n"
                   "                [--initial random|metric] [--json]\n";
      return 2;
    }
  }
  try {
    if (o.compare.empty()) {
      std::cout << grainlab::dd::dd_bench_json(grainlab::dd::run_dd_benchmark(o)) << "\n";
    } else {
      for (const auto& r : grainlab::dd::run_dd_benchmark_compare(o))
        std::cout << grainlab::dd::dd_bench_json(r, -1) << std::endl;
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_dd: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
