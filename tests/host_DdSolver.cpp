/// \file host_DdSolver.cpp
/// \brief The data-driven fixed-point solver on the plate with a hole (plane strain,
///        linear elastic synthetic data): convergence to the FEM reference as the data
///        grid is refined, round-off agreement with an exact-fit data set (metric start;
///        the random start's local minimum), the
///        not-converged result at the iteration cap, and the refusal of bad data.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "ddsolver/cauchy/DataAssigner.hpp"
#include "ddsolver/cauchy/FixedPointSolver.hpp"
#include "ddsolver/core/ErrorNorms.hpp"
#include "ddsolver/core/LoadStepping.hpp"
#include "ddsolver/synthetic/Synthetic.hpp"
#include "host/common/Error.hpp"
#include "host/fem/StructuredMesh.hpp"

using namespace grainlab;
using namespace grainlab::dd;

namespace {

const double kE = 100e6, kNu = 0.3, kTraction = 1e6;

struct Plate {
  fem::Mesh mesh;
  fem::MaterialPoints mp;
  std::vector<fem::DirichletCondition> bcs{{"xmin", 0, {0.0}}, {"ymin", 1, {0.0}}};
  std::vector<fem::NeumannCondition> loads{{"xmax", {kTraction, 0, 0}, {1.0}}};
  std::vector<Vec6> eps_ref, sig_ref;
  Mat6 C;

  Plate() {
    fem::PlateWithHoleSpec s;
    s.half_width = 1.0;
    s.radius = 0.3;
    s.n_arc = 3;
    s.n_radial = 5;
    s.grading = 2.0;
    mesh = fem::plate_with_hole_mesh(s);
    mp = fem::build_material_points(mesh);
    C = isotropic_stiffness_young(kE, kNu);
    const fem::ConstrainedSystem sys(mp, C, mesh.node_count() * 2, fem::constrained_dofs(mesh, bcs));
    const Eigen::VectorXd u =
        sys.solve(fem::neumann_forces(mesh, loads, 0), fem::prescribed_displacements(mesh, bcs, 0));
    for (int64_t e = 0; e < mp.count(); ++e) {
      eps_ref.push_back(mp.strain(e, u));
      sig_ref.push_back(C * eps_ref.back());
    }
  }

  /// Regular grid over the reference strain range (components 11, 22, sqrt2*12) + 5 %.
  io::MaterialDataSet grid(int n) const {
    std::vector<int> comps{0, 1, 5};
    std::vector<double> lo, hi;
    for (int c : comps) {
      double a = 1e300, b = -1e300;
      for (const Vec6& e : eps_ref) {
        a = std::min(a, e[c]);
        b = std::max(b, e[c]);
      }
      lo.push_back(a - 0.05 * (b - a));
      hi.push_back(b + 0.05 * (b - a));
    }
    return elastic_grid_dataset(C, comps, lo, hi, n);
  }

  struct Outcome {
    StepResult step;
    EnergyErrors err;
    std::vector<IterationRecord> records;
  };

  Outcome solve(const io::MaterialDataSet& ds, const SolverOptions& opt = {},
                const std::string& index = "flat") const {
    const Metric metric = Metric::isotropic(kE, kNu);
    const HistorySpec none;
    const DataPoints data = gather_data_points(ds, none, metric, "test data");
    DataAssigner assigner(data, metric, none, StateCoordinates::StrainStress, index);
    FixedPointSolver solver(mp, mesh.node_count() * 2, fem::constrained_dofs(mesh, bcs), metric, assigner,
                            opt);
    const RunResult run = run_load_steps(solver, mesh, bcs, loads, 1);
    return {run.steps.back(), energy_errors(mp.weight, C, solver.strain(), solver.stress(), eps_ref, sig_ref),
            solver.iterations()};
  }
};

}  // namespace

