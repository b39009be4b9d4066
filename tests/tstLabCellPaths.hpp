/// \file tstLabCellPaths.hpp
/// \brief A batch of periodic cells, each on its own strain path (host/lab/PathBatch):
///        every cell reaches its path's strain (F = exp of the integrated rate, analytic
///        for these coaxial and shear paths), rows come at the samples and path ends,
///        void ratios agree with det h, stresses respond with the right sign, and every
///        cell of the batch gives the rows of the same path run alone; a batch stopped at a
///        sample continues from its cursor to the same rows, an ended cell is frozen, and a
///        failing cell is stopped while the others finish as alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/dem/DemEngineState.hpp"
#include "host/lab/PathBatch.hpp"
#include "host/lab/PeriodicLab.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "support/DemPackingSupport.hpp"
#include "support/PathBatchSupport.hpp"

namespace {

using namespace grainlab;
using Engine = dem::DemEngine<TEST_EXECSPACE>;

std::vector<morphology::LevelSetGrain> spheres() {
  morphology::BuildOptions o;
  o.cells_per_diameter = 16;
  o.nodes = 100;
  return {morphology::make_sphere(0.45e-3, o), morphology::make_sphere(0.55e-3, o)};
}

/// 27 spheres inserted at solid fraction 0.3 and compressed isotropically to 0.62 with
/// background damping, then relaxed: a jammed cell (the paths' start).
dem::DemEngineState base_cell(const std::vector<morphology::LevelSetGrain>& m) {
  lab::PeriodicSpecimenOptions o;
  o.grains = 27;
  o.solid_fraction = 0.3;
  o.seed = 5;
  o.material.restitution = 0.5;
  Engine e(m, lab::periodic_random_setup(m, o));
  const double rate = std::log(0.62 / 0.3) / (3.0 * 3000 * e.dt());
  e.set_global_damping(0, 0.05 / e.dt());
  e.set_cell_velocity_gradient(0, {-rate, 0, 0, 0, -rate, 0, 0, 0, -rate});
  e.run(3000);
  e.set_cell_velocity_gradient(0, dem::Mat3d{});
  e.set_global_damping(0, 0.0);
  e.run(300);
  return e.save_state();
}

lab::StrainPathTable path(const std::vector<double>& t, const std::vector<std::array<double, 6>>& eps) {
  lab::StrainPathTable p;
  p.t = t;
  p.eps = eps;
  return p;
}

TEST(TEST_CATEGORY, lab_cell_paths_batch_reaches_each_path_and_equals_it_alone) {
  const std::vector<morphology::LevelSetGrain> m = spheres();
  const dem::DemEngineState base = base_cell(m);
  const double dt = base.dt;
  // Uniaxial compression along z; a pure shear strain eps_xy; two segments (compression
  // along x, then extension along y).
  const std::vector<lab::StrainPathTable> paths = {
      path({0, 800 * dt}, {{0, 0, 0, 0, 0, 0}, {0, 0, -0.01, 0, 0, 0}}),
      path({0, 600 * dt}, {{0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0.005}}),
      path({0, 300 * dt, 700 * dt}, {{0, 0, 0, 0, 0, 0}, {-0.004, 0, 0, 0, 0, 0}, {-0.004, 0.003, 0, 0, 0, 0}})};
  const int ns = static_cast<int>(paths.size());
  Engine batch(m, dem::clone_specimen(base, 0, ns));
  lab::PathBatch<TEST_EXECSPACE> b(batch, m, paths);
  EXPECT_EQ(b.total_steps(), 800);
  std::vector<std::vector<lab::PathRow>> rows(ns);
  b.run(100, [&](const std::vector<lab::PathRow>& r) {
    for (const auto& x : r) rows[x.specimen].push_back(x);
  });
  // Rows at steps 0, 100, ... and at each path's end (800, 600, 700: all on the grid).
  const std::vector<int64_t> last = {800, 600, 700};
  double solid = 0.0;
  for (int g = 0; g < base.n_grains(); ++g) solid += m[base.grains.morphology[g]].volume;
  for (int s = 0; s < ns; ++s) {
    ASSERT_EQ(rows[s].size(), size_t(last[s] / 100 + 1)) << "path " << s;
    EXPECT_EQ(rows[s].back().step, last[s]);
    EXPECT_TRUE(rows[s].back().path_end);
    for (size_t k = 0; k + 1 < rows[s].size(); ++k) EXPECT_FALSE(rows[s][k].path_end);
    // Void ratio: det h / V_solid - 1 of the cell now (held since its path's end).
    EXPECT_NEAR(rows[s].back().void_ratio, batch.cell_volume(s) / solid - 1.0, 1e-12);
  }
  // The cells: F = exp(integral of D). The engine integrates h step by step; its error
  // over n steps at strain eps is about eps^2 / (2 n) < 1e-7 here, hence 1e-6.
  const auto F = [&](int s, int i, int j) { return rows[s].back().strain[3 * i + j] + (i == j ? 1.0 : 0.0); };
  EXPECT_NEAR(F(0, 2, 2), std::exp(-0.01), 1e-6);
  EXPECT_NEAR(F(0, 0, 0), 1.0, 1e-12);
  EXPECT_NEAR(F(1, 0, 0), std::cosh(0.005), 1e-6);  // exp of the symmetric shear D t
  EXPECT_NEAR(F(1, 0, 1), std::sinh(0.005), 1e-6);
  EXPECT_NEAR(F(2, 0, 0), std::exp(-0.004), 1e-6);
  EXPECT_NEAR(F(2, 1, 1), std::exp(0.003), 1e-6);
  // Stress responses: the compressed cell's pressure rises; the shear strain eps_xy > 0
  // raises sigma_xy (tension positive; Voigt xx, yy, zz, yz, xz, xy).
  std::printf("compression: p %.4g -> %.4g Pa, Z %.3g -> %.3g; shear: sigma_xy %.4g -> %.4g Pa\n",
              rows[0].front().pressure, rows[0].back().pressure, rows[0].front().coordination,
              rows[0].back().coordination, rows[1].front().stress[5], rows[1].back().stress[5]);
  EXPECT_GT(rows[0].back().pressure, rows[0].front().pressure);
  EXPECT_GT(rows[1].back().stress[5] - rows[1].front().stress[5], 0.0);
  // Each cell of the batch against its path run alone: the cells bit for bit on every
  // backend (prescribed kinematics). The grains move bit for bit on host backends
  // (tstDemPeriodic), so the stresses are bitwise equal on one host thread; with more
  // threads the homogenization's array reduction splits the batch's contacts among the
  // threads otherwise than the single cell's, a rounding of 1e-12 of the stress at most
  // (measured below 1e-15 relative); on devices the atomic force scatter adds its
  // rounding (positions within 1e-12 m of overlaps ~1e-6 m: 1e-6 of the stress).
  const bool one_thread = test::bitwise_backend<TEST_EXECSPACE>() && TEST_EXECSPACE().concurrency() == 1;
  const double tolerance = test::bitwise_backend<TEST_EXECSPACE>() ? 1e-12 : 1e-6;
  double worst = 0.0;
  for (int s = 0; s < ns; ++s) {
    Engine alone(m, base);
    lab::PathBatch<TEST_EXECSPACE> one(alone, m, {paths[s]});
    std::vector<lab::PathRow> r1;
    one.run(100, [&](const std::vector<lab::PathRow>& r) { r1.insert(r1.end(), r.begin(), r.end()); });
    ASSERT_EQ(r1.size(), rows[s].size()) << "path " << s;
    double scale = 0.0;
    for (const auto& x : r1) scale = std::max(scale, std::fabs(x.pressure));
    for (size_t k = 0; k < r1.size(); ++k) {
      EXPECT_EQ(r1[k].step, rows[s][k].step);
      for (int c = 0; c < 9; ++c) EXPECT_EQ(r1[k].strain[c], rows[s][k].strain[c]) << "path " << s << " row " << k;
      for (int c = 0; c < 6; ++c) {
        worst = std::max(worst, std::fabs(r1[k].stress[c] - rows[s][k].stress[c]) / scale);
        if (one_thread)
          EXPECT_EQ(r1[k].stress[c], rows[s][k].stress[c]) << "path " << s << " row " << k;
        else
          EXPECT_NEAR(r1[k].stress[c], rows[s][k].stress[c], tolerance * scale) << "path " << s << " row " << k;
      }
    }
  }
  std::printf("batch against alone: largest stress difference %.3g of the largest pressure\n", worst);
}

TEST(TEST_CATEGORY, lab_cell_paths_continue_from_a_cursor_and_freeze_ended_cells) {
  const std::vector<morphology::LevelSetGrain> m = spheres();
  const dem::DemEngineState base = base_cell(m);
  const double dt = base.dt;
  const std::vector<lab::StrainPathTable> paths = {
      path({0, 800 * dt}, {{0, 0, 0, 0, 0, 0}, {0, 0, -0.01, 0, 0, 0}}),
      path({0, 300 * dt, 500 * dt}, {{0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0.004}, {0, 0, 0, 0, 0, 0.002}})};
  using Rows = std::vector<lab::PathRow>;
  const auto collect = [](Rows& into) {
    return [&into](const Rows& r) { into.insert(into.end(), r.begin(), r.end()); };
  };
  // Uninterrupted; the grains of the shear cell when its path ends (step 500).
  Rows whole;
  std::vector<Vec3d> at_end, after;
  {
    Engine e(m, dem::clone_specimen(base, 0, 2));
    lab::PathBatch<TEST_EXECSPACE> b(e, m, paths);
    b.run(100, [&](const Rows& r) {
      collect(whole)(r);
      for (const auto& x : r)
        if (x.specimen == 1 && x.path_end) at_end = e.grains_to_host().position;
    });
    after = e.grains_to_host().position;
  }
  // The ended cell is frozen: its grains do not move in the 300 steps after its end, while
  // the other cell's do.
  const int n1 = base.n_grains();
  ASSERT_EQ(at_end.size(), after.size());
  double moved_other = 0.0;
  for (size_t g = 0; g < after.size(); ++g) {
    if (static_cast<int>(g) >= n1) {
      for (int k = 0; k < 3; ++k) EXPECT_EQ(after[g][k], at_end[g][k]) << "frozen grain " << g;
    } else {
      moved_other = std::max(moved_other, std::fabs(after[g][2] - at_end[g][2]));
    }
  }
  EXPECT_GT(moved_other, 0.0);
  // Stopped at step 400 (a sample), saved with its cursor, continued by a new batch from
  // the saved state: the same rows (cells bit for bit on every backend, stresses on the
  // host backends; the continuation on devices within the atomic scatter's rounding).
  const test::StoppedBatch<TEST_EXECSPACE> sc = test::stop_and_continue<TEST_EXECSPACE>(m, base, 2, paths, 100, 400);
  test::expect_continued_rows(sc, 0.0, true);
}

TEST(TEST_CATEGORY, lab_cell_paths_stop_a_failing_cell_and_finish_the_others) {
  const std::vector<morphology::LevelSetGrain> m = spheres();
  const dem::DemEngineState base = base_cell(m);
  const double dt = base.dt;
  // Path 1 compresses its cell by 25% in 40 steps: node penetrations beyond the bound of
  // 0.2 of the radius set here (path 0's stay near 0.1 at 0.5 MPa).
  const std::vector<lab::StrainPathTable> paths = {
      path({0, 600 * dt}, {{0, 0, 0, 0, 0, 0}, {0, 0, -0.01, 0, 0, 0}}),
      path({0, 40 * dt, 600 * dt}, {{0, 0, 0, 0, 0, 0}, {0, 0, -0.25, 0, 0, 0}, {0, 0, -0.25, 0, 0, 0}})};
  using Rows = std::vector<lab::PathRow>;
  dem::DemEngineState two = dem::clone_specimen(base, 0, 2);
  two.setup.config.max_penetration_fraction = 0.2;
  Engine e(m, two);
  lab::PathBatch<TEST_EXECSPACE> b(e, m, paths);
  std::vector<int> reported;
  b.set_failure_handler([&](int s, const dem::DemFailure& f) {
    reported.push_back(s);
    std::printf("cell %d stopped: %s\n", s, f.what());
    EXPECT_GT(f.step(), base.steps);
  });
  Rows rows[2];
  b.run(100, [&](const Rows& r) {
    for (const auto& x : r) rows[x.specimen].push_back(x);
  });
  ASSERT_EQ(reported, std::vector<int>{1});
  EXPECT_EQ(b.failed()[0], 0);
  EXPECT_EQ(b.failed()[1], 1);
  EXPECT_FALSE(rows[1].empty());
  EXPECT_FALSE(rows[1].back().path_end);  // stopped before its end: no end row
  ASSERT_EQ(rows[0].size(), 7u);          // steps 0, 100, ..., 600
  EXPECT_TRUE(rows[0].back().path_end);
  // The surviving cell against its path alone: cells bit for bit on every backend; the
  // grains on the host backends (the stopped cell is frozen), so the stresses there too.
  Engine alone(m, base);
  lab::PathBatch<TEST_EXECSPACE> one(alone, m, {paths[0]});
  Rows r1;
  one.run(100, [&](const Rows& r) { r1.insert(r1.end(), r.begin(), r.end()); });
  ASSERT_EQ(r1.size(), rows[0].size());
  const bool bitwise = test::bitwise_backend<TEST_EXECSPACE>() && TEST_EXECSPACE().concurrency() == 1;
  for (size_t k = 0; k < r1.size(); ++k) {
    for (int c = 0; c < 9; ++c) EXPECT_EQ(r1[k].strain[c], rows[0][k].strain[c]) << "row " << k;
    for (int c = 0; c < 6; ++c) {
      if (bitwise)
        EXPECT_EQ(r1[k].stress[c], rows[0][k].stress[c]) << "row " << k;
      else
        EXPECT_NEAR(r1[k].stress[c], rows[0][k].stress[c], 1e-6 * std::fabs(r1[k].pressure)) << "row " << k;
    }
  }
  // Without a handler the failure ends the run.
  Engine e2(m, two);
  lab::PathBatch<TEST_EXECSPACE> b2(e2, m, paths);
  EXPECT_THROW(b2.run(100, {}), dem::DemFailure);
}

TEST(TEST_CATEGORY, lab_cell_paths_refuse_bad_batches) {
  const std::vector<morphology::LevelSetGrain> m = spheres();
  const dem::DemEngineState base = base_cell(m);
  Engine e(m, dem::clone_specimen(base, 0, 2));
  const lab::StrainPathTable p = path({0, 1e-3}, {{0, 0, 0, 0, 0, 0}, {0, 0, -0.01, 0, 0, 0}});
  EXPECT_THROW(lab::PathBatch<TEST_EXECSPACE>(e, m, {p}), Error);  // one path for two specimens
  lab::StrainPathTable q = p;
  q.eps[0][2] = 1e-3;  // a path must start from zero strain
  EXPECT_THROW(lab::PathBatch<TEST_EXECSPACE>(e, m, {p, q}), Error);
}

}  // namespace
