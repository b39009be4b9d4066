/// \file tstDemFailure.hpp
/// \brief Failure handling: a time step far above the stability limit blows a packing
///        up and the run stops with a DemFailure naming the step, the grains and "time
///        step"; a NaN velocity and a deep overlap are reported with their grains; the
///        run driver keeps the last good checkpoint intact (it restarts) and writes a
///        diagnostic snapshot.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <string>

#include "host/dem/DemCheckpoint.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/dem/DemRun.hpp"
#include "support/DemPackingSupport.hpp"
#include "support/ScratchDir.hpp"

namespace {

using namespace grainlab;

std::string scratch_dir(const std::string& name) {
  const auto dir = test::process_scratch_dir("grainlab_fail_" + std::string(TEST_EXECSPACE::name())) / name;
  std::filesystem::remove_all(dir);
  return dir.string();
}

/// The dense packing with dt = 5 sqrt(m_min / k_n) (250 x its usual step): beyond the
/// Verlet stability limit omega dt < 2 for a single contacting node.
dem::DemSetup exploding_setup() {
  dem::DemSetup s = test::dense_frictional_packing(31);
  s.config.dt_safety = 5.0;
  return s;
}

TEST(TEST_CATEGORY, dem_too_large_time_step_stops_with_named_grains_and_cause) {
  const std::vector<morphology::LevelSetGrain> morph = {test::packing_ellipsoid()};
  dem::DemEngine<TEST_EXECSPACE> e(morph, exploding_setup());
  bool failed = false;
  try {
    e.run(400);
  } catch (const dem::DemFailure& f) {
    failed = true;
    const std::string msg = f.what();
    EXPECT_NE(msg.find("time step"), std::string::npos) << msg;
    EXPECT_NE(msg.find("step " + std::to_string(f.step())), std::string::npos) << msg;
    EXPECT_NE(msg.find("grain"), std::string::npos) << msg;
    ASSERT_FALSE(f.grains().empty());
    EXPECT_NE(msg.find(std::to_string(f.grains()[0].grain)), std::string::npos) << msg;
    EXPECT_EQ(f.grains()[0].specimen, 0);
    EXPECT_EQ(f.step(), e.steps());
    EXPECT_GT(f.step(), 0);
  }
  EXPECT_TRUE(failed) << "dt_safety 5 on a dense packing must blow up within 400 steps";
}

TEST(TEST_CATEGORY, dem_non_finite_velocity_and_deep_overlap_are_reported) {
  const std::vector<morphology::LevelSetGrain> morph = {test::packing_ellipsoid()};
  {
    dem::DemEngine<TEST_EXECSPACE> e(morph, test::dense_frictional_packing(41));
    e.run(2);
    auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e.grains().velocity);
    v(7, 1) = std::numeric_limits<double>::quiet_NaN();
    Kokkos::deep_copy(e.grains().velocity, v);
    try {
      e.check_failure();
      ADD_FAILURE() << "a NaN velocity must be detected";
    } catch (const dem::DemFailure& f) {
      EXPECT_EQ(f.cause(), dem::DemFailureCause::NonFinite);
      ASSERT_FALSE(f.grains().empty());
      EXPECT_EQ(f.grains()[0].grain, 7) << f.what();
      EXPECT_NE(std::string(f.what()).find("grains 7 (specimen 0)"), std::string::npos) << f.what();
    }
  }
  {
    // Two ellipsoids (semi-axes 1.2, 1.0, 0.8 mm) 1.2 mm apart along x: the tip node of
    // the first sits at the second's centroid, 0.8 mm deep (0.67 x the bounding radius
    // 1.2 mm, bound 0.5): the first step's check reports the pair.
    dem::DemSetup s;
    s.materials = {test::material(2650.0, 1.0e4, 0.8e4, 0.5, 0.5)};
    dem::DemGrain a, b;
    b.position = {1.2e-3, 0.0, 0.0};
    s.grains = {a, b};
    dem::DemEngine<TEST_EXECSPACE> e(morph, s);
    try {
      e.step();
      ADD_FAILURE() << "a deep overlap must be detected";
    } catch (const dem::DemFailure& f) {
      EXPECT_EQ(f.cause(), dem::DemFailureCause::Overlap) << f.what();
      ASSERT_EQ(f.grains().size(), 2u) << f.what();
      EXPECT_EQ(f.grains()[0].grain, 0);
      EXPECT_EQ(f.grains()[1].grain, 1);
      EXPECT_NE(std::string(f.what()).find("grain pair (0, 1)"), std::string::npos) << f.what();
    }
    // The same with the checks off: no exception.
    s.config.check_interval = 0;
    dem::DemEngine<TEST_EXECSPACE> off(morph, s);
    EXPECT_NO_THROW(off.step());
  }
}

