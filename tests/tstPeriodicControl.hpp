/// \file tstPeriodicControl.hpp
/// \brief Mixed control of a periodic cell (host/dem/PeriodicServo.hpp) and the periodic
///        loading paths (host/lab/PeriodicLab.hpp): the servo law on a hand-made
///        stiffness, an isotropic hold within 1% of the target, simple shear at constant
///        normal stress (sigma_yy within 2%), a periodic triaxial stage, and the
///        thermodynamic check (stress work = stored + dissipated + kinetic energy change,
///        within 2%) over an isotropic loading-unloading cycle and a shear cycle at I <= 1e-3.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/dem/PeriodicServo.hpp"
#include "host/lab/PeriodicLab.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "support/DemTestSupport.hpp"
#include "support/PeriodicCellSupport.hpp"

namespace {

using namespace grainlab;
using Exec = TEST_EXECSPACE;

using test::kDensity;
using test::kPressure;
using test::kRadius;
const std::vector<morphology::LevelSetGrain>& spheres() { return test::periodic_spheres(); }
lab::PeriodicLabSettings lab_settings() { return test::periodic_lab_settings(); }
const dem::DemEngineState& consolidated_state() { return test::consolidated_periodic_cell<Exec>(); }

TEST(TEST_CATEGORY, periodic_servo_law_on_a_hand_made_stiffness) {
  // One servoed component with E = 1e7 Pa, C = 10 Pa s, dt = 1e-6 s: L = alpha e / (E dt + C).
  dem::CellStiffness k;
  k.modulus[0] = 1.0e7;
  k.viscosity[0] = 10.0;
  dem::PeriodicServoSettings s;
  s.diameter = 1e-3;
  s.density = 2500;
  dem::PeriodicServoInput in;
  in.stiffness = k;
  in.dt = 1e-6;
  in.stress = {-0.9999e5, 0, 0, 0, -1e5, 0, 0, 0, -1e5};
  dem::CellControl c = dem::cell_control_rates(dem::Mat3d{});
  c[0] = {dem::CellControlMode::Stress, -1e5};
  const auto cmd = dem::periodic_servo_command(c, s, in);
  const double expect = 0.5 * (-1e5 + 0.9999e5) / (1.0e7 * 1e-6 + 10.0);
  EXPECT_NEAR(cmd.rate[0], expect, 1e-12 * std::fabs(expect));
  EXPECT_FALSE(cmd.capped);
  // Cap: I = 1e-3 at p = 133 333 Pa gives |L| <= 1e-3 / (1e-3 sqrt(2500 / p)).
  in.stress[0] = -2e5;
  const auto big = dem::periodic_servo_command(c, s, in);
  const double p = (2e5 + 1e5 + 1e5) / 3.0;
  EXPECT_NEAR(big.rate_cap, 1e-3 / (1e-3 * std::sqrt(2500.0 / p)), 1e-12);
  EXPECT_NEAR(big.rate[0], big.rate_cap, 1e-12);
  EXPECT_TRUE(big.capped);
  // Prescribed components are scaled down together to the cap, keeping their ratio.
  const auto pre = dem::periodic_servo_command(dem::cell_control_rates({100, 0, 0, 0, -50, 0, 0, 0, 0}), s, in);
  EXPECT_NEAR(pre.rate[0], pre.rate_cap, 1e-12);
  EXPECT_NEAR(pre.rate[4], -0.5 * pre.rate_cap, 1e-12);
  // Bad settings are refused.
  s.gain_factor = 1.5;
  EXPECT_THROW(dem::periodic_servo_command(c, s, in), Error);
}

TEST(TEST_CATEGORY, periodic_servo_holds_isotropic_target) {
  dem::DemEngine<Exec> e(spheres(), consolidated_state());
  lab::PeriodicLab<Exec> lab(e, lab_settings());
  const double target = 0.8 * kPressure;
  const auto reach = lab.isotropic(target, 20000);
  ASSERT_TRUE(reach.reached) << "p = " << reach.last.pressure;
  double worst = 0, imax = 0;
  const auto hold =
      lab.run(dem::cell_control_isotropic(target), 1500, {}, "hold", [&](const lab::PeriodicSample& p) {
        const homog::Sym6 s = homog::symmetric_part(p.stress);
        for (int d = 0; d < 3; ++d) worst = std::max(worst, std::fabs(s[d] + target) / target);
        for (int d = 3; d < 6; ++d) worst = std::max(worst, std::fabs(s[d]) / target);  // shear stresses -> 0
        imax = std::max(imax, p.inertial_number);
      });
  std::printf(
      "isotropic hold at %.3g Pa: %lld steps to reach, worst deviation %.3g%% over %lld steps, I <= %.2g\n",
      target, (long long)reach.steps, 100 * worst, (long long)hold.steps, imax);
  // Issue #5: within 1% of the target over the hold (normal components; the shear
  // components within 1% of the pressure of zero).
  EXPECT_LT(worst, 0.01);
  EXPECT_LE(imax, 1e-3 * 1.01);  // cap from the pressure at the start of each step
}

TEST(TEST_CATEGORY, periodic_simple_shear_at_constant_normal_stress) {
  dem::DemEngine<Exec> e(spheres(), consolidated_state());
  lab::PeriodicLab<Exec> lab(e, lab_settings());
  double worst = 0, tau = 0, imax = 0;
  const auto res = lab.run(
      dem::cell_control_simple_shear(1e300, kPressure), 20000,
      [&](const lab::PeriodicSample& p) { return p.deformation[1] >= 0.01; }, "shear",
      [&](const lab::PeriodicSample& p) {
        const homog::Sym6 s = homog::symmetric_part(p.stress);
        worst = std::max(worst, std::fabs(s[1] + kPressure) / kPressure);
        tau = std::max(tau, s[5]);
        imax = std::max(imax, p.inertial_number);
      });
  ASSERT_TRUE(res.reached);
  std::printf(
      "simple shear to 1%%: %lld steps, sigma_yy worst deviation %.3g%%, max shear stress %.4g Pa, I <= "
      "%.2g\n",
      (long long)res.steps, 100 * worst, tau, imax);
  // Issue task: sigma_yy within 2% of the target throughout; the specimen carries shear.
  EXPECT_LT(worst, 0.02);
  EXPECT_GT(tau, 0.1 * kPressure);
  // The cap uses the pressure at the start of each step, the sample the pressure after
  // it (which changes by far less than 1% per step).
  EXPECT_LE(imax, 1e-3 * 1.01);
}

/// Dissipated energy of the specimen: friction, contact and background damping.
double dissipated(const dem::DemEnergyReport& r) { return r.friction + r.contact_damping + r.global_damping; }

/// Thermodynamic check over a path run by `path` on a fresh lab from the consolidated
/// state: W = sum V sigma : L dt (Love-Weber stress, trapezoidal) against dA + dD + dK.
template <class Path>
void check_energy_cycle(const char* name, const Path& path) {
  dem::DemEngine<Exec> e(spheres(), consolidated_state());
  lab::PeriodicLab<Exec> lab(e, lab_settings());
  const dem::DemEnergyReport r0 = e.energies()[0];
  double w_peak = 0, imax = 0;
  const auto obs = [&](const lab::PeriodicSample& p) {
    w_peak = std::max(w_peak, p.stress_work);
    imax = std::max(imax, p.inertial_number);
  };
  path(lab, obs);
  const dem::DemEnergyReport r1 = e.energies()[0];
  const double W = lab.stress_work();
  const double dA = r1.elastic - r0.elastic, dK = r1.kinetic() - r0.kinetic(),
               dD = dissipated(r1) - dissipated(r0);
  const double residual = W - (dA + dK + dD);
  EXPECT_NEAR(lab.sample().work_residual, residual, 1e-9 * w_peak);  // the lab's own report
  const double cell_work = r1.work_boundary - r0.work_boundary;
  std::printf(
      "%s: stress work %.5g J (peak %.5g J), dA %.4g J, dD %.4g J (friction %.4g, damping %.4g), dK %.3g J; "
      "residual %.3g J = %.3g%% of the peak work; engine cell work %.5g J, engine balance residual %.3g J; I "
      "<= %.2g\n",
      name, W, w_peak, dA, dD, r1.friction - r0.friction, r1.contact_damping - r0.contact_damping, dK,
      residual, 100 * residual / w_peak, cell_work, r1.residual - r0.residual, imax);
  ASSERT_GT(w_peak, 0.0);
  ASSERT_GT(dD, 0.0);
  // Issue #6: the stress work equals dA + dD within 2% (of the work put in, the peak of
  // the cumulative stress work) at I <= 1e-3. The remainder is the difference between
  // the Love-Weber stress power V sigma : L and the true cell power sum f . (L h n), which
  // is sum_g F_g . L x_g (out-of-balance forces, O(I^2)), plus trapezoidal error.
  EXPECT_LT(std::fabs(residual), 0.02 * w_peak);
  // The engine's own balance includes the cell work: its residual is round-off and
  // O(dt^2) of the contact energy (1e-3 of the energy present and exchanged: stored
  // elastic energy, work, dissipation, as the scale of tstDemPeriodic), and its cell work
  // equals the stress work within the same 2%.
  const double scale = r1.elastic + w_peak + dD;
  EXPECT_LT(std::fabs(r1.residual - r0.residual), 1e-3 * scale);
  EXPECT_NEAR(cell_work, W, 0.02 * w_peak);
  EXPECT_LE(imax, 1e-3 * 1.01);
}

TEST(TEST_CATEGORY, periodic_isotropic_cycle_work_equals_stored_plus_dissipated_energy) {
  check_energy_cycle("isotropic cycle 100 -> 150 -> 100 kPa",
                     [](lab::PeriodicLab<Exec>& lab, const lab::PeriodicObserver& obs) {
                       const auto up = lab.isotropic(1.5 * kPressure, 20000, obs);
                       const auto down = lab.isotropic(kPressure, 20000, obs);
                       ASSERT_TRUE(up.reached && down.reached);
                     });
}

TEST(TEST_CATEGORY, periodic_shear_cycle_work_equals_stored_plus_dissipated_energy) {
  check_energy_cycle("shear cycle to 0.5% at 100 kPa",
                     [](lab::PeriodicLab<Exec>& lab, const lab::PeriodicObserver& obs) {
                       const auto cyc = lab.simple_shear_cycle(0.005, kPressure, 0.0, 20000, obs);
                       ASSERT_TRUE(cyc.reached);
                     });
}

TEST(TEST_CATEGORY, periodic_triaxial_holds_lateral_stress_and_mobilizes_deviator) {
  dem::DemEngine<Exec> e(spheres(), consolidated_state());
  lab::PeriodicLab<Exec> lab(e, lab_settings());
  double worst = 0, qmax = 0;
  const lab::PeriodicSample s0 = lab.sample();
  const auto res = lab.triaxial(kPressure, 0.01, 0.0, 20000, [&](const lab::PeriodicSample& p) {
    const homog::Sym6 s = homog::symmetric_part(p.stress);
    for (int d = 0; d < 2; ++d) worst = std::max(worst, std::fabs(s[d] + kPressure) / kPressure);
    for (int d = 3; d < 6; ++d) worst = std::max(worst, std::fabs(s[d]) / kPressure);
    qmax = std::max(qmax, p.deviatoric);
  });
  ASSERT_TRUE(res.reached);
  std::printf(
      "periodic triaxial to 1%%: %lld steps, lateral stress worst deviation %.3g%%, q %.4g -> max %.4g Pa, "
      "eps_v %.3g, I <= %.2g\n",
      (long long)res.steps, 100 * worst, s0.deviatoric, qmax,
      res.last.strain[0] + res.last.strain[4] + res.last.strain[8], res.max_inertial_number);
  EXPECT_LT(worst, 0.02);
  // Axial loading mobilizes a deviator: q grows from the isotropic state (q0 ~ 1% of p,
  // the servo tolerance) to more than 0.15 p at 1% axial strain.
  EXPECT_LT(s0.deviatoric, 0.03 * kPressure);
  EXPECT_GT(qmax, 0.15 * kPressure);
  EXPECT_NEAR(res.last.strain[8], -0.01, 1e-3);
  // Sample consistency: the void ratio follows the cell volume, (1 + e) / (1 + e0) = det F
  // (same solid volume; round-off).
  const dem::Mat3d& F = res.last.deformation;
  const double detF = F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) +
                      F[2] * (F[3] * F[7] - F[4] * F[6]);
  EXPECT_NEAR((1 + res.last.void_ratio) / (1 + s0.void_ratio), detF, 1e-12);
  EXPECT_NEAR(res.last.volume / s0.volume, detF, 1e-12);
  EXPECT_LE(res.max_inertial_number, 1e-3 * 1.01);
}

}  // namespace
