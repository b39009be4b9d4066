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
#include <string>

#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
#include "host/common/Progress.hpp"
#include "host/lab/LabSession.hpp"

namespace grainlab {
namespace lab {

template <class ExecSpace>
bool LabSession<ExecSpace>::probe_leg(const Vec3d& from, const Vec3d& to, const ProbeStage& s,
                                      EquilibriumState& e) {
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
    const dem::BoxState b = measure(loads);
    Vec3d n, ng;
    wall_contacts(loads, n, ng);
    double modulus = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a)
      modulus = std::min(modulus, kn_ * std::max(n[a], 1.0) * b.length[a] / b.area[a]);
    const double cap = inertial_rate_cap(st, dem::mean_pressure(b.wall_stress));
    f = std::min(1.0, f + 0.5 * modulus * cap * engine_->dt() / dist);
    for (int a = 0; a < 3; ++a) c[a] = {AxisMode::Stress, -(from[a] + f * (to[a] - from[a]))};
    servo_step(c, st, 0.0);
  }
  return hold_to_equilibrium(c, st, s.equilibrium, e);
}

template <class ExecSpace>
StageReport LabSession<ExecSpace>::run_probe(const ProbeStage& s) {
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
          loaded.wall_stress[1] - s0[1], ", ", loaded.wall_stress[2] - s0[2], ") Pa (target (", s1[0] - s0[0],
          ", ", s1[1] - s0[1], ", ", s1[2] - s0[2], ")), strain (", loaded.strain[0], ", ", loaded.strain[1],
          ", ", loaded.strain[2], ") ", equilibrium_summary(e, s.equilibrium));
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

template <class ExecSpace>
StageReport LabSession<ExecSpace>::run_hold(const HoldStage& s) {
  StageReport r;
  gravity_off();
  const dem::BoxState b = measure();
  std::array<AxisControl, 3> c;
  double floor = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double target = s.pressure > 0 ? s.pressure : -b.wall_stress[a];
    c[a] = s.stress_control ? AxisControl{AxisMode::Stress, target} : AxisControl{AxisMode::StrainRate, 0.0};
    floor = std::min(floor, std::max(target, 1.0));
  }
  const ServoSettings st = settings(1e-3, floor);
  const int64_t n =
      checked_count(std::ceil(s.time / engine_->dt()), kMaxSteps, cat("lab stage '", stage_name_, "': steps"),
                    "the most steps a stage may take");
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

}  // namespace lab
}  // namespace grainlab
