/// \file tstLabWallPaths.hpp
/// \brief Paths of a batch of wall boxes (host/lab/PathBatch, walls): a drained triaxial
///        path (axial strain prescribed, lateral wall stresses held), a Rendulic stress
///        probe loaded and unloaded, and an oedometric strain path, cloned from one
///        consolidated 64-sphere box: every box holds its own wall-stress targets, the
///        strain-controlled axes follow their tables, each box equals the same path run
///        alone, and a batch stopped at a sample continues from its cursor (wall servo
///        states included) to the same rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/dem/DemEngineState.hpp"
#include "host/lab/PathBatch.hpp"
#include "support/DemPackingSupport.hpp"
#include "support/LabTestSupport.hpp"
#include "support/PathBatchSupport.hpp"

namespace {

using namespace grainlab;
using Exec = TEST_EXECSPACE;
using Engine = dem::DemEngine<Exec>;
using Rows = std::vector<lab::PathRow>;

constexpr double kP0 = 50e3;  // consolidation pressure of the stored box [Pa]

const std::pair<std::vector<morphology::LevelSetGrain>, dem::DemEngineState>& box() {
  return test::lab_prepared_spheres<Exec>(64, kP0, 0.0);
}

/// Drained triaxial compression (eps_zz -0.2% in 1500 steps, sig_xx, sig_yy held), a
/// stress probe at 60 deg of the Rendulic plane (5 kPa in 800 steps, then unloaded), and
/// an oedometric compression (eps_zz -0.1%, lateral strains zero) and its unloading.
std::vector<lab::StrainPathTable> wall_paths(double dt) {
  const std::array<double, 6> z{};
  std::vector<lab::StrainPathTable> p(3);
  p[0].name = "triaxial";
  p[0].t = {0, 1500 * dt};
  p[0].stress = {1, 1, 0, 0, 0, 0};
  p[0].eps = {z, {0, 0, -0.002, 0, 0, 0}};
  p[0].sig = {z, z};
  p[1] = lab::probe_path("probe", lab::ProbeControl::stress, lab::ProbePlane::rendulic, 60.0, 5e3, 800 * dt, true);
  p[2].name = "oedometer";
  p[2].t = {0, 600 * dt, 1200 * dt};
  p[2].eps = {z, {0, 0, -0.001, 0, 0, 0}, z};
  return p;
}

/// Target of wall-stress axis a of mixed path p at row time t: start + table change.
double target(const lab::StrainPathTable& p, double start, int a, double t) {
  size_t k = 0;
  while (k + 2 < p.t.size() && t > p.t[k + 1]) ++k;
  const double f = std::min(1.0, (t - p.t[k]) / (p.t[k + 1] - p.t[k]));
  return start + p.sig[k][a] + f * (p.sig[k + 1][a] - p.sig[k][a]);
}

Rows run_batch(const std::vector<lab::StrainPathTable>& paths, Engine& e) {
  lab::PathBatch<Exec> b(e, box().first, paths);
  EXPECT_TRUE(b.walls());
  Rows rows;
  b.run(100, [&](const Rows& r) { rows.insert(rows.end(), r.begin(), r.end()); });
  return rows;
}

TEST(TEST_CATEGORY, lab_wall_paths_hold_their_targets_and_equal_them_alone) {
  const auto& m = box().first;
  const dem::DemEngineState& base = box().second;
  const std::vector<lab::StrainPathTable> paths = wall_paths(base.dt);
  const int ns = static_cast<int>(paths.size());
  Engine batch(m, dem::clone_specimen(base, 0, ns));
  lab::PathBatch<Exec> b(batch, m, paths);
  ASSERT_TRUE(b.walls());
  std::vector<Rows> rows(ns);
  b.run(100, [&](const Rows& r) {
    for (const auto& x : r) rows[x.specimen].push_back(x);
  });
  const std::vector<dem::Mat3d> start = b.cursor().stress0;
  ASSERT_EQ(start.size(), size_t(ns));
  ASSERT_EQ(b.cursor().integral.size(), size_t(ns));
  // Every stress-controlled wall stress of every row within 1% of the consolidation
  // pressure of its target (the lab's equilibrium stress tolerance, LabStages.hpp).
  for (int s = 0; s < 2; ++s) {
    double worst = 0;
    for (const auto& r : rows[s])
      for (int a = 0; a < 3; ++a)
        if (paths[s].stress[a])
          worst = std::max(worst, std::fabs(r.wall_stress[a] - target(paths[s], start[s][4 * a], a, r.time)));
    std::printf("path %s: %zu rows, worst wall-stress error %.3g%% of p0\n", paths[s].name.c_str(), rows[s].size(),
                100 * worst / kP0);
    EXPECT_LT(worst, 0.01 * kP0) << paths[s].name;
  }
  // Strain-controlled axes follow their tables (engineering strain of the box lengths):
  // the triaxial axial strain at its end, the oedometer's at its peak and back at zero.
  EXPECT_NEAR(rows[0].back().strain[8], -0.002, 1e-9);
  EXPECT_LT(rows[0].back().wall_stress[2], rows[0].front().wall_stress[2]);  // more axial compression
  double oed_min = 0;
  for (const auto& r : rows[2]) {
    oed_min = std::min(oed_min, r.strain[8]);
    EXPECT_NEAR(r.strain[0], 0.0, 1e-12);
  }
  EXPECT_NEAR(oed_min, -0.001, 1e-9);
  EXPECT_NEAR(rows[2].back().strain[8], 0.0, 1e-9);
  // The probe loads along z and x, y (60 deg: both compressive) and comes back near its
  // start stress.
  EXPECT_LT(rows[1][8].wall_stress[2], start[1][8] - 2e3);
  // Each box against its path alone: bit for bit on one host thread.
  const bool one_thread = test::bitwise_backend<Exec>() && Exec().concurrency() == 1;
  double worst_s = 0, worst_e = 0;
  for (int s = 0; s < ns; ++s) {
    Engine alone(m, base);
    const Rows r1 = run_batch({paths[s]}, alone);
    ASSERT_EQ(r1.size(), rows[s].size()) << paths[s].name;
    for (size_t k = 0; k < r1.size(); ++k) {
      EXPECT_EQ(r1[k].step, rows[s][k].step);
      for (int a = 0; a < 3; ++a) {
        worst_s = std::max(worst_s, std::fabs(r1[k].wall_stress[a] - rows[s][k].wall_stress[a]) / kP0);
        worst_e = std::max(worst_e, std::fabs(r1[k].strain[4 * a] - rows[s][k].strain[4 * a]));
        if (one_thread) {
          EXPECT_EQ(r1[k].wall_stress[a], rows[s][k].wall_stress[a]) << paths[s].name << " row " << k;
          EXPECT_EQ(r1[k].strain[4 * a], rows[s][k].strain[4 * a]) << paths[s].name << " row " << k;
        }
      }
    }
  }
  std::printf("wall batch against alone: largest wall-stress difference %.3g of p0, strain %.3g\n", worst_s,
              worst_e);
  EXPECT_LT(worst_s, 1e-6);
  EXPECT_LT(worst_e, 1e-9);
}

TEST(TEST_CATEGORY, lab_wall_paths_continue_from_a_cursor) {
  const auto& m = box().first;
  const dem::DemEngineState& base = box().second;
  const std::vector<lab::StrainPathTable> paths = wall_paths(base.dt);
  const test::StoppedBatch<Exec> sc = test::stop_and_continue<Exec>(m, base, 3, paths, 100, 700);
  ASSERT_EQ(sc.cursor.integral.size(), 3u);
  test::expect_continued_rows(sc, kP0, false);
  // A wall box path that shears is refused naming the path.
  std::vector<lab::StrainPathTable> shear = paths;
  shear[2].eps[1][5] = 1e-3;
  Engine e3(m, dem::clone_specimen(base, 0, 3));
  try {
    lab::PathBatch<Exec> bad(e3, m, shear);
    ADD_FAILURE() << "a shearing path of a wall box was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("oedometer"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("neither shears"), std::string::npos) << e.what();
  }
}

}  // namespace
