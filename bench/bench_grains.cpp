/// \file bench_grains.cpp
/// \brief Sand-like grain generation throughput: a population generated on one thread
///        (baseline) and on N threads (default 2) in the same run, with a bitwise check
///        that every grain is identical across thread counts. Prints JSON.
///
///   bench_grains [--grains 1000] [--cells 40] [--nodes 500] [--threads 2] [--seed 1]
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/support/BenchArgs.hpp"
#include "host/common/Error.hpp"
#include "host/common/ExitCodes.hpp"
#include "host/morphology/Descriptors.hpp"
#include "host/morphology/SandGrain.hpp"

namespace {

struct Args {
  int grains = 1000;
  double cells = 40;
  int nodes = 500;
  int threads = 2;
  uint64_t seed = 1;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    grainlab::require(i + 1 < argc, "bench_grains: option ", key, " needs a value");
    const char* v = argv[++i];
    const std::string what = "bench_grains: " + key;
    if (key == "--grains")
      a.grains = grainlab::bench::int_arg(what, v);
    else if (key == "--cells")
      a.cells = grainlab::bench::number_arg(what, v, 4, 400);
    else if (key == "--nodes")
      a.nodes = grainlab::bench::int_arg(what, v, 4, 100000);
    else if (key == "--threads")
      a.threads = grainlab::bench::int_arg(what, v, 1, 4096);
    else if (key == "--seed")
      a.seed = grainlab::bench::seed_arg(what, v);
    else
      throw grainlab::Error(grainlab::cat("bench_grains: unknown option ", key));
  }
  grainlab::require(a.grains > 0 && a.nodes > 0 && a.threads > 0 && a.cells > 0,
                    "bench_grains: --grains, --cells, --nodes and --threads must be positive");
  return a;
}

/// FNV-1a over the grid values and node coordinates of one grain.
uint64_t fingerprint(const grainlab::morphology::LevelSetGrain& g) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* p, size_t n) {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  };
  mix(g.phi.data(), g.phi.size() * sizeof(float));
  mix(g.nodes.data(), g.nodes.size() * sizeof(grainlab::Vec3d));
  return h;
}

/// Process CPU time (user + system, all threads) [s]: with the wall time it shows how
/// much of the machine the run actually got.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
}

double bytes_of(const grainlab::morphology::LevelSetGrain& g) {
  return double(sizeof(grainlab::morphology::LevelSetGrain) + g.phi.size() * sizeof(float) +
                g.nodes.size() * sizeof(grainlab::Vec3d) + g.kind.size() + g.parameters.size());
}

struct Run {
  nlohmann::json figures;
  std::vector<uint64_t> prints;
  std::string statistics;
};

Run run(const Args& a, const grainlab::morphology::SandPopulation& pop, int threads) {
  grainlab::morphology::BuildOptions opt;
  opt.cells_per_diameter = a.cells;
  opt.nodes = a.nodes;
  const double c0 = cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<grainlab::morphology::LevelSetGrain> grains =
      grainlab::morphology::make_sand_population(pop, a.grains, a.seed, opt, threads);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = cpu_seconds() - c0;
  Run r;
  double bytes = 0;
  for (const auto& g : grains) {
    r.prints.push_back(fingerprint(g));
    bytes += bytes_of(g);
  }
  r.figures = {{"grains", a.grains},
               {"cells_per_diameter", a.cells},
               {"nodes_per_grain", a.nodes},
               {"seconds", seconds},
               {"grains_per_s", a.grains / seconds},
               {"bytes_per_grain", bytes / a.grains},
               {"threads", threads},
               {"cpu_seconds", cpu},
               {"cpu_ms_per_grain", 1e3 * cpu / a.grains}};
  r.statistics = grainlab::morphology::to_json(grainlab::morphology::library_statistics(grains));
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args a = parse(argc, argv);
    grainlab::morphology::SandPopulation pop;
    pop.d_eq_mean = 1e-3;
    pop.d_eq_std = 0.1e-3;
    pop.elongation_mean = 0.75;
    pop.elongation_std = 0.08;
    pop.flatness_mean = 0.8;
    pop.flatness_std = 0.06;
    pop.irregularity = 0.1;
    pop.roughness = 0.02;
    const Run base = run(a, pop, 1);
    const Run par = run(a, pop, a.threads);
    nlohmann::json out;
    out["benchmark"] = "grains";
    out["population"] = {{"d_eq_mean", pop.d_eq_mean},
                         {"d_eq_std", pop.d_eq_std},
                         {"elongation_mean", pop.elongation_mean},
                         {"elongation_std", pop.elongation_std},
                         {"flatness_mean", pop.flatness_mean},
                         {"flatness_std", pop.flatness_std},
                         {"irregularity", pop.irregularity},
                         {"roughness", pop.roughness},
                         {"seed", a.seed}};
    out["runs"] = {base.figures, par.figures};
    out["speedup"] = base.figures["seconds"].get<double>() / par.figures["seconds"].get<double>();
    out["identical_across_threads"] = base.prints == par.prints;
    out["statistics"] = nlohmann::json::parse(par.statistics);
    std::cout << out.dump(2) << std::endl;
    return base.prints == par.prints ? 0 : 1;
  } catch (const std::exception& e) {
    return grainlab::bench::bench_failure("bench_grains", e);
  }
}
