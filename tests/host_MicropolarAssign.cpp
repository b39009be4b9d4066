/// \file host_MicropolarAssign.cpp
/// \brief Micropolar closest-point assigners and data: FixedMetricAssigner and
///        ParameterFreeAssigner equal exhaustive scans with the fixed and the optimal
///        metric for several index kinds (ids equal, ties to the lower id), warm start
///        keeps tied previous points, the plate benchmark grid obeys the elastic law,
///        data sets round-trip through the file format, and bad input is refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "ddsolver/micropolar/MicropolarAssigners.hpp"
#include "ddsolver/micropolar/MicropolarData.hpp"
#include "ddsolver/micropolar/MicropolarElasticity.hpp"
#include "ddsolver/synthetic/Synthetic.hpp"
#include "support/MicropolarTestSupport.hpp"

using namespace grainlab;
using namespace grainlab::dd;
using grainlab::test::expect_error_containing;
using grainlab::test::random_micropolar_points;

namespace {

const MicropolarModuli kModuli{1.2e9, 0.8e9, 0.3e9, 2e6, 1e6, 3e6};

MicropolarMetricOptions metric_options(MicropolarDimension d, double r) {
  MicropolarMetricOptions o;
  o.dimension = d;
  o.reference = kModuli;
  o.bound_ratio = r;
  return o;
}

/// Exhaustive scan: smallest distance, ties to the lower id.
template <class Dist>
std::vector<int64_t> exhaustive(const MicropolarDataPoints& data, const std::vector<double>& states,
                                Dist dist, std::vector<double>& best_d) {
  const int w = data.layout().state();
  const int64_t nq = static_cast<int64_t>(states.size()) / w;
  std::vector<int64_t> ids(static_cast<size_t>(nq), -1);
  best_d.assign(static_cast<size_t>(nq), INFINITY);
  for (int64_t e = 0; e < nq; ++e)
    for (int64_t i = 0; i < data.n; ++i) {
      const double d = dist(&states[static_cast<size_t>(e * w)], data.point(i));
      if (d < best_d[static_cast<size_t>(e)])
        best_d[static_cast<size_t>(e)] = d, ids[static_cast<size_t>(e)] = i;
    }
  return ids;
}

std::string tmp_path(const std::string& name) {
  return ::testing::TempDir() + "grainlab_mp_" + std::to_string(::getpid()) + "_" + name;
}

/// Assign `queries` from a cold start and expect the ids and distances of the scan
/// (distances to 1e-12 relative: the same double expression); returns the metrics.
std::vector<MicropolarModuli> expect_scan_result(MicropolarAssigner& a, const MicropolarDataPoints& queries,
                                                 const std::vector<int64_t>& ref,
                                                 const std::vector<double>& ref_d, std::vector<int64_t>& ids,
                                                 std::vector<double>& dist) {
  std::vector<MicropolarModuli> m;
  ids.clear();
  a.assign(queries.values, ids, m, dist);
  EXPECT_EQ(ids, ref) << a.description();
  for (size_t e = 0; e < ids.size(); ++e) EXPECT_NEAR(dist[e], ref_d[e], 1e-12 * ref_d[e]) << a.description();
  return m;
}

}  // namespace

