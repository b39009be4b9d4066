/// \file BenchDdCommand.cpp
/// \brief `grainlab bench dd [--data-points N] [--material-points M] [--index NAME]
///        [--compare MODES] [--exact-sample S] [--validate-sample S] [--tracker-list K] [--json]`.
#include "host/app/cli/BenchDdCommand.hpp"

#include <iostream>
#include <memory>
#include <vector>

#include "bench/support/DdBench.hpp"
#include "host/app/cli/BenchGroup.hpp"
#include "host/app/cli/Run.hpp"
#include "host/common/Error.hpp"

namespace grainlab {
namespace cli {

void add_bench_dd_command(CLI::App& app) {
  CLI::App* bench = bench_group(app);
  auto o = std::make_shared<dd::DdBenchOptions>();
  auto json = std::make_shared<bool>(false);
  auto* sub =
      bench->add_subcommand("dd", "Data-driven solver: plate with a hole, elastic grid data, one load step");
  sub->add_option("--data-points", o->data_points, "target number of data points (cubic grid)");
  sub->add_option("--material-points", o->material_points, "target number of material points (Gauss points)");
  sub->add_option("--index", o->index,
                  "index spec: flat, hnsw[:...], ivf[:...], bruteforce, kdtree[:leaf=32]");
  sub->add_option("--compare", o->compare,
                  "modes run on the same data, comma separated: index specs and tracker[-SPEC] "
                  "(e.g. flat,hnsw,tracker or kdtree,tracker-kdtree); one result per mode");
  sub->add_option("--exact-sample", o->exact_sample, "material points compared with exact search (0: all)");
  sub->add_option("--validate-sample", o->validate_sample,
                  "final queries of exact kinds checked against FAISS flat (0: off)");
  sub->add_option("--tracker-list", o->tracker_list, "candidates kept per material point by tracker modes");
  sub->add_option("--max-iterations", o->max_iterations, "iteration cap");
  sub->add_option("--seed", o->seed, "random initial assignment seed");
  sub->add_option("--initial", o->initial,
                  "initial assignment: random (Algorithm 1) or metric (= elastic_predictor: closest to "
                  "the linear solution with the metric as stiffness)")
      ->capture_default_str();
  sub->add_flag("--json", *json, "print the figures as JSON");
  sub->callback([o, json] {
    run_in_kokkos([&] {
      std::vector<dd::DdBenchResult> results;
      if (o->compare.empty())
        results.push_back(dd::run_dd_benchmark(*o));
      else
        results = dd::run_dd_benchmark_compare(*o);
      for (const dd::DdBenchResult& r : results) {
        if (*json) {
          std::cout << dd::dd_bench_json(r, o->compare.empty() ? 2 : -1) << std::endl;
        } else {
          std::cout << "bench dd: " << r.material_points << " material points, " << r.data_points
                    << " data points (" << r.dims << " dims), " << r.mode << "\n  " << r.iterations
                    << " iterations (" << (r.converged ? "converged" : "NOT converged") << "), "
                    << r.ms_per_iteration << " ms/iteration = solve " << r.solve_ms << " + search "
                    << r.search_ms << " (exact search " << r.exact_search_ms
                    << ")\n  agreement with exact search " << r.agreement_with_exact << ", RMS stress error "
                    << r.rms_stress_error << ", index build " << r.index_build_ms << " ms, peak RSS "
                    << r.peak_rss_mb << " MB" << std::endl;
        }
      }
      return 0;
    });
  });
}

}  // namespace cli
}  // namespace grainlab
