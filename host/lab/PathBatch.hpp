/// \file CellPathBatch.hpp
/// \brief A batch of periodic cells, each on its own path (StrainPath.hpp), stepped
///        together in one DemEngine (docs/lab-periodic.md "Strain and mixed paths"): specimen s of
///        the engine follows path s. Strain-controlled components: the host sets a
///        specimen's velocity gradient only where its path changes segment; segment k runs
///        round(dt_k / dt) steps at the rate that gives the table's strain increment
///        exactly. Stress-controlled components (mixed paths): every step, one batched
///        reduction measures the stress of every cell (and every stiffness_interval steps
///        the affine stiffness; dem::cell_response), the servo law (PeriodicServo.hpp)
///        gives each mixed cell its velocity gradient towards its own target, and one
///        call sets the velocity gradients of all cells (DemEngine::set_cell_velocity_gradients).
///        The Love-Weber stress of the samples comes from one batched Homogenizer
///        reduction per sample. A specimen whose path has ended is frozen
///        (DemEngine::set_specimen_frozen: not integrated, its pairs not evaluated) until
///        the longest path ends. A batch can stop at a regular sample (a multiple of
///        sample_every) and continue later from a checkpoint of the engine and its cursor
///        (CellPathCursor), with the same steps and rows as an uninterrupted run. Compiled once per enabled backend in
///        host/lab/CellPathBatch.cpp (`extern template` below).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/dem/DemFailure.hpp"
#include "host/dem/PeriodicServo.hpp"
#include "host/homog/Homogenizer.hpp"
#include "host/lab/StrainPath.hpp"
#include "host/morphology/LevelSetGrain.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace lab {

/// \brief One sample of one cell of the batch.
struct CellPathRow {
  int specimen = 0;         ///< specimen = path index
  int64_t step = 0;         ///< steps since the batch started
  double time = 0;          ///< simulated time since the batch started [s]
  dem::Mat3d strain{};      ///< cell strain sym(F) - I since the start (row-major)
  homog::Sym6 stress{};     ///< symmetric Love-Weber stress [Pa], tension positive
  double pressure = 0;      ///< p = -tr(sigma)/3 [Pa]
  double deviatoric = 0;    ///< q [Pa]
  double void_ratio = 0;    ///< det h / V_solid - 1
  double coordination = 0;  ///< Z
  bool path_end = false;    ///< the sample at the end of this specimen's path
  int segment = 0;          ///< the path segment the cell is in (1-based; the last one at the end)
  homog::MicroState micro;  ///< the homogenized state of the cell (stress, fabric, energies)
};

/// \brief Where a batch stands: the steps done since its start, the start time and the
///        cells at the start (the strain reference). Saved with an engine checkpoint, it
///        lets a new CellPathBatch continue the same paths from that step.
struct CellPathCursor {
  int64_t step = 0;            ///< steps since the batch started
  double time0 = 0;            ///< engine time at the batch's start [s]
  std::vector<dem::Mat3d> h0;  ///< cell matrix of every specimen at the batch's start
  std::vector<uint8_t> failed;  ///< per specimen, 1 when it failed and was stopped (empty: none)
  /// \brief Per specimen the cell's stress at the batch's start (the reference of the
  ///        stress-controlled components; empty when no path is mixed) [Pa].
  std::vector<dem::Mat3d> stress0;
};

/// \brief Called when specimen `specimen` of the batch failed (`failure` names it), before
///        it is stopped (DemEngine::quarantine_specimen): the place for its report and a
///        diagnostic snapshot of the engine.
using CellPathFailureHandler = std::function<void(int specimen, const dem::DemFailure& failure)>;

/// \brief Called with the rows of every sample: one per specimen still on its path, and
///        the final row of each path that ends at this step.
using CellPathObserver = std::function<void(const std::vector<CellPathRow>&)>;

