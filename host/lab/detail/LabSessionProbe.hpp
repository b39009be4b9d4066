/// \file LabSessionProbe.hpp
/// \brief LabSession members (host/lab/LabSession.hpp): stress probes (a straight stress path
///        and its optional unloading) and holds of the wall stresses or positions.
///        Included only by host/lab/LabSession.cpp, which instantiates LabSession once per
///        enabled backend.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>

#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
#include "host/common/Progress.hpp"
#include "host/lab/LabSession.hpp"
#include "host/lab/detail/LabCursor.hpp"

namespace grainlab {
namespace lab {

template <class ExecSpace>
bool LabSession<ExecSpace>::probe_leg(const Vec3d& from, const Vec3d& to, const ProbeStage& s,
                                      EquilibriumState& e, std::map<std::string, double> locals) {
  double floor = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) floor = std::min({floor, -from[a], -to[a]});
  const ServoSettings st = settings(s.inertial_number, floor);
  // Ramp rate: the stress rate an upper-bound modulus (wall springs) gives at half the
  // strain-rate cap; the servo's cap limits the actual path speed.
  double dist = 0.0;
  for (int a = 0; a < 3; ++a) dist += (to[a] - from[a]) * (to[a] - from[a]);
  dist = std::sqrt(dist);
  std::array<AxisControl, 3> c;
  const auto targets = [&](double f) {
    for (int a = 0; a < 3; ++a) c[a] = {AxisMode::Stress, -(from[a] + f * (to[a] - from[a]))};
  };
  // A resumed leg continues its ramp at the fraction f of its cursor, or its hold.
  const bool resumed = resuming();
  double f = resumed ? resume_.at("f") : 0.0;
  const bool in_ramp = !resumed || resume_.at("ramp") != 0.0;
  int64_t k = resumed ? static_cast<int64_t>(resume_.at("ramp_k")) : 0;
  if (resumed && in_ramp) resume_.clear();
  while (in_ramp && f < 1.0) {
    const WallLoads loads = engine_->wall_loads();
    const dem::BoxState b = measure(loads);
    Vec3d n, ng;
    wall_contacts(loads, n, ng);
    double modulus = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a)
      modulus = std::min(modulus, kn_ * std::max(n[a], 1.0) * b.length[a] / b.area[a]);
    const double cap = inertial_rate_cap(st, dem::mean_pressure(b.wall_stress));
    f = std::min(1.0, f + 0.5 * modulus * cap * engine_->dt() / dist);
    targets(f);
    servo_step(c, st, 0.0);
    if (++k % s.equilibrium.check_every == 0 && f < 1.0) {  // the ramp is sampled like the hold
      const LabSample smp = sample();
      std::map<std::string, double> m = locals;
      m["ramp"] = 1.0;
      m["f"] = f;
      m["ramp_k"] = static_cast<double>(k);
      mark_cursor(std::move(m));
      emit(smp);
    }
  }
  targets(1.0);
  locals["ramp"] = 0.0;
  locals["f"] = 1.0;
  locals["ramp_k"] = static_cast<double>(k);
  return hold_to_equilibrium(c, st, s.equilibrium, e, &locals);
}

template <class ExecSpace>
StageReport LabSession<ExecSpace>::run_probe(const ProbeStage& s) {
  StageReport r;
  gravity_off();
  // Cursor: the leg (0 loading, 1 unloading), the start stress, and for the unloading leg
  // the loaded sample and the loading leg's equilibrium.
  const bool resumed = resuming();
  const int leg = resumed ? static_cast<int>(resume_.at("leg")) : 0;
  Vec3d s0 = measure().wall_stress;
  if (resumed) s0 = {resume_.at("s0_x"), resume_.at("s0_y"), resume_.at("s0_z")};
  const double n = std::sqrt(s.direction[0] * s.direction[0] + s.direction[1] * s.direction[1] +
                             s.direction[2] * s.direction[2]);
  Vec3d s1;
  for (int a = 0; a < 3; ++a) {
    s1[a] = s0[a] + s.magnitude * s.direction[a] / n;
    require(s1[a] < 0 && s0[a] < 0, "lab stage '", stage_name_, "' (probe): magnitude = ", s.magnitude,
            " Pa along this direction leaves the compressive range on axis ", "xyz"[a], " (start stress ",
            s0[a], " Pa, end ", s1[a], " Pa); allowed: every wall stress stays compressive");
  }
  std::map<std::string, double> locals{{"leg", 0.0}, {"s0_x", s0[0]}, {"s0_y", s0[1]}, {"s0_z", s0[2]}};
  EquilibriumState e;
  LabSample loaded;
  if (leg == 0) {
    probe_leg(s0, s1, s, e, locals);
    loaded = sample();
  } else {
    loaded = detail::get_sample(resume_, "loaded", stage_name_);
    e = detail::get_equilibrium(resume_, "loaded_eq");
  }
  bool met = e.met;
  r.milestones.push_back(loaded);
  std::string text =
      cat("probe of ", s.magnitude, " Pa: stress increment (", loaded.wall_stress[0] - s0[0], ", ",
          loaded.wall_stress[1] - s0[1], ", ", loaded.wall_stress[2] - s0[2], ") Pa (target (", s1[0] - s0[0],
          ", ", s1[1] - s0[1], ", ", s1[2] - s0[2], ")), strain (", loaded.strain[0], ", ", loaded.strain[1],
          ", ", loaded.strain[2], ") ", equilibrium_summary(e, s.equilibrium));
  if (s.unload) {
    locals["leg"] = 1.0;
    detail::put_sample(locals, "loaded", loaded);
    detail::put_equilibrium(locals, "loaded_eq", e);
    met = probe_leg(s1, s0, s, e, locals) && met;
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

template <class ExecSpace>
StageReport LabSession<ExecSpace>::run_hold(const HoldStage& s) {
  StageReport r;
  gravity_off();
  // Cursor: the step k reached, the largest deviation so far and the held targets.
  const bool resumed = resuming();
  const dem::BoxState b = measure();
  std::array<AxisControl, 3> c;
  Vec3d target;
  double floor = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    target[a] = resumed ? resume_.at(std::string("target_") + "xyz"[a])
                        : (s.pressure > 0 ? s.pressure : -b.wall_stress[a]);
    c[a] = s.stress_control ? AxisControl{AxisMode::Stress, target[a]} : AxisControl{AxisMode::StrainRate, 0.0};
    floor = std::min(floor, std::max(target[a], 1.0));
  }
  const ServoSettings st = settings(1e-3, floor);
  const int64_t n =
      checked_count(std::ceil(s.time / engine_->dt()), kMaxSteps, cat("lab stage '", stage_name_, "': steps"),
                    "the most steps a stage may take");
  Progress prog("lab " + stage_name_, n);
  double worst = resumed ? resume_.at("worst") : 0.0;
  const int64_t k0 = resumed ? static_cast<int64_t>(resume_.at("k")) : 0;
  resume_.clear();
  for (int64_t k = k0; k < n; ++k) {
    servo_step(c, st, 0.0);
    if (s.stress_control)  // the stresses the servo saw before this step
      for (int a = 0; a < 3; ++a)
        worst = std::max(worst, std::fabs(-last_box_.wall_stress[a] - c[a].target) / c[a].target);
    if ((k + 1) % 200 == 0) {
      const LabSample smp = sample();
      mark_cursor({{"k", static_cast<double>(k + 1)},
                   {"worst", worst},
                   {"target_x", target[0]},
                   {"target_y", target[1]},
                   {"target_z", target[2]}});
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

}  // namespace lab
}  // namespace grainlab