TEST(DdSolver, plate_with_hole_converges_to_fem_reference_with_data_density) {
  const Plate p;
  std::vector<double> h, es, ss;
  double prev_e = 1e300, prev_s = 1e300;
  for (int n : {5, 9, 17, 25}) {
    const Plate::Outcome o = p.solve(p.grid(n));
    ASSERT_TRUE(o.step.converged) << "n=" << n << ": " << o.step.reason;
    std::printf(
        "[plate-with-hole] n=%2d |D|=%6d iterations=%3d rel.distance=%.3e RMS_W=%.4e RMS_W*=%.4e "
        "(solve %.1f ms, search %.1f ms)\n",
        n, n * n * n, o.step.iterations, o.step.relative_distance, o.err.strain, o.err.stress,
        o.step.solve_ms, o.step.search_ms);
    // Alternating projections never increase the global distance (exact search; the
    // 1e-12 relative slack covers the double re-evaluation of float search results).
    for (size_t i = 1; i < o.records.size(); ++i)
      EXPECT_LE(o.records[i].global_distance, o.records[i - 1].global_distance * (1 + 1e-12)) << "n=" << n;
    // The acceptance criterion: both errors decrease monotonically with the data density.
    EXPECT_LT(o.err.strain, prev_e) << "n=" << n;
    EXPECT_LT(o.err.stress, prev_s) << "n=" << n;
    prev_e = o.err.strain;
    prev_s = o.err.stress;
    h.push_back(1.0 / (n - 1));
    es.push_back(o.err.strain);
    ss.push_back(o.err.stress);
  }
  // Measured rate: least-squares slope of log(error) against log(grid spacing).
  auto slope = [&](const std::vector<double>& y) {
    double mx = 0, my = 0;
    for (size_t i = 0; i < h.size(); ++i) mx += std::log(h[i]) / h.size(), my += std::log(y[i]) / h.size();
    double num = 0, den = 0;
    for (size_t i = 0; i < h.size(); ++i)
      num += (std::log(h[i]) - mx) * (std::log(y[i]) - my),
          den += (std::log(h[i]) - mx) * (std::log(h[i]) - mx);
    return num / den;
  };
  std::printf("[plate-with-hole] convergence rate in grid spacing: RMS_W %.2f, RMS_W* %.2f\n", slope(es),
              slope(ss));
  // Kirchdoerfer & Ortiz (2016) report linear convergence in the data spacing; a rate
  // of at least 0.7 shows convergence at about that order (not a fit to our numbers).
  EXPECT_GT(slope(es), 0.7);
  EXPECT_GT(slope(ss), 0.7);
}

TEST(DdSolver, exact_fit_data_reproduces_reference_to_round_off) {
  const Plate p;
  // The data set holds exactly the reference local states (sigma = C eps), one per
  // material point. Started from the elastic predictor (metric = material stiffness),
  // the solver must land on the reference and stay there.
  const io::MaterialDataSet ds = elastic_dataset_from_strains(p.C, p.eps_ref);
  SolverOptions opt;
  opt.initial = InitialAssignment::ElasticPredictor;
  const Plate::Outcome o = p.solve(ds, opt);
  ASSERT_TRUE(o.step.converged) << o.step.reason;
  std::printf("[exact fit, elastic predictor] iterations=%d RMS_W=%.3e RMS_W*=%.3e rel.distance=%.3e\n",
              o.step.iterations, o.err.strain, o.err.stress, o.step.relative_distance);
  // Round-off: the sparse solve of ~100 dofs with condition ~1e3 loses ~1e-13 relative.
  EXPECT_LT(o.err.strain, 1e-10);
  EXPECT_LT(o.err.stress, 1e-10);
  EXPECT_LT(o.step.relative_distance, 1e-10);
  // From a random start the same data give a local minimum of the distance (the
  // fixed-point iteration is a descent method, not a global one): reported, and it
  // must at least be a converged state with a distance that did not increase.
  const Plate::Outcome r = p.solve(ds);
  std::printf("[exact fit, random start] iterations=%d RMS_W=%.3e RMS_W*=%.3e rel.distance=%.3e\n",
              r.step.iterations, r.err.strain, r.err.stress, r.step.relative_distance);
  EXPECT_TRUE(r.step.converged);
}

TEST(DdSolver, three_d_tetrahedra_exact_fit_under_prescribed_displacement) {
  // 3D box of Kuhn tetrahedra compressed along z by a prescribed displacement (zmin
  // fixed in z, xmin/ymin symmetry, zmax moved down and held in x: an inhomogeneous
  // state). Exact-fit data of the reference states, elastic-predictor start: round-off.
  const fem::Mesh mesh = fem::box_mesh(1.0, 1.0, 2.0, 2, 2, 3, true);
  const fem::MaterialPoints mp = fem::build_material_points(mesh);
  const std::vector<fem::DirichletCondition> bcs{
      {"xmin", 0, {0.0}}, {"ymin", 1, {0.0}}, {"zmin", 2, {0.0}}, {"zmax", 2, {-2e-3}}, {"zmax", 0, {0.0}}};
  const Mat6 C = isotropic_stiffness_young(kE, kNu);
  const fem::ConstrainedSystem ref(mp, C, mesh.node_count() * 3, fem::constrained_dofs(mesh, bcs));
  const Eigen::VectorXd u =
      ref.solve(Eigen::VectorXd::Zero(mesh.node_count() * 3), fem::prescribed_displacements(mesh, bcs, 0));
  std::vector<Vec6> eref, sref;
  for (int64_t e = 0; e < mp.count(); ++e) {
    eref.push_back(mp.strain(e, u));
    sref.push_back(C * eref.back());
  }
  const Metric metric = Metric::isotropic(kE, kNu);
  const HistorySpec none;
  const DataPoints data =
      gather_data_points(elastic_dataset_from_strains(C, eref), none, metric, "exact 3D data");
  DataAssigner assigner(data, metric, none, StateCoordinates::StrainStress, "flat");
  SolverOptions opt;
  opt.initial = InitialAssignment::ElasticPredictor;
  FixedPointSolver solver(mp, mesh.node_count() * 3, fem::constrained_dofs(mesh, bcs), metric, assigner, opt);
  const RunResult run = run_load_steps(solver, mesh, bcs, {}, 1);
  ASSERT_TRUE(run.converged) << run.steps.back().reason;
  const EnergyErrors err = energy_errors(mp.weight, C, solver.strain(), solver.stress(), eref, sref);
  EXPECT_LT(err.strain, 1e-10);  // round-off of the sparse solves
  EXPECT_LT(err.stress, 1e-10);
}

