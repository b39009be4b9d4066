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

namespace {

using namespace grainlab;

struct CellsBenchOptions {
  int batch = 256;  ///< cells in the batch
  int steps = 20;   ///< timed steps
  bench::CellBenchSpecimen cell;  ///< the cell, its grains and the backends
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
  for (int g = 0; g < o.cell.grains; ++g)
    for (int d = 0; d < 3; ++d) diff = std::max(diff, std::abs(a.position[g][d] - b.position[g][d]));

  nlohmann::json j = bench::cell_bench_backend_fields<Exec>();
  j["batch"] = o.batch;
  j["grains_per_cell"] = o.cell.grains;
  j["nodes_per_grain"] = o.cell.nodes;
  j["cells_per_diameter"] = o.cell.cells;
  j["steps"] = o.steps;
  j["dt"] = single.dt();
  j["single_seconds"] = t1;
  j["batch_seconds"] = tn;
  j["single_cell_steps_per_s"] = o.steps / t1;
  j["batch_cell_steps_per_s"] = double(o.batch) * o.steps / tn;
  j["batch_grain_steps_per_s"] = double(o.batch) * o.cell.grains * o.steps / tn;
  j["batch_speedup"] = (double(o.batch) * o.steps / tn) / (o.steps / t1);
  j["candidate_pairs_per_grain"] = double(single.n_pairs()) / o.cell.grains;
  j["copy0_max_position_difference_m"] = diff;
  j["device_bytes_per_grain"] = double(batch.device_bytes()) / (double(o.batch) * o.cell.grains);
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
    else if (a == "--steps")
      o.steps = bench::int_arg(a, v);
    else if (!bench::parse_cell_bench_option(a, v, o.cell))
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
    grainlab::default_thread_binding();
    Kokkos::ScopeGuard kokkos(argc, argv);
    const auto morph = bench::cell_bench_morphologies(o.cell);
    const auto t_prep = std::chrono::steady_clock::now();
    const dem::DemEngineState cell = bench::prepared_periodic_cell(o.cell, morph);
    const double prep_s = 1e-3 * ms_since(t_prep);
    const nlohmann::json all = bench::run_cell_bench_backends(o.cell, prep_s, [&](auto exec) {
      return run_backend<decltype(exec)>(o, morph, cell);
    });
    std::cout << all.dump(2) << std::endl;
  } catch (const std::exception& ex) {
    return grainlab::bench::bench_failure("bench_cells", ex);
  }
  return 0;
}
