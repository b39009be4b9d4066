/// \file tstLabSettlePaths.hpp
/// \brief Settle segments of a path batch (host/lab/PathBatch, StrainPathTable::settle):
///        each specimen of a batch of periodic cells leaves its settle segment at the first
///        check where it meets the equilibrium criteria (measured per specimen in one
///        batched measure), so the specimens end their paths at their own steps; each
///        specimen's rows equal those of its path alone; a batch stopped inside a settle
///        segment continues from its cursor to the same rows; a segment that cannot settle
///        runs its longest duration and is reported as not met.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/dem/DemEngineState.hpp"
#include "host/lab/Equilibrium.hpp"
#include "host/lab/PathBatch.hpp"
#include "support/PathBatchSupport.hpp"
#include "support/PeriodicCellSupport.hpp"

namespace {

using namespace grainlab;
using Exec = TEST_EXECSPACE;
using Engine = dem::DemEngine<Exec>;
using Rows = std::vector<lab::PathRow>;

constexpr int64_t kCheck = 100;  // steps between settle checks

/// Criteria checked every kCheck steps: an unbalanced-force bound of 1e-3 (a tenth of the
/// default, so that settling takes several checks) and a kinetic-energy bound of 1e-2:
/// frictional spheres without rolling resistance keep rolling modes that the contact
/// damping does not remove (in this cell the skeleton's kinetic-energy ratio levels off
/// at about 5e-3 while the unbalanced-force ratio falls below 1e-4).
lab::EquilibriumCriteria criteria() {
  lab::EquilibriumCriteria c;
  c.check_every = kCheck;
  c.kinetic_energy_ratio = 1e-2;
  c.unbalanced_force_ratio = 1e-3;
  return c;
}

/// A strain path: eps_zz over `load` steps, then a settle of at most `settle` steps.
lab::StrainPathTable compress_and_settle(double dt, double eps_zz, int64_t load, int64_t settle) {
  lab::StrainPathTable p;
  p.name = "compress";
  const std::array<double, 6> z{}, e{0, 0, eps_zz, 0, 0, 0};
  p.t = {0, load * dt, (load + settle) * dt};
  p.eps = {z, e, e};
  p.settle = {0, 0, 1};
  return p;
}

/// Two strain paths of different rates and a stress probe, each settling after loading
/// (the probe also after unloading).
std::vector<lab::StrainPathTable> settle_paths(double dt) {
  std::vector<lab::StrainPathTable> p;
  p.push_back(compress_and_settle(dt, -0.002, 200, 8000));
  p.push_back(compress_and_settle(dt, -0.001, 600, 8000));
  p.push_back(lab::probe_path("probe", lab::ProbeControl::stress, lab::ProbePlane::rendulic, 60.0, 1.0e4, 400 * dt,
                              true, 8000 * dt));
  return p;
}

struct BatchRun {
  Rows rows;
  std::vector<lab::SettleRecord> settles;
};

BatchRun run_batch(const std::vector<morphology::LevelSetGrain>& m, const dem::DemEngineState& base,
                   const std::vector<lab::StrainPathTable>& paths) {
  Engine e(m, dem::clone_specimen(base, 0, static_cast<int>(paths.size())));
  lab::PathBatch<Exec> b(e, m, paths);
  b.set_equilibrium(criteria());
  BatchRun out;
  b.run(100, [&](const Rows& r) { out.rows.insert(out.rows.end(), r.begin(), r.end()); });
  out.settles = b.settle_records();
  EXPECT_TRUE(b.finished());
  return out;
}

TEST(TEST_CATEGORY, lab_settle_segments_end_at_equilibrium_per_specimen_and_equal_them_alone) {
  const auto& m = test::periodic_spheres();
  const dem::DemEngineState& base = test::consolidated_periodic_cell<Exec>();
  const std::vector<lab::StrainPathTable> paths = settle_paths(base.dt);
  const BatchRun batch = run_batch(m, base, paths);
  // Every settle segment (one per strain path, two for the probe) met the criteria at a
  // check on its grid, before its longest duration; the measures at its end meet them.
  ASSERT_EQ(batch.settles.size(), 4u);
  const lab::EquilibriumCriteria c = criteria();
  std::vector<int64_t> end_step(paths.size(), -1);
  int64_t longest = 0;
  for (const lab::SettleRecord& r : batch.settles) {
    longest = std::max(longest, r.steps);
    std::printf("specimen %d segment %d: settled %s after %lld steps (step %lld): %s\n", r.specimen, r.segment,
                r.met ? "by equilibrium" : "NOT", (long long)r.steps, (long long)r.step,
                lab::equilibrium_summary(r.state, c).c_str());
    EXPECT_TRUE(r.met);
    EXPECT_EQ(r.steps % kCheck, 0);
    EXPECT_GT(r.steps, 0);
    EXPECT_LT(r.steps, 8000);
    EXPECT_LT(r.state.unbalanced_force_ratio, c.unbalanced_force_ratio);
    EXPECT_LT(r.state.kinetic_energy_ratio, c.kinetic_energy_ratio);
    EXPECT_LT(r.state.stress_error, c.stress_tolerance);
    end_step[r.specimen] = std::max(end_step[r.specimen], r.step);
  }
  EXPECT_GT(longest, 2 * kCheck);  // the measures decide, not the first check
  // The batch ends with its last path, far before the settle segments' longest durations.
  EXPECT_LT(*std::max_element(end_step.begin(), end_step.end()), 8000);
  // The paths end where their last settle ended (the strain paths) or their unloading's
  // settle ended (the probe); the segments settle at their own steps.
  for (const lab::PathRow& r : batch.rows)
    if (r.path_end) {
      EXPECT_EQ(r.step, end_step[r.specimen]) << "specimen " << r.specimen;
    }
  std::vector<int64_t> settled_at;
  for (const lab::SettleRecord& r : batch.settles) settled_at.push_back(r.step);
  std::sort(settled_at.begin(), settled_at.end());
  EXPECT_GT(std::unique(settled_at.begin(), settled_at.end()) - settled_at.begin(), 1);  // not all at one step
  // Each specimen against its path alone: the same rows and settle steps; bit for bit on
  // one host thread (the equilibrium and stress measures sum a specimen's items in the
  // same order in a batch as alone); otherwise the servo's and measures' rounding: the
  // rows of tstLabMixedPaths' bounds, and the same settle steps.
  const bool one_thread = test::bitwise_backend<Exec>() && Exec().concurrency() == 1;
  for (int s = 0; s < static_cast<int>(paths.size()); ++s) {
    const BatchRun alone = run_batch(m, base, {paths[s]});
    Rows mine;
    for (const lab::PathRow& r : batch.rows)
      if (r.specimen == s) mine.push_back(r);
    std::vector<int64_t> a, b;
    for (const auto& r : alone.settles) a.push_back(r.step);
    for (const auto& r : batch.settles)
      if (r.specimen == s) b.push_back(r.step);
    EXPECT_EQ(a, b) << "specimen " << s;
    ASSERT_EQ(alone.rows.size(), mine.size()) << "specimen " << s;
    for (size_t k = 0; k < mine.size(); ++k) {
      EXPECT_EQ(alone.rows[k].step, mine[k].step);
      for (int q = 0; q < 6; ++q) {
        if (one_thread)
          EXPECT_EQ(alone.rows[k].stress[q], mine[k].stress[q]) << "specimen " << s << " row " << k;
        else
          EXPECT_NEAR(alone.rows[k].stress[q], mine[k].stress[q], 1e-6 * test::kPressure);
      }
      for (int q = 0; q < 9; ++q) {
        if (one_thread)
          EXPECT_EQ(alone.rows[k].strain[q], mine[k].strain[q]) << "specimen " << s << " row " << k;
        else
          EXPECT_NEAR(alone.rows[k].strain[q], mine[k].strain[q], 1e-9);
      }
    }
  }
}

TEST(TEST_CATEGORY, lab_settle_segments_continue_from_a_cursor) {
  const auto& m = test::periodic_spheres();
  const dem::DemEngineState& base = test::consolidated_periodic_cell<Exec>();
  std::vector<lab::StrainPathTable> paths = settle_paths(base.dt);
  paths.resize(2);
  // Stopped at step 300: specimen 0 in its settle segment (checked every 100 steps from
  // step 200), specimen 1 still loading.
  const test::StoppedBatch<Exec> sc = test::stop_and_continue<Exec>(
      m, base, 2, paths, 100, 300, [](lab::PathBatch<Exec>& b) { b.set_equilibrium(criteria()); });
  ASSERT_EQ(sc.cursor.segment.size(), 2u);
  EXPECT_EQ(sc.cursor.segment[0], 1);  // in its settle segment
  EXPECT_EQ(sc.cursor.segment[1], 0);
  test::expect_continued_rows(sc, test::kPressure, false);
  // A cursor without a segment schedule is refused for paths with settle segments.
  lab::PathCursor bad = sc.cursor;
  bad.segment.clear();
  bad.segment_end.clear();
  Engine e3(m, sc.saved);
  EXPECT_THROW(lab::PathBatch<Exec>(e3, m, paths, &bad), Error);
}

TEST(TEST_CATEGORY, lab_settle_segment_that_cannot_settle_runs_its_longest) {
  const auto& m = test::periodic_spheres();
  const dem::DemEngineState& base = test::consolidated_periodic_cell<Exec>();
  // A kinetic-energy bound no moving specimen meets: the settle runs all its 250 steps
  // (not a multiple of the check interval) and is reported as not met.
  Engine e(m, dem::clone_specimen(base, 0, 1));
  lab::PathBatch<Exec> b(e, m, {compress_and_settle(base.dt, -0.002, 200, 250)});
  lab::EquilibriumCriteria c = criteria();
  c.kinetic_energy_ratio = 1e-30;
  b.set_equilibrium(c);
  Rows rows;
  b.run(100, [&](const Rows& r) { rows.insert(rows.end(), r.begin(), r.end()); });
  ASSERT_EQ(b.settle_records().size(), 1u);
  const lab::SettleRecord& r = b.settle_records()[0];
  EXPECT_FALSE(r.met);
  EXPECT_EQ(r.steps, 250);
  EXPECT_EQ(r.step, 450);
  EXPECT_GT(r.state.kinetic_energy_ratio, 1e-30);
  ASSERT_FALSE(rows.empty());
  EXPECT_TRUE(rows.back().path_end);
  EXPECT_EQ(rows.back().step, 450);
  EXPECT_EQ(b.total_steps(), 450);
}

}  // namespace
