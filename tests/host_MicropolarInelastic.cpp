/// \file host_MicropolarInelastic.cpp
/// \brief Inelastic micropolar data-driven solves (thesis section 6.4, Eqs. 6.30-6.32):
///        the restricted assigners (fixed and parameter-free metric, with and without the
///        dissipation coordinate, exact index kinds) equal a brute-force scan over the
///        admissible subset, also where the unrestricted nearest point is inadmissible;
///        "no admissible point" is refused naming the material point; a loading-unloading
///        patch on data of a hardening elastoplastic law follows the elastic unloading
///        branch and accumulates the law's dissipation, which it does not without history.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "ddsolver/micropolar/MicropolarAssigners.hpp"
#include "ddsolver/micropolar/MicropolarData.hpp"
#include "ddsolver/micropolar/MicropolarSolver.hpp"
#include "ddsolver/synthetic/MicropolarPlasticData.hpp"
#include "host/fem/MicropolarPoints.hpp"
#include "host/fem/StructuredMesh.hpp"
#include "support/MicropolarTestSupport.hpp"

using namespace grainlab;
using namespace grainlab::dd;
using grainlab::test::expect_error_containing;

namespace {

const MicropolarModuli kModuli{1.0e9, 1.0e9, 0.5e9, 0.0, 0.5e7, 0.5e7};
constexpr MicropolarDimension kPlane = MicropolarDimension::Plane;

MicropolarMetricOptions metric_options(double r, MicropolarDimension d = kPlane) {
  MicropolarMetricOptions o;
  o.dimension = d;
  o.reference = kModuli;
  o.bound_ratio = r;
  return o;
}

/// A history over `data` with random A, D columns of the magnitude of the work terms
/// (|sigma| |d eps| ~ 1e3 Pa) and each material point committed to a random data point.
MicropolarEnergyHistory random_history(const HistorySpec& spec, const MicropolarDataPoints& data,
                                       int64_t points, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 2e3);
  std::vector<double> A(static_cast<size_t>(data.n)), D(static_cast<size_t>(data.n));
  for (int64_t i = 0; i < data.n; ++i) A[static_cast<size_t>(i)] = U(rng), D[static_cast<size_t>(i)] = U(rng);
  MicropolarEnergyHistory h(spec, data.layout(), A, D, points);
  std::uniform_int_distribution<int64_t> pick(0, data.n - 1);
  std::vector<int64_t> ids(static_cast<size_t>(points));
  std::vector<double> y;
  for (auto& id : ids) {
    id = pick(rng);
    y.insert(y.end(), data.point(id), data.point(id) + data.layout().state());
  }
  h.commit(ids, y);
  return h;
}

}  // namespace

