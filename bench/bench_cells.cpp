/// \file bench_cells.cpp
/// \brief Throughput of a batch of small periodic unit cells stepped together (one
///        DemEngine over N specimens, clone_specimen) against the same cell stepped alone,
///        i.e. against running the N cells one after another, on every requested backend
///        in the same run. The thesis' phase-space sampling runs many such cells.
///
/// One periodic cell of --grains sand-like grains is inserted at random (solid fraction
/// 0.1) and compressed isotropically at a constant cell strain rate to solid fraction
/// --fraction on Kokkos' default execution space (frictional contacts, background
/// damping); its state is then the start of every timed run. Per backend: the single
/// cell and the batch of --batch copies each run --steps timed steps under a slow
/// isotropic compression (cell velocity gradient -rate I, so every cell deforms).
/// Prints a JSON array, one object per backend: backend, device, threads, batch,
/// grains_per_cell, nodes_per_grain, steps, single_cell_steps_per_s,
/// batch_cell_steps_per_s, batch_grain_steps_per_s, batch_speedup (batch over the cells
/// one after another), copy0_max_position_difference_m (the batch's first copy against
/// the single cell after the same steps: 0 on host backends, atomics' round-off on GPUs).
///
/// Usage: bench_cells [--batch 256] [--grains 500] [--nodes-per-grain 500] [--cells 30]
///                    [--morphologies 16] [--fraction 0.5] [--compress-steps 4000]
///                    [--steps 20] [--backends host,device] [--seed 1]
///        host threads: OMP_NUM_THREADS.
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "bench/support/BenchArgs.hpp"
#include "bench/support/CellBench.hpp"
#include "host/common/Error.hpp"
#include "host/common/ThreadBinding.hpp"
#include "host/common/Timing.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/dem/DemEngineState.hpp"
#include "host/morphology/SandGrain.hpp"

