/// \file LabSession.hpp
/// \brief The in-silico lab's stage runner: one specimen in a closed box of six
///        frictionless walls, owned together with its engine, morphology library, material
///        and seed; runs the stages of host/lab/LabStages.hpp (preparation, consolidation,
///        triaxial, probe, hold) under servo control with the inertial number kept under
///        each stage's bound (docs/lab.md).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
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

namespace grainlab {
namespace lab {

/// \brief Stage runner on ExecSpace (see file comment).
template <class ExecSpace = Kokkos::DefaultExecutionSpace>
class LabSession {
 public:
  /// \brief Axial strain rate of a triaxial stage as a fraction of the inertial-number rate.
  static constexpr double kAxialShare = 0.6;
  using Engine = DemEngine<ExecSpace>;
  using Observer = std::function<void(const LabSample&)>;

  /// \brief A new specimen from a preparation stage (InsertStage or PluviateStage): builds
  ///        its DemSetup (host/lab/Preparation.hpp) and the engine. The deposition itself
  ///        runs with run(preparation, ...), which must be the first stage.
  LabSession(const LabInputs& inputs, const Stage& preparation, const std::string& name)
      : morph_(inputs.morphologies) {
    validate_lab_inputs(inputs);
    validate_stage(preparation, name);
    DemSetup setup;
    if (const auto* ins = std::get_if<InsertStage>(&preparation))
      setup = insertion_setup(inputs, *ins, name);
    else if (const auto* plu = std::get_if<PluviateStage>(&preparation))
      setup = pluviation_setup(inputs, *plu, name);
    else
      throw Error(cat("lab stage '", name, "' (", stage_type_name(preparation),
                      "): a new specimen needs a preparation stage (insert or pluviate) first"));
    pending_ = static_cast<int>(preparation.index());
    engine_ = std::make_unique<Engine>(morph_, setup);
    init();
  }

  /// \brief Continue from a saved state (DemEngine::save_state, read_dem_checkpoint) of a
  ///        lab specimen: specimen 0 must be a wall box; material 0 is the grain material.
  LabSession(const std::vector<LevelSetGrain>& morphologies, const DemEngineState& state)
      : morph_(morphologies) {
    engine_ = std::make_unique<Engine>(morph_, state);
    init();
  }

  /// \brief Run one stage; `observer` gets a LabSample every sample interval and at the
  ///        end; `progress`: a progress line on stderr. Throws grainlab::Error naming the
  ///        stage and key for invalid parameters (validate_stage), before any step.
  StageReport run(const Stage& stage, const std::string& name, const Observer& observer = Observer(),
                  bool progress = true) {
    validate_stage(stage, name);
    require(
        !std::holds_alternative<SimpleShearStage>(stage), "lab stage '", name,
        "' (simple_shear): a periodic-cell stage; this specimen is in a wall box (recipes: [run] boundary = "
        "\"periodic\")");
    const bool prep =
        std::holds_alternative<InsertStage>(stage) || std::holds_alternative<PluviateStage>(stage);
    if (prep)
      require(
          pending_ == static_cast<int>(stage.index()), "lab stage '", name, "' (", stage_type_name(stage),
          "): a preparation stage must be the first stage of a new specimen, of the kind it was made with");
    else
      require(pending_ < 0, "lab stage '", name, "': run the preparation stage first");
    const auto t0 = std::chrono::steady_clock::now();
    const int64_t s0 = engine_->steps();
    const double time0 = engine_->time();
    max_inertial_ = 0.0;
    ref_length_ = measure().length;
    observer_ = observer;
    stage_name_ = name;
    progress_on_ = progress;
    StageReport r;
    if (const auto* s = std::get_if<InsertStage>(&stage)) r = run_insert(*s);
    if (const auto* s = std::get_if<PluviateStage>(&stage)) r = run_pluviate(*s);
    if (const auto* s = std::get_if<ConsolidateStage>(&stage)) r = run_consolidate(*s);
    if (const auto* s = std::get_if<TriaxialStage>(&stage)) r = run_triaxial(*s);
    if (const auto* s = std::get_if<ProbeStage>(&stage)) r = run_probe(*s);
    if (const auto* s = std::get_if<HoldStage>(&stage)) r = run_hold(*s);
    stop_walls();
    integral_ = {0, 0, 0};
    if (prep) pending_ = -1;
    r.stage = name;
    r.steps = engine_->steps() - s0;
    r.sim_time = engine_->time() - time0;
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.final_sample = sample();
    r.max_inertial_number = max_inertial_;
    emit(r.final_sample);
    observer_ = Observer();
    return r;
  }