// Restricted assignment = brute-force scan over the admissible subset (cold start: the
// minimum itself; ids equal, distances to 1e-12 relative, the same double expressions),
// for both metrics (r = 1 fixed, r = 3 parameter-free), energy_weight 0 (filter only) and
// 5000 (dissipation coordinate w D / sqrt(c), c the mean eigenvalue of C computed here from
// the dense tensor; a weight at which the dissipation term changes some answers), flat and k-d tree indices,
// 2D and 3D. The random histories make much of the data inadmissible per point, so the unrestricted nearest
// point is often inadmissible: such cases must occur and be answered by another (admissible) point. An
// approximate index (HNSW, 2D) is not certified but returns admissible points only.
TEST(MicropolarInelastic, RestrictedAssignmentEqualsAdmissibleScan) {
  for (MicropolarDimension d : {kPlane, MicropolarDimension::Spatial}) {
    const bool plane = d == kPlane;
    const MicropolarDataPoints data = test::random_micropolar_points(d, plane ? 2000 : 600, 21);
    const int64_t M = plane ? 60 : 30;
    const MicropolarDataPoints queries = test::random_micropolar_points(d, M, 22);
    const int w = data.layout().state();
    const double c = test::dense_C(kModuli, d, PlaneCondition::Strain).trace() / data.layout().strain;
    for (double weight : {0.0, 5000.0}) {
      HistorySpec spec;
      spec.mode = HistoryMode::Energy;
      spec.energy_weight = weight;
      const MicropolarEnergyHistory h = random_history(spec, data, M, 23);
      for (double r : {1.0, 3.0}) {
        const MicropolarMetric metric(metric_options(r, d));
        int64_t unrestricted_inadmissible = 0, moved_by_dissipation = 0;
        std::vector<int64_t> ref(static_cast<size_t>(M), -1);
        std::vector<double> ref_mech(static_cast<size_t>(M));
        for (int64_t e = 0; e < M; ++e) {
          const double* z = queries.point(e);
          double best = INFINITY, best_all = INFINITY, best_mech = INFINITY;
          int64_t nearest_all = -1, nearest_mech = -1;
          for (int64_t i = 0; i < data.n; ++i) {
            const double mech = r == 1.0 ? metric.fixed_distance(z, data.point(i))
                                         : metric.optimal_distance(z, data.point(i));
            const double dD = weight / std::sqrt(c) * (h.data_dissipation(i) - h.state(e).D);
            const double total = mech + dD * dD;
            if (total < best_all) best_all = total, nearest_all = i;
            if (!h.admissible(e, data.point(i), i)) continue;
            if (mech < best_mech) best_mech = mech, nearest_mech = i;
            if (total < best)
              best = total, ref[static_cast<size_t>(e)] = i, ref_mech[static_cast<size_t>(e)] = mech;
          }
          ASSERT_GE(ref[static_cast<size_t>(e)], 0);
          if (!h.admissible(e, data.point(nearest_all), nearest_all)) ++unrestricted_inadmissible;
          moved_by_dissipation += nearest_mech != ref[static_cast<size_t>(e)];
        }
        EXPECT_GT(unrestricted_inadmissible, 0) << "no query exercises the restriction";
        if (weight > 0) {
          EXPECT_GT(moved_by_dissipation, 0) << "the dissipation term changes no answer";
        }
        for (const char* spec_index : {"flat", "kdtree:leaf=8", "hnsw"}) {
          const bool approximate = std::string(spec_index) == "hnsw";
          if (approximate && !plane) continue;
          std::unique_ptr<MicropolarIndexedAssigner> a;
          if (r == 1.0)
            a = std::make_unique<FixedMetricAssigner>(data, metric_options(r, d), spec_index, true, &h);
          else
            a = std::make_unique<ParameterFreeAssigner>(data, metric_options(r, d), spec_index, true, 4, &h);
          EXPECT_EQ(a->index().dims(), w + (weight > 0 ? 1 : 0));
          std::vector<int64_t> ids;
          std::vector<MicropolarModuli> m;
          std::vector<double> dist;
          a->assign(queries.values, ids, m, dist);
          if (approximate) {
            // Approximate candidate lists are trusted (not certified), but every answer
            // must still be admissible.
            EXPECT_FALSE(a->last_stats().certified);
            for (int64_t e = 0; e < M; ++e)
              EXPECT_TRUE(
                  h.admissible(e, data.point(ids[static_cast<size_t>(e)]), ids[static_cast<size_t>(e)]));
            continue;
          }
          EXPECT_EQ(ids, ref) << a->description() << ", weight " << weight;
          for (int64_t e = 0; e < M; ++e)
            EXPECT_NEAR(dist[static_cast<size_t>(e)], ref_mech[static_cast<size_t>(e)],
                        1e-12 * ref_mech[static_cast<size_t>(e)]);
          EXPECT_TRUE(a->last_stats().certified);
          std::printf(
              "%s %s weight %.0f: %lld of %lld unrestricted nearest inadmissible, %.1f candidates/query, "
              "%d rounds\n",
              plane ? "2D" : "3D", a->description().c_str(), weight,
              static_cast<long long>(unrestricted_inadmissible), static_cast<long long>(M),
              double(a->last_stats().candidates) / M, a->last_stats().rounds);
          // Warm restart from the answer: nothing changes.
          a->assign(queries.values, ids, m, dist);
          EXPECT_EQ(a->last_stats().changed, 0);
        }
      }
    }
  }
}

