/// \file host_LabBoundary.cpp
/// \brief Lab boundary measures (wall box, stresses, strain, void ratio), the servo law's
///        arithmetic and the stage parameter validation.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "host/common/Error.hpp"
#include "host/dem/WallBox.hpp"
#include "host/lab/LabValidate.hpp"
#include "host/lab/Servo.hpp"

namespace {

using namespace grainlab;
using namespace grainlab::lab;

dem::DemSetup box_setup(const Vec3d& lo, const Vec3d& hi) {
  dem::DemSetup s;
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      dem::DemWall w;
      w.normal = {0, 0, 0};
      w.normal[a] = side == 0 ? 1.0 : -1.0;
      w.point = {0, 0, 0};
      w.point[a] = side == 0 ? lo[a] : hi[a];
      s.walls.push_back(w);
    }
  return s;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(LabBoundary, wall_box_measures_match_hand_values) {
  dem::DemSetup s = box_setup({0, 0, 0}, {2e-3, 3e-3, 4e-3});
  std::swap(s.walls[0], s.walls[5]);  // order must not matter
  const dem::WallBox b = dem::find_wall_box(s, 0);
  std::vector<Vec3d> pts;
  for (const dem::DemWall& w : s.walls) pts.push_back(w.point);
  // Grains push each wall outward (force on the wall along -n): |F . n| = 1, 3 N on x, 2 N on
  // both y walls, 0.5 and 1.5 N on z. Tangential components must not count.
  std::vector<Vec3d> f(6, Vec3d{0, 0, 0});
  const double mag[6] = {1.0, 3.0, 2.0, 2.0, 0.5, 1.5};
  for (int a = 0; a < 3; ++a) {
    f[b.lo[a]][a] = -mag[2 * a];
    f[b.hi[a]][a] = mag[2 * a + 1];
    f[b.lo[a]][(a + 1) % 3] = 7.0;
  }
  const dem::BoxState m = dem::measure_box(b, s.walls, pts, f);
  EXPECT_DOUBLE_EQ(m.length[0], 2e-3);
  EXPECT_DOUBLE_EQ(m.length[1], 3e-3);
  EXPECT_DOUBLE_EQ(m.length[2], 4e-3);
  EXPECT_DOUBLE_EQ(m.area[0], 12e-6);
  EXPECT_DOUBLE_EQ(m.area[2], 6e-6);
  EXPECT_DOUBLE_EQ(m.volume, 24e-9);
  // sigma = -(|F_lo| + |F_hi|) / 2 / A; exact up to round-off (1e-12 relative).
  EXPECT_NEAR(m.wall_stress[0], -2.0 / 12e-6, 1e-12 * 2.0 / 12e-6);
  EXPECT_NEAR(m.wall_stress[1], -2.0 / 8e-6, 1e-12 * 2.0 / 8e-6);
  EXPECT_NEAR(m.wall_stress[2], -1.0 / 6e-6, 1e-12 * 1.0 / 6e-6);
  const Vec3d e = dem::boundary_strain({1.9e-3, 3e-3, 4.4e-3}, m.length);
  EXPECT_NEAR(e[0], -0.05, 1e-12);
  EXPECT_NEAR(e[2], 0.1, 1e-12);
  EXPECT_NEAR(dem::mean_pressure({-1, -2, -3}), 2.0, 1e-15);
  EXPECT_NEAR(dem::deviator_stress({-1, -1, -4}), 3.0, 1e-14);  // triaxial: q = |s_a - s_r|
  EXPECT_NEAR(dem::void_ratio(24e-9, 16e-9), 0.5, 1e-15);
}

TEST(LabBoundary, wall_box_refuses_non_boxes_naming_the_specimen) {
  dem::DemSetup s = box_setup({0, 0, 0}, {1, 1, 1});
  s.walls.pop_back();
  EXPECT_NE(error_of([&] {
              dem::find_wall_box(s, 0);
            }).find("specimen 0 is not a closed box: no wall with inward normal -z"),
            std::string::npos);
  dem::DemSetup t = box_setup({0, 0, 0}, {1, 1, 1});
  t.walls[3].normal = {0, 0.6, 0.8};
  EXPECT_NE(error_of([&] { dem::find_wall_box(t, 0); }).find("specimen 0 is not a box: wall 3"),
            std::string::npos);
}

TEST(LabBoundary, servo_law_gain_cap_and_constant_volume) {
  ServoSettings st;
  st.gain_factor = 0.5;
  st.inertial_number = 1e-3;
  st.pressure_floor = 1e3;
  st.diameter = 1e-3;
  st.density = 2500;
  st.kn = 3e4;
  st.grain_mass = 1.3e-6;
  st.damping_ratio = 0.16;
  ServoInput in;
  in.box.length = {4e-3, 4e-3, 4e-3};
  in.box.area = {16e-6, 16e-6, 16e-6};
  in.box.wall_stress = {-49e3, -50e3, -50e3};
  in.wall_nodes = {20, 20, 20};
  in.wall_grains = {10, 10, 10};
  in.dt = 6e-7;
  std::array<AxisControl, 3> c{AxisControl{AxisMode::Stress, 50e3}, AxisControl{AxisMode::StrainRate, -2.0},
                               AxisControl{AxisMode::ConstantVolume, 0}};
  in.reference_volume = 64e-9;
  const ServoCommand cmd = servo_command(c, st, in);
  // Hand value: dF = 1e3 Pa * 16e-6 m^2 = 0.016 N; K = 6e5 N/m, C = 2 0.16 sqrt(1.3e-6 6e5 10)
  const double K = 6e5, C = 2 * 0.16 * std::sqrt(1.3e-6 * K * 10);
  const double vp = 0.5 * 0.016 / (K * 6e-7 + C);
  const double tau = 4.0 * M_PI * std::sqrt(1.3e-6 / 3e4);
  const double vi = vp * 6e-7 / tau;
  EXPECT_NEAR(cmd.strain_rate[0], -2.0 * (vp + vi) / 4e-3, 1e-12);
  EXPECT_NEAR(cmd.integral[0], vi, 1e-15);
  EXPECT_DOUBLE_EQ(cmd.strain_rate[1], -2.0);
  // Constant volume: the product of the lengths after the step equals the reference.
  double v = 1.0;
  for (int a = 0; a < 3; ++a) v *= in.box.length[a] * (1.0 + cmd.strain_rate[a] * in.dt);
  EXPECT_NEAR(v, 64e-9, 1e-15 * 64e-9);
  // A large error is capped at the inertial-number rate at p = max(p, floor).
  in.box.wall_stress = {-1e3, -50e3, -50e3};
  const ServoCommand big = servo_command({AxisControl{AxisMode::Stress, 50e3}, c[1], c[1]}, st, in);
  const double p = (1e3 + 50e3 + 50e3) / 3.0;
  EXPECT_NEAR(big.rate_cap, 1e-3 / (1e-3 * std::sqrt(2500 / p)), 1e-12);
  EXPECT_NEAR(big.strain_rate[0], -big.rate_cap, 1e-12);
  EXPECT_TRUE(big.capped);
  EXPECT_NEAR(inertial_number(big.rate_cap, 1e-3, 2500, p), 1e-3, 1e-15);
}

TEST(LabBoundary, validation_names_stage_key_and_range) {
  ConsolidateStage c;
  c.pressure = -5;
  const std::string m = error_of([&] { validate_stage(c, "consol"); });
  EXPECT_NE(m.find("lab stage 'consol' (consolidate): pressure = -5"), std::string::npos) << m;
  EXPECT_NE(m.find("allowed: > 0 Pa"), std::string::npos) << m;
  TriaxialStage t;
  t.axial_strain = 1.0;
  EXPECT_NE(error_of([&] { validate_stage(t, "shear"); }).find("'shear' (triaxial): axial_strain = 1"),
            std::string::npos);
  t.axial_strain = 0;
  EXPECT_NE(error_of([&] { validate_stage(t, "shear"); }).find("axial_strain = 0"), std::string::npos);
  t.axial_strain = 0.1;
  t.inertial_number = 0;
  EXPECT_NE(error_of([&] { validate_stage(t, "shear"); }).find("inertial_number = 0"), std::string::npos);
  PluviateStage p;
  p.grains = 10;
  p.drop_height = -1;
  EXPECT_NE(error_of([&] { validate_stage(p, "rain"); }).find("'rain' (pluviate): drop_height = -1"),
            std::string::npos);
  ProbeStage pr;
  pr.magnitude = 1e3;
  pr.direction = {0, 0, 0};
  EXPECT_NE(error_of([&] { validate_stage(pr, "probe1"); }).find("direction"), std::string::npos);
  HoldStage h;
  EXPECT_NE(error_of([&] { validate_stage(h, "h"); }).find("time = 0"), std::string::npos);
  InsertStage in;
  in.grains = 10;
  in.solid_fraction = 0.5;
  EXPECT_NE(error_of([&] { validate_stage(in, "ins"); }).find("solid_fraction = 0.5"), std::string::npos);
  LabInputs li;
  li.morphologies.resize(1);
  li.material.mu = -0.1;
  EXPECT_NE(error_of([&] { validate_lab_inputs(li); }).find("friction (mu) = -0.1"), std::string::npos);
  // Valid stages pass.
  ConsolidateStage good;
  good.pressure = 1e5;
  EXPECT_EQ(error_of([&] { validate_stage(good, "ok"); }), "");
  EXPECT_EQ(error_of([&] { validate_stage(TriaxialStage{}, "ok"); }), "");
}

}  // namespace