  /// \brief Boundary measures now (strain against the current stage's start box).
  LabSample sample() const {
    const BoxState b = measure();
    LabSample s;
    s.stage = stage_name_;
    s.step = engine_->steps();
    s.time = engine_->time();
    s.box = b.length;
    s.strain = boundary_strain(b.length, ref_length_);
    s.wall_stress = b.wall_stress;
    s.p = mean_pressure(b.wall_stress);
    s.q = deviator_stress(b.wall_stress);
    s.void_ratio = void_ratio(b.volume, grain_volume_);
    s.inertial_number = last_inertial_;
    const EquilibriumState e = equilibrium(nullptr, EquilibriumCriteria{});
    s.unbalanced_force_ratio = e.unbalanced_force_ratio;
    s.kinetic_energy_ratio = e.kinetic_energy_ratio;
    return s;
  }

  /// \brief Equilibrium measures now; `control`: stress targets to compare against (or null).
  EquilibriumState equilibrium(const std::array<AxisControl, 3>* control,
                               const EquilibriumCriteria& c) const {
    EquilibriumState e = equilibrium_ratios(*engine_, mass_);
    if (control) {
      const BoxState b = measure();
      for (int a = 0; a < 3; ++a)
        if ((*control)[a].mode == AxisMode::Stress)
          e.stress_error = std::max(
              e.stress_error, std::fabs(-b.wall_stress[a] - (*control)[a].target) / (*control)[a].target);
    }
    e.met = equilibrium_met(e, c);
    return e;
  }

  /// \brief The engine (stepping it directly bypasses the servo).
  Engine& engine() { return *engine_; }
  const Engine& engine() const { return *engine_; }
  /// \brief Complete state (a checkpoint of it restarts the session bit for bit).
  DemEngineState save_state() const { return engine_->save_state(); }
  const std::vector<LevelSetGrain>& morphologies() const { return morph_; }
  const WallBox& box() const { return box_; }
  /// \brief Current box measures (lengths, areas, wall stresses, volume).
  BoxState measure() const { return measure(engine_->wall_loads()); }
  /// \brief Current wall-to-wall lengths [m] (wall positions only: no device access).
  Vec3d lengths() const {
    Vec3d l;
    for (int a = 0; a < 3; ++a)
      l[a] = engine_->wall_position(box_.hi[a])[a] - engine_->wall_position(box_.lo[a])[a];
    return l;
  }
  /// \brief Mean volume-equivalent diameter [m], total grain volume [m^3], density [kg/m^3].
  double mean_diameter() const { return d_; }
  double grain_volume() const { return grain_volume_; }
  double density() const { return rho_; }
  /// \brief Servo gain factor alpha (< 1) used by all stress-controlled stages (default 0.5).
  void set_gain_factor(double alpha) {
    require(alpha > 0 && alpha < 1, "lab servo: gain factor must lie in (0, 1), got ", alpha);
    alpha_ = alpha;
  }

