/// \file LabRunOutputs.hpp
/// \brief The run-folder writes shared by the wall-bounded (LabRun.cpp) and periodic
///        (PeriodicRun.cpp) recipe runs (docs/formats/lab-run.md): ParaView snapshots and
///        their series index, the files of a completed stage (checkpoint, end snapshot,
///        time series, material data, manifest) and those of a failed one.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "host/app/lab/LabRecipe.hpp"
#include "host/app/lab/LabRunRecord.hpp"
#include "host/app/lab/ResumePoint.hpp"
#include "host/app/lab/TimeSeries.hpp"
#include "host/dem/DemCheckpoint.hpp"
#include "host/dem/DemSnapshot.hpp"
#include "host/io/MaterialDataSet.hpp"

namespace grainlab {
namespace lab {

/// \brief Writes the run folder `dir` of `recipe` for `engine` (DemEngine<ExecSpace>);
///        keeps references to the record, the time series and the material data the run fills.
template <class Engine>
class LabRunOutputs {
 public:
  LabRunOutputs(const LabRecipe& recipe, const std::string& dir, const Engine& engine,
                const std::vector<morphology::LevelSetGrain>& morphologies, LabRunRecord& record,
                const TimeSeries& series, const io::MaterialDataSet& data)
      : recipe_(recipe),
        dir_(dir),
        engine_(engine),
        morph_(morphologies),
        rec_(record),
        series_(series),
        data_(data) {
    if (recipe.output.snapshot_every > 0) next_snapshot_ = engine.steps() + recipe.output.snapshot_every;
  }

  /// \brief Snapshot snapshots/<base>.* of the current state, added to snapshots/series.xdmf.
  void snapshot(const std::string& base) {
    write_dem_snapshot(dir_ + "/snapshots/" + base, dem::dem_snapshot_data(engine_), morph_);
    snapshots_.emplace_back(engine_.time(), dir_ + "/snapshots/" + base + ".xdmf");
    dem::write_dem_series_index(dir_ + "/snapshots/series.xdmf", snapshots_);
  }

  /// \brief The `[output] snapshot_every` snapshot <stage>_step<N> when `step` reached it.
  void interval_snapshot(const std::string& stage, int64_t step) {
    if (next_snapshot_ <= 0 || step < next_snapshot_) return;
    snapshot(stage + "_step" + std::to_string(step));
    while (next_snapshot_ <= step) next_snapshot_ += recipe_.output.snapshot_every;
  }

  /// \brief The snapshots of the series index and the next interval snapshot step (resume).
  const std::vector<std::pair<double, std::string>>& snapshots() const { return snapshots_; }
  int64_t next_snapshot() const { return next_snapshot_; }
  void restore(std::vector<std::pair<double, std::string>> snapshots, int64_t next_snapshot) {
    snapshots_ = std::move(snapshots);
    next_snapshot_ = next_snapshot;
  }
  /// \brief The time series and the material data so far (a mid-stage checkpoint).
  void write_progress() const {
    write_series();
    if (recipe_.output.material_data && data_.total_rows() > 0)
      io::write_material_dataset(dir_ + "/material_data.h5", data_);
  }

  /// \brief A failed stage: diagnostic snapshot snapshots/failure_<stage>, the time series
  ///        so far, the manifest with status "failed in stage ...".
  void failure(const std::string& stage, const std::string& what, double wall_seconds) {
    write_dem_snapshot(dir_ + "/snapshots/failure_" + stage, dem::dem_snapshot_data(engine_), morph_);
    write_series();
    finish_run_record(rec_, dir_, "failed in stage '" + stage + "': " + what, wall_seconds);
  }

  /// \brief Stage `k` (0-based) completed: checkpoints/<k+1>_<stage>.h5 of `state`, the end
  ///        snapshot, the time series and material data so far, the stage in the manifest.
  void stage_end(size_t k, const StageRecipe& stage, const StageReport& report,
                 const dem::DemEngineState& state, const StageEnergyBalance& balance) {
    const std::string ckpt = dir_ + "/checkpoints/" + stage_checkpoint_name(k, stage);
    dem::write_dem_checkpoint(ckpt, state, morph_);
    if (recipe_.output.stage_snapshots) snapshot(stage.name + "_end");
    write_series();
    if (recipe_.output.material_data && data_.total_rows() > 0)
      io::write_material_dataset(dir_ + "/material_data.h5", data_);
    add_stage_record(rec_, stage, report, ckpt, balance.work_lw, balance.residual(engine_.energies()[0]));
    write_run_record(rec_, dir_);
  }

 private:
  void write_series() const {
    series_.write_csv(dir_ + "/timeseries.csv");
    series_.write_hdf5(dir_ + "/timeseries.h5");
  }

  const LabRecipe& recipe_;
  std::string dir_;
  const Engine& engine_;
  const std::vector<morphology::LevelSetGrain>& morph_;
  LabRunRecord& rec_;
  const TimeSeries& series_;
  const io::MaterialDataSet& data_;
  std::vector<std::pair<double, std::string>> snapshots_;
  int64_t next_snapshot_ = -1;
};

}  // namespace lab
}  // namespace grainlab