// A material point from whose converged state no data point is admissible is refused
// naming it: its converged state carries the largest D column (monotone rule excludes all
// others) and sits beyond its own data point along sigma (the way back does negative work).
TEST(MicropolarInelastic, NoAdmissiblePointIsRefused) {
  const MicropolarDataPoints data = test::random_micropolar_points(kPlane, 50, 31);
  std::vector<double> A(50, 0.0), D(50);
  for (int i = 0; i < 50; ++i) D[static_cast<size_t>(i)] = i;
  HistorySpec spec;
  spec.mode = HistoryMode::Energy;
  MicropolarEnergyHistory h(spec, data.layout(), A, D, 2);
  std::vector<double> y(data.point(0), data.point(0) + 12);  // point 0: admissible everywhere (D = 0)
  std::vector<double> y49(data.point(49), data.point(49) + 12);
  for (int k = 0; k < 6; ++k) y49[static_cast<size_t>(k)] += 1e-9 * y49[static_cast<size_t>(6 + k)];
  y.insert(y.end(), y49.begin(), y49.end());
  h.commit({0, 49}, y);
  for (int64_t i = 0; i < 50; ++i) ASSERT_FALSE(h.admissible(1, data.point(i), i));
  FixedMetricAssigner a(data, metric_options(1.0), "flat", true, &h);
  std::vector<int64_t> ids;
  std::vector<MicropolarModuli> m;
  std::vector<double> dist;
  const std::vector<double> states(data.values.begin(), data.values.begin() + 24);
  expect_error_containing([&] { a.assign(states, ids, m, dist); },
                          "no admissible data point for material point 1");
  // A history of another size or another data set is refused.
  MicropolarEnergyHistory other(spec, data.layout(), std::vector<double>(49, 0.0),
                                std::vector<double>(49, 0.0), 2);
  expect_error_containing([&] { FixedMetricAssigner(data, metric_options(1.0), "flat", true, &other); },
                          "energy history holds 49");
  expect_error_containing([&] { a.assign(data.values, ids, m, dist); },
                          "50 local states for an energy history of 2");
}

namespace {

/// Homogeneous uniaxial patch (1 x 0.5 m, one quad, 4 material points): u_x = 0 and
/// theta = 0 on x = 0, u_y = 0 on y = 0, u_x = e_k on x = 1 (strain path e_k), free top.
struct PatchRun {
  std::vector<double> stress;       ///< sigma11 of material point 0 per step
  std::vector<double> plastic;      ///< ep of its data point per step
  std::vector<double> dissipation;  ///< its accumulated Eq. 6.31 dissipation per step
  bool converged = true;
};

PatchRun run_patch(const io::MaterialDataSet& ds, const std::vector<double>& path, bool parameter_free,
                   bool history) {
  const fem::Mesh mesh = fem::rectangle_mesh(1.0, 0.5, 1, 1);
  const fem::MaterialPoints mp = fem::build_micropolar_points(mesh);
  const std::vector<fem::DirichletCondition> bcs = {
      {"xmin", 0, {0.0}}, {"ymin", 1, {0.0}}, {"xmin", 2, {0.0}}, {"xmax", 0, path}};
  const MicropolarDataPoints data = gather_micropolar_points(ds, kPlane, "patch data");
  HistorySpec spec;
  spec.mode = HistoryMode::Energy;
  std::vector<double> A, D;
  gather_energy_columns(ds, spec, "patch data", A, D);
  const std::vector<double> ep_col = [&] {
    std::vector<double> v;
    const size_t nc = ds.columns.size(), c = static_cast<size_t>(ds.column_index("ep"));
    for (size_t r = 0; r < ds.trajectories[0].values.size() / nc; ++r)
      v.push_back(ds.trajectories[0].values[r * nc + c]);
    return v;
  }();
  MicropolarEnergyHistory h(spec, data.layout(), A, D, mp.count());
  // Reference metric with uniaxial modulus 2 mu = 2E (lambda = 0): twice as stiff as the
  // material, as in the Cauchy test (host_DdHistory.cpp): with 2 mu = E the elastic
  // unloading point and the previous (peak) state are equidistant from the first local
  // state of an unloading step, a tie that the warm start resolves by staying at the peak.
  MicropolarMetricOptions mo = metric_options(parameter_free ? 2.0 : 1.0);
  mo.reference.lambda = 0.0;
  mo.reference.mu = 2e9;
  std::unique_ptr<MicropolarIndexedAssigner> a;
  const MicropolarEnergyHistory* hp = history ? &h : nullptr;
  if (parameter_free)
    a = std::make_unique<ParameterFreeAssigner>(data, mo, "kdtree", true, 16, hp);
  else
    a = std::make_unique<FixedMetricAssigner>(data, mo, "flat", true, hp);
  MicropolarSolverOptions so;
  so.initial = InitialAssignment::ElasticPredictor;
  so.initial_metric = mo.reference;
  so.max_iterations = 200;
  MicropolarSolver solver(mp, fem::constrained_dofs(mesh, bcs, 3), *a, so);
  solver.set_history(&h);  // committed in both runs; restricts the assigner only with `history`
  PatchRun out;
  const RunResult run = run_load_steps(
      solver, mesh, bcs, {}, {}, static_cast<int>(path.size()),
      [&](const StepResult&, const MicropolarSolver& s) {
        out.stress.push_back(s.states()[6]);
        out.plastic.push_back(ep_col[static_cast<size_t>(s.assignment()[0])]);
        out.dissipation.push_back(h.state(0).D_accumulated);
        for (int64_t e = 1; e < mp.count(); ++e)
          EXPECT_EQ(s.assignment()[static_cast<size_t>(e)], s.assignment()[0]) << "patch not homogeneous";
      });
  out.converged = run.converged;
  return out;
}

}  // namespace