TEST(TEST_CATEGORY, dem_run_failure_keeps_last_good_checkpoint_which_restarts) {
  const std::vector<morphology::LevelSetGrain> morph = {test::packing_ellipsoid()};
  dem::DemRunOptions opt;
  opt.directory = scratch_dir("run");
  opt.checkpoint_every = 5;
  opt.progress = false;
  // 10 good steps (checkpoints at 5 and 10), then the same run continued with a time
  // step 250 x larger (5 x sqrt(m_min / k_n)) until it fails.
  dem::DemEngine<TEST_EXECSPACE> good(morph, test::dense_frictional_packing(31));
  opt.steps = 10;
  const dem::DemRunReport rep = dem::run_dem(good, morph, opt);
  EXPECT_EQ(rep.checkpoints, 2);
  dem::DemEngineState st = good.save_state();
  const double big_dt = 250.0 * st.dt;
  st.dt = big_dt;
  dem::DemEngine<TEST_EXECSPACE> bad(morph, st);
  opt.steps = 400;
  int64_t failed_at = -1;
  try {
    dem::run_dem(bad, morph, opt);
  } catch (const dem::DemFailure& f) {
    failed_at = f.step();
    const std::string msg = f.what();
    EXPECT_NE(msg.find("time step"), std::string::npos) << msg;
    EXPECT_FALSE(f.grains().empty());
  }
  ASSERT_GT(failed_at, 10) << "the continued run must fail";
  const std::string ck = dem::dem_checkpoint_path(opt.directory);
  EXPECT_TRUE(std::filesystem::exists(opt.directory + "/failure_step" + std::to_string(failed_at) + ".h5"));
  // The newest checkpoint is the last multiple of 5 before the failure (a good state),
  // the previous one 5 steps older; both read back intact.
  const dem::DemCheckpoint c = dem::read_dem_checkpoint(ck);
  EXPECT_EQ(c.state.steps, ((failed_at - 1) / 5) * 5);
  EXPECT_EQ(dem::read_dem_checkpoint(dem::dem_previous_checkpoint_path(opt.directory)).state.steps, c.state.steps - 5);
  // A write that fails (here: an inconsistent state, refused before any file is
  // touched) leaves the checkpoint as it was.
  dem::DemEngineState broken = c.state;
  broken.pairs.first.pop_back();
  EXPECT_THROW(dem::write_rotating_dem_checkpoint(opt.directory, broken, morph), Error);
  EXPECT_EQ(test::first_state_difference(dem::read_dem_checkpoint(ck).state, c.state), "");
  // Restarting from it with the same large step reproduces the failure at the same step
  // (bitwise continuation on host backends; on GPUs the atomic force scatter differs by
  // rounding, far too little to move the step at which the exponential blow-up crosses
  // the bound), after a clean check of the restored state.
  dem::DemEngineState again = c.state;
  again.dt = big_dt;
  dem::DemEngine<TEST_EXECSPACE> r(c.morphologies, again);
  EXPECT_NO_THROW(r.check_failure());
  int64_t refailed_at = -1;
  try {
    r.run(400);
  } catch (const dem::DemFailure& f) {
    refailed_at = f.step();
  }
  EXPECT_EQ(refailed_at, failed_at);
  std::filesystem::remove_all(opt.directory);
}

}  // namespace
