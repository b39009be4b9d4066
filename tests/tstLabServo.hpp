/// \file tstLabServo.hpp
/// \brief Lab servo walls on a consolidated sphere packing (64 grains, three sizes):
///        holding 50 kPa, a change of target, constant-volume compression, the engine
///        setters the lab uses, and a session continued from a saved state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "host/homog/Homogenizer.hpp"
#include "host/lab/Equilibrium.hpp"
#include "host/lab/LabSession.hpp"
#include "support/EquilibriumReference.hpp"
#include "support/LabTestSupport.hpp"

namespace {

using namespace grainlab;
using namespace grainlab::lab;
using Session = LabSession<TEST_EXECSPACE>;

const std::pair<std::vector<morphology::LevelSetGrain>, dem::DemEngineState>& packing() {
  return test::lab_prepared_spheres<TEST_EXECSPACE>(64, 50e3, 0.0);
}

TEST(TEST_CATEGORY, lab_equilibrium_measures_equal_a_host_reference_and_leave_out_rattlers) {
  const auto& p = packing();
  dem::DemEngine<TEST_EXECSPACE> e(p.first, p.second);
  e.step();
  const EquilibriumState eq = equilibrium_ratios(e);
  // The device rattler sweep agrees with the Homogenizer's (the same kernel) and with a
  // sequential host removal (independent code): the same rattler fraction, exactly (ratios
  // of the same integers).
  const homog::RegionBox box = homog::specimen_wall_box(e, 0);
  homog::Homogenizer<TEST_EXECSPACE> h(e, homog::regions_whole_specimens(e, {box.volume()}));
  const homog::MicroState m = h.compute(e)[0];
  EXPECT_EQ(eq.rattler_fraction, m.rattler_fraction);
  EXPECT_GT(m.rattler_fraction, 0.0);  // the specimen has rattlers, else this tests nothing
  const dem::DemHostGrains g = e.grains_to_host();
  const dem::DemHostContacts ct = e.contacts_to_host();
  const std::vector<uint8_t> on = test::host_skeleton(e, ct);
  int rattlers = 0;
  for (uint8_t x : on) rattlers += x ? 0 : 1;
  EXPECT_EQ(eq.rattler_fraction, double(rattlers) / double(e.n_grains()));
  // The host kinetic energy over all grains equals the engine's energy tally (translational
  // + rotational about the principal axes) to round-off: the formula and inertia convention.
  const double all = test::host_kinetic_energy(e, g, std::vector<uint8_t>(e.n_grains(), 1));
  const dem::DemEnergyReport en = e.energies()[0];
  ASSERT_GT(en.kinetic(), 0.0);
  EXPECT_NEAR(all, en.kinetic(), 1e-12 * en.kinetic());
  EXPECT_NEAR(eq.kinetic_energy_ratio_all, all / en.elastic, 1e-12 * eq.kinetic_energy_ratio_all);
  // The skeleton's share: the kinetic energy of the host skeleton (round-off of sums in
  // another order: 1e-12 relative).
  const double skeleton = test::host_kinetic_energy(e, g, on);
  EXPECT_NEAR(eq.kinetic_energy_ratio * en.elastic, skeleton, 1e-12 * all);
  EXPECT_LT(eq.kinetic_energy_ratio, eq.kinetic_energy_ratio_all);
  const double ufr = test::host_unbalanced_force_ratio(e, g, ct);
  EXPECT_NEAR(eq.unbalanced_force_ratio, ufr, 1e-12 * ufr);
}

TEST(TEST_CATEGORY, lab_equilibrium_measures_of_a_batch_are_per_specimen) {
  // Three clones, specimen 1 given a velocity kick: every specimen's measures equal the
  // host reference of that specimen; the kicked one alone has a larger kinetic energy.
  const auto& p = packing();
  dem::DemEngineState st = dem::clone_specimen(p.second, 0, 3);
  for (size_t k = 0; k < st.grains.specimen.size(); ++k)
    if (st.grains.specimen[k] == 1) st.grains.velocity[3 * k] += 0.05;
  dem::DemEngine<TEST_EXECSPACE> e(p.first, st);
  e.step();
  const std::vector<EquilibriumState> eq = specimen_equilibrium(e);
  ASSERT_EQ(eq.size(), 3u);
  const dem::DemHostGrains g = e.grains_to_host();
  const dem::DemHostContacts ct = e.contacts_to_host();
  const std::vector<uint8_t> on = test::host_skeleton(e, ct);
  const std::vector<dem::DemEnergyReport> en = e.energies();
  for (int s = 0; s < 3; ++s) {
    const double ke = test::host_kinetic_energy(e, g, on, s);
    EXPECT_NEAR(eq[s].kinetic_energy_ratio * en[s].elastic, ke, 1e-12 * ke) << "specimen " << s;
    const double ufr = test::host_unbalanced_force_ratio(e, g, ct, s);
    EXPECT_NEAR(eq[s].unbalanced_force_ratio, ufr, 1e-12 * ufr) << "specimen " << s;
  }
  EXPECT_GT(eq[1].kinetic_energy_ratio, 10.0 * eq[0].kinetic_energy_ratio);
  EXPECT_NEAR(eq[2].kinetic_energy_ratio, eq[0].kinetic_energy_ratio, 1e-9 * eq[0].kinetic_energy_ratio);
}

TEST(TEST_CATEGORY, lab_servo_holds_50kpa_within_one_percent) {
  const auto& p = packing();
  Session s(p.first, p.second);
  HoldStage h;
  h.time = 4e-3;  // ~7000 steps, ~25 passages of a load change across the specimen
  h.pressure = 50e3;
  double worst = 0.0;
  int samples = 0;
  const StageReport r = s.run(
      h, "hold",
      [&](const LabSample& x) {
        ++samples;
        for (int a = 0; a < 3; ++a) worst = std::max(worst, std::fabs(-x.wall_stress[a] - 50e3) / 50e3);
      },
      false);
  // Every sample (each 200 steps) of every axis within 1% of 50 kPa (the acceptance bound).
  EXPECT_GT(samples, 30);
  EXPECT_LT(worst, 0.01) << r.summary;
  EXPECT_LE(r.max_inertial_number, 1e-3 * (1 + 1e-12));
}

TEST(TEST_CATEGORY, lab_servo_reaches_new_target_without_overshoot) {
  const auto& p = packing();
  Session s(p.first, p.second);
  ConsolidateStage c;
  c.pressure = 80e3;
  c.inertial_number = 1e-2;  // ten times the default bound, to keep the test short
  c.equilibrium.check_every = 20;
  c.equilibrium.kinetic_energy_ratio = 1e-2;
  c.equilibrium.max_time = 0.01;
  double peak = 0.0;
  const StageReport r = s.run(
      c, "reload",
      [&](const LabSample& x) {
        for (int a = 0; a < 3; ++a) peak = std::max(peak, -x.wall_stress[a]);
      },
      false);
  // Overshoot bound of the acceptance: 5% over the target on any axis at any sample
  // (every 20 steps, ~0.2 response times); reached within the 1% stress tolerance.
  std::printf("largest wall stress %.1f Pa (target 80000 Pa)\n", peak);
  EXPECT_LT(peak, 1.05 * 80e3) << r.summary;
  EXPECT_GT(peak, 0.99 * 80e3) << r.summary;
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(-r.final_sample.wall_stress[a], 80e3, 0.01 * 80e3) << r.summary;
  EXPECT_LT(r.final_sample.void_ratio, p.second.setup.grains.empty() ? 0.0 : 10.0);
}

TEST(TEST_CATEGORY, lab_constant_volume_compression_keeps_volume) {
  const auto& p = packing();
  Session s(p.first, p.second);
  const double v0 = s.measure().volume;
  TriaxialStage t;
  t.axial_strain = 0.02;
  t.constant_volume = true;
  t.inertial_number = 5e-3;  // 5x the default bound: short test; the volume constraint is kinematic
  t.sample_every = 100;
  double worst = 0.0;
  const StageReport r = s.run(
      t, "undrained",
      [&](const LabSample& x) {
        worst = std::max(worst, std::fabs(x.box[0] * x.box[1] * x.box[2] - v0) / v0);
      },
      false);
  // Acceptance: volume within 0.1% (the servo makes it exact to round-off each step).
  EXPECT_LT(worst, 1e-3) << r.summary;
  EXPECT_LE(r.final_sample.strain[2], -0.02);
  // Undrained compression of a dense packing: lateral walls move out as much as the axial
  // wall moves in, and the deviator builds up.
  EXPECT_GT(r.final_sample.strain[0], 0.0);
  EXPECT_GT(r.final_sample.q, 10e3) << r.summary;
}

TEST(TEST_CATEGORY, lab_engine_setters_switch_friction_gravity_damping) {
  const auto& p = packing();
  dem::DemEngine<TEST_EXECSPACE> e(p.first, p.second);
  // The packing was consolidated frictionless: its grain pairs hold no history slots
  // (material 0 is restored to mu = 0.5 at the stage end, but no list rebuild since).
  e.set_material_friction(kLabGrainMaterial, 0.0);
  e.rebuild();
  EXPECT_EQ(e.history_slots(), 0);
  e.set_material_friction(kLabGrainMaterial, 0.3);
  e.set_gravity(0, {0, 0, -9.81});
  e.set_global_damping(0, 5.0);
  e.run(20);
  // Frictional now: the contacting pairs got slots on demand (widening) and the setup, hence
  // a checkpoint, keeps mu, gravity and damping.
  EXPECT_GT(e.history_slots(), 0);
  const dem::DemEngineState st = e.save_state();
  EXPECT_EQ(st.setup.materials[kLabGrainMaterial].mu, 0.3);
  EXPECT_TRUE(st.setup.materials[kLabGrainMaterial].friction);
  EXPECT_EQ(st.setup.specimens[0].gravity[2], -9.81);
  EXPECT_EQ(st.setup.specimens[0].global_damping, 5.0);
  const dem::DemEngine<TEST_EXECSPACE> back(p.first, st);
  EXPECT_EQ(back.setup().materials[kLabGrainMaterial].mu, 0.3);
  // Some contact carries a tangential force now: the total contact force is not along the
  // normal for every contact.
  const dem::DemHostContacts c = e.contacts_to_host();
  double max_tangential = 0.0;
  for (size_t k = 0; k < c.force.size(); ++k) {
    const Vec3d& f = c.force[k];
    const Vec3d& n = c.normal[k];
    const double fn = f[0] * n[0] + f[1] * n[1] + f[2] * n[2];
    double ft2 = 0.0;
    for (int d = 0; d < 3; ++d) ft2 += (f[d] - fn * n[d]) * (f[d] - fn * n[d]);
    max_tangential = std::max(max_tangential, std::sqrt(ft2) / std::max(std::fabs(fn), 1e-30));
  }
  EXPECT_GT(max_tangential, 1e-6);
  EXPECT_THROW(e.set_material_friction(kLabGrainMaterial, -0.1), Error);
  EXPECT_THROW(e.set_global_damping(3, 1.0), Error);
}

TEST(TEST_CATEGORY, lab_session_refuses_bad_stage_before_running) {
  const auto& p = packing();
  Session s(p.first, p.second);
  const int64_t steps = s.engine().steps();
  TriaxialStage t;
  t.axial_strain = 1.5;
  try {
    s.run(t, "shear", {}, false);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("lab stage 'shear' (triaxial): axial_strain = 1.5"),
              std::string::npos)
        << e.what();
  }
  InsertStage ins;
  ins.grains = 5;
  EXPECT_THROW(s.run(ins, "again", {}, false), Error);  // preparation only on a new specimen
  EXPECT_EQ(s.engine().steps(), steps);
}

}  // namespace
