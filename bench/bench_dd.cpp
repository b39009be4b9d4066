/// \file bench_dd.cpp
/// \brief Data-driven solver benchmark (also `grainlab bench dd`): prints JSON with
///        data_points, material_points, dims, index, ms_per_iteration, search_ms,
///        solve_ms and agreement_with_exact (the exact search of the same queries is the
///        baseline, measured in the same run).
///        With --compare MODES (e.g. "flat,hnsw,tracker" or "kdtree,tracker-kdtree") every
///        mode runs on the same data and one JSON object per mode is printed, one per line.
///        Usage: bench_dd [--data-points N] [--material-points M] [--index NAME] [--compare MODES]
///               [--exact-sample S] [--validate-sample S] [--tracker-list K] [--max-iterations K]
///               [--seed S] [--initial random|metric] [--json]
///        A value that is not a whole integer in its range exits 1 naming the option.
#include <Kokkos_Core.hpp>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "bench/support/BenchArgs.hpp"
#include "bench/support/DdBench.hpp"
#include "host/common/ThreadBinding.hpp"

int main(int argc, char** argv) {
  grainlab::default_thread_binding();
  Kokkos::ScopeGuard kokkos(argc, argv);
  grainlab::dd::DdBenchOptions o;
  using grainlab::bench::int64_arg;
  try {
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
        o.data_points = int64_arg(a, value());
      else if (a == "--material-points")
        o.material_points = int64_arg(a, value());
      else if (a == "--index")
        o.index = value();
      else if (a == "--compare")
        o.compare = value();
      else if (a == "--exact-sample")
        o.exact_sample = int64_arg(a, value(), 0);
      else if (a == "--validate-sample")
        o.validate_sample = int64_arg(a, value(), 0);
      else if (a == "--tracker-list")
        o.tracker_list = int64_arg(a, value(), 1, 1000000);
      else if (a == "--max-iterations")
        o.max_iterations = grainlab::bench::int_arg(a, value(), 1, 100000000);
      else if (a == "--seed")
        o.seed = grainlab::bench::seed_arg(a, value());
      else if (a == "--initial")
        o.initial = value();
      else if (a == "--json") {
      } else {
        std::cerr
            << "usage: bench_dd [--data-points N] [--material-points M] [--index NAME] [--compare MODES] "
               "[--exact-sample S] [--validate-sample S] [--tracker-list K] [--max-iterations K]\n"
               "                [--seed S] [--initial random|metric] [--json]\n";
        return grainlab::bench::kUsageExit;
      }
    }
    if (o.compare.empty()) {
      std::cout << grainlab::dd::dd_bench_json(grainlab::dd::run_dd_benchmark(o)) << "\n";
    } else {
      for (const auto& r : grainlab::dd::run_dd_benchmark_compare(o))
        std::cout << grainlab::dd::dd_bench_json(r, -1) << std::endl;
    }
  } catch (const std::exception& e) {
    return grainlab::bench::bench_failure("bench_dd", e);
  }
  return 0;
}
