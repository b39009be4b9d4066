/// \file tstLabPeriodicRecipe.hpp
/// \brief A periodic lab recipe end to end (tests/data/lab_periodic.toml, `[run] boundary =
///        "periodic"`): periodic insertion of 64 spheres, isotropic consolidation to 50 kPa,
///        drained triaxial compression at constant lateral stress, back to isotropic, simple
///        shear at constant normal stress; the run folder of a wall-bounded run (manifest,
///        time series, material data, periodic checkpoints, snapshots, plots). And a
///        periodic consolidation to a target void ratio (tests/data/lab_periodic_void_ratio.toml):
///        reached by the friction search, the trials monotone in friction, an unreachable
///        target reported as not reached with the frictionless end.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "host/app/lab/LabRun.hpp"
#include "host/common/Error.hpp"
#include "host/dem/DemCheckpoint.hpp"
#include "support/TestData.hpp"

namespace {

using namespace grainlab;
using namespace grainlab::lab;

using test::test_data_file;

/// Column `name` of the rows of stage `stage` of a run's timeseries.csv.
std::vector<double> series_column(const std::string& csv, const std::string& stage, const std::string& name) {
  std::ifstream in(csv);
  std::string line, cell;
  std::getline(in, line);
  std::stringstream header(line);
  int col = -1;
  for (int k = 0; std::getline(header, cell, ','); ++k)
    if (cell == name) col = k;
  EXPECT_GE(col, 0) << name;
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::vector<std::string> cells;
    while (std::getline(row, cell, ',')) cells.push_back(cell);
    if (col >= 0 && !cells.empty() && cells[0] == stage) out.push_back(std::stod(cells[col]));
  }
  return out;
}

bool nonempty(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  return in.good() && in.tellg() > 0;
}

