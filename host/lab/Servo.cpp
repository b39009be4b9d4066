/// \file Servo.cpp
/// \brief Servo law (see Servo.hpp).
#include "host/lab/Servo.hpp"

#include <algorithm>
#include <cmath>

#include "host/lab/Preparation.hpp"

namespace grainlab {
namespace lab {

ServoSettings wall_servo_settings(const dem::DemSetup& setup, const std::vector<morphology::LevelSetGrain>& m,
                                  const dem::WallBox& box) {
  ServoSettings st;
  std::vector<double> mass;
  int material = -1;
  for (const dem::DemGrain& g : setup.grains)
    if (g.specimen == box.specimen) {
      if (material < 0) material = g.material;
      mass.push_back(setup.materials[g.material].density * m[g.morphology].volume);
    }
  if (material < 0) return st;
  const dem::DemMaterial& gm = setup.materials[material];
  st.density = gm.density;
  st.kn = gm.kn;
  const double lne = std::log(std::min(gm.restitution, setup.materials[setup.walls[box.lo[0]].material].restitution));
  st.damping_ratio = -lne / std::sqrt(M_PI * M_PI + lne * lne);
  st.diameter = mean_grain_diameter(setup, m, box.specimen);
  st.grain_mass = 0.0;
  for (double x : mass) st.grain_mass += x / mass.size();
  return st;
}

double inertial_rate_cap(const ServoSettings& s, double p) {
  const double pf = std::max(p, s.pressure_floor);
  return s.inertial_number / (s.diameter * std::sqrt(s.density / pf));
}

double inertial_number(double rate, double d, double rho, double p) {
  return std::fabs(rate) * d * std::sqrt(rho / std::max(p, 1e-12));
}

double servo_response_time(const ServoSettings& s, double length, double dt) {
  const double tc = 3.14159265358979323846 * std::sqrt(s.grain_mass / s.kn);
  return std::max(dt, length / s.diameter * tc);
}

ServoCommand servo_command(const std::array<AxisControl, 3>& c, const ServoSettings& s,
                           const ServoInput& in) {
  ServoCommand out;
  const double p = dem::mean_pressure(in.box.wall_stress);
  out.rate_cap = inertial_rate_cap(s, p);
  int n_cv = 0;
  for (int a = 0; a < 3; ++a) {
    switch (c[a].mode) {
      case AxisMode::StrainRate:
        out.strain_rate[a] = c[a].target;
        break;
      case AxisMode::ConstantVolume:
        ++n_cv;
        break;
      case AxisMode::Stress: {
        const double P = -in.box.wall_stress[a];
        const double K = s.kn * std::max(in.wall_nodes[a], 1.0);
        const double C =
            2.0 * s.damping_ratio * std::sqrt(s.grain_mass * K * std::max(in.wall_grains[a], 1.0));
        const double v_p = s.gain_factor * (c[a].target - P) * in.box.area[a] / (K * in.dt + C);
        const double tau = servo_response_time(s, in.box.length[a], in.dt);
        const double v_cap = 0.5 * out.rate_cap * in.box.length[a];
        double v_i = std::max(-v_cap, std::min(v_cap, in.integral[a] + v_p * in.dt / tau));
        // Conditional integration (anti-windup): while the command is at the cap, an
        // increment that pushes further into the cap is not integrated, so the integral
        // does not carry the wall past the target once the error changes sign.
        const bool at_cap = std::fabs(2.0 * (v_p + v_i) / in.box.length[a]) > out.rate_cap;
        if (at_cap && (v_i - in.integral[a]) * (v_p + v_i) > 0) v_i = in.integral[a];
        out.integral[a] = v_i;
        double rate = -2.0 * (v_p + v_i) / in.box.length[a];
        if (std::fabs(rate) > out.rate_cap) {
          rate = std::copysign(out.rate_cap, rate);
          out.capped = true;
        }
        out.strain_rate[a] = rate;
        break;
      }
    }
  }
  if (n_cv > 0) {
    // Volume after the step: prod L_a (1 + eps_a dt); solve for the common factor of the
    // constant-volume axes.
    double v_next = 1.0;
    for (int a = 0; a < 3; ++a)
      v_next *=
          in.box.length[a] * (c[a].mode == AxisMode::ConstantVolume ? 1.0 : 1.0 + out.strain_rate[a] * in.dt);
    const double f = std::pow(in.reference_volume / v_next, 1.0 / n_cv);
    for (int a = 0; a < 3; ++a)
      if (c[a].mode == AxisMode::ConstantVolume) out.strain_rate[a] = (f - 1.0) / in.dt;
  }
  return out;
}

}  // namespace lab
}  // namespace grainlab