// FixedMetricAssigner = exhaustive scan with the fixed metric, for exact index kinds,
// 2D and 3D; distances to 1e-12 relative (both evaluate the same double expression).
TEST(MicropolarAssign, FixedMetricEqualsExhaustiveScan) {
  for (MicropolarDimension d : {MicropolarDimension::Plane, MicropolarDimension::Spatial}) {
    const MicropolarDataPoints data =
        random_micropolar_points(d, d == MicropolarDimension::Plane ? 3000 : 1000, 5);
    const MicropolarDataPoints queries = random_micropolar_points(d, 150, 6);
    const MicropolarMetric metric(metric_options(d, 1.0));
    std::vector<double> ref_d;
    const std::vector<int64_t> ref = exhaustive(
        data, queries.values, [&](const double* z, const double* y) { return metric.fixed_distance(z, y); },
        ref_d);
    for (const char* spec : {"flat", "kdtree:leaf=8", "bruteforce", "ivf:nlist=4,nprobe=4"}) {
      FixedMetricAssigner a(data, metric_options(d, 1.0), spec);
      std::vector<int64_t> ids;
      std::vector<double> dist;
      std::vector<MicropolarModuli> m = expect_scan_result(a, queries, ref, ref_d, ids, dist);
      for (const MicropolarModuli& me : m) ASSERT_EQ(me.kappa, kModuli.kappa);
      EXPECT_EQ(a.last_stats().changed, static_cast<int64_t>(ids.size()));
      // Second call warm-started from the answer: nothing changes.
      a.assign(queries.values, ids, m, dist);
      EXPECT_EQ(a.last_stats().changed, 0) << spec;
    }
  }
}

// ParameterFreeAssigner = exhaustive scan with the optimal metric (certified by the
// d_opt >= d_ref / r bound), for exact index kinds, 2D and 3D, r = 4; the metric
// returned is the minimiser of that pair (distance identical to the scan's).
TEST(MicropolarAssign, ParameterFreeEqualsExhaustiveScan) {
  for (MicropolarDimension d : {MicropolarDimension::Plane, MicropolarDimension::Spatial}) {
    const MicropolarDataPoints data =
        random_micropolar_points(d, d == MicropolarDimension::Plane ? 3000 : 800, 7);
    const MicropolarDataPoints queries = random_micropolar_points(d, 100, 8);
    const MicropolarMetric metric(metric_options(d, 4.0));
    std::vector<double> ref_d;
    const std::vector<int64_t> ref = exhaustive(
        data, queries.values, [&](const double* z, const double* y) { return metric.optimal_distance(z, y); },
        ref_d);
    for (const char* spec : {"flat", "kdtree:leaf=8", "bruteforce"}) {
      ParameterFreeAssigner a(data, metric_options(d, 4.0), spec, true, 4);
      std::vector<int64_t> ids;
      std::vector<double> dist;
      const std::vector<MicropolarModuli> m = expect_scan_result(a, queries, ref, ref_d, ids, dist);
      const int w = data.layout().state();
      for (size_t e = 0; e < ids.size(); ++e) {
        const double* z = &queries.values[e * static_cast<size_t>(w)];
        ASSERT_NEAR(grainlab::test::dense_distance(m[e], d, PlaneCondition::Strain, z, data.point(ids[e])),
                    dist[e], 1e-9 * dist[e])
            << spec;
      }
      EXPECT_TRUE(a.last_stats().certified);
      EXPECT_GT(a.last_stats().rounds, 1) << "the initial 4 candidates should not suffice everywhere";
      RecordProperty(
          std::string("candidates_per_query_") + spec + (d == MicropolarDimension::Plane ? "_2d" : "_3d"),
          std::to_string(double(a.last_stats().candidates) / double(ids.size())));
    }
  }
}

