/// \file PathBatch.hpp
/// \brief A batch of specimens, each on its own path (StrainPath.hpp), stepped together in
///        one DemEngine (docs/lab-periodic.md "Strain and mixed paths", docs/lab.md
///        "Campaigns"): specimen s of the engine follows path s. The specimens are all
///        periodic cells or all wall boxes (six axis-aligned walls each).
///        Strain-controlled components: the host sets a specimen's velocity gradient (cells)
///        or wall velocities (boxes) only where its path changes segment; segment k runs
///        round(dt_k / dt) steps at the rate that gives the table's strain increment
///        exactly. Stress-controlled components (mixed paths): every step one batched
///        measure of every specimen (cells: the Love-Weber stress, and every
///        stiffness_interval steps the affine stiffness, dem::cell_response; boxes: the
///        wall loads, DemEngine::wall_loads) feeds the servo law of each mixed specimen
///        towards its own target (cells: PeriodicServo.hpp; boxes: Servo.hpp), and the
///        cells' velocity gradients are set in one call
///        (DemEngine::set_cell_velocity_gradients). The homogenized state of the samples
///        comes from one batched Homogenizer reduction per sample. A specimen whose path
///        has ended is frozen (DemEngine::set_specimen_frozen: not integrated, its pairs
///        not evaluated) until the last path ends. A settle segment of a path (a hold,
///        StrainPathTable::settle) ends when its specimen meets the equilibrium criteria
///        (set_equilibrium; checked every check_every steps from the segment's start, from
///        one batched measure of every specimen, specimen_equilibrium) or at its longest
///        duration: specimens leave such segments, and end their paths, at their own steps. A batch can stop at a regular sample
///        (a multiple of sample_every) and continue later from a checkpoint of the engine
///        and its cursor (PathCursor), with the same steps and rows as an uninterrupted
///        run. Compiled once per enabled backend in host/lab/PathBatch.cpp (`extern
///        template` below).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/dem/DemFailure.hpp"
#include "host/dem/PeriodicServo.hpp"
#include "host/dem/WallBox.hpp"
#include "host/homog/Homogenizer.hpp"
#include "host/lab/Equilibrium.hpp"
#include "host/lab/LabStages.hpp"
#include "host/lab/Servo.hpp"
#include "host/lab/StrainPath.hpp"
#include "host/morphology/LevelSetGrain.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace lab {

/// \brief One sample of one specimen of the batch.
struct PathRow {
  int specimen = 0;  ///< specimen = path index
  int64_t step = 0;  ///< steps since the batch started
  double time = 0;   ///< simulated time since the batch started [s]
  /// \brief Strain since the start (row-major): cells sym(F) - I; boxes the boundary
  ///        strain (L - L0) / L0 on the diagonal.
  dem::Mat3d strain{};
  homog::Sym6 stress{};           ///< symmetric Love-Weber stress [Pa], tension positive
  Vec3d wall_stress{0, 0, 0};     ///< boxes: the wall stresses sigma_aa [Pa], tension positive (cells: 0)
  double pressure = 0;            ///< p = -tr(sigma)/3 [Pa]
  double deviatoric = 0;          ///< q [Pa]
  double void_ratio = 0;          ///< volume (det h or the box) / V_solid - 1
  double coordination = 0;        ///< Z
  bool path_end = false;          ///< the sample at the end of this specimen's path
  int segment = 0;                ///< the path segment the specimen is in (1-based; the last one at the end)
  homog::MicroState micro;        ///< the homogenized state of the specimen (stress, fabric, energies)
};

/// \brief Where a batch stands. Saved with an engine checkpoint, it lets a new PathBatch
///        continue the same paths from that step.
struct PathCursor {
  int64_t step = 0;   ///< steps since the batch started
  double time0 = 0;   ///< engine time at the batch's start [s]
  /// \brief Per specimen the strain reference: the cell matrix at the batch's start, or
  ///        for a box diag(L0) of its lengths at the start [m].
  std::vector<dem::Mat3d> h0;
  std::vector<uint8_t> failed;  ///< per specimen, 1 when it failed and was stopped (empty: none)
  /// \brief Per specimen the stress at the batch's start (the reference of the
  ///        stress-controlled components; boxes: the wall stresses on the diagonal; empty
  ///        when no path is mixed) [Pa].
  std::vector<dem::Mat3d> stress0;
  /// \brief Boxes on mixed paths: per specimen the wall servo's integral velocity state
  ///        (ServoCommand::integral) [m/s]; empty otherwise.
  std::vector<Vec3d> integral;
  /// \brief Per specimen the segment it is in (0-based; the number of segments once its
  ///        path has ended) and the step that segment ends at the latest. Empty in a cursor
  ///        of a batch without settle segments: then both follow from `step`.
  std::vector<int64_t> segment, segment_end;
};