// Loading to e = 1.5e-3 (yield at 1e-3) and unloading to 0 on data of the hardening law
// (MicropolarPlasticData.hpp: E = 2 GPa, sigma_y = 2 MPa, H = 0.5 GPa, de = 1e-4). The law:
// sigma = E e up to yield, then sigma = sigma_y + H ep with ep = (e - 1e-3) E / (E + H);
// unloading elastic at ep_max = 4e-4, residual stress -E ep_max = -0.8 MPa, dissipation
// sigma_y ep_max = 800 Pa. Every state of the path is a data point, and the trapezoidal
// Eq. 6.31 is exact on each linear segment, so stress, plastic strain and dissipation must
// match the law to round-off (1e-9 relative). Without history the same solver returns to
// the virgin branch (sigma = 0 at e = 0): the history is what selects the unloading branch.
TEST(MicropolarInelastic, LoadingUnloadingFollowsElasticUnloadingBranch) {
  const MicropolarPlasticLaw law;
  const io::MaterialDataSet ds = micropolar_plastic_dataset(law);
  std::vector<double> path;
  for (int k = 1; k <= 15; ++k) path.push_back(k * law.strain_step);
  for (int k = 14; k >= 0; --k) path.push_back(k * law.strain_step);
  const double E = law.young, dep = plastic_strain_step(law), ey = law.yield_stress / E;
  for (bool pf : {false, true}) {
    const PatchRun run = run_patch(ds, path, pf, true);
    ASSERT_TRUE(run.converged) << (pf ? "parameter-free" : "fixed");
    ASSERT_EQ(run.stress.size(), path.size());
    double ep_max = 0;
    for (size_t k = 0; k < path.size(); ++k) {
      const double e = path[k];
      const bool loading = k < 15;
      const double ep = loading ? std::max(0.0, (e - ey) * E / (E + law.hardening)) : ep_max;
      if (loading) ep_max = ep;
      const double s = E * (e - ep);
      EXPECT_NEAR(run.plastic[k], ep, 1e-9 * dep) << "step " << k << (pf ? " parameter-free" : " fixed");
      EXPECT_NEAR(run.stress[k], s, 1e-9 * law.yield_stress) << "step " << k;
      EXPECT_NEAR(run.dissipation[k], law.yield_stress * ep, 1e-9 * law.yield_stress * dep) << "step " << k;
    }
    std::printf("%s: ep_max %.4e, final sigma11 %.6e Pa (law %.6e), dissipation %.6f Pa (law %.6f)\n",
                pf ? "parameter-free" : "fixed", ep_max, run.stress.back(), -E * ep_max,
                run.dissipation.back(), law.yield_stress * ep_max);
  }
  const PatchRun free_run = run_patch(ds, path, false, false);
  ASSERT_TRUE(free_run.converged);
  std::printf("without history: final sigma11 %.6e Pa, ep %.3e\n", free_run.stress.back(),
              free_run.plastic.back());
  // Without history the unloading steps go back down the loading curve (lower plastic
  // strain: the hardening points, then the virgin branch), ending at the virgin state.
  int on_loading_curve = 0;
  for (size_t k = 15; k < path.size(); ++k) on_loading_curve += free_run.plastic[k] < 5 * dep - 1e-9 * dep;
  EXPECT_GT(on_loading_curve, 10) << "without history the solver should return along the loading curve";
  EXPECT_NEAR(free_run.stress.back(), 0.0, 1e-9 * law.yield_stress);
}
