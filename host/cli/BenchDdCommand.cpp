/// \file BenchDdCommand.cpp
/// \brief `grainlab bench dd [--data-points N] [--material-points M] [--index NAME] [--json]`.
#include "host/cli/BenchDdCommand.hpp"

#include <iostream>
#include <memory>

#include "ddsolver/Benchmark.hpp"
#include "host/cli/Run.hpp"
#include "host/common/Error.hpp"
#include "search/SearchError.hpp"

namespace grainlab {
namespace cli {

void add_bench_dd_command(CLI::App& app) {
  CLI::App* bench = nullptr;
  for (CLI::App* s : app.get_subcommands({}))
    if (s->get_name() == "bench") bench = s;
  if (bench == nullptr) {
    bench = app.add_subcommand("bench", "Benchmarks (machine-readable figures with --json)");
    bench->require_subcommand(1);
  }
  auto o = std::make_shared<dd::DdBenchOptions>();
  auto json = std::make_shared<bool>(false);
  auto* sub = bench->add_subcommand("dd", "Data-driven solver: plate with a hole, elastic grid data, one load step");
  sub->add_option("--data-points", o->data_points, "target number of data points (cubic grid)");
  sub->add_option("--material-points", o->material_points, "target number of material points (Gauss points)");
  sub->add_option("--index", o->index, "index spec: flat, hnsw[:...], ivf[:...], bruteforce");
  sub->add_option("--max-iterations", o->max_iterations, "iteration cap");
  sub->add_option("--seed", o->seed, "random initial assignment seed");
  sub->add_flag("--json", *json, "print the figures as JSON");
  sub->callback([o, json] {
    run_in_kokkos([&] {
      dd::DdBenchResult r;
      try {
        r = dd::run_dd_benchmark(*o);
      } catch (const search::SearchError& e) {
        throw Error(e.what());
      }
      if (*json) {
        std::cout << dd::dd_bench_json(r) << "\n";
      } else {
        std::cout << "bench dd: " << r.material_points << " material points, " << r.data_points << " data points ("
                  << r.dims << " dims), index " << r.index << "\n  " << r.iterations << " iterations ("
                  << (r.converged ? "converged" : "NOT converged") << "), " << r.ms_per_iteration
                  << " ms/iteration = solve " << r.solve_ms << " + search " << r.search_ms << " (exact search "
                  << r.exact_search_ms << ")\n  agreement with exact search " << r.agreement_with_exact
                  << ", RMS stress error " << r.rms_stress_error << "\n";
      }
      return 0;
    });
  });
}

}  // namespace cli
}  // namespace grainlab
