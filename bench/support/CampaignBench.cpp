/// \file CampaignBench.cpp
/// \brief The campaign benchmark (see CampaignBench.hpp).
#include "bench/support/CampaignBench.hpp"

#include <Kokkos_Core.hpp>
#include <array>
#include <chrono>
#include <cmath>
#include <random>

#include "bench/support/CellBench.hpp"
#include "host/common/Error.hpp"
#include "host/common/Timing.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/dem/WallBox.hpp"
#include "host/lab/BoxControl.hpp"
#include "host/lab/PathBatch.hpp"

namespace grainlab {
namespace bench {

namespace {

/// Path i: out along a random unit direction of strain space and back, --steps each
/// (cells); a Rendulic stress probe of norm probe_fraction x p0 (walls).
std::vector<lab::StrainPathTable> make_paths(const CampaignBenchOptions& o, double dt, double p0) {
  if (o.boundary == "walls") {
    std::vector<lab::StrainPathTable> p;
    for (int i = 0; i < o.paths; ++i)
      p.push_back(lab::probe_path("probe" + std::to_string(i), lab::ProbeControl::stress, lab::ProbePlane::rendulic,
                                  360.0 * i / o.paths, o.probe_fraction * p0, o.steps * dt, true));
    return p;
  }
  std::mt19937_64 rng(o.cell.seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::vector<lab::StrainPathTable> p(o.paths);
  for (int i = 0; i < o.paths; ++i) {
    std::array<double, 6> d;
    double n = 0.0;
    for (int c = 0; c < 6; ++c) {
      d[c] = nd(rng);
      n += d[c] * d[c] * (c < 3 ? 1.0 : 2.0);  // tensor norm: off-diagonals twice
    }
    for (double& x : d) x *= o.strain / std::sqrt(n);
    p[i].name = "path" + std::to_string(i);
    const double k = std::round(o.steps * (1.0 + o.length_spread * i / std::max(1, o.paths - 1)));
    p[i].t = {0.0, k * dt, 2.0 * k * dt};
    p[i].eps = {{0, 0, 0, 0, 0, 0}, d, {0, 0, 0, 0, 0, 0}};
    if (o.control == "mixed") {  // eps_zz of magnitude --strain, the other stresses held
      p[i].eps[1] = {0, 0, d[2] < 0 ? -o.strain : o.strain, 0, 0, 0};
      p[i].stress = {1, 1, 0, 1, 1, 1};
      p[i].sig.assign(3, std::array<double, 6>{});
    }
  }
  return p;
}

/// Mean wall pressure of a prepared box [Pa].
double box_pressure(const std::vector<morphology::LevelSetGrain>& morph, const dem::DemEngineState& state) {
  dem::DemEngine<Kokkos::DefaultExecutionSpace> e(morph, state);
  return dem::mean_pressure(lab::measure_boxes(e, {dem::find_wall_box(e.setup(), 0)}, e.wall_loads())[0].wall_stress);
}

template <class Exec>
nlohmann::json run_backend(const CampaignBenchOptions& o, const std::vector<morphology::LevelSetGrain>& morph,
                           const dem::DemEngineState& cell, double p0) {
  const std::vector<lab::StrainPathTable> paths = make_paths(o, cell.dt, p0);
  double specimen_steps = 0.0;  // steps of every path, summed
  int64_t longest = 0;
  for (const auto& p : paths) {
    const int64_t n = lab::strain_path_total_steps(p, cell.dt);
    specimen_steps += double(n);
    longest = std::max(longest, n);
  }
  // Sequential: each path alone, one after another.
  double t_seq = 0.0;
  for (int i = 0; i < o.paths; ++i) {
    dem::DemEngine<Exec> e(morph, cell);
    lab::PathBatch<Exec> b(e, morph, {paths[i]});
    Kokkos::fence();
    const auto t0 = std::chrono::steady_clock::now();
    b.run(o.sample_every, [](const std::vector<lab::PathRow>&) {});
    Kokkos::fence();
    t_seq += 1e-3 * ms_since(t0);
  }
  // Batched: all paths in one engine.
  dem::DemEngine<Exec> batch(morph, dem::clone_specimen(cell, 0, o.paths));
  lab::PathBatch<Exec> b(batch, morph, paths);
  int64_t rows = 0;
  Kokkos::fence();
  auto t0 = std::chrono::steady_clock::now();
  b.run(o.sample_every, [&](const std::vector<lab::PathRow>& r) { rows += static_cast<int64_t>(r.size()); });
  Kokkos::fence();
  const double t_batch = 1e-3 * ms_since(t0);
  // Held: the same batch with its ended cells stepped on at L = 0 (not frozen).
  double t_held = 0.0;
  if (o.length_spread > 0) {
    dem::DemEngine<Exec> held(morph, dem::clone_specimen(cell, 0, o.paths));
    lab::PathBatch<Exec> h(held, morph, paths);
    h.set_freeze_ended(false);
    Kokkos::fence();
    t0 = std::chrono::steady_clock::now();
    h.run(o.sample_every, [](const std::vector<lab::PathRow>&) {});
    Kokkos::fence();
    t_held = 1e-3 * ms_since(t0);
  }
  // Uncontrolled: the same batch, each cell at its first segment's rate, no samples.
  dem::DemEngine<Exec> free_batch(morph, dem::clone_specimen(cell, 0, o.paths));
  if (o.boundary != "walls")
    for (int i = 0; i < o.paths; ++i) free_batch.set_cell_velocity_gradient(i, lab::strain_path_rate(paths[i], 0));
  Kokkos::fence();
  t0 = std::chrono::steady_clock::now();
  free_batch.run(longest);
  Kokkos::fence();
  const double t_free = 1e-3 * ms_since(t0);

  nlohmann::json j = cell_bench_backend_fields<Exec>();
  j["paths"] = o.paths;
  j["grains_per_cell"] = o.cell.grains;
  j["nodes_per_grain"] = o.cell.nodes;
  j["steps_per_path"] = 2LL * o.steps;
  j["length_spread"] = o.length_spread;
  j["control"] = o.boundary == "walls" ? "stress" : o.control;
  j["boundary"] = o.boundary;
  if (o.boundary == "walls") {
    j["start_pressure"] = p0;
    j["probe_norm"] = o.probe_fraction * p0;
  }
  j["specimen_steps"] = specimen_steps;
  j["sample_every"] = o.sample_every;
  j["dt"] = cell.dt;
  j["sequential_seconds"] = t_seq;
  j["batched_seconds"] = t_batch;
  j["uncontrolled_seconds"] = t_free;
  j["sequential_specimen_steps_per_s"] = specimen_steps / t_seq;
  j["batched_specimen_steps_per_s"] = specimen_steps / t_batch;
  j["uncontrolled_specimen_steps_per_s"] = double(o.paths) * double(longest) / t_free;
  j["batch_speedup"] = t_seq / t_batch;
  j["control_share"] = j["batched_specimen_steps_per_s"].get<double>() / j["uncontrolled_specimen_steps_per_s"].get<double>();
  if (o.length_spread > 0) {
    j["held_seconds"] = t_held;
    j["held_specimen_steps_per_s"] = specimen_steps / t_held;
    j["freeze_speedup"] = t_held / t_batch;
  }
  j["rows"] = rows;
  j["device_bytes_per_grain"] = double(batch.device_bytes()) / (double(o.paths) * o.cell.grains);
  return j;
}

}  // namespace

nlohmann::json run_campaign_bench(const CampaignBenchOptions& o) {
  require(o.paths >= 1 && o.cell.grains >= 1 && o.steps >= 1 && o.sample_every >= 1,
          "bench campaign: --paths, --grains, --steps and --sample-every must be >= 1");
  require(o.control == "strain" || o.control == "mixed", "bench campaign: --control must be strain or mixed, got '",
          o.control, "'");
  require(o.boundary == "periodic" || o.boundary == "walls", "bench campaign: --boundary must be periodic or walls, got '",
          o.boundary, "'");
  const bool walls = o.boundary == "walls";
  const auto morph = cell_bench_morphologies(o.cell);
  const auto t_prep = std::chrono::steady_clock::now();
  const dem::DemEngineState cell = walls ? prepared_wall_box(o.cell, morph) : prepared_periodic_cell(o.cell, morph);
  const double p0 = walls ? box_pressure(morph, cell) : 0.0;
  require(!walls || p0 > 0.0, "bench campaign: the prepared box carries no load (p = ", p0,
          " Pa); raise --fraction or --compress-steps");
  const double prep_s = 1e-3 * ms_since(t_prep);
  return run_cell_bench_backends(o.cell, prep_s,
                                 [&](auto exec) { return run_backend<decltype(exec)>(o, morph, cell, p0); });
}

}  // namespace bench
}  // namespace grainlab