 private:
  void init() {
    const DemSetup& s = engine_->setup();
    box_ = find_wall_box(s, 0);
    require(s.materials.size() >= 1, "lab session: the setup has no material");
    mu_material_ = s.materials[kLabGrainMaterial].mu;
    if (!s.materials[kLabGrainMaterial].friction) mu_material_ = 0.0;
    rho_ = s.materials[kLabGrainMaterial].density;
    kn_ = s.materials[kLabGrainMaterial].kn;
    {
      const double lne = std::log(std::min(s.materials[kLabGrainMaterial].restitution,
                                           s.materials[s.walls[box_.lo[0]].material].restitution));
      zeta_ = -lne / std::sqrt(M_PI * M_PI + lne * lne);
    }
    d_ = mean_grain_diameter(s, morph_);
    grain_volume_ = total_grain_volume(s, morph_);
    mass_.resize(s.grains.size());
    for (size_t k = 0; k < s.grains.size(); ++k)
      mass_[k] = s.materials[s.grains[k].material].density * morph_[s.grains[k].morphology].volume;
    m_mean_ = 0.0;
    for (double m : mass_) m_mean_ += m / mass_.size();
    ref_length_ = measure().length;
  }

  ServoSettings settings(double inertial, double floor) const {
    ServoSettings st;
    st.gain_factor = alpha_;
    st.inertial_number = inertial;
    st.pressure_floor = floor;
    st.diameter = d_;
    st.density = rho_;
    st.kn = kn_;
    st.grain_mass = m_mean_;
    st.damping_ratio = zeta_;
    return st;
  }

  using WallLoads = std::vector<typename EnergyTally<ExecSpace>::WallLoad>;

  /// \brief Box measures from the wall loads of the last evaluation.
  BoxState measure(const WallLoads& loads) const {
    std::vector<Vec3d> pts(engine_->n_walls()), forces(loads.size());
    for (int w = 0; w < engine_->n_walls(); ++w) pts[w] = engine_->wall_position(w);
    for (size_t w = 0; w < loads.size(); ++w)
      forces[w] = {loads[w].force.x, loads[w].force.y, loads[w].force.z};
    return measure_box(box_, engine_->setup().walls, pts, forces);
  }

  /// \brief Contacting nodes and touching grains per wall, means of the two walls of each axis.
  void wall_contacts(const WallLoads& loads, Vec3d& nodes, Vec3d& grains) const {
    for (int a = 0; a < 3; ++a) {
      nodes[a] = 0.5 * (double(loads[box_.lo[a]].nodes) + double(loads[box_.hi[a]].nodes));
      grains[a] = 0.5 * (double(loads[box_.lo[a]].grains) + double(loads[box_.hi[a]].grains));
    }
  }

  void set_wall_rates(const Vec3d& rate, const Vec3d& length) {
    for (int a = 0; a < 3; ++a) {
      const double v = 0.5 * rate[a] * length[a];
      Vec3d lo{0, 0, 0}, hi{0, 0, 0};
      lo[a] = -v;
      hi[a] = v;
      engine_->set_wall_velocity(box_.lo[a], lo);
      engine_->set_wall_velocity(box_.hi[a], hi);
    }
  }

  void stop_walls() {
    for (int w = 0; w < engine_->n_walls(); ++w) engine_->set_wall_velocity(w, {0, 0, 0});
  }

  /// \brief One servo-controlled step; returns the command applied.
  ServoCommand servo_step(const std::array<AxisControl, 3>& c, const ServoSettings& st, double ref_volume) {
    ServoInput in;
    const WallLoads loads = engine_->wall_loads();  // one reduction for stresses and contacts
    in.box = measure(loads);
    last_box_ = in.box;
    wall_contacts(loads, in.wall_nodes, in.wall_grains);
    in.dt = engine_->dt();
    in.reference_volume = ref_volume;
    in.integral = integral_;
    const ServoCommand cmd = servo_command(c, st, in);
    integral_ = cmd.integral;
    set_wall_rates(cmd.strain_rate, in.box.length);
    const double p = std::max(mean_pressure(in.box.wall_stress), st.pressure_floor);
    double rmax = 0.0;
    for (int a = 0; a < 3; ++a) rmax = std::max(rmax, std::fabs(cmd.strain_rate[a]));
    last_inertial_ = inertial_number(rmax, d_, rho_, p);
    max_inertial_ = std::max(max_inertial_, last_inertial_);
    engine_->step();
    return cmd;
  }

