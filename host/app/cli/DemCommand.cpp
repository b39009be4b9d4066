/// \file DemCommand.cpp
/// \brief `grainlab dem pack` (first state from a morphology library) and `grainlab dem
///        continue | clone | info` on DEM checkpoints.
#include "host/app/cli/DemCommand.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "host/app/cli/Backend.hpp"
#include "host/app/cli/Run.hpp"
#include "host/common/Error.hpp"
#include "host/common/ExitCodes.hpp"
#include "host/common/Limits.hpp"
#include "host/common/StopSignal.hpp"
#include "host/dem/DemCheckpoint.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/dem/DemLimits.hpp"
#include "host/dem/DemRun.hpp"
#include "host/dem/LatticePacking.hpp"
#include "host/io/Hdf5.hpp"
#include "host/morphology/MorphologyLibrary.hpp"

namespace grainlab {
namespace cli {
namespace {

// Refuse a file that is not a DEM checkpoint with a message that says so (before the
// reader's schema check, whose message names the format keys only).
void require_dem_checkpoint_file(const std::string& command, const std::string& path) {
  const io::h5::Location root = io::h5::open_file(path);
  const std::string format = root.has_attr("format") ? root.read_attr_string("format") : std::string();
  require(format == dem::kDemCheckpointFormat, "dem ", command, ": '", path,
          "' is not a DEM checkpoint (format '", format.empty() ? std::string("none") : format,
          "', expected '", dem::kDemCheckpointFormat, "')");
}

dem::DemCheckpoint read_checkpoint_for(const std::string& command, const std::string& path) {
  require_dem_checkpoint_file(command, path);
  return dem::read_dem_checkpoint(path);
}

// Run `engine` through run_dem and, when snapshots were written, index them as
// <dir>/series.xdmf (snapshot times: the engine clock at step s, t0 + (s - s0) dt);
// `series_path` is set to it ("" when none was written).
template <class Engine>
dem::DemRunReport run_with_series(Engine& engine, const std::vector<morphology::LevelSetGrain>& morph,
                                  const dem::DemRunOptions& o, bool initial_snapshot,
                                  std::string& series_path) {
  series_path.clear();
  io::ensure_directory(o.directory);
  const int64_t s0 = engine.steps();
  const double t0 = engine.time(), dt = engine.dt();
  std::vector<std::pair<double, std::string>> series;
  auto snapshot_xdmf = [&](int64_t s) {
    return o.directory + "/snapshot_step" + std::to_string(s) + ".xdmf";
  };
  if (initial_snapshot && o.snapshot_every > 0) {
    write_dem_snapshot(o.directory + "/snapshot_step" + std::to_string(s0), dem::dem_snapshot_data(engine),
                       morph);
    series.emplace_back(t0, snapshot_xdmf(s0));
  }
  dem::DemRunReport r = dem::run_dem(engine, morph, o);
  r.snapshots += static_cast<int>(series.size());
  if (o.snapshot_every > 0) {
    for (int64_t s = s0 + 1; s <= engine.steps(); ++s)
      if (s % o.snapshot_every == 0) series.emplace_back(t0 + double(s - s0) * dt, snapshot_xdmf(s));
    if (!series.empty()) {
      series_path = o.directory + "/series.xdmf";
      dem::write_dem_series_index(series_path, series);
    }
  }
  return r;
}

struct PackArgs {
  std::string library, out, backend;
  int grains = 0;
  double fraction = 0, gravity = 9.81, damping = 50.0, mu = 0.4, restitution = 0.6;
  uint64_t seed = 1;
  int64_t settle_steps = 100000, checkpoint_every = 0, snapshot_every = 0;
};

void validate_pack_args(const PackArgs& a) {
  require(a.grains >= 1, "dem pack: --grains must be >= 1 (got ", a.grains, ")");
  require(std::isfinite(a.fraction) && a.fraction >= 0 && a.fraction < 1,
          "dem pack: --fraction must lie in [0, 1) (0: densest lattice without overlaps; got ", a.fraction,
          ")");
  require(std::isfinite(a.gravity) && a.gravity >= 0, "dem pack: --gravity must be >= 0 m/s^2 (got ",
          a.gravity, ")");
  require_in_range(a.gravity, 0, 1e4, "dem pack: --gravity", "m/s^2");
  require(std::isfinite(a.damping) && a.damping >= 0, "dem pack: --damping must be >= 0 1/s (got ", a.damping,
          ")");
  require_in_range(a.damping, 0, 1e9, "dem pack: --damping", "1/s");
  require(std::isfinite(a.mu) && a.mu >= 0, "dem pack: --mu must be >= 0 (got ", a.mu, ")");
  require_in_range(a.mu, 0, 10, "dem pack: --mu");
  require(std::isfinite(a.restitution) && a.restitution > 0 && a.restitution <= 1,
          "dem pack: --restitution must lie in (0, 1] (the lab recipe's range; got ", a.restitution, ")");
  require(a.settle_steps >= 0, "dem pack: --settle-steps must be >= 0 (got ", a.settle_steps, ")");
  require(a.settle_steps <= kMaxSteps, "dem pack: --settle-steps = ", a.settle_steps, " is out of range [0, ",
          kMaxSteps, "]");
  dem::require_dem_memory(a.grains, 8, "dem pack: --grains");
  require(a.checkpoint_every >= 0 && a.snapshot_every >= 0,
          "dem pack: --checkpoint-every and --snapshot-every must be >= 0");
  require(std::filesystem::is_regular_file(a.library), "dem pack: morphology library '", a.library,
          "' does not exist (make one with `grainlab grains generate`)");
}

template <class ExecSpace>
int run_pack(const PackArgs& a) {
  validate_pack_args(a);
  const morphology::MorphologyLibrary lib = morphology::read_morphology_library(a.library);
  require(!lib.grains.empty(), "dem pack: morphology library '", a.library, "' holds no morphologies");
  dem::LatticePackingOptions lp;
  lp.grains = a.grains;
  lp.fraction = a.fraction;
  lp.seed = a.seed;
  lp.gravity = {0, 0, -a.gravity};
  lp.global_damping = a.damping;
  lp.mu = a.mu;
  lp.restitution = a.restitution;
  const dem::LatticeGeometry geo = dem::lattice_geometry(lib.grains, lp);
  const dem::DemSetup setup = dem::lattice_packing_setup(lib.grains, lp);
  dem::DemEngine<ExecSpace> engine(lib.grains, setup);
  dem::DemRunOptions o;
  o.steps = a.settle_steps;
  o.directory = a.out;
  o.checkpoint_every = a.checkpoint_every;
  o.snapshot_every = a.snapshot_every;
  dem::DemRunReport r;
  std::string series;
  try {
    r = run_with_series(engine, lib.grains, o, true, series);
  } catch (const dem::DemFailure& f) {
    std::cerr << "grainlab: dem pack: " << f.what() << "\n"
              << "grainlab: diagnostic snapshot " << a.out << "/failure_step" << f.step()
              << ".h5; last good checkpoint " << dem::dem_checkpoint_path(a.out) << " (if one was written)\n";
    return exit_status(ExitCode::numerical_failure);
  }
  if (a.settle_steps == 0) {  // no step taken: the checkpoint holds the lattice itself
    io::ensure_directory(a.out);
    r.last_checkpoint = dem::write_rotating_dem_checkpoint(a.out, engine.save_state(), lib.grains);
    ++r.checkpoints;
  }
  // Settling measures: kinetic energy over the work of gravity so far, and the force of
  // the grains on the walls along gravity over their weight (1 at rest on the floor).
  const dem::DemEnergyReport e = engine.energies()[0];
  double weight = 0;
  for (const auto& g : setup.grains)
    weight += setup.materials[g.material].density * lib.grains[g.morphology].volume;
  weight *= a.gravity;
  Vec3d wall_sum{0, 0, 0};
  for (const auto& f : engine.wall_forces())
    for (int c = 0; c < 3; ++c) wall_sum[c] += f[c];
  std::cout << std::setprecision(6) << "dem pack: " << a.grains << " grains of " << lib.grains.size()
            << " morphologies from " << a.library << " on a " << geo.side << "x" << geo.side << "x"
            << geo.layers << " lattice (spacing " << geo.spacing << " m, solid fraction " << geo.fraction
            << ")\n"
            << "  settled " << r.steps_taken << " steps, simulated time " << engine.time() << " s (dt "
            << engine.dt() << " s), gravity " << a.gravity << " m/s^2, damping " << a.damping << " 1/s, mu "
            << a.mu << ", restitution " << a.restitution << "\n"
            << "  kinetic energy " << e.kinetic() << " J, kinetic / work of gravity "
            << (e.work_body > 0 ? e.kinetic() / e.work_body : 0.0) << "\n"
            << "  wall force (" << wall_sum[0] << ", " << wall_sum[1] << ", " << wall_sum[2] << ") N, weight "
            << weight << " N, wall force along gravity / weight "
            << (weight > 0 ? 0.0 - wall_sum[2] / weight : 0.0) << "\n"
            << "  checkpoint " << r.last_checkpoint << ", " << r.checkpoints << " checkpoints, "
            << r.snapshots << " snapshots" << (series.empty() ? std::string() : " (series " + series + ")")
            << "\n";
  return 0;
}

struct ContinueArgs {
  std::string checkpoint, out, backend;
  int64_t steps = 0, checkpoint_every = 0, snapshot_every = 0;
};

template <class ExecSpace>
int run_continue(const ContinueArgs& a) {
  const dem::DemCheckpoint c = read_checkpoint_for("continue", a.checkpoint);
  dem::DemEngine<ExecSpace> engine(c.morphologies, c.state);
  dem::DemRunOptions o;
  o.steps = a.steps;
  o.directory = a.out;
  o.checkpoint_every = a.checkpoint_every;
  o.snapshot_every = a.snapshot_every;
  install_stop_handlers();  // SIGINT/SIGTERM: checkpoint after the step, exit 130/143
  try {
    std::string series;
    const dem::DemRunReport r = run_with_series(engine, c.morphologies, o, false, series);
    std::cout << "dem continue: " << r.steps_taken << " steps to step " << engine.steps()
              << " (t = " << engine.time() << " s), " << r.checkpoints
              << " checkpoints (last: " << r.last_checkpoint << "), " << r.snapshots << " snapshots"
              << (series.empty() ? std::string() : " (series " + series + ")") << "\n";
  } catch (const dem::DemFailure& f) {
    std::cerr << "grainlab: dem continue: " << f.what() << "\n"
              << "grainlab: diagnostic snapshot " << a.out << "/failure_step" << f.step()
              << ".h5; last good checkpoint " << dem::dem_checkpoint_path(a.out) << " (if one was written)\n";
    return exit_status(ExitCode::numerical_failure);
  }
  return 0;
}

int run_clone(const std::string& in, int copies, int specimen, const std::string& out) {
  const dem::DemCheckpoint c = read_checkpoint_for("clone", in);
  // (clone_specimen refuses a batch beyond an int of grains or this machine's memory,
  // naming the copies, before anything is copied.)
  const dem::DemEngineState batch = dem::clone_specimen(c.state, specimen, copies);
  dem::write_dem_checkpoint(out, batch, c.morphologies);
  std::cout << "dem clone: specimen " << specimen << " of " << in << " x " << copies << " -> " << out << " ("
            << batch.n_grains() << " grains)\n";
  return 0;
}


int run_info(const std::string& path, bool json) {
  const dem::DemCheckpoint c = read_checkpoint_for("info", path);
  const dem::DemEngineState& s = c.state;
  nlohmann::json j;
  j["file"] = path;
  j["format"] = dem::kDemCheckpointFormat;
  j["schema_version"] = dem::kDemCheckpointSchemaVersion;
  j["grains"] = s.n_grains();
  j["walls"] = s.setup.walls.size();
  j["specimens"] = s.setup.specimens.size();
  j["materials"] = s.setup.materials.size();
  j["material_properties"] = nlohmann::json::array();
  for (const dem::DemMaterial& m : s.setup.materials)
    j["material_properties"].push_back({{"name", m.name},
                                        {"density", m.density},
                                        {"kn", m.kn},
                                        {"kt", m.kt},
                                        {"mu", m.mu},
                                        {"restitution", m.restitution},
                                        {"friction", m.friction}});
  j["morphologies"] = c.morphologies.size();
  j["candidate_pairs"] = s.pairs.first.size();
  j["wall_pairs"] = s.wall_pairs.wall.size();
  j["history_slots"] = s.pair_history.node.size() + s.wall_history.node.size();
  j["steps"] = s.steps;
  j["time"] = s.time;
  j["dt"] = s.dt;
  j["skin"] = s.skin;
  j["rebuilds"] = s.rebuilds;
  j["state_digest"] = dem::dem_state_digest(s);
  if (json) {
    std::cout << j.dump(2) << "\n";
  } else {
    for (auto it = j.begin(); it != j.end(); ++it) std::cout << it.key() << ": " << it.value().dump() << "\n";
  }
  return 0;
}

}  // namespace

void add_dem_commands(CLI::App& app) {
  auto* group = app.add_subcommand("dem", "LS-DEM runs: pack a first state, continue, clone, info");
  group->require_subcommand(1);

  auto pa = std::make_shared<PackArgs>();
  auto* pack =
      group->add_subcommand("pack", "Lattice of grains from a morphology library, settled under gravity");
  pack->add_option("library", pa->library, "Morphology library (.h5, from `grainlab grains generate`)")
      ->required();
  pack->add_option("--grains", pa->grains, "Number of grains (>= 1)")->required();
  pack->add_option("--out", pa->out, "Output folder (checkpoint.h5, snapshots, series.xdmf)")->required();
  pack->add_option("--fraction", pa->fraction,
                   "Solid fraction of the initial lattice (0: densest without overlaps)")
      ->capture_default_str();
  pack->add_option("--seed", pa->seed, "Seed of the morphology choice and orientations")
      ->capture_default_str();
  pack->add_option("--gravity", pa->gravity, "Gravity along -z [m/s^2]")->capture_default_str();
  pack->add_option("--settle-steps", pa->settle_steps, "Settling steps")->capture_default_str();
  pack->add_option("--damping", pa->damping, "Global damping rate during settling [1/s]")
      ->capture_default_str();
  pack->add_option("--mu", pa->mu, "Coulomb friction coefficient")->capture_default_str();
  pack->add_option("--restitution", pa->restitution, "Coefficient of restitution of the contacts, in (0, 1]")
      ->capture_default_str();
  pack->add_option("--checkpoint-every", pa->checkpoint_every,
                   "Checkpoint every K steps (0: only at the end)");
  pack->add_option("--snapshot-every", pa->snapshot_every, "Snapshot every M steps (0: none)");
  add_backend_option(pack, pa->backend);
  pack->callback([pa] {
    run_in_kokkos([&] {
      return with_backend(pa->backend, [&](auto space) { return run_pack<decltype(space)>(*pa); });
    });
  });

  auto ca = std::make_shared<ContinueArgs>();
  auto* cont = group->add_subcommand("continue", "Continue a run from a checkpoint (bitwise restart)");
  cont->add_option("checkpoint", ca->checkpoint, "DEM checkpoint (.h5)")
      ->required()
      ->check(CLI::ExistingFile);
  cont->add_option("--steps", ca->steps, "Steps to take")->required()->check(CLI::NonNegativeNumber);
  cont->add_option("--out", ca->out, "Output folder (checkpoint.h5, snapshots)")->required();
  cont->add_option("--checkpoint-every", ca->checkpoint_every,
                   "Checkpoint every K steps (0: only at the end)")
      ->check(CLI::NonNegativeNumber);
  cont->add_option("--snapshot-every", ca->snapshot_every, "Snapshot every M steps (0: none)")
      ->check(CLI::NonNegativeNumber);
  add_backend_option(cont, ca->backend);
  cont->callback([ca] {
    run_in_kokkos([&] {
      return with_backend(ca->backend, [&](auto space) { return run_continue<decltype(space)>(*ca); });
    });
  });

  auto in = std::make_shared<std::string>(), out = std::make_shared<std::string>();
  auto copies = std::make_shared<int>(1), specimen = std::make_shared<int>(0);
  auto* cl = group->add_subcommand("clone", "Clone one specimen of a checkpoint into a batch of N copies");
  cl->add_option("checkpoint", *in, "DEM checkpoint (.h5)")->required()->check(CLI::ExistingFile);
  cl->add_option("--copies", *copies, "Number of copies")->required()->check(CLI::PositiveNumber);
  cl->add_option("--specimen", *specimen, "Specimen to clone (default 0)")->check(CLI::NonNegativeNumber);
  cl->add_option("-o,--output", *out, "Output checkpoint (.h5)")->required();
  cl->callback([in, out, copies, specimen] {
    run_in_kokkos([&] { return run_clone(*in, *copies, *specimen, *out); });
  });

  auto info_path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto* inf = group->add_subcommand("info", "Summary of a DEM checkpoint");
  inf->add_option("checkpoint", *info_path, "DEM checkpoint (.h5)")->required()->check(CLI::ExistingFile);
  inf->add_flag("--json", *json, "JSON output");
  inf->callback([info_path, json] { run_in_kokkos([&] { return run_info(*info_path, *json); }); });
}

}  // namespace cli
}  // namespace grainlab
