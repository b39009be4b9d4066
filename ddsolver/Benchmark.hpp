/// \file Benchmark.hpp
/// \brief The data-driven solver benchmark behind bench/bench_dd and `grainlab bench dd`:
///        plate with a hole (plane strain) with about M material points, linear elastic
///        grid data with about N points, one load step solved with the chosen index;
///        per-iteration timings split into linear solves and search, and the agreement of
///        every assignment with an exact search of the same queries (the baseline,
///        measured in the same run).
#pragma once

#include <cstdint>
#include <string>

namespace grainlab {
namespace dd {

/// \brief Benchmark size and index.
struct DdBenchOptions {
  int64_t data_points = 100000;    ///< target; the grid has round(N^(1/3))^3 points
  int64_t material_points = 2000;  ///< target; 4 per quad of the plate mesh
  std::string index = "flat";
  int max_iterations = 500;
  uint64_t seed = 1;
};

/// \brief Measured figures (times in milliseconds).
struct DdBenchResult {
  int64_t data_points = 0;
  int64_t material_points = 0;
  int dims = 0;
  std::string index;
  int iterations = 0;
  bool converged = false;
  double ms_per_iteration = 0;    ///< solve + search
  double search_ms = 0;           ///< per iteration
  double solve_ms = 0;            ///< per iteration
  double exact_search_ms = 0;     ///< per iteration, exact search of the same queries (baseline)
  double agreement_with_exact = 0;  ///< fraction of assignments as close as the exact nearest point
  double index_build_ms = 0;
  double setup_ms = 0;            ///< assembly + factorization
  double rms_stress_error = 0;    ///< RMS_W* against the FEM reference
};

/// \brief Run the benchmark.
DdBenchResult run_dd_benchmark(const DdBenchOptions& options);

/// \brief JSON object with the result fields (pretty-printed when indent >= 0).
std::string dd_bench_json(const DdBenchResult& r, int indent = 2);

}  // namespace dd
}  // namespace grainlab