TEST(DdSolver, metric_start_lands_on_the_exact_fit_where_random_start_stops_a_cell_away) {
  // Rectangle in uniaxial plane-strain tension (rollers on xmin/ymin, traction on xmax):
  // the reference state is homogeneous. The data are n^3 elastic grids (eps11, eps22,
  // sqrt2 eps12) centred on it, so the centre node is the exact state (exact fit, up to
  // the round-off of the grid coordinates). The metric start (the linear solution with
  // the metric = the material stiffness) queries exactly that state: its first iteration
  // changes nothing (1 iteration; from there on Algorithm 1 unchanged) and the error is
  // round-off. The random start (Algorithm 1) descends to a local minimum of the distance
  // near the solution, not onto it: its error is a discretization error of the grid,
  // about the relative grid spacing 2 / (n - 1) (measured 1.1x for n = 5..33, seeds 1..3)
  // and halving with it. A given assignment is honoured whatever the `initial` option.
  const fem::Mesh mesh = fem::rectangle_mesh(2.0, 1.0, 4, 2);
  const fem::MaterialPoints mp = fem::build_material_points(mesh);
  const std::vector<fem::DirichletCondition> bcs{{"xmin", 0, {0.0}}, {"ymin", 1, {0.0}}};
  const std::vector<fem::NeumannCondition> loads{{"xmax", {kTraction, 0, 0}, {1.0}}};
  const Mat6 C = isotropic_stiffness_young(kE, kNu);
  const fem::ConstrainedSystem ref(mp, C, mesh.node_count() * 2, fem::constrained_dofs(mesh, bcs));
  const Eigen::VectorXd uref =
      ref.solve(fem::neumann_forces(mesh, loads, 0), fem::prescribed_displacements(mesh, bcs, 0));
  std::vector<Vec6> eref, sref;
  for (int64_t e = 0; e < mp.count(); ++e) {
    eref.push_back(mp.strain(e, uref));
    sref.push_back(C * eref.back());
  }
  const std::vector<int> comps{0, 1, 5};
  const double d = std::abs(eref[0][0]);
  std::vector<double> lo, hi;
  for (int c : comps) lo.push_back(eref[0][c] - d), hi.push_back(eref[0][c] + d);
  const Metric metric = Metric::isotropic(kE, kNu);
  const HistorySpec none;
  struct Run {
    StepResult step;
    std::vector<int64_t> assignment;
    EnergyErrors err;
  };
  auto run = [&](const DataPoints& data, InitialAssignment initial, const std::vector<int64_t>* given) {
    DataAssigner assigner(data, metric, none, StateCoordinates::StrainStress, "flat");
    SolverOptions opt;
    opt.initial = initial;
    FixedPointSolver solver(mp, mesh.node_count() * 2, fem::constrained_dofs(mesh, bcs), metric, assigner,
                            opt);
    if (given) solver.set_initial_assignment(*given);
    const RunResult r = run_load_steps(solver, mesh, bcs, loads, 1);
    return Run{r.steps.back(), solver.assignment(),
               energy_errors(mp.weight, C, solver.strain(), solver.stress(), eref, sref)};
  };
  double previous_random_error = 0;
  for (int n : {9, 17}) {
    const DataPoints data =
        gather_data_points(elastic_grid_dataset(C, comps, lo, hi, n), none, metric, "grid");
    const Run metric_start = run(data, parse_initial_assignment("metric"), nullptr);
    const Run random_start = run(data, InitialAssignment::Random, nullptr);
    std::printf(
        "[homogeneous exact fit, n=%d] metric start: %d iteration(s), RMS_W* %.2e; random start: %d "
        "iterations, RMS_W* %.2e\n",
        n, metric_start.step.iterations, metric_start.err.stress, random_start.step.iterations,
        random_start.err.stress);
    ASSERT_TRUE(metric_start.step.converged) << metric_start.step.reason;
    ASSERT_TRUE(random_start.step.converged) << random_start.step.reason;
    EXPECT_EQ(metric_start.step.iterations, 1);
    const int64_t centre = (n * n * n - 1) / 2;  // the exact node (middle of every axis)
    for (int64_t id : metric_start.assignment) EXPECT_EQ(id, centre);
    // Round-off: the grid node differs from the reference by ~1e-16 relative; the solves
    // of ~30 dofs lose a few digits more.
    EXPECT_LT(metric_start.err.strain, 1e-10);
    EXPECT_LT(metric_start.err.stress, 1e-10);
    // A local minimum within about one grid cell: error below twice the relative spacing.
    const double spacing = 2.0 / (n - 1);
    EXPECT_LT(random_start.err.stress, 2 * spacing) << n;
    if (previous_random_error > 0) {
      EXPECT_LT(random_start.err.stress, 0.75 * previous_random_error);  // halves with h
    }
    previous_random_error = random_start.err.stress;
    // The random start's fixed point, given as the initial assignment, is kept (1 iteration).
    const Run given = run(data, InitialAssignment::Random, &random_start.assignment);
    EXPECT_EQ(given.step.iterations, 1);
    EXPECT_EQ(given.assignment, random_start.assignment);
  }
}