  void emit(const LabSample& s) const {
    if (observer_) observer_(s);
  }

  static std::string kpa(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", x / 1e3);
    return b;
  }
  std::string extra(const LabSample& s) const {
    char b[200];
    std::snprintf(b, sizeof b, "eps_z=%.4f eps_v=%.4f p=%skPa q=%skPa I=%.2g", s.strain[2],
                  s.strain[0] + s.strain[1] + s.strain[2], kpa(s.p).c_str(), kpa(s.q).c_str(),
                  s.inertial_number);
    return b;
  }

  void gravity_off() {
    engine_->set_gravity(0, {0, 0, 0});
    engine_->set_global_damping(0, 0.0);
  }
  void stage_friction(double f) {
    if (f >= 0) engine_->set_material_friction(kLabGrainMaterial, f);
  }
  void restore_friction() {
    if (engine_->setup().materials[kLabGrainMaterial].mu != mu_material_ ||
        engine_->setup().materials[kLabGrainMaterial].friction != (mu_material_ > 0))
      engine_->set_material_friction(kLabGrainMaterial, mu_material_);
  }

  /// \brief Servo with `c` until `crit` holds or max_time passes; samples every check.
  bool hold_to_equilibrium(const std::array<AxisControl, 3>& c, const ServoSettings& st,
                           const EquilibriumCriteria& crit, EquilibriumState& last) {
    const double t_end = engine_->time() + crit.max_time;
    Progress prog("lab " + stage_name_, static_cast<int64_t>(crit.max_time / engine_->dt()));
    const int64_t s0 = engine_->steps();
    for (;;) {
      for (int k = 0; k < crit.check_every; ++k) servo_step(c, st, 0.0);
      last = equilibrium(&c, crit);
      const LabSample s = sample();
      emit(s);
      if (progress_on_) prog.update(engine_->steps() - s0, engine_->time(), extra(s));
      if (last.met || engine_->time() >= t_end) break;
    }
    if (progress_on_) prog.finish(extra(sample()));
    return last.met;
  }

  StageReport run_insert(const InsertStage& s) {
    StageReport r;
    const BoxState b = measure();
    r.equilibrium_met = true;
    r.summary = cat("inserted ", s.grains, " grains, solid fraction ", grain_volume_ / b.volume,
                    ", void ratio ", void_ratio(b.volume, grain_volume_));
    return r;
  }

