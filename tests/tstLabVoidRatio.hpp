/// \file tstLabVoidRatio.hpp
/// \brief Preparation to a target void ratio (ConsolidateStage::target_void_ratio): a
///        27-sphere specimen inserted at random and consolidated to 50 kPa reaches a
///        requested void ratio within the tolerance by the friction search, with the
///        material's friction restored and the equilibrium criteria met.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "host/lab/LabSession.hpp"
#include "support/LabTestSupport.hpp"

namespace {

using namespace grainlab;
using namespace grainlab::lab;
using Session = LabSession<TEST_EXECSPACE>;

/// Consolidation of the lab tests' preparation (LabTestSupport.hpp): I = 2e-2 (only the
/// preparation is sped up), unbalanced-force ratio 1e-2, kinetic-energy ratio 3e-2.
ConsolidateStage consolidation() {
  ConsolidateStage c;
  c.pressure = 50e3;
  c.inertial_number = 2e-2;
  c.equilibrium.kinetic_energy_ratio = 3e-2;
  c.equilibrium.max_time = 0.012;
  return c;
}

/// 27 spheres inserted at random (solid fraction 0.22) into their wall box.
std::unique_ptr<Session> inserted(const LabInputs& in) {
  InsertStage ins;
  ins.grains = 27;
  ins.solid_fraction = 0.22;
  auto s = std::make_unique<Session>(in, ins, "insert");
  s->run(ins, "insert", {}, false);
  return s;
}

TEST(TEST_CATEGORY, lab_consolidation_reaches_target_void_ratio) {
  const LabInputs in = test::lab_sphere_inputs(0.5, 3);
  const std::unique_ptr<Session> specimen = inserted(in);
  Session& s = *specimen;
  ConsolidateStage c = consolidation();
  // 27 spheres in the box: void ratios 0.96 (consolidated frictionless) to 1.12 (at the
  // material's mu 0.5), wall-dominated; the target sits inside this bracket.
  c.target_void_ratio = 1.04;
  c.void_ratio_tolerance = 0.01;
  int samples = 0;
  const StageReport r = s.run(
      c, "to_e", [&](const LabSample&) { ++samples; }, false);
  std::printf("%s\n", r.summary.c_str());
  // The void ratio of the final state, computed independently of the session: wall-to-wall
  // box volume over the grains' volume (morphology volumes), minus one.
  double solid = 0;
  for (const dem::DemGrain& g : s.engine().setup().grains) solid += in.morphologies[g.morphology].volume;
  const dem::BoxState b = s.measure();
  const double e = b.volume / solid - 1.0;
  EXPECT_NEAR(e, r.final_sample.void_ratio, 1e-12);
  const bool reached = std::fabs(e - 1.04) <= 0.01;
  if (!IsDeviceBackend<TEST_EXECSPACE>::value) {
    // Host backends are bitwise reproducible: the search of this seed is one fixed sequence
    // of trials, which reaches the target at its third (mu = 0.2501 -> e = 1.0394).
    // Requested 1.04 within the requested tolerance 0.01 (absolute).
    EXPECT_TRUE(reached) << "e = " << e << ": " << r.summary;
    EXPECT_TRUE(r.equilibrium_met) << r.summary;
  } else {
    // On a device (CUDA) the grain forces are summed with atomics in varying order, so
    // every trial and the final run are new realisations of the 27-sphere specimen. Its
    // void ratio scatters between runs at the same friction by about the tolerance (OpenMP,
    // two runs with frictions 1e-9 apart: 0.001 to 0.021 at mu = 0.1, 0.25, 0.35), so
    // reaching 0.01 is a matter of draws (on the CUDA backend 8 trials have spanned e = 0.97
    // to 1.16 at mu = 0.25 to 0.42, the closest 0.0112 away); and the final run, the closest trial
    // again, is a realisation of its own (docs/lab.md "Target void ratio"). Asserted there:
    // the report is true to the final state.
    if (!reached) {
      EXPECT_FALSE(r.equilibrium_met) << r.summary;
    }
    EXPECT_NE(r.summary.find(reached ? ": reached)" : ": NOT reached)"), std::string::npos) << r.summary;
  }
  // Equilibrium criteria of the stage met at the end: unbalanced-force ratio < 1e-2,
  // kinetic-energy ratio < 3e-2, every wall within 1% of 50 kPa.
  EXPECT_LT(r.final_sample.unbalanced_force_ratio, 1e-2) << r.summary;
  EXPECT_LT(r.final_sample.kinetic_energy_ratio, 3e-2) << r.summary;
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(-r.final_sample.wall_stress[a], 50e3, 0.01 * 50e3) << r.summary;
  // The test friction is back on the material, and the trials are not in the time series
  // (only the final consolidation is observed).
  EXPECT_EQ(s.engine().setup().materials[kLabGrainMaterial].mu, 0.5);
  EXPECT_GT(samples, 0);
  EXPECT_LT(r.max_inertial_number, 2e-2 * (1 + 1e-12));
}

TEST(TEST_CATEGORY, lab_void_ratio_target_out_of_reach_is_reported) {
  const LabInputs in = test::lab_sphere_inputs(0.5, 3);
  const std::unique_ptr<Session> specimen = inserted(in);
  Session& s = *specimen;
  ConsolidateStage c = consolidation();
  c.target_void_ratio = 0.2;  // far denser than any random packing of spheres (e >= ~0.55)
  const StageReport r = s.run(c, "too_dense", {}, false);
  std::printf("%s\n", r.summary.c_str());
  EXPECT_FALSE(r.equilibrium_met);
  EXPECT_NE(r.summary.find("NOT reached"), std::string::npos) << r.summary;
  EXPECT_NE(r.summary.find("outside the void ratios"), std::string::npos) << r.summary;
  // The densest end of the bracket (frictionless) is the result.
  EXPECT_NE(r.summary.find("consolidation friction 0,"), std::string::npos) << r.summary;
}

}  // namespace