/// \brief The end of one settle segment of one specimen.
struct SettleRecord {
  int specimen = 0;
  int segment = 0;       ///< 1-based, as PathRow::segment
  int64_t step = 0;      ///< batch step at which the segment ended
  int64_t steps = 0;     ///< steps the segment took
  bool met = false;      ///< the criteria were met (else the segment ran its longest duration)
  EquilibriumState state;  ///< the measures at its end (stress_error of the stress-controlled components)
};

/// \brief Called when specimen `specimen` of the batch failed (`failure` names it), before
///        it is stopped (DemEngine::quarantine_specimen): the place for its report and a
///        diagnostic snapshot of the engine.
using PathFailureHandler = std::function<void(int specimen, const dem::DemFailure& failure)>;

/// \brief Called with the rows of every sample: one per specimen still on its path, and
///        the final row of each path that ends at this step.
using PathObserver = std::function<void(const std::vector<PathRow>&)>;

/// \brief Drives the specimens of `engine` along `paths` (one per specimen).
template <class ExecSpace>
class PathBatch {
 public:
  using Engine = dem::DemEngine<ExecSpace>;
  /// \brief One path per specimen (each validated; a box's path has no shear: its yz, xz,
  ///        xy columns are strain-controlled and zero); strains are measured from the
  ///        specimens as they are now. With `resume` (the cursor of a checkpoint of this
  ///        batch, `engine` restored from that checkpoint), the batch continues from the
  ///        cursor's step.
  PathBatch(Engine& engine, const std::vector<morphology::LevelSetGrain>& morphologies,
            std::vector<StrainPathTable> paths, const PathCursor* resume = nullptr);
  /// \brief Whether the specimens are wall boxes (else periodic cells).
  bool walls() const { return walls_; }
  /// \brief Steps of the longest path (settle segments at their longest).
  int64_t total_steps() const { return total_; }
  /// \brief Steps of path s (settle segments at their longest).
  int64_t path_steps(int s) const { return path_total_[s]; }
  /// \brief Whether path s has ended (or its specimen failed).
  bool ended(int s) const { return failed_[s] || segment_[s] >= segment_steps_[s].size(); }
  /// \brief Whether every path has ended.
  bool finished() const;
  /// \brief The settle segments ended so far by this object (in order; a batch continued
  ///        from a cursor lists those after the cursor's step).
  const std::vector<SettleRecord>& settle_records() const { return settle_records_; }
  /// \brief Criteria that end the settle segments (unbalanced-force and kinetic-energy
  ///        ratios; stress error of the stress-controlled components relative to the
  ///        larger of |p target| and the servo's pressure floor; check_every); max_time is
  ///        not used (a segment's duration is its longest). Defaults: EquilibriumCriteria.
  void set_equilibrium(const EquilibriumCriteria& c);
  /// \brief Whether a specimen is frozen at its path's end (default), or held (L = 0, walls
  ///        at rest) and still stepped (the comparison of bench_campaign --length-spread).
  void set_freeze_ended(bool freeze) { freeze_ = freeze; }
  /// \brief With a handler, a specimen that fails (DemFailure) is reported to it and
  ///        stopped, and the others go on; without one (default) the failure ends run().
  void set_failure_handler(PathFailureHandler handler) { on_failure_ = std::move(handler); }
  /// \brief Per specimen, whether it failed and was stopped.
  const std::vector<uint8_t>& failed() const { return failed_; }
  /// \brief The batch's cursor now (in an observer: at the sample's step).
  PathCursor cursor() const;
  /// \brief Servo settings of cell s (mixed paths). By default: gain 0.5, inertial number
  ///        1e-3, pressure floor 1 kPa, d the mean volume-equivalent diameter and rho the
  ///        mean density of its grains, prescribed components not capped (the table's
  ///        strain rates are imposed as given).
  dem::PeriodicServoSettings& servo(int s) { return servo_.at(size_t(s)); }
  /// \brief Wall servo settings of box s (mixed paths): wall_servo_settings of its grains,
  ///        gain 0.5, inertial number 1e-3, pressure floor 1 kPa.
  ServoSettings& wall_servo(int s) { return wall_servo_.at(size_t(s)); }
  /// \brief Steps between the affine-stiffness measures of the cell servo: it is measured
  ///        at the multiples of this interval (default 10) and of sample_every, so that a
  ///        batch continued from a regular sample measures where an uninterrupted one did,
  ///        and a cell measures where it would alone.
  void set_stiffness_interval(int steps);
  /// \brief Step the batch until every path has ended; the observer gets a sample at the
  ///        start (not when resumed: that sample came before the checkpoint), every
  ///        `sample_every` steps (>= 1) and at each path's end. Samples fall on the
  ///        multiples of `sample_every` counted from the batch's start. A stopped (failed)
  ///        specimen has no more rows.
  void run(int64_t sample_every, const PathObserver& observer);