  StageReport run_pluviate(const PluviateStage& s) {
    StageReport r;
    stage_friction(s.friction);
    const DemSetup& setup = engine_->setup();
    const double g = s.gravity;
    const BoxState b0 = measure();
    const double fill = grain_volume_ / (0.6 * b0.length[0] * b0.length[1]);
    double z_top = 0.0, r_max = 0.0;
    for (const DemGrain& gr : setup.grains) {
      z_top = std::max(z_top, gr.position[2]);
      r_max = std::max(r_max, morph_[gr.morphology].bounding_radius);
    }
    const double v0 = std::sqrt(2.0 * g * s.drop_height);
    const double fall = std::max(0.0, z_top - fill);
    const double t_land = 1.2 * (-v0 + std::sqrt(v0 * v0 + 2.0 * g * fall)) / g;
    Progress prog("lab " + stage_name_,
                  static_cast<int64_t>((t_land + s.equilibrium.max_time) / engine_->dt()));
    const int64_t s0 = engine_->steps();
    const double t0 = engine_->time();
    while (engine_->time() - t0 < t_land) {
      engine_->step();
      if (progress_on_ && engine_->steps() % 100 == 0)
        prog.update(engine_->steps() - s0, engine_->time(), "falling");
    }
    const double gamma = s.settle_damping >= 0 ? s.settle_damping : 0.01 * std::sqrt(kn_ / m_mean_);
    engine_->set_global_damping(0, gamma);
    EquilibriumState e;
    const double t_end = engine_->time() + s.equilibrium.max_time;
    for (;;) {
      engine_->run(s.equilibrium.check_every);
      e = equilibrium(nullptr, s.equilibrium);
      const LabSample smp = sample();
      emit(smp);
      if (progress_on_)
        prog.update(
            engine_->steps() - s0, engine_->time(),
            cat("settling: unbalanced ", e.unbalanced_force_ratio, " kinetic ", e.kinetic_energy_ratio));
      if (e.met || engine_->time() >= t_end) break;
    }
    engine_->set_global_damping(0, 0.0);
    // Top wall down onto the deposit: the highest bounding sphere.
    const DemHostGrains h = engine_->grains_to_host();
    double top = 0.0;
    for (size_t k = 0; k < h.position.size(); ++k)
      top = std::max(top, h.position[k][2] + morph_[h.morphology[k]].bounding_radius);
    Vec3d p = engine_->wall_position(box_.hi[2]);
    p[2] = top;
    engine_->set_wall_position(box_.hi[2], p);
    restore_friction();
    if (progress_on_) prog.finish(cat("deposit height ", top));
    r.equilibrium_met = e.met;
    const BoxState b = measure();
    r.summary = cat("pluviated ", setup.grains.size(), " grains (entry speed ", v0, " m/s, damping ", gamma,
                    " 1/s after ", t_land, " s), deposit height ", top, " m, void ratio ",
                    void_ratio(b.volume, grain_volume_), "; ", equilibrium_summary(e, s.equilibrium));
    return r;
  }

  StageReport run_consolidate(const ConsolidateStage& s) {
    if (s.target_void_ratio > 0) return run_consolidate_to_void_ratio(s);
    StageReport r;
    gravity_off();
    stage_friction(s.friction);
    const std::array<AxisControl, 3> c{AxisControl{AxisMode::Stress, s.pressure},
                                       AxisControl{AxisMode::Stress, s.pressure},
                                       AxisControl{AxisMode::Stress, s.pressure}};
    EquilibriumState e;
    r.equilibrium_met = hold_to_equilibrium(c, settings(s.inertial_number, s.pressure), s.equilibrium, e);
    restore_friction();
    const LabSample smp = sample();
    r.summary = cat("consolidated to p = ", smp.p, " Pa (target ", s.pressure, " Pa), void ratio ",
                    smp.void_ratio, "; ", equilibrium_summary(e, s.equilibrium));
    return r;
  }

  /// \brief Back to a saved state of this specimen; the engine object stays the same (its
  ///        users keep their references).
  void reset_to(const DemEngineState& state) {
    *engine_ = Engine(morph_, state);
    integral_ = {0, 0, 0};
  }

  /// \brief Consolidation at inter-particle friction `friction`, then the material's
  ///        friction restored and held to equilibrium again (a lower friction can let the
  ///        structure collapse). Returns whether both holds met the criteria.
  bool consolidate_with_friction(const ConsolidateStage& s, double friction, EquilibriumState& e) {
    gravity_off();
    stage_friction(friction);
    const std::array<AxisControl, 3> c{AxisControl{AxisMode::Stress, s.pressure},
                                       AxisControl{AxisMode::Stress, s.pressure},
                                       AxisControl{AxisMode::Stress, s.pressure}};
    const ServoSettings st = settings(s.inertial_number, s.pressure);
    const bool met = hold_to_equilibrium(c, st, s.equilibrium, e);
    restore_friction();
    return hold_to_equilibrium(c, st, s.equilibrium, e) && met;
  }

