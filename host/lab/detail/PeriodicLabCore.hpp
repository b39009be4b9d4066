/// \file PeriodicLabCore.hpp
/// \brief PeriodicLab members (host/lab/PeriodicLab.hpp): construction, samples, one
///        controlled step with its stress work, the homogenized state and the affine stiffness.
///        Included only by host/lab/PeriodicLab.cpp, which instantiates it once per enabled
///        backend.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "host/common/Error.hpp"
#include "host/dem/CellResponse.hpp"
#include "host/lab/PeriodicLab.hpp"

namespace grainlab {
namespace lab {

template <class ExecSpace>
PeriodicLab<ExecSpace>::PeriodicLab(Engine& engine, const PeriodicLabSettings& settings)
    : engine_(engine), settings_(settings), homog_(engine, homog::regions_periodic_cells(engine)) {
  const int s = settings.specimen;
  require(s >= 0 && s < engine.n_specimens(), "PeriodicLab: specimen ", s, " out of range (",
          engine.n_specimens(), ")");
  require(engine.cell(s).periodic, "PeriodicLab: specimen ", s, " is not periodic");
  require(settings.stiffness_interval >= 1, "PeriodicLab: stiffness_interval must be >= 1, got ",
          settings.stiffness_interval);
  require(settings.observe_every >= 1, "PeriodicLab: observe_every must be >= 1, got ",
          settings.observe_every);
  set_reference_cell();
  measure();
  update_stiffness();
  energy0_ = engine.energies()[s];
}

template <class ExecSpace>
void PeriodicLab<ExecSpace>::set_reference_cell() {
  const PeriodicCell& c = engine_.cell(settings_.specimen);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) h0_[3 * r + k] = c.h[r][k];
}

template <class ExecSpace>
void PeriodicLab<ExecSpace>::reload_contact_laws() {
  measure();
  update_stiffness();
}

template <class ExecSpace>
PeriodicSample PeriodicLab<ExecSpace>::sample() const {
  PeriodicSample p = light_sample();
  p.energy = engine_.energies()[settings_.specimen];
  const auto change = [](const dem::DemEnergyReport& a, const dem::DemEnergyReport& b) {
    return (b.elastic - a.elastic) + (b.kinetic() - a.kinetic()) + (b.friction - a.friction) +
           (b.contact_damping - a.contact_damping) + (b.global_damping - a.global_damping);
  };
  p.work_residual = work_ - change(energy0_, p.energy);
  return p;
}

template <class ExecSpace>
double PeriodicLab<ExecSpace>::inertial_number(const dem::Mat3d& L, double pressure) const {
  double m = 0;
  for (double x : L) m = std::max(m, std::fabs(x));
  return m * settings_.servo.diameter * std::sqrt(settings_.servo.density / std::max(pressure, 1e-12));
}

template <class ExecSpace>
dem::PeriodicServoCommand PeriodicLab<ExecSpace>::step(const dem::CellControl& control) {
  const int s = settings_.specimen;
  if (since_stiffness_ >= settings_.stiffness_interval) update_stiffness();
  dem::PeriodicServoInput in;
  in.stress = to_mat(homog::symmetric_part(state_.stress));
  in.stiffness = stiff_;
  in.dt = engine_.dt();
  const dem::PeriodicServoCommand cmd = dem::periodic_servo_command(control, settings_.servo, in);
  engine_.set_cell_velocity_gradient(s, cmd.rate);
  const double p0 = stress_power(cmd.rate);
  engine_.step();
  measure();
  work_ += 0.5 * engine_.dt() * (p0 + stress_power(cmd.rate));
  ++since_stiffness_;
  return cmd;
}

template <class ExecSpace>
std::string PeriodicLab<ExecSpace>::fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

template <class ExecSpace>
std::string PeriodicLab<ExecSpace>::status_line(const PeriodicSample& p) const {
  char b[160];
  std::snprintf(b, sizeof b, "p=%.4g q=%.4g e=%.4f eps_v=%.3g I=%.2g", p.pressure, p.deviatoric, p.void_ratio,
                p.strain[0] + p.strain[4] + p.strain[8], p.inertial_number);
  return b;
}

template <class ExecSpace>
PeriodicSample PeriodicLab<ExecSpace>::light_sample() const {
  PeriodicSample p;
  const PeriodicCell& c = engine_.cell(settings_.specimen);
  p.step = engine_.steps();
  p.time = engine_.time();
  p.strain = dem::cell_strain(c, h0_);
  p.deformation = dem::cell_deformation_gradient(c, h0_);
  p.stress = state_.stress;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) p.rate[3 * r + k] = c.L[r][k];
  p.pressure = state_.pressure;
  p.deviatoric = state_.deviatoric;
  p.void_ratio = state_.void_ratio;
  p.volume = state_.volume;
  p.coordination = state_.coordination;
  p.inertial_number = inertial_number(p.rate, p.pressure);
  p.stress_work = work_;
  return p;
}

template <class ExecSpace>
double PeriodicLab<ExecSpace>::stress_power(const dem::Mat3d& L) const {
  double s = 0;
  for (int q = 0; q < 9; ++q) s += state_.stress[q] * L[q];
  return state_.volume * s;
}

template <class ExecSpace>
void PeriodicLab<ExecSpace>::measure() {
  const auto geo = homog::periodic_cell_geometry(engine_, settings_.specimen);
  homog_.set_region_geometry(settings_.specimen, geo.first, geo.second);
  state_ = homog_.compute(engine_)[settings_.specimen];
}

template <class ExecSpace>
void PeriodicLab<ExecSpace>::update_stiffness() {
  stiff_ = dem::cell_response(engine_, true)[settings_.specimen].stiffness;
  since_stiffness_ = 0;
}

}  // namespace lab
}  // namespace grainlab
