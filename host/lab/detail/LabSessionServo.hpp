/// \file LabSessionServo.hpp
/// \brief LabSession members (host/lab/LabSession.hpp): servo control of the six walls (one
///        servo-controlled step, wall rates and measures) and the hold to equilibrium.
///        Included only by host/lab/LabSession.cpp, which instantiates LabSession once per
///        enabled backend.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "host/common/Limits.hpp"
#include "host/common/Progress.hpp"
#include "host/lab/BoxControl.hpp"
#include "host/lab/LabSession.hpp"

namespace grainlab {
namespace lab {

template <class ExecSpace>
ServoSettings LabSession<ExecSpace>::settings(double inertial, double floor) const {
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

template <class ExecSpace>
dem::BoxState LabSession<ExecSpace>::measure(const WallLoads& loads) const {
  return measure_boxes(*engine_, {box_}, loads)[0];
}

template <class ExecSpace>
void LabSession<ExecSpace>::wall_contacts(const WallLoads& loads, Vec3d& nodes, Vec3d& grains) const {
  box_wall_contacts(box_, loads, nodes, grains);
}

template <class ExecSpace>
void LabSession<ExecSpace>::set_wall_rates(const Vec3d& rate, const Vec3d& length) {
  set_box_wall_rates(*engine_, box_, rate, length);
}

template <class ExecSpace>
void LabSession<ExecSpace>::stop_walls() {
  for (int w = 0; w < engine_->n_walls(); ++w) engine_->set_wall_velocity(w, {0, 0, 0});
}

template <class ExecSpace>
ServoCommand LabSession<ExecSpace>::servo_step(const std::array<AxisControl, 3>& c, const ServoSettings& st,
                                               double ref_volume) {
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
  const double p = std::max(dem::mean_pressure(in.box.wall_stress), st.pressure_floor);
  double rmax = 0.0;
  for (int a = 0; a < 3; ++a) rmax = std::max(rmax, std::fabs(cmd.strain_rate[a]));
  last_inertial_ = inertial_number(rmax, d_, rho_, p);
  max_inertial_ = std::max(max_inertial_, last_inertial_);
  engine_->step();
  return cmd;
}

template <class ExecSpace>
void LabSession<ExecSpace>::gravity_off() {
  engine_->set_gravity(0, {0, 0, 0});
  engine_->set_global_damping(0, 0.0);
}

template <class ExecSpace>
void LabSession<ExecSpace>::stage_friction(double f) {
  if (f >= 0) engine_->set_material_friction(kLabGrainMaterial, f);
}

template <class ExecSpace>
void LabSession<ExecSpace>::restore_friction() {
  if (engine_->setup().materials[kLabGrainMaterial].mu != mu_material_ ||
      engine_->setup().materials[kLabGrainMaterial].friction != (mu_material_ > 0))
    engine_->set_material_friction(kLabGrainMaterial, mu_material_);
}

template <class ExecSpace>
bool LabSession<ExecSpace>::hold_to_equilibrium(const std::array<AxisControl, 3>& c, const ServoSettings& st,
                                                const EquilibriumCriteria& crit, EquilibriumState& last,
                                                const std::map<std::string, double>* locals) {
  // A resumed hold continues after the sample its cursor was marked at: that sample was
  // recorded, so only its end test is repeated (a pure function of the restored state).
  const bool resumable = locals != nullptr;
  bool resumed = resumable && resuming();
  const double t_end = resumed ? resume_.at("t_end") : engine_->time() + crit.max_time;
  Progress prog("lab " + stage_name_, checked_count(crit.max_time / engine_->dt(), kMaxSteps,
                                                    cat("lab stage '", stage_name_, "': steps"),
                                                    "the most steps a stage may take"));
  const int64_t s0 = resumed ? static_cast<int64_t>(resume_.at("hold_s0")) : engine_->steps();
  if (resumed) resume_.clear();
  for (;;) {
    if (!resumed)
      for (int k = 0; k < crit.check_every; ++k) servo_step(c, st, 0.0);
    last = equilibrium(&c, crit);
    if (!resumed) {
      const LabSample s = sample();
      if (resumable) {
        std::map<std::string, double> m = *locals;
        m["t_end"] = t_end;
        m["hold_s0"] = static_cast<double>(s0);
        mark_cursor(std::move(m));
      }
      emit(s);
      if (progress_on_) prog.update(engine_->steps() - s0, engine_->time(), extra(s));
    }
    resumed = false;
    if (last.met || engine_->time() >= t_end) break;
  }
  if (progress_on_) prog.finish(extra(sample()));
  return last.met;
}

}  // namespace lab
}  // namespace grainlab
