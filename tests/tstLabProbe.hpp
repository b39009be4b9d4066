/// \file tstLabProbe.hpp
/// \brief Stress probing from a stored state (thesis 3.3.1): a triaxial-compression probe
///        and an isotropic-extension probe of 5 kPa (the thesis' probe norm) from a 64-grain
///        sphere packing consolidated to 50 kPa reach the target stress increment, unload
///        back to the start stress, and report the plastic (residual) strain.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "host/lab/LabSession.hpp"
#include "support/LabTestSupport.hpp"

namespace {

using namespace grainlab;
using namespace grainlab::lab;
using Session = LabSession<TEST_EXECSPACE>;

constexpr double kP0 = 50e3;         // consolidation pressure of the stored state [Pa]
constexpr double kProbe = 5e3;       // probe norm [Pa] (thesis 3.3.1: 5 kPa)
constexpr double kTolerance = 2e-3;  // relative stress tolerance of the probe's equilibrium

struct ProbeResult {
  Vec3d start, loaded, unloaded;  ///< wall stresses [Pa]
  Vec3d strain_loaded, strain_plastic;
  StageReport report;
};

ProbeResult probe(const std::array<double, 3>& direction) {
  const auto& p = test::lab_prepared_spheres<TEST_EXECSPACE>(64, kP0, 0.0);
  Session s(p.first, p.second);
  ProbeResult r;
  r.start = s.measure().wall_stress;
  ProbeStage pr;
  pr.direction = direction;
  pr.magnitude = kProbe;
  pr.inertial_number = 1e-3;
  // Equilibrium of each leg: every wall within 0.2% of its target (100 Pa at 50 kPa,
  // 2% of the probe norm), unbalanced-force ratio 1e-2 (default), kinetic-energy ratio
  // 1e-3 (the frictionless preparation leaves the spheres spinning, docs/lab.md).
  pr.equilibrium.stress_tolerance = kTolerance;
  pr.equilibrium.kinetic_energy_ratio = 1e-3;
  pr.equilibrium.check_every = 100;
  pr.equilibrium.max_time = 0.01;
  r.report = s.run(pr, "probe", {}, false);
  EXPECT_EQ(r.report.milestones.size(), 2u);
  if (r.report.milestones.size() == 2) {
    r.loaded = r.report.milestones[0].wall_stress;
    r.unloaded = r.report.milestones[1].wall_stress;
    r.strain_loaded = r.report.milestones[0].strain;
    r.strain_plastic = r.report.milestones[1].strain;
  }
  std::printf(
      "probe (%g, %g, %g) x %g Pa from (%.6g, %.6g, %.6g) Pa: loaded (%.6g, %.6g, %.6g) Pa, "
      "strain (%.4g, %.4g, %.4g); unloaded (%.6g, %.6g, %.6g) Pa, plastic strain (%.4g, %.4g, %.4g); "
      "%lld steps\n%s\n",
      direction[0], direction[1], direction[2], kProbe, r.start[0], r.start[1], r.start[2], r.loaded[0],
      r.loaded[1], r.loaded[2], r.strain_loaded[0], r.strain_loaded[1], r.strain_loaded[2], r.unloaded[0],
      r.unloaded[1], r.unloaded[2], r.strain_plastic[0], r.strain_plastic[1], r.strain_plastic[2],
      (long long)r.report.steps, r.report.summary.c_str());
  return r;
}

/// Euclidean norm of a - b - c.
double norm_diff(const Vec3d& a, const Vec3d& b, const Vec3d& c = {0, 0, 0}) {
  double s = 0;
  for (int k = 0; k < 3; ++k) s += (a[k] - b[k] - c[k]) * (a[k] - b[k] - c[k]);
  return std::sqrt(s);
}

void expect_reaches_and_returns(const ProbeResult& r, const std::array<double, 3>& direction) {
  const double n =
      std::sqrt(direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2]);
  const Vec3d inc{kProbe * direction[0] / n, kProbe * direction[1] / n, kProbe * direction[2] / n};
  ASSERT_TRUE(r.report.equilibrium_met) << r.report.summary;
  // Loaded: the achieved increment equals the target increment within the equilibrium
  // tolerance: each wall within 0.2% of its target stress (<= ~110 Pa), so the norm of
  // the error within sqrt(3) x 0.2% x 55 kPa = 190 Pa = 3.8% of the probe norm.
  const double bound = std::sqrt(3.0) * kTolerance * (kP0 + kProbe);
  EXPECT_LT(norm_diff(r.loaded, r.start, inc), bound) << r.report.summary;
  // Unloaded: back at the start stress within the same tolerance (the servo targets the
  // start stress itself; the remaining error is the equilibrium bound, not a drift).
  EXPECT_LT(norm_diff(r.unloaded, r.start), bound) << r.report.summary;
  EXPECT_LE(r.report.max_inertial_number, 1e-3 * (1 + 1e-12));
}

TEST(TEST_CATEGORY, lab_probe_triaxial_compression_reaches_increment_and_unloads) {
  const std::array<double, 3> dir{0, 0, -1};  // triaxial compression (TC): dsigma_zz < 0
  const ProbeResult r = probe(dir);
  expect_reaches_and_returns(r, dir);
  // Response: axial shortening under the axial load, lateral swelling, and mostly
  // recovered on unloading: a probe of 10% of p from the isotropic consolidated state is
  // predominantly elastic (thesis 3.3, state A), so the plastic strain (reported) is
  // below half the loaded strain (measured: -6e-6 of -2.2e-4, within the strain that the
  // 0.2% stress tolerance leaves undetermined, ~4e-6).
  EXPECT_LT(r.strain_loaded[2], 0.0);
  EXPECT_GT(r.strain_loaded[0] + r.strain_loaded[1], 0.0);
  EXPECT_LT(std::fabs(r.strain_plastic[2]), 0.5 * std::fabs(r.strain_loaded[2]));
}

TEST(TEST_CATEGORY, lab_probe_isotropic_extension_reaches_increment_and_unloads) {
  const std::array<double, 3> dir{1, 1, 1};  // isotropic extension (IE): unloading of p by 2.9 kPa
  const ProbeResult r = probe(dir);
  expect_reaches_and_returns(r, dir);
  // The specimen swells when p drops and shrinks back when it returns.
  const double ev_loaded = r.strain_loaded[0] + r.strain_loaded[1] + r.strain_loaded[2];
  const double ev_plastic = r.strain_plastic[0] + r.strain_plastic[1] + r.strain_plastic[2];
  EXPECT_GT(ev_loaded, 0.0);
  EXPECT_LT(std::fabs(ev_plastic), 0.5 * ev_loaded);  // mostly reversible (as above)
}

}  // namespace
