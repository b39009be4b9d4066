/// \file DdBench.hpp
/// \brief The data-driven solver benchmark behind bench/bench_dd and `grainlab bench dd`:
///        plate with a hole (plane strain) with about M material points, linear elastic
///        grid data with about N points, one load step solved with the chosen index;
///        per-iteration timings split into linear solves and search, and the agreement of
///        every assignment with an exact search of the same queries (the baseline,
///        measured in the same run).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace grainlab {
namespace dd {

/// \brief Benchmark size and index.
struct DdBenchOptions {
  int64_t data_points = 100000;    ///< target; the grid has round(N^(1/3))^3 points
  int64_t material_points = 2000;  ///< target; 4 per quad of the plate mesh
  std::string index = "flat";
  int max_iterations = 500;
  uint64_t seed = 1;
  /// Initial assignment: "random" (Algorithm 1) or "metric" (= "elastic_predictor": closest to the
  /// linear solution with the metric as stiffness: the first queries start near the data).
  std::string initial = "random";
  /// Modes run one after the other on the same data (comma separated; empty: `index`
  /// alone): an index spec (queries warm-started from the previous ids), or
  /// "tracker[-SPEC]" (ClosestPointTracker over index SPEC, default hnsw; exact
  /// refresh on exact kinds, warm refresh otherwise). Indices are built once per spec.
  std::string compare;
  int64_t tracker_list = 16;      ///< K of the tracker modes
  int64_t exact_sample = 0;       ///< material points compared with exact search per iteration (0: all)
  int64_t validate_sample = 100;  ///< final queries of exact kinds checked against FAISS flat (0: off;
                                  ///< skipped above 2e7 data points, where flat is too slow)
};

/// \brief Measured figures (times in milliseconds).
struct DdBenchResult {
  int64_t data_points = 0;
  int64_t material_points = 0;
  int dims = 0;
  std::string index;
  std::string mode;     ///< the --compare entry (index spec or tracker-SPEC)
  std::string initial;  ///< initial assignment (DdBenchOptions::initial)
  int iterations = 0;
  bool converged = false;
  double ms_per_iteration = 0;      ///< solve + search
  double search_ms = 0;             ///< per iteration
  double solve_ms = 0;              ///< per iteration
  double exact_search_ms = 0;       ///< per iteration, exact search of the same queries (baseline)
  double agreement_with_exact = 0;  ///< fraction of assignments as close as the exact nearest point
  double index_build_ms = 0;
  double setup_ms = 0;          ///< assembly + factorization
  double initial_ms = 0;        ///< initial assignment (metric start: linear solve + one search)
  double rms_stress_error = 0;  ///< RMS_W* against the FEM reference
  double data_ms = 0;           ///< generating the data points
  double peak_rss_mb = 0;       ///< process peak resident set size after this mode (getrusage)
  std::string loadavg;          ///< /proc/loadavg when the mode finished (the machine is shared)
  int64_t exact_compared = 0;   ///< assignments compared with exact search (all iterations)
  std::vector<double> iteration_search_ms;
  std::vector<int64_t> iteration_changed;
  std::vector<double> iteration_certified;  ///< tracker modes: fraction certified per iteration
  int64_t flat_validated = 0;               ///< final queries checked against FAISS flat (exact kinds)
  double flat_agreement = -1;               ///< fraction of them with the flat nearest distance (-1: not run)
};

/// \brief Run the benchmark with options.index only (options.compare ignored).
DdBenchResult run_dd_benchmark(const DdBenchOptions& options);

/// \brief Run every mode of options.compare (or options.index when empty) on the same
///        mesh and data; one result per mode, in order.
std::vector<DdBenchResult> run_dd_benchmark_compare(const DdBenchOptions& options);

/// \brief JSON object with the result fields (pretty-printed when indent >= 0).
std::string dd_bench_json(const DdBenchResult& r, int indent = 2);

}  // namespace dd
}  // namespace grainlab
