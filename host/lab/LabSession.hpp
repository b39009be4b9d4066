/// \file LabSession.hpp
/// \brief The in-silico lab's stage runner: one specimen in a closed box of six
///        frictionless walls, owned together with its engine, morphology library, material
///        and seed; runs the stages of host/lab/LabStages.hpp (preparation, consolidation,
///        triaxial, probe, hold) under servo control with the inertial number kept under
///        each stage's bound (docs/lab.md) The member definitions are in
///        host/lab/detail/LabSession*.hpp, compiled once per enabled backend in
///        host/lab/LabSession.cpp (explicit instantiation; `extern template` below).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "host/common/Error.hpp"
#include "host/common/Progress.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/dem/WallBox.hpp"
#include "host/lab/Equilibrium.hpp"
#include "host/lab/LabStages.hpp"
#include "host/lab/LabValidate.hpp"
#include "host/lab/Preparation.hpp"
#include "host/lab/Servo.hpp"
#include "host/lab/VoidRatioSearch.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace lab {

/// \brief Stage runner on ExecSpace (see file comment).
template <class ExecSpace = Kokkos::DefaultExecutionSpace>
class LabSession {
 public:
  /// \brief Axial strain rate of a triaxial stage as a fraction of the inertial-number rate.
  static constexpr double kAxialShare = 0.6;
  using Engine = dem::DemEngine<ExecSpace>;
  using Observer = std::function<void(const LabSample&)>;

  /// \brief A new specimen from a preparation stage (InsertStage or PluviateStage): builds
  ///        its DemSetup (host/lab/Preparation.hpp) and the engine. The deposition itself
  ///        runs with run(preparation, ...), which must be the first stage.
  LabSession(const LabInputs& inputs, const Stage& preparation, const std::string& name);

  /// \brief Continue from a saved state (DemEngine::save_state, read_dem_checkpoint) of a
  ///        lab specimen: specimen 0 must be a wall box; material 0 is the grain material.
  LabSession(const std::vector<morphology::LevelSetGrain>& morphologies, const dem::DemEngineState& state);

  /// \brief Run one stage; `observer` gets a LabSample every sample interval and at the
  ///        end; `progress`: a progress line on stderr. Throws grainlab::Error naming the
  ///        stage and key for invalid parameters (validate_stage), before any step.
  StageReport run(const Stage& stage, const std::string& name, const Observer& observer = Observer(),
                  bool progress = true);

  /// \brief Boundary measures now (strain against the current stage's start box).
  LabSample sample() const;

  /// \brief Equilibrium measures now; `control`: stress targets to compare against (or null).
  EquilibriumState equilibrium(const std::array<AxisControl, 3>* control, const EquilibriumCriteria& c) const;

  /// \brief The engine (stepping it directly bypasses the servo).
  Engine& engine() { return *engine_; }
  const Engine& engine() const { return *engine_; }
  /// \brief Complete state (a checkpoint of it restarts the session bit for bit).
  dem::DemEngineState save_state() const;
  /// \brief Engine wall indices of the specimen's six box walls.
  const dem::WallBox& box() const { return box_; }
  /// \brief Current box measures (lengths, areas, wall stresses, volume).
  dem::BoxState measure() const;
  /// \brief Current wall-to-wall lengths [m] (wall positions only: no device access).
  Vec3d lengths() const;
  /// \brief Loop state of the stage in progress at its last sample, when that stage can be
  ///        resumed mid-stage (every stage but insertion, which takes no steps, and a
  ///        consolidation to a target void ratio, whose trials are not sampled); empty
  ///        otherwise. Together with save_state() at that sample it
  ///        lets a new session continue the stage bit for bit (resume_stage()). Values are
  ///        doubles (step counts below 2^53 are exact).
  const std::map<std::string, double>& stage_cursor() const { return cursor_; }
  /// \brief The next run() continues the stage whose stage_cursor() was `cursor` (this
  ///        session built from the save_state() taken with it) instead of starting it.
  void resume_stage(std::map<std::string, double> cursor) { resume_ = std::move(cursor); }
  /// \brief Servo gain factor alpha (< 1) used by all stress-controlled stages (default 0.5).
  void set_gain_factor(double alpha);

 private:
  using WallLoads = std::vector<typename EnergyTally<ExecSpace>::WallLoad>;

  // Session state and reports (detail/LabSessionCore.hpp).
  void init();
  /// \brief Set stage_cursor() from the stage's loop variables and the session's state.
  void mark_cursor(std::map<std::string, double> locals);
  /// \brief Whether this stage continues from resume_stage(); the cursor is in resume_.
  bool resuming() const { return !resume_.empty(); }
  void emit(const LabSample& s) const;
  static std::string kpa(double x);
  std::string extra(const LabSample& s) const;
  /// \brief Back to a saved state of this specimen; the engine object stays the same (its
  ///        users keep their references).
  void reset_to(const dem::DemEngineState& state);

