/// \file PeriodicServo.cpp
/// \brief Mixed control of the velocity gradient of a periodic cell.
#include "host/dem/PeriodicServo.hpp"

#include <algorithm>
#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dem {

CellControl cell_control_rates(const Mat3d& L) {
  CellControl c;
  for (int k = 0; k < 9; ++k) c[k] = {CellControlMode::StrainRate, L[k]};
  return c;
}

namespace {
/// Shear stresses servoed to zero through the upper off-diagonal rates (xy, xz, yz); the
/// lower ones stay prescribed at 0, so the cell does not spin.
void free_of_shear_stress(CellControl& c) {
  c[1] = {CellControlMode::Stress, 0.0};
  c[2] = {CellControlMode::Stress, 0.0};
  c[5] = {CellControlMode::Stress, 0.0};
}
}  // namespace

CellControl cell_control_isotropic(double pressure) {
  CellControl c = cell_control_rates(Mat3d{});
  for (int d = 0; d < 3; ++d) c[4 * d] = {CellControlMode::Stress, -pressure};
  free_of_shear_stress(c);
  return c;
}

CellControl cell_control_triaxial(double axial_rate, double lateral_pressure) {
  CellControl c = cell_control_rates(Mat3d{});
  c[0] = {CellControlMode::Stress, -lateral_pressure};
  c[4] = {CellControlMode::Stress, -lateral_pressure};
  c[8] = {CellControlMode::StrainRate, axial_rate};
  free_of_shear_stress(c);
  return c;
}

CellControl cell_control_simple_shear(double shear_rate, double normal_pressure) {
  CellControl c = cell_control_rates(Mat3d{});
  c[1] = {CellControlMode::StrainRate, shear_rate};
  c[4] = {CellControlMode::Stress, -normal_pressure};
  return c;
}

double periodic_rate_cap(const PeriodicServoSettings& s, double pressure) {
  const double p = std::max(pressure, s.pressure_floor);
  return s.inertial_number / (s.diameter * std::sqrt(s.density / p));
}

PeriodicServoCommand periodic_servo_command(const CellControl& control, const PeriodicServoSettings& settings,
                                            const PeriodicServoInput& in) {
  require(settings.gain_factor > 0.0 && settings.gain_factor < 1.0,
          "periodic servo: gain_factor must be in (0, 1), got ", settings.gain_factor);
  require(settings.inertial_number > 0.0, "periodic servo: inertial_number must be > 0, got ",
          settings.inertial_number);
  require(settings.diameter > 0.0 && settings.density > 0.0 && settings.pressure_floor > 0.0,
          "periodic servo: diameter, density and pressure_floor must be > 0");
  require(in.dt > 0.0, "periodic servo: dt must be > 0, got ", in.dt);
  PeriodicServoCommand cmd;
  const double p = -(in.stress[0] + in.stress[4] + in.stress[8]) / 3.0;
  cmd.rate_cap = periodic_rate_cap(settings, p);
  const double cap = cmd.rate_cap;
  // Prescribed components, scaled together to the cap.
  double largest = 0.0;
  for (int q = 0; q < 9; ++q)
    if (control[q].mode == CellControlMode::StrainRate) {
      require(std::isfinite(control[q].target), "periodic servo: prescribed L component ", q / 3, q % 3,
              " is not finite");
      largest = std::max(largest, std::fabs(control[q].target));
    }
  const double scale = (settings.cap_prescribed && largest > cap) ? cap / largest : 1.0;
  if (scale < 1.0) cmd.capped = true;
  for (int q = 0; q < 9; ++q)
    if (control[q].mode == CellControlMode::StrainRate) cmd.rate[q] = scale * control[q].target;
  // Servoed components.
  for (int q = 0; q < 9; ++q) {
    if (control[q].mode != CellControlMode::Stress) continue;
    require(std::isfinite(control[q].target), "periodic servo: target stress of component ", q / 3, q % 3,
            " is not finite");
    const int i = q / 3, j = q % 3;
    double e_sum = 0.0, g_sum = 0.0;
    for (int r = 0; r < 9; ++r) {
      if (control[r].mode != CellControlMode::Stress) continue;
      const int idx = 27 * i + 9 * j + 3 * (r / 3) + r % 3;
      e_sum += std::fabs(in.stiffness.modulus[idx]);
      g_sum += std::fabs(in.stiffness.viscosity[idx]);
    }
    // Symmetric targets act on the symmetric stress: sigma_ij and sigma_ji are the same
    // component, so an off-diagonal pair both servoed share the response.
    const double err = control[q].target - 0.5 * (in.stress[q] + in.stress[3 * j + i]);
    const double denom = e_sum * in.dt + g_sum;
    double L = denom > 0.0 ? settings.gain_factor * err / denom : (err > 0 ? cap : (err < 0 ? -cap : 0.0));
    if (std::fabs(L) > cap) {
      L = L > 0 ? cap : -cap;
      cmd.capped = true;
    }
    cmd.rate[q] = L;
  }
  return cmd;
}

}  // namespace dem
}  // namespace grainlab
