/// \file DemCommand.cpp
/// \brief `grainlab dem continue | clone | info` on DEM checkpoints.
#include "host/cli/DemCommand.hpp"

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>
#include <string>

#include "host/cli/Run.hpp"
#include "host/common/Error.hpp"
#include "host/dem/DemCheckpoint.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/dem/DemRun.hpp"

namespace grainlab {
namespace cli {
namespace {

struct ContinueArgs {
  std::string checkpoint, out;
  int64_t steps = 0, checkpoint_every = 0, snapshot_every = 0;
};

int run_continue(const ContinueArgs& a) {
  const DemCheckpoint c = read_dem_checkpoint(a.checkpoint);
  DemEngine<> engine(c.morphologies, c.state);
  DemRunOptions o;
  o.steps = a.steps;
  o.directory = a.out;
  o.checkpoint_every = a.checkpoint_every;
  o.snapshot_every = a.snapshot_every;
  try {
    const DemRunReport r = run_dem(engine, c.morphologies, o);
    std::cout << "dem continue: " << r.steps_taken << " steps to step " << engine.steps() << " (t = " << engine.time()
              << " s), " << r.checkpoints << " checkpoints (last: " << r.last_checkpoint << "), " << r.snapshots
              << " snapshots\n";
  } catch (const DemFailure& f) {
    std::cerr << "grainlab: dem continue: " << f.what() << "\n"
              << "grainlab: diagnostic snapshot " << a.out << "/failure_step" << f.step()
              << ".h5; last good checkpoint " << dem_checkpoint_path(a.out) << " (if one was written)\n";
    return 3;
  }
  return 0;
}

int run_clone(const std::string& in, int copies, int specimen, const std::string& out) {
  const DemCheckpoint c = read_dem_checkpoint(in);
  const DemEngineState batch = clone_specimen(c.state, specimen, copies);
  write_dem_checkpoint(out, batch, c.morphologies);
  std::cout << "dem clone: specimen " << specimen << " of " << in << " x " << copies << " -> " << out << " ("
            << batch.n_grains() << " grains)\n";
  return 0;
}

int run_info(const std::string& path, bool json) {
  const DemCheckpoint c = read_dem_checkpoint(path);
  const DemEngineState& s = c.state;
  nlohmann::json j;
  j["file"] = path;
  j["format"] = kDemCheckpointFormat;
  j["schema_version"] = kDemCheckpointSchemaVersion;
  j["grains"] = s.n_grains();
  j["walls"] = s.setup.walls.size();
  j["specimens"] = s.setup.specimens.size();
  j["materials"] = s.setup.materials.size();
  j["morphologies"] = c.morphologies.size();
  j["candidate_pairs"] = s.pairs.first.size();
  j["wall_pairs"] = s.wall_pairs.wall.size();
  j["history_slots"] = s.pair_history.node.size() + s.wall_history.node.size();
  j["steps"] = s.steps;
  j["time"] = s.time;
  j["dt"] = s.dt;
  j["skin"] = s.skin;
  j["rebuilds"] = s.rebuilds;
  if (json) {
    std::cout << j.dump(2) << "\n";
  } else {
    for (auto it = j.begin(); it != j.end(); ++it) std::cout << it.key() << ": " << it.value().dump() << "\n";
  }
  return 0;
}

}  // namespace

void add_dem_commands(CLI::App& app) {
  auto* group = app.add_subcommand("dem", "LS-DEM runs from checkpoints: continue, clone, info");
  group->require_subcommand(1);

  auto ca = std::make_shared<ContinueArgs>();
  auto* cont = group->add_subcommand("continue", "Continue a run from a checkpoint (bitwise restart)");
  cont->add_option("checkpoint", ca->checkpoint, "DEM checkpoint (.h5)")->required()->check(CLI::ExistingFile);
  cont->add_option("--steps", ca->steps, "Steps to take")->required()->check(CLI::NonNegativeNumber);
  cont->add_option("--out", ca->out, "Output folder (checkpoint.h5, snapshots)")->required();
  cont->add_option("--checkpoint-every", ca->checkpoint_every, "Checkpoint every K steps (0: only at the end)")
      ->check(CLI::NonNegativeNumber);
  cont->add_option("--snapshot-every", ca->snapshot_every, "Snapshot every M steps (0: none)")
      ->check(CLI::NonNegativeNumber);
  cont->callback([ca] { run_in_kokkos([&] { return run_continue(*ca); }); });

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