  // Servo control of the walls (detail/LabSessionServo.hpp).
  ServoSettings settings(double inertial, double floor) const;
  /// \brief Box measures from the wall loads of the last evaluation.
  dem::BoxState measure(const WallLoads& loads) const;
  /// \brief Contacting nodes and touching grains per wall, means of the two walls of each axis.
  void wall_contacts(const WallLoads& loads, Vec3d& nodes, Vec3d& grains) const;
  void set_wall_rates(const Vec3d& rate, const Vec3d& length);
  void stop_walls();
  /// \brief One servo-controlled step; returns the command applied.
  ServoCommand servo_step(const std::array<AxisControl, 3>& c, const ServoSettings& st, double ref_volume);
  void gravity_off();
  void stage_friction(double f);
  void restore_friction();
  /// \brief Servo with `c` until `crit` holds or max_time passes; samples every check.
  ///        `locals` (non-null): the hold is resumable; every sample marks a stage cursor
  ///        of these caller's loop variables and the hold's own, and a resumed session
  ///        continues the hold from that cursor.
  bool hold_to_equilibrium(const std::array<AxisControl, 3>& c, const ServoSettings& st,
                           const EquilibriumCriteria& crit, EquilibriumState& last,
                           const std::map<std::string, double>* locals = nullptr);

  // Preparation stages (detail/LabSessionPreparation.hpp).
  StageReport run_insert(const InsertStage& s);
  StageReport run_pluviate(const PluviateStage& s);

  // Consolidation (detail/LabSessionConsolidation.hpp).
  StageReport run_consolidate(const ConsolidateStage& s);
  /// \brief Consolidation at inter-particle friction `friction` (< 0: the material's),
  ///        then, when it differs, the material's friction restored and held to
  ///        equilibrium again (a lower friction can let the structure collapse): the state
  ///        reported is the one at the material's friction. Returns whether both holds met
  ///        the criteria; `resumable`: the holds mark stage cursors and continue one.
  bool consolidate_with_friction(const ConsolidateStage& s, double friction, EquilibriumState& e,
                                 bool resumable = false);
  /// \brief ConsolidateStage::target_void_ratio: friction search over trial
  ///        consolidations from the stage's start state (VoidRatioSearch), then the closest
  ///        trial again as the stage's result (observed; the trials are not).
  StageReport run_consolidate_to_void_ratio(const ConsolidateStage& s);

  // Triaxial compression (detail/LabSessionTriaxial.hpp).
  StageReport run_triaxial(const TriaxialStage& s);

  // Stress probes and holds (detail/LabSessionProbe.hpp).
  /// \brief Servo the stress targets from `from` to `to` (tension positive) along the
  ///        straight path, then hold to equilibrium; ramp and hold are sampled every
  ///        `s.equilibrium.check_every` steps, each sample marking a cursor of `locals`
  ///        and the leg's own variables (a resumed session continues the leg).
  bool probe_leg(const Vec3d& from, const Vec3d& to, const ProbeStage& s, EquilibriumState& e,
                 std::map<std::string, double> locals);
  StageReport run_probe(const ProbeStage& s);
  StageReport run_hold(const HoldStage& s);

  std::vector<morphology::LevelSetGrain> morph_;
  std::unique_ptr<Engine> engine_;
  dem::WallBox box_;
  Vec3d ref_length_{1, 1, 1};
  Vec3d integral_{0, 0, 0};
  dem::BoxState last_box_;
  double d_ = 0, rho_ = 0, m_mean_ = 0, zeta_ = 0, kn_ = 0, grain_volume_ = 0, mu_material_ = 0, alpha_ = 0.5;
  double max_inertial_ = 0, last_inertial_ = 0;
  int pending_ = -1;
  std::string stage_name_;
  bool progress_on_ = true;
  Observer observer_;
  std::map<std::string, double> cursor_, resume_;
  int64_t stage_s0_ = 0;
  double stage_time0_ = 0, stage_wall0_ = 0;
  int stage_kind_ = -1;
  std::chrono::steady_clock::time_point stage_t0_;
};

#define GRAINLAB_LAB_SESSION_EXTERN(Space) extern template class LabSession<Space>;
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_LAB_SESSION_EXTERN)
#undef GRAINLAB_LAB_SESSION_EXTERN

}  // namespace lab
}  // namespace grainlab