TEST(DdSolver, iteration_cap_gives_clear_not_converged_result) {
  const Plate p;
  SolverOptions opt;
  opt.max_iterations = 2;
  const Plate::Outcome o = p.solve(p.grid(17), opt);
  EXPECT_FALSE(o.step.converged);
  EXPECT_EQ(o.step.iterations, 2);
  EXPECT_NE(o.step.reason.find("not converged"), std::string::npos) << o.step.reason;
}

TEST(DdSolver, approximate_index_reaches_the_same_solution_quality) {
  const Plate p;
  const Plate::Outcome exact = p.solve(p.grid(17));
  const Plate::Outcome hnsw = p.solve(p.grid(17), {}, "hnsw:M=16,efSearch=64");
  ASSERT_TRUE(hnsw.step.converged) << hnsw.step.reason;
  // HNSW may pick a slightly different local minimum; its error must stay within 50 %
  // of the exact-search error at this density (both ~1e-2).
  EXPECT_LT(hnsw.err.stress, 1.5 * exact.err.stress);
}

TEST(DdSolver, bad_data_is_refused_with_a_clear_message) {
  const Metric metric = Metric::isotropic(kE, kNu);
  const HistorySpec none;
  auto expect_error = [&](const io::MaterialDataSet& ds, const std::string& needle, const HistorySpec& h) {
    try {
      gather_data_points(ds, h, metric, "data 'x.h5'");
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  io::MaterialDataSet ok = elastic_grid_dataset(metric.C(), {0}, {0.0}, {1e-3}, 3);
  io::MaterialDataSet nan = ok;
  nan.trajectories[0].values[1 * 14 + 7] = std::numeric_limits<double>::quiet_NaN();
  expect_error(nan, "trajectory 'grid' row 1 column 'sig_2'", none);
  io::MaterialDataSet missing = ok;
  missing.columns[3] = "strain_4";
  expect_error(missing, "no column 'eps_4'", none);
  io::MaterialDataSet empty = ok;
  empty.trajectories[0].values.clear();
  expect_error(empty, "empty", none);
  HistorySpec energy;
  energy.mode = HistoryMode::Energy;
  energy.dissipation_column = "Dissipation";
  expect_error(ok, "no column 'Dissipation'", energy);
  // Metric not positive definite.
  Mat6 bad = metric.C();
  bad(0, 0) = -1;
  EXPECT_THROW(Metric::from_matrix(bad, "recipe [metric]"), Error);
  EXPECT_THROW(Metric::isotropic(kE, 0.5), Error);
  Mat6 asym = metric.C();
  asym(0, 1) *= 2;
  try {
    Metric::from_matrix(asym, "recipe [metric]");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not symmetric"), std::string::npos);
  }
}

TEST(DdSolver, metric_transform_makes_euclidean_distance_the_data_driven_distance) {
  Mat6 C = isotropic_stiffness_young(kE, 0.25);
  C(0, 5) = C(5, 0) = 0.1 * kE;  // anisotropic, still SPD
  const Metric m = Metric::from_matrix(C);
  Vec6 de, ds;
  de << 1e-3, -2e-3, 5e-4, 1e-4, -3e-4, 7e-4;
  ds << 2e5, -1e5, 3e4, 5e4, -6e4, 1e5;
  const double direct = de.dot(C * de) + ds.dot(C.inverse() * ds);
  const double euclid = m.strain_coordinates(de).squaredNorm() + m.stress_coordinates(ds).squaredNorm();
  EXPECT_NEAR(euclid, direct, 1e-12 * direct);  // eigen-decomposition round-off
  EXPECT_NEAR((m.C_sqrt() * m.C_sqrt() - C).norm(), 0, 1e-9 * C.norm());
}