TEST(TEST_CATEGORY, lab_periodic_recipe_runs_consolidation_triaxial_and_simple_shear) {
  const LabRecipe recipe = parse_lab_recipe(test_data_file("lab_periodic.toml"));
  ASSERT_TRUE(recipe.periodic);
  LabRunOptions o;
  o.directory =
      cat("lab_periodic_run_", ::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name(),
          "_", getpid());
  o.progress = false;
  const LabRunRecord rec = run_lab_recipe<TEST_EXECSPACE>(recipe, o);
  ASSERT_EQ(rec.status, "completed");
  ASSERT_EQ(rec.stages.size(), 5u);
  for (const StageRecord& s : rec.stages)
    std::printf("%s: %lld steps, %.3g s wall; %s; work_lw %.4g J, thermo residual %.3g\n", s.name.c_str(),
                (long long)s.report.steps, s.report.wall_seconds, s.report.summary.c_str(), s.work_lw,
                s.thermo_residual);
  const double p = 50e3;
  // Consolidations: the Love-Weber normal stresses within the stage's stress tolerance
  // (1%) of 50 kPa and the equilibrium criteria met (unbalanced-force ratio < 1e-2,
  // kinetic-energy ratio < 5e-2, the recipe's bounds).
  for (int k : {1, 3}) {
    const StageReport& r = rec.stages[k].report;
    EXPECT_TRUE(r.equilibrium_met) << r.summary;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(-r.final_sample.wall_stress[a], p, 0.01 * p) << r.summary;
    EXPECT_LT(r.final_sample.unbalanced_force_ratio, 1e-2) << r.summary;
    EXPECT_LT(r.final_sample.kinetic_energy_ratio, 5e-2) << r.summary;
  }
  // Triaxial: 1% axial strain reached (the stop is checked every step; one step changes
  // the strain by < 1e-5), lateral stresses held within 2% at every sample (the
  // acceptance bound of the periodic servo tests, tstPeriodicControl, at the same
  // I <= 1e-3; measured 0.5%), the axial stress the major principal stress (measured
  // 77 kPa: > 1.3 x 50 kPa) and a deviator mobilized from the isotropic state (q from < 1%
  // of p, the consolidation's tolerance, to q/p > 0.3, measured 0.45), the inertial number
  // within its bound (the cap uses the pressure at the start of each step: 1% slack).
  const StageReport& tri = rec.stages[2].report;
  EXPECT_TRUE(tri.equilibrium_met) << tri.summary;
  EXPECT_NEAR(tri.final_sample.strain[2], -0.01, 1e-4) << tri.summary;
  for (int a = 0; a < 2; ++a) EXPECT_NEAR(-tri.final_sample.wall_stress[a], p, 0.02 * p) << tri.summary;
  EXPECT_LT(rec.stages[1].report.final_sample.q, 0.01 * p);
  EXPECT_GT(-tri.final_sample.wall_stress[2], 1.3 * p) << tri.summary;
  EXPECT_GT(tri.final_sample.q, 0.3 * tri.final_sample.p) << tri.summary;
  const std::string csv = o.directory + "/timeseries.csv";
  for (const char* c : {"sig_xx", "sig_yy"})
    for (double v : series_column(csv, "compression", c)) EXPECT_NEAR(-v, p, 0.02 * p) << c;
  EXPECT_LE(tri.max_inertial_number, 1e-3 * 1.01) << tri.summary;
  // Simple shear: sigma_yy held within 2% of 50 kPa at every sample (same bound; measured
  // 0.2%) and a shear stress mobilized (|sigma_xy| > 0.1 sigma_n at 1%: measured 0.32;
  // 0.19 in tstPeriodicControl's 27-sphere cell at 100 kPa).
  const StageReport& sh = rec.stages[4].report;
  EXPECT_TRUE(sh.equilibrium_met) << sh.summary;
  EXPECT_NEAR(-sh.final_sample.wall_stress[1], p, 0.02 * p) << sh.summary;
  for (double v : series_column(csv, "shear", "sig_yy")) EXPECT_NEAR(-v, p, 0.02 * p);
  double tau = 0;
  for (double v : series_column(csv, "shear", "lw_xy")) tau = std::max(tau, std::fabs(v));
  EXPECT_GT(tau, 0.1 * p) << sh.summary;
  EXPECT_LE(sh.max_inertial_number, 1e-3 * 1.01) << sh.summary;
  // Energy balance of the loading stages (thesis Eq. 4.23) with the work of the
  // Love-Weber stress on the cell's velocity gradient: the gap is the out-of-balance
  // forces, O(I^2); the 2% bound of tstPeriodicControl at the same I <= 1e-3.
  for (int k : {2, 4}) EXPECT_LT(std::fabs(rec.stages[k].thermo_residual), 0.02) << rec.stages[k].name;
  // The run folder of a wall-bounded run; the checkpoints hold the periodic cell.
  for (const char* f : {"manifest.json", "recipe.toml", "timeseries.csv", "timeseries.h5", "material_data.h5",
                        "summary.txt", "snapshots/series.xdmf", "plots/q_over_p.png", "plots/stress_path.png",
                        "checkpoints/1_insertion.h5", "checkpoints/5_shear.h5"})
    EXPECT_TRUE(nonempty(o.directory + "/" + f)) << f;
  const dem::DemCheckpoint c = dem::read_dem_checkpoint(o.directory + "/checkpoints/5_shear.h5");
  EXPECT_TRUE(c.state.setup.specimens[0].periodic);
  ASSERT_EQ(rec.triaxial.size(), 1u);
  EXPECT_GT(rec.triaxial[0].figures.peak_friction_angle, 0.0);  // sigma_a > sigma_r
}

/// (friction, void ratio) of every trial in a stage summary, from the search's
/// VoidRatioSearch::describe() ("mu=0 -> e=0.61, mu=0.4 -> e=0.74, ...").
std::vector<std::pair<double, double>> search_trials(const std::string& summary) {
  std::vector<std::pair<double, double>> t;
  const std::regex trial("mu=([-+0-9.eE]+) -> e=([-+0-9.eE]+)");
  for (auto it = std::sregex_iterator(summary.begin(), summary.end(), trial); it != std::sregex_iterator();
       ++it)
    t.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  return t;
}

