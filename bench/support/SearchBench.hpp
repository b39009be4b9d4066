/// \file SearchBench.hpp
/// \brief Closest-point search benchmark shared by bench_search: exact vs HNSW vs IVF vs
///        warm-started searches in the same run, plus a data-driven-like fixed-point loop
///        whose converged assignments are compared across search modes. Prints JSON.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace grainlab {
namespace bench {

/// \brief Options of the search benchmark (defaults finish in about a minute on 2 cores).
struct SearchBenchOptions {
  int64_t data_points = 100000;
  int64_t queries = 10000;
  int dims = 12;
  std::vector<std::string> indexes = {"flat", "hnsw:M=16,efConstruction=40,efSearch=128,efWarm=16",
                                      "ivf:nlist=0,nprobe=16"};
  std::string distribution = "uniform";  ///< "uniform" in [0,1]^d or "paths" (random-walk loading paths)
  int64_t exact_sample = 0;              ///< queries checked against exact search (0: all)
  double move = 0.25;              ///< warm test: query displacement, in units of the median NN distance
  bool fixed_point = true;         ///< run the fixed-point loop
  bool warm_test = true;           ///< run the displaced-query warm-start test
  int64_t material_points = 2000;  ///< fixed-point loop: material points
  int max_iterations = 60;         ///< fixed-point loop: iteration cap
  std::vector<std::string> fixed_point_modes = {"exact", "cold", "warm", "tracked", "tracked-exact"};
  int64_t tracker_list = 16;  ///< ClosestPointTracker list size K
  std::string warm_index;     ///< index used by the warm/cold modes (default: first non-exact)
  std::string load_index;     ///< load this index file instead of building warm_index
  std::string save_index;     ///< save the built warm_index here
  int build_threads = 0;      ///< OpenMP threads for index builds (0: as for queries)
  std::string output;         ///< write the JSON here instead of stdout
  uint64_t seed = 42;
};

/// \brief Parse command-line flags (see the usage text); throws grainlab::Error naming
///        the flag or value that is refused.
SearchBenchOptions parse_search_bench_args(int argc, char** argv);

/// \brief Run the benchmark and return its figures; `progress` (optional) receives the
///        figures gathered so far after each section (so long runs leave partial results).
nlohmann::json run_search_bench(const SearchBenchOptions& o,
                                const std::function<void(const nlohmann::json&)>& progress = {});

}  // namespace bench
}  // namespace grainlab