 private:
  std::vector<PathRow> sample(const std::vector<uint8_t>& include, const std::vector<uint8_t>& ends);
  /// \brief First step of the segment specimen s is in.
  int64_t segment_begin(int s) const { return next_change_[s] - segment_steps_[s][segment_[s]]; }
  /// \brief Equilibrium measures now of the specimens of `which` (one batched measure;
  ///        with stress_error and met; the others default).
  std::vector<EquilibriumState> settle_measures(const std::vector<uint8_t>& which) const;
  /// \brief Strain rate of the strain-controlled components of segment k of path s
  ///        (row-major; scaled to give the table's increment over the segment's steps).
  dem::Mat3d rate(int s, size_t k) const;
  /// \brief Stress target of component u (Voigt) of mixed specimen s in segment k at the
  ///        end of the step that ends at `step_end`: start stress + interpolated change.
  double stress_target(int s, size_t k, int u, int64_t segment_begin, int64_t step_end) const;
  /// \brief Control of mixed cell s in segment k for the step that ends at `step_end`.
  dem::CellControl cell_control(int s, size_t k, int64_t segment_begin, int64_t step_end) const;
  /// \brief Prescribe the strain rate D (row-major) of specimen s: cells collect it for
  ///        apply_rates(); boxes move their walls at 0.5 D_aa L0_a at once.
  void prescribe(int s, const dem::Mat3d& D);
  /// \brief Set the collected velocity gradients of the cells (one engine call).
  void apply_rates();
  /// \brief One servo update of the active mixed specimens (cells: refresh measures the
  ///        stiffness).
  void servo_step(const std::vector<uint8_t>& active, bool refresh);
  using WallLoads = std::vector<typename EnergyTally<ExecSpace>::WallLoad>;
  /// \brief Current box measures of every box (one wall-load reduction; the loads of every
  ///        wall to `loads` when given).
  std::vector<dem::BoxState> boxes(WallLoads* loads = nullptr) const;

  Engine& engine_;
  bool walls_ = false;
  std::vector<StrainPathTable> paths_;
  std::vector<std::vector<int64_t>> segment_steps_;  ///< per path, steps of each segment
  std::vector<dem::Mat3d> h0_;                       ///< strain references (cells or diag(L0))
  std::vector<double> solid_;                        ///< grain volume per specimen [m^3]
  std::vector<dem::WallBox> box_;                    ///< boxes: their walls
  std::unique_ptr<homog::Homogenizer<ExecSpace>> homog_;
  std::vector<int64_t> path_total_;  ///< per path, its steps
  int64_t total_ = 0;
  int64_t step_ = 0;
  double time0_ = 0;
  bool freeze_ = true;
  std::vector<uint8_t> failed_;
  PathFailureHandler on_failure_;
  std::vector<uint8_t> mixed_;      ///< per specimen, its path has stress components
  std::vector<dem::Mat3d> stress0_;  ///< stress at the batch's start (mixed batches)
  std::vector<Vec3d> integral_;      ///< boxes on mixed paths: wall servo integral state
  std::vector<dem::PeriodicServoSettings> servo_;
  std::vector<ServoSettings> wall_servo_;
  std::vector<dem::CellStiffness> stiffness_;  ///< last affine stiffness per cell
  std::vector<dem::Mat3d> pending_;            ///< cells: velocity gradients to set
  bool pending_changed_ = false;
  int stiffness_interval_ = 10;
  std::vector<size_t> segment_;       ///< per specimen its segment (segments: path ended)
  std::vector<int64_t> next_change_;  ///< per specimen the step its segment ends (at the latest)
  EquilibriumCriteria equilibrium_;
  std::vector<SettleRecord> settle_records_;
  int64_t last_stiffness_ = -1;  ///< step of the last stiffness measure
};

#define GRAINLAB_PATH_BATCH_EXTERN(Space) extern template class PathBatch<Space>;
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_PATH_BATCH_EXTERN)
#undef GRAINLAB_PATH_BATCH_EXTERN

}  // namespace lab
}  // namespace grainlab