namespace {

using namespace grainlab;

struct CellsBenchOptions {
  int batch = 256;        ///< cells in the batch
  int grains = 500;       ///< grains per cell
  int nodes = 500;        ///< surface nodes per grain
  double cells = 30;      ///< level-set cells per equivalent diameter
  int morphologies = 16;  ///< distinct sand-like shapes
  double fraction = 0.5;  ///< solid fraction after the preparatory compression
  int compress_steps = 4000;
  int steps = 20;  ///< timed steps
  std::vector<std::string> backends{"host", "device"};
  uint64_t seed = 1;
};

dem::Mat3d isotropic_rate(double rate) { return dem::Mat3d{-rate, 0, 0, 0, -rate, 0, 0, 0, -rate}; }

template <class Exec>
double timed_steps(dem::DemEngine<Exec>& e, int steps, double rate) {
  for (int s = 0; s < e.n_specimens(); ++s) e.set_cell_velocity_gradient(s, isotropic_rate(rate));
  e.run(2);  // warm-up (first touch, history growth)
  Kokkos::fence();
  const auto t0 = std::chrono::steady_clock::now();
  e.run(steps);
  Kokkos::fence();
  return 1e-3 * ms_since(t0);
}

template <class Exec>
nlohmann::json run_backend(const CellsBenchOptions& o, const std::vector<morphology::LevelSetGrain>& morph,
                           const dem::DemEngineState& cell) {
  dem::DemEngine<Exec> single(morph, cell);
  // A slow compression (1% volumetric strain per 10^4 steps) keeps every cell deforming.
  const double rate = 0.01 / (3.0 * 1e4 * single.dt());
  const double t1 = timed_steps(single, o.steps, rate);
  dem::DemEngine<Exec> batch(morph, dem::clone_specimen(cell, 0, o.batch));
  const double tn = timed_steps(batch, o.steps, rate);

  const auto a = single.grains_to_host();
  const auto b = batch.grains_to_host();
  double diff = 0;
  for (int g = 0; g < o.grains; ++g)
    for (int d = 0; d < 3; ++d) diff = std::max(diff, std::abs(a.position[g][d] - b.position[g][d]));

  nlohmann::json j;
  j["backend"] = backend_name<Exec>();
  j["device"] = device_description<Exec>();
  j["threads"] = Kokkos::DefaultHostExecutionSpace().concurrency();
  j["batch"] = o.batch;
  j["grains_per_cell"] = o.grains;
  j["nodes_per_grain"] = o.nodes;
  j["cells_per_diameter"] = o.cells;
  j["steps"] = o.steps;
  j["dt"] = single.dt();
  j["single_seconds"] = t1;
  j["batch_seconds"] = tn;
  j["single_cell_steps_per_s"] = o.steps / t1;
  j["batch_cell_steps_per_s"] = double(o.batch) * o.steps / tn;
  j["batch_grain_steps_per_s"] = double(o.batch) * o.grains * o.steps / tn;
  j["batch_speedup"] = (double(o.batch) * o.steps / tn) / (o.steps / t1);
  j["candidate_pairs_per_grain"] = double(single.n_pairs()) / o.grains;
  j["copy0_max_position_difference_m"] = diff;
  j["device_bytes_per_grain"] = double(batch.device_bytes()) / (double(o.batch) * o.grains);
  return j;
}

/// False on an unknown option or a missing value; a bad value throws grainlab::Error
/// naming the option (bench/support/BenchArgs.hpp).
bool parse(int argc, char** argv, CellsBenchOptions& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json") continue;
    if (i + 1 >= argc) return false;
    const std::string v = argv[++i];
    if (a == "--batch")
      o.batch = bench::int_arg(a, v);
    else if (a == "--grains")
      o.grains = bench::int_arg(a, v);
    else if (a == "--nodes-per-grain" || a == "--nodes")
      o.nodes = bench::int_arg(a, v, 4, 100000);
    else if (a == "--cells")
      o.cells = bench::number_arg(a, v, 4, 400);
    else if (a == "--morphologies")
      o.morphologies = bench::int_arg(a, v, 1, 1000000);
    else if (a == "--fraction")
      o.fraction = bench::number_arg(a, v, 0, 1);
    else if (a == "--compress-steps")
      o.compress_steps = bench::int_arg(a, v);
    else if (a == "--steps")
      o.steps = bench::int_arg(a, v);
    else if (a == "--seed")
      o.seed = bench::seed_arg(a, v);
    else if (a == "--backends") {
      o.backends.clear();
      std::stringstream ss(v);
      for (std::string item; std::getline(ss, item, ',');) o.backends.push_back(item);
    } else
      return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CellsBenchOptions o;
  try {
    if (!parse(argc, argv, o)) {
      std::cerr
          << "usage: bench_cells [--batch 256] [--grains 500] [--nodes-per-grain 500] [--cells 30]\n"
             "                   [--morphologies 16] [--fraction 0.5] [--compress-steps 4000] [--steps 20]\n"
             "                   [--backends host,device] [--seed 1]\n";
      return grainlab::bench::kUsageExit;
    }
    require(o.batch > 0 && o.grains > 0 && o.nodes > 0 && o.steps > 0 && o.compress_steps > 0 &&
                o.morphologies > 0,
            "bench_cells: --batch, --grains, --nodes-per-grain, --steps, --compress-steps and --morphologies "
            "must be positive");
    require(o.fraction > 0.3 && o.fraction < 0.7, "bench_cells: --fraction must lie in (0.3, 0.7) (got ",
            o.fraction, ")");
    for (const auto& b : o.backends)
      require(b == "host" || b == "device", "bench_cells: unknown backend '", b, "' (host, device)");
    grainlab::default_thread_binding();
    Kokkos::ScopeGuard kokkos(argc, argv);
    morphology::BuildOptions bo;
    bo.cells_per_diameter = o.cells;
    bo.nodes = o.nodes;
    bo.seed = o.seed;
    const auto morph = morphology::make_sand_population(morphology::SandPopulation{}, o.morphologies, o.seed, bo);
    const auto t_prep = std::chrono::steady_clock::now();
    bench::CellBenchSpecimen cs;
    cs.grains = o.grains;
    cs.fraction = o.fraction;
    cs.compress_steps = o.compress_steps;
    cs.seed = o.seed;
    const dem::DemEngineState cell = bench::prepared_periodic_cell(cs, morph);
    const double prep_s = 1e-3 * ms_since(t_prep);
    nlohmann::json all = nlohmann::json::array();
    for (const auto& b : o.backends) {
      nlohmann::json j = b == "host" ? run_backend<Kokkos::DefaultHostExecutionSpace>(o, morph, cell)
                                     : run_backend<Kokkos::DefaultExecutionSpace>(o, morph, cell);
      j["preparation_s"] = prep_s;
      all.push_back(j);
    }
    std::cout << all.dump(2) << std::endl;
  } catch (const std::exception& ex) {
    return grainlab::bench::bench_failure("bench_cells", ex);
  }
  return 0;
}
