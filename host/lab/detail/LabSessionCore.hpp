/// \file LabSessionCore.hpp
/// \brief LabSession members (host/lab/LabSession.hpp): construction, the stage dispatch of
///        run(), samples and equilibrium measures, progress text, reset to a saved state.
///        Included only by host/lab/LabSession.cpp, which instantiates LabSession once per
///        enabled backend.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "host/common/Error.hpp"
#include "host/lab/LabSession.hpp"
#include "host/lab/LabValidate.hpp"
#include "host/lab/Preparation.hpp"

namespace grainlab {
namespace lab {

template <class ExecSpace>
LabSession<ExecSpace>::LabSession(const LabInputs& inputs, const Stage& preparation, const std::string& name)
    : morph_(inputs.morphologies) {
  validate_lab_inputs(inputs);
  validate_stage(preparation, name);
  dem::DemSetup setup;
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

template <class ExecSpace>
LabSession<ExecSpace>::LabSession(const std::vector<morphology::LevelSetGrain>& morphologies,
                                  const dem::DemEngineState& state)
    : morph_(morphologies) {
  engine_ = std::make_unique<Engine>(morph_, state);
  init();
}

template <class ExecSpace>
StageReport LabSession<ExecSpace>::run(const Stage& stage, const std::string& name, const Observer& observer,
                                       bool progress) {
  validate_stage(stage, name);
  require(
      !std::holds_alternative<SimpleShearStage>(stage), "lab stage '", name,
      "' (simple_shear): a periodic-cell stage; this specimen is in a wall box (recipes: [run] boundary = "
      "\"periodic\")");
  const bool prep =
      std::holds_alternative<InsertStage>(stage) || std::holds_alternative<PluviateStage>(stage);
  if (prep)  // a resumed preparation stage continues in a session made from its checkpoint
    require(pending_ == static_cast<int>(stage.index()) || resuming(), "lab stage '", name, "' (",
            stage_type_name(stage),
            "): a preparation stage must be the first stage of a new specimen, of the kind it was made with");
  else
    require(pending_ < 0, "lab stage '", name, "': run the preparation stage first");
  const auto t0 = std::chrono::steady_clock::now();
  int64_t s0 = engine_->steps();
  double time0 = engine_->time(), wall0 = 0.0;
  cursor_.clear();
  stage_kind_ = static_cast<int>(stage.index());
  if (resuming()) {
    const auto& c = resume_;
    require(c.count("kind") && static_cast<int>(c.at("kind")) == stage_kind_, "lab stage '", name,
            "': the resume point belongs to another kind of stage");
    s0 = static_cast<int64_t>(c.at("s0"));
    time0 = c.at("time0");
    wall0 = c.at("wall0");
    max_inertial_ = c.at("max_inertial");
    last_inertial_ = c.at("last_inertial");
    ref_length_ = {c.at("ref_x"), c.at("ref_y"), c.at("ref_z")};
    integral_ = {c.at("int_x"), c.at("int_y"), c.at("int_z")};
    last_box_.wall_stress = {c.at("lastbox_x"), c.at("lastbox_y"), c.at("lastbox_z")};
    mu_material_ = c.at("mu_material");  // the state may carry a stage's temporary friction
  } else {
    max_inertial_ = 0.0;
    ref_length_ = measure().length;
  }
  stage_s0_ = s0;
  stage_time0_ = time0;
  stage_wall0_ = wall0;
  stage_t0_ = t0;
  observer_ = observer;
  stage_name_ = name;
  progress_on_ = progress;
  StageReport r;
  const bool resumed = resuming();
  try {
    if (const auto* s = std::get_if<InsertStage>(&stage)) r = run_insert(*s);
    if (const auto* s = std::get_if<PluviateStage>(&stage)) r = run_pluviate(*s);
    if (const auto* s = std::get_if<ConsolidateStage>(&stage)) r = run_consolidate(*s);
    if (const auto* s = std::get_if<TriaxialStage>(&stage)) r = run_triaxial(*s);
    if (const auto* s = std::get_if<ProbeStage>(&stage)) r = run_probe(*s);
    if (const auto* s = std::get_if<HoldStage>(&stage)) r = run_hold(*s);
  } catch (const std::out_of_range&) {
    if (!resumed) throw;
    throw Error(cat("lab stage '", name, "': the resume point's stage cursor lacks entries of a ",
                    stage_type_name(stage), " stage (a resume point of another grainlab version?)"));
  }
  stop_walls();
  integral_ = {0, 0, 0};
  resume_.clear();
  cursor_.clear();
  if (prep) pending_ = -1;
  r.stage = name;
  r.steps = engine_->steps() - s0;
  r.sim_time = engine_->time() - time0;
  r.wall_seconds = wall0 + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.final_sample = sample();
  r.max_inertial_number = max_inertial_;
  emit(r.final_sample);
  observer_ = Observer();
  return r;
}

template <class ExecSpace>
LabSample LabSession<ExecSpace>::sample() const {
  const dem::BoxState b = measure();
  LabSample s;
  s.stage = stage_name_;
  s.step = engine_->steps();
  s.time = engine_->time();
  s.box = b.length;
  s.strain = dem::boundary_strain(b.length, ref_length_);
  s.wall_stress = b.wall_stress;
  s.p = dem::mean_pressure(b.wall_stress);
  s.q = dem::deviator_stress(b.wall_stress);
  s.void_ratio = dem::void_ratio(b.volume, grain_volume_);
  s.inertial_number = last_inertial_;
  const EquilibriumState e = equilibrium(nullptr, EquilibriumCriteria{});
  s.unbalanced_force_ratio = e.unbalanced_force_ratio;
  s.kinetic_energy_ratio = e.kinetic_energy_ratio;
  return s;
}

template <class ExecSpace>
dem::DemEngineState LabSession<ExecSpace>::save_state() const {
  return engine_->save_state();
}

template <class ExecSpace>
dem::BoxState LabSession<ExecSpace>::measure() const {
  return measure(engine_->wall_loads());
}

template <class ExecSpace>
EquilibriumState LabSession<ExecSpace>::equilibrium(const std::array<AxisControl, 3>* control,
                                                    const EquilibriumCriteria& c) const {
  EquilibriumState e = equilibrium_ratios(*engine_);
  if (control) {
    const dem::BoxState b = measure();
    for (int a = 0; a < 3; ++a)
      if ((*control)[a].mode == AxisMode::Stress)
        e.stress_error = std::max(e.stress_error,
                                  std::fabs(-b.wall_stress[a] - (*control)[a].target) / (*control)[a].target);
  }
  e.met = equilibrium_met(e, c);
  return e;
}

template <class ExecSpace>
Vec3d LabSession<ExecSpace>::lengths() const {
  Vec3d l;
  for (int a = 0; a < 3; ++a)
    l[a] = engine_->wall_position(box_.hi[a])[a] - engine_->wall_position(box_.lo[a])[a];
  return l;
}

template <class ExecSpace>
void LabSession<ExecSpace>::set_gain_factor(double alpha) {
  require(alpha > 0 && alpha < 1, "lab servo: gain factor must lie in (0, 1), got ", alpha);
  alpha_ = alpha;
}

template <class ExecSpace>
void LabSession<ExecSpace>::init() {
  const dem::DemSetup& s = engine_->setup();
  box_ = dem::find_wall_box(s, 0);
  require(s.materials.size() >= 1, "lab session: the setup has no material");
  mu_material_ = s.materials[kLabGrainMaterial].mu;
  if (!s.materials[kLabGrainMaterial].friction) mu_material_ = 0.0;
  const ServoSettings w = wall_servo_settings(s, morph_, box_);
  rho_ = w.density;
  kn_ = w.kn;
  zeta_ = w.damping_ratio;
  d_ = w.diameter;
  m_mean_ = w.grain_mass;
  grain_volume_ = total_grain_volume(s, morph_);
  ref_length_ = measure().length;
}

template <class ExecSpace>
void LabSession<ExecSpace>::mark_cursor(std::map<std::string, double> c) {
  c["kind"] = stage_kind_;
  c["s0"] = static_cast<double>(stage_s0_);
  c["time0"] = stage_time0_;
  c["wall0"] =
      stage_wall0_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_t0_).count();
  c["max_inertial"] = max_inertial_;
  c["last_inertial"] = last_inertial_;
  c["ref_x"] = ref_length_[0], c["ref_y"] = ref_length_[1], c["ref_z"] = ref_length_[2];
  c["int_x"] = integral_[0], c["int_y"] = integral_[1], c["int_z"] = integral_[2];
  c["lastbox_x"] = last_box_.wall_stress[0], c["lastbox_y"] = last_box_.wall_stress[1];
  c["lastbox_z"] = last_box_.wall_stress[2];
  c["mu_material"] = mu_material_;
  cursor_ = std::move(c);
}

template <class ExecSpace>
void LabSession<ExecSpace>::emit(const LabSample& s) const {
  if (observer_) observer_(s);
}

template <class ExecSpace>
std::string LabSession<ExecSpace>::kpa(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x / 1e3);
  return b;
}

template <class ExecSpace>
std::string LabSession<ExecSpace>::extra(const LabSample& s) const {
  char b[200];
  std::snprintf(b, sizeof b, "eps_z=%.4f eps_v=%.4f p=%skPa q=%skPa I=%.2g", s.strain[2],
                s.strain[0] + s.strain[1] + s.strain[2], kpa(s.p).c_str(), kpa(s.q).c_str(),
                s.inertial_number);
  return b;
}

template <class ExecSpace>
void LabSession<ExecSpace>::reset_to(const dem::DemEngineState& state) {
  *engine_ = Engine(morph_, state);
  integral_ = {0, 0, 0};
}

}  // namespace lab
}  // namespace grainlab