  /// \brief ConsolidateStage::target_void_ratio: friction search over trial
  ///        consolidations from the stage's start state (VoidRatioSearch), then the closest
  ///        trial again as the stage's result (observed; the trials are not).
  StageReport run_consolidate_to_void_ratio(const ConsolidateStage& s) {
    StageReport r;
    const DemEngineState start = engine_->save_state();
    const Observer observer = observer_;
    const std::string name = stage_name_;
    observer_ = Observer();
    const VoidRatioSearch search =
        search_consolidation_friction(s, mu_material_, name, [&](double mu, int index) {
          if (index > 0) reset_to(start);
          stage_name_ = cat(name, " trial ", index + 1, " mu=", mu);
          EquilibriumState e;
          // Named fields, not a braced list: nvcc 13's front end mangles {mu, sample().x, met}
          // in a call inside this template member into a comma expression.
          VoidRatioTrial trial;
          trial.friction = mu;
          trial.equilibrium = consolidate_with_friction(s, mu, e);
          trial.void_ratio = sample().void_ratio;
          trial.steps = engine_->steps() - start.steps;
          return trial;
        });
    reset_to(start);
    stage_name_ = name;
    observer_ = observer;
    EquilibriumState e;
    const bool met = consolidate_with_friction(s, search.best().friction, e);
    const LabSample smp = sample();
    r.equilibrium_met = met && void_ratio_reached(s, smp.void_ratio);
    r.summary = cat("consolidated to p = ", smp.p, " Pa (target ", s.pressure, " Pa), ",
                    void_ratio_search_summary(s, search, smp.void_ratio, mu_material_), "; ",
                    equilibrium_summary(e, s.equilibrium));
    return r;
  }

  StageReport run_triaxial(const TriaxialStage& s) {
    StageReport r;
    gravity_off();
    const BoxState b0 = measure();
    const double p_lat =
        s.lateral_pressure > 0 ? s.lateral_pressure : -0.5 * (b0.wall_stress[0] + b0.wall_stress[1]);
    require(p_lat > 0, "lab stage '", stage_name_,
            "' (triaxial): the specimen carries no lateral stress to hold; set lateral_pressure > 0 or "
            "consolidate first");
    const double p_start = std::max(mean_pressure(b0.wall_stress), p_lat);
    const ServoSettings st = settings(s.inertial_number, p_lat);
    // Axial rate at kAxialShare of the bound with the current p (floored at half the start
    // value): the lateral walls need up to about the axial rate to follow a dense
    // specimen's dilatancy, and their servo is capped at the bound itself.
    const auto axial_rate = [&](double p) {
      return kAxialShare * s.inertial_number / (d_ * std::sqrt(rho_ / std::max(p, 0.5 * p_start)));
    };
    std::array<AxisControl, 3> c;
    const AxisMode lateral = s.constant_volume ? AxisMode::ConstantVolume : AxisMode::Stress;
    c[0] = {lateral, p_lat};
    c[1] = {lateral, p_lat};
    c[2] = {AxisMode::StrainRate, -axial_rate(p_start)};
    const double v_ref = b0.volume;
    int64_t every = s.sample_every;
    if (every <= 0) every = std::max<int64_t>(1, static_cast<int64_t>(1e-4 / (-c[2].target * engine_->dt())));
    const int64_t total = static_cast<int64_t>(s.axial_strain / (-c[2].target * engine_->dt()));
    Progress prog("lab " + stage_name_, total);
    const int64_t s0 = engine_->steps();
    LabSample peak;
    double peak_ratio = -1.0;
    last_box_ = b0;
    const auto track = [&](int64_t k) {
      if (k % 10 == 0)
        c[2].target = std::copysign(axial_rate(mean_pressure(last_box_.wall_stress)), c[2].target);
      servo_step(c, st, v_ref);
      if ((k + 1) % every == 0) {
        const LabSample smp = sample();
        emit(smp);
        if (smp.p > 0 && smp.q / smp.p > peak_ratio && c[2].target < 0) {
          peak_ratio = smp.q / smp.p;
          peak = smp;
        }
        if (progress_on_) prog.update(engine_->steps() - s0, engine_->time(), extra(smp));
      }
    };
    int64_t k = 0;
    while (boundary_strain(lengths(), ref_length_)[2] > -s.axial_strain) track(k++);
    const LabSample loaded = sample();
    std::string unload;
    if (s.unload_to >= 0) {
      c[2].target = -c[2].target;
      for (;;) {
        const LabSample smp = sample();
        if (smp.p > 0 && smp.q / smp.p <= s.unload_to) break;
        if (smp.strain[2] >= 0.0) break;
        track(k++);
      }
      const LabSample u = sample();
      unload = cat("; unloaded to q/p = ", u.p > 0 ? u.q / u.p : 0.0, " (target ", s.unload_to,
                   ") at eps_z = ", u.strain[2]);
    }
    if (progress_on_) prog.finish(extra(sample()));
    if (peak_ratio >= 0) r.milestones.push_back(peak);
    r.equilibrium_met = true;
    const double eps_v = loaded.strain[0] + loaded.strain[1] + loaded.strain[2];
    r.summary = cat(s.constant_volume ? "constant-volume" : "drained",
                    " triaxial compression to eps_z = ", loaded.strain[2],
                    ": q/p = ", loaded.p > 0 ? loaded.q / loaded.p : 0.0, " (peak ", peak_ratio,
                    " at eps_z = ", peak.strain[2], "), eps_v = ", eps_v, ", max inertial number ",
                    max_inertial_, " (bound ", s.inertial_number, ")", unload);
    return r;
  }