// r = 1: the parameter-free assigner is the fixed one. Duplicate data rows tie exactly:
// the lower id wins from a cold start, a warm start keeps the previous (higher) id.
TEST(MicropolarAssign, UnitRatioAndTies) {
  MicropolarDataPoints data = random_micropolar_points(MicropolarDimension::Plane, 500, 9);
  const MicropolarDataPoints queries = random_micropolar_points(MicropolarDimension::Plane, 50, 10);
  FixedMetricAssigner fixed(data, metric_options(MicropolarDimension::Plane, 1.0), "flat");
  ParameterFreeAssigner pf(data, metric_options(MicropolarDimension::Plane, 1.0), "flat");
  std::vector<int64_t> a, b;
  std::vector<MicropolarModuli> m;
  std::vector<double> da, db;
  fixed.assign(queries.values, a, m, da);
  pf.assign(queries.values, b, m, db);
  EXPECT_EQ(a, b);
  // Make row 400 a copy of row ids[0] (> 400 or < 400): exact tie.
  const int w = data.layout().state();
  const std::vector<double> q0(queries.values.begin(), queries.values.begin() + w);
  std::vector<int64_t> ids;
  pf.assign(q0, ids, m, da);
  const int64_t hi = std::max<int64_t>(ids[0], 400), lo = std::min<int64_t>(ids[0], 400);
  MicropolarDataPoints dup = data;
  std::copy_n(data.point(ids[0]), w, &dup.values[static_cast<size_t>(400 * w)]);
  ParameterFreeAssigner pf2(dup, metric_options(MicropolarDimension::Plane, 4.0), "kdtree");
  FixedMetricAssigner fx2(dup, metric_options(MicropolarDimension::Plane, 1.0), "kdtree");
  for (MicropolarAssigner* as :
       {static_cast<MicropolarAssigner*>(&pf2), static_cast<MicropolarAssigner*>(&fx2)}) {
    std::vector<int64_t> cold;
    as->assign(q0, cold, m, da);
    EXPECT_EQ(cold[0], lo) << as->description();
    std::vector<int64_t> warm{hi};
    as->assign(q0, warm, m, da);
    EXPECT_EQ(warm[0], hi) << as->description();
  }
}

// The plate benchmark grid: n^6 points, the stresses on the grid, strains and curvatures
// from the plane-stress law (C eps = sigma, D kappa = mu to round-off 1e-12 relative).
TEST(MicropolarData, PlaneGridObeysElasticLawAndRoundTrips) {
  MicropolarPlaneGrid g;
  g.lo = {-1e6, -2e5, -2e5, -1e6, -10.0, -10.0};
  g.hi = {1e6, 2e5, 3e5, 2e6, 10.0, 20.0};
  g.n = 3;
  const MicropolarDataPoints p = micropolar_plane_grid_points(kModuli, PlaneCondition::Stress, g);
  ASSERT_EQ(p.n, 729);
  const Eigen::MatrixXd C =
      grainlab::test::dense_C(kModuli, MicropolarDimension::Plane, PlaneCondition::Stress);
  const Eigen::MatrixXd D = grainlab::test::dense_D(kModuli, MicropolarDimension::Plane);
  for (int64_t i = 0; i < p.n; ++i) {
    const Eigen::Map<const Eigen::VectorXd> v(p.point(i), 12);
    EXPECT_LE((C * v.segment(0, 4) - v.segment(6, 4)).norm(), 1e-12 * (1 + v.segment(6, 4).norm()));
    EXPECT_LE((D * v.segment(4, 2) - v.segment(10, 2)).norm(), 1e-12 * (1 + v.segment(10, 2).norm()));
  }
  EXPECT_EQ(p.point(0)[6], -1e6);         // first point: lower corner, sigma11 fastest
  EXPECT_EQ(p.point(1)[6], 0.0);          // sigma11 second level
  EXPECT_EQ(p.point(p.n - 1)[11], 20.0);  // last point: upper corner
  const std::vector<std::string> cols = micropolar_columns(MicropolarDimension::Plane);
  ASSERT_EQ(cols.size(), 12u);
  EXPECT_EQ(cols[4], "kap_31");
  EXPECT_EQ(cols[11], "mu_32");
  EXPECT_EQ(micropolar_columns(MicropolarDimension::Spatial).size(), 36u);
  const std::string path = tmp_path("grid.h5");
  io::write_material_dataset(path, micropolar_dataset(p));
  const MicropolarDataPoints back =
      gather_micropolar_points(io::read_material_dataset(path), MicropolarDimension::Plane, path);
  EXPECT_EQ(back.values, p.values);
  std::remove(path.c_str());
}

