/// \file DemRun.hpp
/// \brief Run driver: step a DemEngine for N steps with periodic atomic checkpoints
///        (<dir>/checkpoint.h5, the previous one kept as <dir>/checkpoint.prev.h5),
///        periodic snapshots (<dir>/snapshot_step<N>.h5/.xdmf), a progress line, and on
///        DemFailure a diagnostic snapshot <dir>/failure_step<N> before rethrowing (the
///        last good checkpoint is never touched by a failing run). After
///        install_stop_handlers() a SIGINT/SIGTERM ends the loop after the current step
///        with a checkpoint, then throws grainlab::Interrupted (exit 130/143).
#pragma once

#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include "host/common/Progress.hpp"
#include "host/common/StopSignal.hpp"
#include "host/dem/DemCheckpoint.hpp"
#include "host/dem/DemFailure.hpp"
#include "host/dem/DemSnapshot.hpp"
#include "host/io/AtomicFile.hpp"

namespace grainlab {
namespace dem {

/// \brief Settings of run_dem().
struct DemRunOptions {
  int64_t steps = 0;             ///< steps to take
  std::string directory = ".";   ///< where checkpoints and snapshots go (created if missing)
  int64_t checkpoint_every = 0;  ///< checkpoint every this many steps of the engine's clock (0: never)
  int64_t snapshot_every = 0;    ///< snapshot every this many steps (0: never)
  bool final_checkpoint = true;  ///< also checkpoint after the last step
  bool progress = true;          ///< progress line on stderr (Progress)
  bool failure_snapshot = true;  ///< write <dir>/failure_step<N> on DemFailure
};

/// \brief What run_dem() did.
struct DemRunReport {
  int64_t steps_taken = 0;
  int checkpoints = 0;
  int snapshots = 0;
  std::string last_checkpoint;  ///< path of the newest checkpoint ("" if none)
};

/// \brief "<directory>/checkpoint.h5".
std::string dem_checkpoint_path(const std::string& directory);
/// \brief "<directory>/checkpoint.prev.h5".
std::string dem_previous_checkpoint_path(const std::string& directory);

/// \brief Write `state` as <directory>/checkpoint.h5, first keeping the current one (if
///        any) as checkpoint.prev.h5. The new file is written completely under a
///        temporary name and renamed over checkpoint.h5 (the old one stays reachable as
///        a hard link until then), so at every instant checkpoint.h5 is a complete file.
///        Returns the checkpoint path.
std::string write_rotating_dem_checkpoint(const std::string& directory, const DemEngineState& state,
                                          const std::vector<morphology::LevelSetGrain>& morphologies);

/// \brief Step `engine` options.steps times (see the file comment). Checkpoints are taken
///        only after a passed DemEngine::check_failure(), so a checkpoint never holds a
///        failed state. Rethrows the DemFailure after writing the diagnostic snapshot.
template <class Engine>
DemRunReport run_dem(Engine& engine, const std::vector<morphology::LevelSetGrain>& morphologies,
                     const DemRunOptions& options) {
  io::ensure_directory(options.directory);
  DemRunReport report;
  Progress progress("dem run", options.steps);
  auto checkpoint = [&]() {
    engine.check_failure();
    report.last_checkpoint =
        write_rotating_dem_checkpoint(options.directory, engine.save_state(), morphologies);
    ++report.checkpoints;
  };
  try {
    for (int64_t k = 0; k < options.steps; ++k) {
      engine.step();
      ++report.steps_taken;
      const int64_t s = engine.steps();
      if (options.snapshot_every > 0 && s % options.snapshot_every == 0) {
        write_dem_snapshot(options.directory + "/snapshot_step" + std::to_string(s),
                           dem_snapshot_data(engine), morphologies);
        ++report.snapshots;
      }
      const bool last = k + 1 == options.steps;
      const int sig = stop_requested();
      if ((options.checkpoint_every > 0 && s % options.checkpoint_every == 0) ||
          (last && options.final_checkpoint) || sig != 0)
        checkpoint();
      if (options.progress) progress.update(report.steps_taken, engine.time());
      if (sig != 0) {
        if (options.progress) progress.finish("interrupted");
        throw Interrupted(sig, cat("dem run stopped by ", signal_name(sig), " at step ", s, " after ",
                                   report.steps_taken, " steps; checkpoint ", report.last_checkpoint));
      }
    }
  } catch (const DemFailure& f) {
    if (options.progress) progress.finish("failed");
    if (options.failure_snapshot) {
      const std::string base = options.directory + "/failure_step" + std::to_string(f.step());
      try {
        write_dem_snapshot(base, dem_snapshot_data(engine), morphologies);
      } catch (const Error& e) {  // the failure is what the caller must see; say why the snapshot is missing
        std::cerr << "grainlab: could not write the diagnostic snapshot '" << base << "': " << e.what()
                  << "\n";
      }
    }
    throw;
  }
  if (options.progress) progress.finish();
  return report;
}

}  // namespace dem
}  // namespace grainlab