  /// \brief Servo the stress targets from `from` to `to` (tension positive) along the
  ///        straight path, then hold to equilibrium.
  bool probe_leg(const Vec3d& from, const Vec3d& to, const ProbeStage& s, EquilibriumState& e) {
    double floor = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) floor = std::min({floor, -from[a], -to[a]});
    const ServoSettings st = settings(s.inertial_number, floor);
    // Ramp rate: the stress rate an upper-bound modulus (wall springs) gives at half the
    // strain-rate cap; the servo's cap limits the actual path speed.
    double dist = 0.0;
    for (int a = 0; a < 3; ++a) dist += (to[a] - from[a]) * (to[a] - from[a]);
    dist = std::sqrt(dist);
    std::array<AxisControl, 3> c;
    double f = 0.0;
    while (f < 1.0) {
      const WallLoads loads = engine_->wall_loads();
      const BoxState b = measure(loads);
      Vec3d n, ng;
      wall_contacts(loads, n, ng);
      double modulus = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a)
        modulus = std::min(modulus, kn_ * std::max(n[a], 1.0) * b.length[a] / b.area[a]);
      const double cap = inertial_rate_cap(st, mean_pressure(b.wall_stress));
      f = std::min(1.0, f + 0.5 * modulus * cap * engine_->dt() / dist);
      for (int a = 0; a < 3; ++a) c[a] = {AxisMode::Stress, -(from[a] + f * (to[a] - from[a]))};
      servo_step(c, st, 0.0);
    }
    return hold_to_equilibrium(c, st, s.equilibrium, e);
  }

