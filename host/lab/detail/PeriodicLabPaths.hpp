/// \file PeriodicLabPaths.hpp
/// \brief PeriodicLab members (host/lab/PeriodicLab.hpp): the loading paths (run to a stop
///        criterion, hold, isotropic, simple shear cycle, triaxial) and
///        consolidate_periodic_specimen.
///        Included only by host/lab/PeriodicLab.cpp, which instantiates it once per enabled
///        backend.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

#include "host/common/Error.hpp"
#include "host/common/Progress.hpp"
#include "host/lab/PeriodicLab.hpp"

namespace grainlab {
namespace lab {

template <class ExecSpace>
PeriodicPathResult PeriodicLab<ExecSpace>::run(const dem::CellControl& control, int64_t max_steps,
                                               const std::function<bool(const PeriodicSample&)>& stop,
                                               const std::string& label, const PeriodicObserver& observer) {
  require(max_steps >= 0, "PeriodicLab::run: max_steps must be >= 0, got ", max_steps);
  PeriodicPathResult res;
  Progress progress(label, max_steps);
  if (observer) observer(sample());
  for (int64_t k = 0; k < max_steps; ++k) {
    step(control);
    ++res.steps;
    const PeriodicSample quick = light_sample();
    res.max_inertial_number = std::max(res.max_inertial_number, quick.inertial_number);
    if (observer && res.steps % settings_.observe_every == 0) observer(sample());
    if (settings_.progress) progress.update(res.steps, engine_.time(), status_line(quick));
    if (stop && stop(quick)) {
      res.reached = true;
      break;
    }
  }
  res.last = sample();
  if (observer && res.steps % settings_.observe_every != 0) observer(res.last);
  if (settings_.progress) progress.finish(status_line(res.last));
  return res;
}

template <class ExecSpace>
PeriodicPathResult PeriodicLab<ExecSpace>::hold(const dem::CellControl& control, int64_t max_steps,
                                                const std::string& label, const PeriodicObserver& observer) {
  double scale = 0;
  for (const auto& c : control)
    if (c.mode == dem::CellControlMode::Stress) scale = std::max(scale, std::fabs(c.target));
  int inside = 0;
  const auto stop = [&](const PeriodicSample& p) {
    const homog::Sym6 sym = homog::symmetric_part(p.stress);
    const dem::Mat3d m = to_mat(sym);
    bool ok = true;
    for (int q = 0; q < 9; ++q)
      if (control[q].mode == dem::CellControlMode::Stress)
        ok = ok && std::fabs(m[q] - control[q].target) <= settings_.stress_tolerance * scale;
    inside = ok ? inside + 1 : 0;
    return inside >= settings_.settle_steps;
  };
  return run(control, max_steps, stop, label, observer);
}

template <class ExecSpace>
PeriodicPathResult PeriodicLab<ExecSpace>::isotropic(double pressure, int64_t max_steps,
                                                     const PeriodicObserver& observer) {
  require(pressure > 0 && std::isfinite(pressure), "PeriodicLab::isotropic: pressure must be > 0, got ",
          pressure);
  return hold(dem::cell_control_isotropic(pressure), max_steps, "isotropic p=" + fmt(pressure), observer);
}

template <class ExecSpace>
PeriodicPathResult PeriodicLab<ExecSpace>::simple_shear_cycle(double gamma_max, double normal_pressure,
                                                              double rate, int64_t max_steps,
                                                              const PeriodicObserver& observer) {
  require(gamma_max > 0 && std::isfinite(gamma_max),
          "PeriodicLab::simple_shear_cycle: gamma_max must be > 0");
  require(normal_pressure > 0, "PeriodicLab::simple_shear_cycle: normal_pressure must be > 0");
  require(rate > 0 || settings_.servo.cap_prescribed,
          "PeriodicLab::simple_shear_cycle: rate <= 0 (run at the cap) needs servo.cap_prescribed");
  const double g0 = dem::cell_deformation_gradient(engine_.cell(settings_.specimen), h0_)[1];
  const double r = rate > 0 ? rate : 1e300;  // scaled down to the cap by the servo
  const auto forward = run(
      dem::cell_control_simple_shear(r, normal_pressure), max_steps,
      [&](const PeriodicSample& p) { return p.deformation[1] - g0 >= gamma_max; },
      "simple shear to " + fmt(gamma_max), observer);
  PeriodicPathResult back = run(
      dem::cell_control_simple_shear(-r, normal_pressure), max_steps,
      [&](const PeriodicSample& p) { return p.deformation[1] - g0 <= 0.0; }, "simple shear back", observer);
  back.reached = back.reached && forward.reached;
  back.max_inertial_number = std::max(back.max_inertial_number, forward.max_inertial_number);
  back.steps += forward.steps;
  return back;
}

template <class ExecSpace>
PeriodicPathResult PeriodicLab<ExecSpace>::triaxial(double lateral_pressure, double axial_strain, double rate,
                                                    int64_t max_steps, const PeriodicObserver& observer) {
  require(lateral_pressure > 0, "PeriodicLab::triaxial: lateral_pressure must be > 0");
  require(axial_strain > 0 && axial_strain < 1, "PeriodicLab::triaxial: axial_strain must be in (0, 1)");
  require(rate > 0 || settings_.servo.cap_prescribed,
          "PeriodicLab::triaxial: rate <= 0 (run at the cap) needs servo.cap_prescribed");
  const double e0 = dem::cell_strain(engine_.cell(settings_.specimen), h0_)[8];
  const double r = rate > 0 ? rate : 1e300;
  return run(
      dem::cell_control_triaxial(-r, lateral_pressure), max_steps,
      [&](const PeriodicSample& p) { return e0 - p.strain[8] >= axial_strain; },
      "triaxial to " + fmt(axial_strain), observer);
}

template <class ExecSpace>
PeriodicPathResult consolidate_periodic_specimen(dem::DemEngine<ExecSpace>& engine,
                                                 const PeriodicLabSettings& settings, double pressure,
                                                 double preparation_inertial_number, int64_t max_steps,
                                                 const PeriodicObserver& observer) {
  require(preparation_inertial_number > 0,
          "consolidate_periodic_specimen: preparation_inertial_number must be > 0");
  PeriodicLabSettings fast = settings;
  fast.servo.inertial_number = preparation_inertial_number;
  fast.servo.pressure_floor = std::max(settings.servo.pressure_floor, pressure);
  PeriodicLab<ExecSpace> lab(engine, fast);
  const PeriodicPathResult first = lab.isotropic(pressure, max_steps, observer);
  lab.settings().servo = settings.servo;
  PeriodicPathResult second = lab.isotropic(pressure, max_steps, observer);
  second.steps += first.steps;
  second.max_inertial_number = std::max(second.max_inertial_number, first.max_inertial_number);
  return second;
}

}  // namespace lab
}  // namespace grainlab
