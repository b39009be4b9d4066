/// \file bench_search.cpp
/// \brief Closest-point search benchmark: exact (FAISS flat) vs HNSW vs IVF vs
///        warm-started HNSW in the same run, and a fixed-point loop comparing converged
///        assignments. Prints one JSON object (or writes it to --output); `--help`
///        lists the flags.
#include <Kokkos_Core.hpp>
#include <cstdio>
#include <exception>

#include "bench/support/BenchArgs.hpp"
#include "bench/support/SearchBench.hpp"
#include "host/common/ThreadBinding.hpp"
#include "host/io/AtomicFile.hpp"

int main(int argc, char** argv) {
  grainlab::default_thread_binding();
  Kokkos::ScopeGuard guard(argc, argv);
  try {
    const auto options = grainlab::bench::parse_search_bench_args(argc, argv);
    std::function<void(const nlohmann::json&)> progress;
    if (!options.output.empty())
      progress = [&](const nlohmann::json& partial) {
        grainlab::io::write_text_file_atomic(options.output, partial.dump(2) + "\n");
      };
    const auto figures = grainlab::bench::run_search_bench(options, progress);
    if (options.output.empty()) {
      std::printf("%s\n", figures.dump(2).c_str());
    } else {
      grainlab::io::write_text_file_atomic(options.output, figures.dump(2) + "\n");
    }
  } catch (const std::exception& e) {
    return grainlab::bench::bench_failure("bench_search", e);
  }
  return 0;
}