// Bad input: Cauchy data (no couple-stress columns), a missing column, data of the wrong
// width, a NaN data row (named), a non-finite local state (named), a plane-stress metric
// family, dimension mismatch, previous ids out of range.
TEST(MicropolarAssign, BadInputRefused) {
  const io::MaterialDataSet cauchy =
      elastic_grid_dataset(isotropic_stiffness_young(1e9, 0.3), {0, 1}, {0, 0}, {1e-3, 1e-3}, 3);
  expect_error_containing([&] { gather_micropolar_points(cauchy, MicropolarDimension::Plane, "plate.h5"); },
                          "plate.h5: material data set has no column 'gam_11': it holds Cauchy states");
  io::MaterialDataSet partial = micropolar_dataset(random_micropolar_points(MicropolarDimension::Plane, 5, 1));
  partial.columns[10] = "other";  // mu_31 missing
  expect_error_containing([&] { gather_micropolar_points(partial, MicropolarDimension::Plane, "p.h5"); },
                          "p.h5: material data set has no column 'mu_31'");
  MicropolarDataPoints bad = random_micropolar_points(MicropolarDimension::Plane, 20, 2);
  bad.values.pop_back();
  expect_error_containing(
      [&] { FixedMetricAssigner a(bad, metric_options(MicropolarDimension::Plane, 1), "flat"); },
      "values for 20 points of 12 components");
  bad = random_micropolar_points(MicropolarDimension::Plane, 20, 2);
  bad.values[7 * 12 + 3] = std::nan("");
  expect_error_containing(
      [&] { ParameterFreeAssigner a(bad, metric_options(MicropolarDimension::Plane, 2), "flat"); },
      "micropolar data point (row) 7 has a non-finite value in state component 3");
  const MicropolarDataPoints good = random_micropolar_points(MicropolarDimension::Plane, 20, 2);
  MicropolarMetricOptions ps = metric_options(MicropolarDimension::Plane, 2);
  ps.plane = PlaneCondition::Stress;
  expect_error_containing([&] { FixedMetricAssigner a(good, ps, "flat"); }, "plane-strain form");
  expect_error_containing(
      [&] { FixedMetricAssigner a(good, metric_options(MicropolarDimension::Spatial, 1), "flat"); },
      "the data are 2D states, the metric is 3D");
  ParameterFreeAssigner a(good, metric_options(MicropolarDimension::Plane, 2), "flat");
  std::vector<double> states(24, 0.0);
  states[12 + 5] = INFINITY;
  std::vector<int64_t> ids;
  std::vector<MicropolarModuli> m;
  std::vector<double> dist;
  expect_error_containing([&] { a.assign(states, ids, m, dist); },
                          "local state of material point 1 is not finite");
  states[17] = 0;
  expect_error_containing([&] { a.assign(std::vector<double>(13, 0.0), ids, m, dist); },
                          "not whole states of 12");
  ids = {0, 20};
  expect_error_containing([&] { a.assign(states, ids, m, dist); }, "previous id 20 of material point 1");
  expect_error_containing(
      [&] { FixedMetricAssigner f(good, metric_options(MicropolarDimension::Plane, 1), "nosuch"); },
      "micropolar closest-point index 'nosuch'");
}

