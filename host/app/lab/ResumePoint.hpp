/// \file ResumePoint.hpp
/// \brief The resume point of a run folder (checkpoints/resume.json, format
///        `grainlab.lab_resume`, docs/formats/lab-run.md "Locking, reuse and resume"),
///        shared by the wall-bounded and the periodic recipe runs: what `run --resume`
///        continues from, read once at the start and written after the files it names.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "host/app/lab/LabRunRecord.hpp"
#include "host/app/lab/TimeSeries.hpp"
#include "host/io/MaterialDataSet.hpp"

namespace grainlab {
namespace lab {

/// \brief Everything a resume point records besides the engine state (the checkpoint it
///        names): where the run stands and how much of each output is valid.
struct ResumeProgress {
  size_t stage = 0;          ///< 0-based index of the stage to continue
  bool mid_stage = false;    ///< continue inside that stage (else: start it)
  std::string checkpoint;    ///< file in checkpoints/ (empty: start the run over)
  int64_t step = 0;          ///< engine step of the checkpoint
  std::vector<double> reference;  ///< material-data strain reference (box lengths or cell h)
  bool have_reference = false;
  std::vector<std::pair<double, std::string>> snapshots;  ///< series index so far
  int64_t next_snapshot = -1;
  std::map<std::string, double> cursor;  ///< the stage's loop state (mid-stage only)
  StageEnergyBalance balance;            ///< the stage's energy balance (mid-stage only)
  int64_t last_step = -1;                ///< step of the stage's last sample (mid-stage only)
};

/// \brief File name in checkpoints/ of the checkpoint of stage `k` (0-based): <k+1>_<name>.h5.
std::string stage_checkpoint_name(size_t k, const StageRecipe& stage);

/// \brief "checkpoint DIR/<resume point>" (or that a resume starts over, when the run has
///        none yet; `note` appended to the checkpoint), then how to continue the run.
std::string resume_hint(const LabRunRecord& rec, const std::string& dir, const std::string& note = "");

/// \brief The resume point of run folder `dir`: read by a resumed run, written at the
///        start, at every stage end and at every mid-stage checkpoint.
class ResumePoint {
 public:
  /// \brief A new run (`resume` false) or one continued from `dir`'s resume point: then the
  ///        manifest's record is read into `rec` and its stages cut to those completed.
  ResumePoint(const LabRecipe& recipe, const std::string& dir, bool resume, LabRunRecord& rec);

  /// \brief Whether this run continues an earlier one.
  bool resumed() const { return resumed_; }
  /// \brief The point continued from (meaningful when resumed()).
  const ResumeProgress& progress() const { return from_; }
  /// \brief Wall seconds of the runs this one continues.
  double wall_before() const { return wall_before_; }

  /// \brief The time series and material data of a resumed run cut to the point's rows
  ///        (rows written after it, e.g. by a failure, are dropped); no-op for a new run.
  void restore_outputs(TimeSeries& series, io::MaterialDataSet& data) const;

  /// \brief Write checkpoints/resume.json for `p` with the output sizes of `series` and
  ///        `data` (after the files it names are complete); the mid-stage checkpoint it no
  ///        longer names is removed, and rec.resume_point set (empty for no checkpoint).
  void write(const ResumeProgress& p, const TimeSeries& series, const io::MaterialDataSet& data,
             LabRunRecord& rec);

 private:
  const LabRecipe& recipe_;
  std::string dir_, json_;
  bool resumed_ = false;
  double wall_before_ = 0.0;
  size_t rows_ = 0;
  std::vector<size_t> material_;
  ResumeProgress from_;
  std::string last_checkpoint_;
};

}  // namespace lab
}  // namespace grainlab
