/// \file LabRunRecord.hpp
/// \brief The record of a lab run and the non-template parts of `grainlab run`: the
///        run manifest (manifest.json, docs/formats/lab-run.md), the time-series and
///        material-data columns and rows, and the end-of-run outputs (plots, summary).
#pragma once

#include <string>
#include <vector>

#include "host/app/lab/LabRecipe.hpp"
#include "host/app/lab/TimeSeries.hpp"
#include "host/dem/DemTypes.hpp"
#include "host/homog/MicroState.hpp"
#include "host/io/MaterialDataSet.hpp"
#include "host/lab/LabStages.hpp"
#include "host/lab/TriaxialSummary.hpp"

namespace grainlab {
namespace lab {

/// \brief Format name and version of manifest.json.
constexpr const char* kRunManifestFormat = "grainlab.lab_run";
/// Manifest schema: 2 added status "interrupted", "stopped", "resume_point"; 3 gives the
/// triaxial figures' strains extension positive, as the time series (min_volumetric_strain
/// replaces max_contraction).
constexpr int64_t kRunManifestVersion = 3;

/// \brief One completed stage.
struct StageRecord {
  std::string name, type, checkpoint;
  StageReport report;
  double work_lw = 0;          ///< work of the Love-Weber stress over the stage [J]
  double thermo_residual = 0;  ///< StageEnergyBalance::residual at the stage end
};

/// \brief Triaxial figures of one compression stage.
struct TriaxialRecord {
  std::string stage;
  double confining_pressure = 0;  ///< [Pa]
  TriaxialFigures figures;
  std::string paragraph;
};

/// \brief The time now, UTC, as "YYYY-MM-DDTHH:MM:SSZ" (manifest timestamps).
std::string utc_now();

/// \brief What a run did (written as manifest.json).
struct LabRunRecord {
  std::string recipe, name, directory, started_utc, finished_utc, status = "running";
  uint64_t seed = 0;
  int grains = 0;
  double dt = 0, wall_seconds = 0;
  std::string build;    ///< build_info()
  std::string backend;  ///< Kokkos execution space and concurrency
  std::vector<StageRecord> stages;
  std::vector<TriaxialRecord> triaxial;
  std::vector<std::string> outputs;
  std::string stopped_stage;   ///< where an interrupted or failed run stopped ("" if not)
  int64_t stopped_step = -1;   ///< engine step it stopped at (-1: unknown)
  std::string stopped_signal;  ///< "SIGINT" / "SIGTERM" for an interrupted run
  std::string resume_point;    ///< latest checkpoint a `--resume` continues from
};

/// \brief Record with the recipe, versions, backend and start time filled in.
LabRunRecord start_run_record(const LabRecipe& recipe, const std::string& directory);
/// \brief Copy the recipe text to <dir>/recipe.toml.
void write_run_start(const LabRecipe& recipe, const std::string& directory);
/// \brief Start a run folder: <dir>, <dir>/checkpoints and <dir>/snapshots created, the
///        recipe copied (write_run_start); returns start_run_record().
LabRunRecord begin_lab_run(const LabRecipe& recipe, const std::string& directory);
/// \brief Append a completed stage.
void add_stage_record(LabRunRecord& rec, const StageRecipe& stage, const StageReport& report,
                      const std::string& checkpoint, double work_lw, double thermo_residual);
/// \brief Write <dir>/manifest.json atomically.
void write_run_record(const LabRunRecord& rec, const std::string& directory);
/// \brief The stages, start time and wall time of <dir>/manifest.json (`--resume`); the
///        checkpoint paths are re-rooted at `directory`.
void read_run_record(LabRunRecord& rec, const std::string& directory);
/// \brief Set status, wall time and finish time; write the manifest.
void finish_run_record(LabRunRecord& rec, const std::string& directory, const std::string& status,
                       double wall_seconds);
/// \brief A run ended by an error other than a DEM failure or an interrupt, in `stage`:
///        the manifest records "failed in stage '<stage>': <what>" with the stage as where
///        the run stopped, as far as it can still be written (never throws; the caller
///        rethrows the error).
void record_failed_run(LabRunRecord& rec, const std::string& directory, const std::string& stage,
                       const std::exception& error, double wall_seconds) noexcept;
/// \brief The whole text of a file (IoError naming it when it cannot be read).
std::string read_text(const std::string& path);
/// \brief Plots, triaxial summaries (summary.txt) and the output list of a finished run.
void finish_lab_outputs(LabRunRecord& rec, const LabRecipe& recipe, const TimeSeries& series,
                        const std::string& directory);

/// \brief Micro-macro energy balance of one stage (thesis Eq. 4.23): the work of the
///        Love-Weber stress on the boundary strain, integrated over the samples with the
///        trapezoidal rule (strain increments 2 dL / (L0 + L1), volume the mean of the two),
///        against the change of stored energy plus dissipation plus kinetic energy minus
///        the work of gravity.
struct StageEnergyBalance {
  double work_lw = 0;  ///< [J]
  double elastic0 = 0, friction0 = 0, damping0 = 0, kinetic0 = 0, body0 = 0;
  Vec3d box0{0, 0, 0};
  homog::Sym6 stress0{};
  bool have_previous = false;
  /// \brief Reset at the start of a stage with the engine's energies then.
  void start(const dem::DemEnergyReport& e);
  /// \brief Add one sample: box lengths [m] and the symmetric Love-Weber stress [Pa].
  void add(const Vec3d& box, const homog::Sym6& stress);
  /// \brief (work_lw - (dE_elastic + dD_friction + dD_damping + dE_kinetic - W_gravity)) / max(|work_lw|,
  /// |dD|).
  double residual(const dem::DemEnergyReport& e) const;
};

/// \brief Columns of timeseries.csv/.h5 (docs/formats/lab-run.md).
std::vector<std::string> lab_timeseries_columns();
/// \brief The empty material_data.h5 of a run: the homogenized-state columns and the
///        provenance of `recipe` (producer, recipe path, run name, seed).
io::MaterialDataSet lab_run_material_data(const LabRecipe& recipe);
/// \brief One time-series row: boundary measures, homogenized state and energies.
std::vector<double> lab_timeseries_row(const LabSample& s, const homog::MicroState& m,
                                       const dem::DemEnergyReport& e, const StageEnergyBalance& balance);

}  // namespace lab
}  // namespace grainlab