/// \brief Drives the periodic specimens of `engine` along `paths` (one per specimen).
template <class ExecSpace>
class CellPathBatch {
 public:
  using Engine = dem::DemEngine<ExecSpace>;
  /// \brief Every specimen of `engine` periodic, one path per specimen (each validated);
  ///        strains are measured from the cells as they are now.
  ///        With `resume` (the cursor of a checkpoint of this batch, `engine` restored from
  ///        that checkpoint), the batch continues from the cursor's step.
  CellPathBatch(Engine& engine, const std::vector<morphology::LevelSetGrain>& morphologies,
                std::vector<StrainPathTable> paths, const CellPathCursor* resume = nullptr);
  /// \brief Steps of the longest path.
  int64_t total_steps() const { return total_; }
  /// \brief Steps of path s.
  int64_t path_steps(int s) const { return path_total_[s]; }
  /// \brief Whether a cell is frozen at its path's end (default), or held at L = 0 and
  ///        still stepped (the comparison of bench_campaign --length-spread).
  void set_freeze_ended(bool freeze) { freeze_ = freeze; }
  /// \brief With a handler, a specimen that fails (DemFailure) is reported to it and
  ///        stopped, and the others go on; without one (default) the failure ends run().
  void set_failure_handler(CellPathFailureHandler handler) { on_failure_ = std::move(handler); }
  /// \brief Per specimen, whether it failed and was stopped.
  const std::vector<uint8_t>& failed() const { return failed_; }
  /// \brief The batch's cursor now (in an observer: at the sample's step).
  CellPathCursor cursor() const { return {step_, time0_, h0_, failed_, stress0_}; }
  /// \brief Servo settings of specimen s (mixed paths). By default: gain 0.5, inertial
  ///        number 1e-3, pressure floor 1 kPa, d the mean volume-equivalent diameter and
  ///        rho the mean density of its grains, prescribed components not capped (the
  ///        table's strain rates are imposed as given).
  dem::PeriodicServoSettings& servo(int s) { return servo_.at(size_t(s)); }
  /// \brief Steps between the affine-stiffness measures of the servo: it is measured at
  ///        the multiples of this interval (default 10) and of sample_every, so that a
  ///        batch continued from a regular sample measures where an uninterrupted one did,
  ///        and a cell measures where it would alone.
  void set_stiffness_interval(int steps);
  /// \brief Step the batch until every path has ended; the observer gets a sample at the
  ///        start (not when resumed: that sample came before the checkpoint), every
  ///        `sample_every` steps (>= 1) and at each path's end. Samples fall on the
  ///        multiples of `sample_every` counted from the batch's start. A stopped (failed)
  ///        specimen has no more rows.
  void run(int64_t sample_every, const CellPathObserver& observer);

 private:
  std::vector<CellPathRow> sample(const std::vector<uint8_t>& include, const std::vector<uint8_t>& ends,
                                  const std::vector<size_t>& segment);
  dem::Mat3d rate(int s, size_t k) const;
  /// \brief Control of mixed cell s in segment k for the step that ends at `step_end`
  ///        (steps since the batch's start): stress targets interpolated at that step.
  dem::CellControl control(int s, size_t k, int64_t segment_begin, int64_t step_end) const;
  /// \brief One servo update of the active mixed cells (refresh: measure the stiffness).
  void servo_step(const std::vector<uint8_t>& active, const std::vector<size_t>& segment,
                  const std::vector<int64_t>& next_change, bool refresh);

  Engine& engine_;
  std::vector<StrainPathTable> paths_;
  std::vector<std::vector<int64_t>> segment_steps_;  ///< per path, steps of each segment
  std::vector<dem::Mat3d> h0_;                       ///< cells at the start
  std::vector<double> solid_;                        ///< grain volume per specimen [m^3]
  std::unique_ptr<homog::Homogenizer<ExecSpace>> homog_;
  std::vector<int64_t> path_total_;                  ///< per path, its steps
  int64_t total_ = 0;
  int64_t step_ = 0;
  double time0_ = 0;
  bool freeze_ = true;
  std::vector<uint8_t> failed_;
  CellPathFailureHandler on_failure_;
  std::vector<uint8_t> mixed_;                  ///< per specimen, its path has stress components
  std::vector<dem::Mat3d> stress0_;             ///< stress at the batch's start (mixed batches)
  std::vector<dem::PeriodicServoSettings> servo_;
  std::vector<dem::CellStiffness> stiffness_;  ///< last affine stiffness per specimen
  int stiffness_interval_ = 10;
  int64_t last_stiffness_ = -1;  ///< step of the last stiffness measure
};

#define GRAINLAB_CELL_PATH_BATCH_EXTERN(Space) extern template class CellPathBatch<Space>;
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_CELL_PATH_BATCH_EXTERN)
#undef GRAINLAB_CELL_PATH_BATCH_EXTERN

}  // namespace lab
}  // namespace grainlab