TEST(TEST_CATEGORY, lab_periodic_consolidation_reaches_target_void_ratio) {
  const LabRecipe recipe = parse_lab_recipe(test_data_file("lab_periodic_void_ratio.toml"));
  ASSERT_TRUE(recipe.periodic);
  LabRunOptions o;
  o.directory =
      cat("lab_periodic_e_", ::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name(), "_",
          getpid());
  o.progress = false;
  const LabRunRecord rec = run_lab_recipe<TEST_EXECSPACE>(recipe, o);
  ASSERT_EQ(rec.status, "completed");
  ASSERT_EQ(rec.stages.size(), 3u);
  for (const StageRecord& s : rec.stages)
    std::printf("%s: %lld steps, %.3g s wall; %s\n", s.name.c_str(), (long long)s.report.steps,
                s.report.wall_seconds, s.report.summary.c_str());
  const ConsolidateStage& want = std::get<ConsolidateStage>(recipe.stages[1].stage);
  const StageReport& r = rec.stages[1].report;
  // The void ratio of the stage's final state computed independently of the homogenizer:
  // cell volume det h of the stage's checkpoint over the sum of the grains' morphology
  // volumes, minus one.
  const dem::DemCheckpoint c = dem::read_dem_checkpoint(o.directory + "/checkpoints/2_to_target.h5");
  const std::vector<double>& h = c.state.cell_h;
  ASSERT_EQ(h.size(), 9u);
  const double volume = h[0] * (h[4] * h[8] - h[5] * h[7]) - h[1] * (h[3] * h[8] - h[5] * h[6]) +
                        h[2] * (h[3] * h[7] - h[4] * h[6]);
  double solid = 0;
  for (int m : c.state.grains.morphology) solid += c.morphologies[m].volume;
  const double e = volume / solid - 1.0;
  EXPECT_NEAR(e, r.final_sample.void_ratio, 1e-9 * e);  // the same quantity (round-off)
  // Reached: within the requested absolute tolerance of the target, with the equilibrium
  // criteria of the stage met (equilibrium_met needs both).
  EXPECT_NEAR(e, want.target_void_ratio, want.void_ratio_tolerance) << r.summary;
  EXPECT_TRUE(r.equilibrium_met) << r.summary;
  EXPECT_NE(r.summary.find(": reached)"), std::string::npos) << r.summary;
  EXPECT_LT(r.final_sample.unbalanced_force_ratio, want.equilibrium.unbalanced_force_ratio) << r.summary;
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(-r.final_sample.wall_stress[a], want.pressure,
                want.equilibrium.stress_tolerance * want.pressure)
        << r.summary;
  // The trials: the two ends of the bracket [0, material mu] first, then at least one
  // secant trial between them (the target is inside the bracket). Physics: a higher
  // consolidation friction holds a looser structure, so the void ratio grows with the
  // friction over all trials, up to the scatter of one 100-grain consolidation: runs that
  // differ only in rounding (Serial against two OpenMP threads) gave e = 0.681 and 0.660
  // at the same secant friction (0.34), so two trials closer than 0.025 in e are not
  // ordered by the physics.
  std::vector<std::pair<double, double>> t = search_trials(r.summary);
  ASSERT_GE(t.size(), 3u) << r.summary;
  EXPECT_EQ(t[0].first, 0.0);
  EXPECT_EQ(t[1].first, recipe.material.mu);
  EXPECT_LT(t[0].second, want.target_void_ratio) << r.summary;
  EXPECT_GT(t[1].second, want.target_void_ratio) << r.summary;
  std::sort(t.begin(), t.end());
  for (size_t k = 1; k < t.size(); ++k) EXPECT_GE(t[k].second, t[k - 1].second - 0.025) << r.summary;
  EXPECT_EQ(c.state.setup.materials[0].mu, recipe.material.mu);  // material friction restored
  // The next stage continues from the reached state: a target below the frictionless void
  // ratio of that state is out of reach; the search stops after the two ends of the
  // bracket and reports it, with the denser (frictionless) end as the stage's result.
  const ConsolidateStage& dense = std::get<ConsolidateStage>(recipe.stages[2].stage);
  const StageReport& u = rec.stages[2].report;
  const std::vector<std::pair<double, double>> tu = search_trials(u.summary);
  EXPECT_FALSE(u.equilibrium_met) << u.summary;
  EXPECT_NE(u.summary.find("NOT reached"), std::string::npos) << u.summary;
  EXPECT_NE(u.summary.find("outside the void ratios"), std::string::npos) << u.summary;
  EXPECT_NE(u.summary.find("consolidation friction 0,"), std::string::npos) << u.summary;
  ASSERT_EQ(tu.size(), 2u) << u.summary;
  EXPECT_GT(tu[0].second, dense.target_void_ratio + dense.void_ratio_tolerance) << u.summary;
  EXPECT_LE(tu[0].second, tu[1].second) << u.summary;
  EXPECT_GT(u.final_sample.void_ratio, dense.target_void_ratio + dense.void_ratio_tolerance) << u.summary;
}

}  // namespace