  StageReport run_probe(const ProbeStage& s) {
    StageReport r;
    gravity_off();
    const Vec3d s0 = measure().wall_stress;
    const double n = std::sqrt(s.direction[0] * s.direction[0] + s.direction[1] * s.direction[1] +
                               s.direction[2] * s.direction[2]);
    Vec3d s1;
    for (int a = 0; a < 3; ++a) {
      s1[a] = s0[a] + s.magnitude * s.direction[a] / n;
      require(s1[a] < 0 && s0[a] < 0, "lab stage '", stage_name_, "' (probe): magnitude = ", s.magnitude,
              " Pa along this direction leaves the compressive range on axis ", "xyz"[a], " (start stress ",
              s0[a], " Pa, end ", s1[a], " Pa); allowed: every wall stress stays compressive");
    }
    EquilibriumState e;
    bool met = probe_leg(s0, s1, s, e);
    LabSample loaded = sample();
    r.milestones.push_back(loaded);
    std::string text =
        cat("probe of ", s.magnitude, " Pa: stress increment (", loaded.wall_stress[0] - s0[0], ", ",
            loaded.wall_stress[1] - s0[1], ", ", loaded.wall_stress[2] - s0[2], ") Pa (target (",
            s1[0] - s0[0], ", ", s1[1] - s0[1], ", ", s1[2] - s0[2], ")), strain (", loaded.strain[0], ", ",
            loaded.strain[1], ", ", loaded.strain[2], ") ", equilibrium_summary(e, s.equilibrium));
    if (s.unload) {
      met = probe_leg(s1, s0, s, e) && met;
      const LabSample back = sample();
      r.milestones.push_back(back);
      text += cat("; after unloading: stress offset (", back.wall_stress[0] - s0[0], ", ",
                  back.wall_stress[1] - s0[1], ", ", back.wall_stress[2] - s0[2], ") Pa, plastic strain (",
                  back.strain[0], ", ", back.strain[1], ", ", back.strain[2], ") ",
                  equilibrium_summary(e, s.equilibrium));
    }
    r.equilibrium_met = met;
    r.summary = text;
    return r;
  }

  StageReport run_hold(const HoldStage& s) {
    StageReport r;
    gravity_off();
    const BoxState b = measure();
    std::array<AxisControl, 3> c;
    double floor = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      const double target = s.pressure > 0 ? s.pressure : -b.wall_stress[a];
      c[a] =
          s.stress_control ? AxisControl{AxisMode::Stress, target} : AxisControl{AxisMode::StrainRate, 0.0};
      floor = std::min(floor, std::max(target, 1.0));
    }
    const ServoSettings st = settings(1e-3, floor);
    const int64_t n = static_cast<int64_t>(std::ceil(s.time / engine_->dt()));
    Progress prog("lab " + stage_name_, n);
    double worst = 0.0;
    for (int64_t k = 0; k < n; ++k) {
      servo_step(c, st, 0.0);
      if (s.stress_control)  // the stresses the servo saw before this step
        for (int a = 0; a < 3; ++a)
          worst = std::max(worst, std::fabs(-last_box_.wall_stress[a] - c[a].target) / c[a].target);
      if ((k + 1) % 200 == 0) {
        const LabSample smp = sample();
        emit(smp);
        if (progress_on_) prog.update(k + 1, engine_->time(), extra(smp));
      }
    }
    if (progress_on_) prog.finish(extra(sample()));
    r.equilibrium_met = true;
    r.summary = s.stress_control ? cat("held the wall stresses for ", s.time,
                                       " s; largest relative stress deviation ", worst)
                                 : cat("walls fixed for ", s.time, " s");
    return r;
  }

  std::vector<LevelSetGrain> morph_;
  std::unique_ptr<Engine> engine_;
  WallBox box_;
  std::vector<double> mass_;
  Vec3d ref_length_{1, 1, 1};
  Vec3d integral_{0, 0, 0};
  BoxState last_box_;
  double d_ = 0, rho_ = 0, m_mean_ = 0, zeta_ = 0, kn_ = 0, grain_volume_ = 0, mu_material_ = 0, alpha_ = 0.5;
  double max_inertial_ = 0, last_inertial_ = 0;
  int pending_ = -1;
  std::string stage_name_;
  bool progress_on_ = true;
  Observer observer_;
};

}  // namespace lab
}  // namespace grainlab
