/// \file LabSessionTriaxial.hpp
/// \brief LabSession members (host/lab/LabSession.hpp): drained and constant-volume triaxial
///        compression with optional unloading.
///        Included only by host/lab/LabSession.cpp, which instantiates LabSession once per
///        enabled backend.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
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
StageReport LabSession<ExecSpace>::run_triaxial(const TriaxialStage& s) {
  StageReport r;
  gravity_off();
  const bool resumed = resuming();
  const std::map<std::string, double> cur = resume_;
  resume_.clear();
  const dem::BoxState b0 = measure();
  const double p_lat = resumed                  ? cur.at("p_lat")
                       : s.lateral_pressure > 0 ? s.lateral_pressure
                                                : -0.5 * (b0.wall_stress[0] + b0.wall_stress[1]);
  require(p_lat > 0, "lab stage '", stage_name_,
          "' (triaxial): the specimen carries no lateral stress to hold; set lateral_pressure > 0 or "
          "consolidate first");
  const double p_start = resumed ? cur.at("p_start") : std::max(dem::mean_pressure(b0.wall_stress), p_lat);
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
  c[2] = {AxisMode::StrainRate, resumed ? cur.at("start_rate") : -axial_rate(p_start)};
  const double start_rate = c[2].target;
  const double v_ref = resumed ? cur.at("v_ref") : b0.volume;
  int64_t every = s.sample_every;
  if (every <= 0)
    every = std::max<int64_t>(
        1, checked_count(1e-4 / (-c[2].target * engine_->dt()), kMaxSteps,
                         cat("lab stage '", stage_name_, "': steps"), "the most steps a stage may take"));
  const int64_t total =
      checked_count(s.axial_strain / (-c[2].target * engine_->dt()), kMaxSteps,
                    cat("lab stage '", stage_name_, "': steps"), "the most steps a stage may take");
  Progress prog("lab " + stage_name_, total);
  const int64_t s0 = resumed ? static_cast<int64_t>(cur.at("tri_s0")) : engine_->steps();
  LabSample peak;
  double peak_ratio = -1.0;
  LabSample loaded;
  int phase = 0;  // 0: loading, 1: unloading
  int64_t k = 0;
  if (resumed) {
    c[2].target = cur.at("axial_target");
    peak_ratio = cur.at("peak_ratio");
    if (peak_ratio >= 0) peak = detail::get_sample(cur, "peak", stage_name_);
    phase = static_cast<int>(cur.at("phase"));
    if (phase == 1) loaded = detail::get_sample(cur, "loaded", stage_name_);
    k = static_cast<int64_t>(cur.at("k"));
  } else {
    last_box_ = b0;
  }
  const auto track = [&](int64_t kk) {
    if (kk % 10 == 0)
      c[2].target = std::copysign(axial_rate(dem::mean_pressure(last_box_.wall_stress)), c[2].target);
    servo_step(c, st, v_ref);
    if ((kk + 1) % every == 0) {
      const LabSample smp = sample();
      if (smp.p > 0 && smp.q / smp.p > peak_ratio && c[2].target < 0) {
        peak_ratio = smp.q / smp.p;
        peak = smp;
      }
      std::map<std::string, double> m{
          {"p_lat", p_lat},           {"p_start", p_start},     {"start_rate", start_rate},
          {"v_ref", v_ref},           {"tri_s0", double(s0)},   {"axial_target", c[2].target},
          {"peak_ratio", peak_ratio}, {"phase", double(phase)}, {"k", double(kk + 1)}};
      if (peak_ratio >= 0) detail::put_sample(m, "peak", peak);
      if (phase == 1) detail::put_sample(m, "loaded", loaded);
      mark_cursor(std::move(m));
      emit(smp);
      if (progress_on_) prog.update(engine_->steps() - s0, engine_->time(), extra(smp));
    }
  };
  if (phase == 0) {
    while (dem::boundary_strain(lengths(), ref_length_)[2] > -s.axial_strain) track(k++);
    loaded = sample();
  }
  std::string unload;
  if (s.unload_to >= 0) {
    if (phase == 0) c[2].target = -c[2].target;
    phase = 1;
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

}  // namespace lab
}  // namespace grainlab