// The certified tracker of the Cauchy assigner (core/Assigner.hpp) answers the fixed
// metric's assignments as the exhaustive scan does while the states move; the
// parameter-free assigner, which certifies its own candidate lists, refuses it.
TEST(MicropolarAssign, FixedMetricTrackerEqualsExhaustiveScan) {
  const MicropolarDimension d = MicropolarDimension::Plane;
  const MicropolarDataPoints data = random_micropolar_points(d, 2000, 5);
  MicropolarDataPoints queries = random_micropolar_points(d, 100, 6);
  const MicropolarMetric metric(metric_options(d, 1.0));
  FixedMetricAssigner a(data, metric_options(d, 1.0), "flat");
  search::TrackerOptions to;
  to.list_size = 8;
  a.set_tracker(true, to);
  std::vector<int64_t> ids;
  std::vector<double> dist;
  std::vector<MicropolarModuli> m;
  for (int round = 0; round < 3; ++round) {
    std::vector<double> ref_d;
    const std::vector<int64_t> ref = exhaustive(
        data, queries.values, [&](const double* z, const double* y) { return metric.fixed_distance(z, y); },
        ref_d);
    a.assign(queries.values, ids, m, dist);
    EXPECT_EQ(ids, ref) << "round " << round;
    EXPECT_EQ(a.last_tracker_stats().queries, 100) << "round " << round;
    for (double& v : queries.values) v *= 1.01;
  }
  ParameterFreeAssigner p(data, metric_options(d, 2.0), "flat");
  expect_error_containing([&] { p.set_tracker(true); }, "the certified tracker serves the fixed metric only");
  p.set_tracker(false);
}

// Internal-variable history (the Cauchy parametrization of thesis Eq. 4.17, for the
// micropolar continuum): two copies of the data differ only in q (0 and 1); both metrics
// assign the scan's closest state from the copy whose q matches the material point's
// converged q, report the Eq. 6.9 distance, and a commit takes the assigned q.
TEST(MicropolarAssign, InternalVariablesSelectTheMatchingCopy) {
  const MicropolarDimension d = MicropolarDimension::Plane;
  const MicropolarDataPoints base = random_micropolar_points(d, 600, 9);
  const MicropolarDataPoints queries = random_micropolar_points(d, 40, 10);
  MicropolarDataPoints data = base;
  data.n = 2 * base.n;
  data.values.insert(data.values.end(), base.values.begin(), base.values.end());
  std::vector<double> q(static_cast<size_t>(data.n), 0.0);
  std::fill(q.begin() + base.n, q.end(), 1.0);
  HistorySpec spec;
  spec.mode = HistoryMode::InternalVariables;
  spec.groups = {{"q", {"q"}, 0.0}};
  for (double r : {1.0, 4.0}) {
    const MicropolarMetric metric(metric_options(d, r));
    std::vector<double> ref_d;
    const std::vector<int64_t> ref = exhaustive(
        base, queries.values,
        [&](const double* z, const double* y) {
          return r == 1.0 ? metric.fixed_distance(z, y) : metric.optimal_distance(z, y);
        },
        ref_d);
    for (double q0 : {0.0, 1.0}) {
      MicropolarInternalVariables iv(spec, 1, q, {0.0}, {q0}, 40);
      std::unique_ptr<MicropolarIndexedAssigner> a;
      if (r == 1.0)
        a = std::make_unique<FixedMetricAssigner>(data, metric_options(d, r), "flat", true, nullptr, &iv);
      else
        a = std::make_unique<ParameterFreeAssigner>(data, metric_options(d, r), "flat", true, 16, nullptr,
                                                    &iv);
      std::vector<int64_t> ids;
      std::vector<double> dist;
      std::vector<MicropolarModuli> m;
      a->assign(queries.values, ids, m, dist);
      const int64_t offset = q0 == 1.0 ? base.n : 0;
      for (size_t e = 0; e < ids.size(); ++e) {
        EXPECT_EQ(ids[e], ref[e] + offset) << "r " << r << " q0 " << q0 << " point " << e;
        EXPECT_NEAR(dist[e], ref_d[e], 1e-12 * ref_d[e]) << "r " << r << " point " << e;
      }
      EXPECT_NE(a->description().find("internal-variable history"), std::string::npos) << a->description();
      iv.commit(ids);
      for (int64_t e = 0; e < iv.points(); ++e) EXPECT_EQ(iv.state(e)[0], q0);
    }
  }
  expect_error_containing(
      [&] {
        MicropolarInternalVariables(spec, 1, q, {0.0}, {0.0, 1.0}, 4);
      },
      "1 weights and 2 initial values");
}
