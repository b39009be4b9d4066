/// \file host_MicropolarSolver.cpp
/// \brief The micropolar data-driven solver (thesis Algorithm 5): with exact-fit data
///        (the classical solution's local states plus noise points) it returns the
///        classical FEM solution to round-off, for fixed and point-dependent metrics (the
///        matrix is refactorized exactly when a metric changes); on a uniform-grid data set
///        the global distance never increases and the solver converges; the iteration cap
///        reports "not converged"; bad input is refused. Closest points come from a
///        test-only exact scan (O(M |D|)), independent of the production assigners.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "ddsolver/micropolar/MicropolarElasticity.hpp"
#include "ddsolver/micropolar/MicropolarHistory.hpp"
#include "ddsolver/micropolar/MicropolarSolver.hpp"
#include "host/common/Error.hpp"
#include "host/fem/BoundaryConditions.hpp"
#include "host/fem/MicropolarLoads.hpp"
#include "host/fem/MicropolarPoints.hpp"
#include "host/fem/StructuredMesh.hpp"

using namespace grainlab;
using namespace grainlab::dd;

namespace {

/// Test-only exact closest-point scan: squared distance Eq. 6.9 with the metric of each
/// candidate (metric_of(id); a constant function is the fixed metric). Keeps the previous
/// point unless another one is closer by a relative 1e-12. With `history` set, only the
/// candidates it admits for the material point are considered.
class ScanAssigner final : public MicropolarAssigner {
 public:
  ScanAssigner(MicropolarLayout layout, MicropolarDimension dim, std::vector<double> data,
               std::function<MicropolarModuli(int64_t)> metric_of)
      : layout_(layout), dim_(dim), data_(std::move(data)), metric_of_(std::move(metric_of)) {
    const int64_t n = size();
    const int H = layout_.half();
    M_.resize(static_cast<size_t>(n));
    Minv_.resize(static_cast<size_t>(n));
    for (int64_t i = 0; i < n; ++i) {
      if (layout_.curvature == 0) {  // Cauchy-size layout for the bad-input test: identity metric
        M_[static_cast<size_t>(i)] = Minv_[static_cast<size_t>(i)] = Eigen::MatrixXd::Identity(H, H);
        continue;
      }
      M_[static_cast<size_t>(i)] = micropolar_block(metric_of_(i), dim_);
      Minv_[static_cast<size_t>(i)] = M_[static_cast<size_t>(i)].inverse();
    }
  }
  double sq_distance(const double* z, int64_t id) const {
    const int H = layout_.half();
    const double* y = &data_[static_cast<size_t>(id * layout_.state())];
    Eigen::VectorXd dk(H), ds(H);
    for (int k = 0; k < H; ++k) dk[k] = z[k] - y[k], ds[k] = z[H + k] - y[H + k];
    return dk.dot(M_[static_cast<size_t>(id)] * dk) + ds.dot(Minv_[static_cast<size_t>(id)] * ds);
  }
  void assign(const std::vector<double>& states, std::vector<int64_t>& ids,
              std::vector<MicropolarModuli>& metric, std::vector<double>& distance) override {
    const size_t S = static_cast<size_t>(layout_.state());
    const size_t m = states.size() / S;
    ids.resize(m, -1);
    metric.resize(m);
    distance.resize(m);
    for (size_t e = 0; e < m; ++e) {
      const double* z = &states[e * S];
      auto ok = [&](int64_t i) {
        return !history ||
               history->admissible(static_cast<int64_t>(e), &data_[static_cast<size_t>(i) * S], i);
      };
      int64_t best = ids[e] >= 0 && ok(ids[e]) ? ids[e] : -1;
      double bd = best >= 0 ? sq_distance(z, best) : 1e300;
      for (int64_t i = 0; i < size(); ++i) {
        if (!ok(i)) continue;
        const double d = sq_distance(z, i);
        if (d < bd * (1 - 1e-12)) bd = d, best = i;
      }
      if (best < 0) throw Error("test scan: no admissible data point");
      ids[e] = best;
      distance[e] = bd;
      metric[e] = metric_of_(best);
    }
    ++calls;
  }
  MicropolarLayout layout() const override { return layout_; }
  int64_t size() const override { return static_cast<int64_t>(data_.size()) / layout_.state(); }
  std::vector<double> data_point(int64_t id) const override {
    const auto b = data_.begin() + id * layout_.state();
    return std::vector<double>(b, b + layout_.state());
  }
  std::string description() const override { return "test-only exact scan"; }
  int calls = 0;
  const MicropolarEnergyHistory* history = nullptr;

 private:
  MicropolarLayout layout_;
  MicropolarDimension dim_;
  std::vector<double> data_;
  std::function<MicropolarModuli(int64_t)> metric_of_;
  std::vector<Eigen::MatrixXd> M_, Minv_;
};

/// Material of the plate (plane stress) and its metric in the solver's (plane-strain form)
/// family: lambda replaced by the plane-stress 2 lambda mu / (lambda + 2 mu).
const MicropolarModuli kMaterial{1.0e9, 1.0e9, 0.5e9, 0.0, 0.5e7, 0.5e7};
MicropolarModuli material_metric() {
  MicropolarModuli m = kMaterial;
  m.lambda = 2 * kMaterial.lambda * kMaterial.mu / (kMaterial.lambda + 2 * kMaterial.mu);
  return m;
}

/// Quarter plate with a hole under isotropic tension (section 6.3.2), coarse.
struct Plate {
  fem::Mesh mesh;
  fem::MaterialPoints mp;
  std::vector<fem::DirichletCondition> bcs;
  std::vector<fem::NeumannCondition> loads;
  Eigen::VectorXd f, q0;
  std::vector<int64_t> fixed;
  MicropolarElasticSolution reference;
};

Plate make_plate(int n) {
  Plate p;
  fem::PlateWithHoleSpec s;
  s.n_arc = n;
  s.n_radial = n;
  s.grading = 2.0;
  p.mesh = fem::plate_with_hole_mesh(s);
  p.mp = fem::build_micropolar_points(p.mesh);
  p.bcs = {{"xmin", 0, {0.0}}, {"ymin", 1, {0.0}}, {"xmin", 2, {0.0}}, {"ymin", 2, {0.0}}};
  p.loads = {{"xmax", {1e6, 0, 0}, {1.0}}, {"ymax", {0, 1e6, 0}, {1.0}}};
  p.f = fem::micropolar_loads(p.mesh, p.loads, {}, 0);
  p.q0 = fem::prescribed_displacements(p.mesh, p.bcs, 0, 3);
  p.fixed = fem::constrained_dofs(p.mesh, p.bcs, 3);
  p.reference = solve_micropolar_elastic(p.mp, kMaterial, PlaneCondition::Stress, p.fixed, p.f, p.q0);
  return p;
}

/// The classical states of every material point followed by `noise` random states of the
/// same magnitude (exact-fit data).
std::vector<double> exact_fit_data(const Plate& p, int noise, uint64_t seed) {
  std::vector<double> d = p.reference.states;
  double scale[12] = {};
  for (size_t i = 0; i < d.size(); ++i) scale[i % 12] = std::max(scale[i % 12], std::abs(d[i]));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k < noise; ++k)
    for (int c = 0; c < 12; ++c) d.push_back(scale[c] * U(rng));
  return d;
}

/// Largest difference of the solver's states from the reference, relative per half.
double state_error(const MicropolarSolver& s, const Plate& p) {
  double ek = 0, es = 0, nk = 0, ns = 0;
  const std::vector<double>& z = s.states();
  for (size_t i = 0; i < z.size(); ++i) {
    const double diff = std::abs(z[i] - p.reference.states[i]);
    if (i % 12 < 6)
      ek = std::max(ek, diff), nk = std::max(nk, std::abs(p.reference.states[i]));
    else
      es = std::max(es, diff), ns = std::max(ns, std::abs(p.reference.states[i]));
  }
  return std::max(ek / nk, es / ns);
}

}  // namespace

TEST(MicropolarSolver, exact_fit_data_reproduces_the_classical_solution) {
  const Plate p = make_plate(4);
  const MicropolarModuli mm = material_metric();
  ScanAssigner data(MicropolarLayout::of(MicropolarDimension::Plane), MicropolarDimension::Plane,
                    exact_fit_data(p, 400, 5), [&](int64_t) { return mm; });
  // k = 0: elastic predictor of the material metric (lands on the classical states);
  // k = 1: the classical data points given, with a metric 2x stiffer in C and 0.5x in D:
  // with every z^e* on the equilibrium set, the (u, theta) solve returns the classical
  // field for any metric and the (eta, zeta) solve returns zero.
  MicropolarModuli off = mm;
  off.lambda *= 2, off.mu *= 2, off.kappa *= 2, off.beta *= 0.5, off.gamma *= 0.5;
  std::vector<int64_t> exact_ids(static_cast<size_t>(p.mp.count()));
  for (size_t e = 0; e < exact_ids.size(); ++e) exact_ids[e] = static_cast<int64_t>(e);
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k);
    MicropolarSolverOptions o;
    o.initial = k == 0 ? InitialAssignment::ElasticPredictor : InitialAssignment::Given;
    o.initial_metric = k == 0 ? mm : off;
    MicropolarSolver solver(p.mp, p.fixed, data, o);
    if (k == 1) solver.set_initial_assignment(exact_ids);
    const StepResult r = solver.solve_step(0, p.f, p.q0);
    std::printf(
        "start %d: converged %d in %d iterations, distance %.3e, state error %.3e, factorizations %d\n", k,
        r.converged, r.iterations, r.global_distance, state_error(solver, p), solver.factorization_count());
    ASSERT_TRUE(r.converged) << r.reason;
    EXPECT_EQ(r.iterations, 1);
    // Each material point sits on its own classical state: distance and error are round-off
    // of the solves (condition ~1e6, values ~1e-4 strain / 1e6 Pa).
    EXPECT_LT(state_error(solver, p), 1e-9);
    EXPECT_LT(r.relative_distance, 1e-9);
    for (int64_t n = 0; n < p.mp.n_dofs; ++n)
      EXPECT_NEAR(solver.dofs()[n], p.reference.dofs[n], 1e-9 * p.reference.dofs.cwiseAbs().maxCoeff());
    EXPECT_LT(solver.multipliers().norm(), 1e-9 * p.reference.dofs.norm());
    EXPECT_EQ(solver.assignment(), exact_ids);
    // The constructor's factorization served the step.
    EXPECT_EQ(solver.factorization_count(), 1);
  }
}

TEST(MicropolarSolver, exact_fit_data_3d_reproduces_the_classical_solution) {
  // Spatial problem (36-value states): a hexahedral bar fixed at x = 0 (u and theta), with
  // a traction and a couple traction on x = 1; exact-fit data from the classical solution.
  const fem::Mesh m = fem::box_mesh(1.0, 0.5, 0.5, 3, 2, 2);
  const fem::MaterialPoints mp = fem::build_micropolar_points(m);
  std::vector<fem::DirichletCondition> bcs;
  for (int c = 0; c < 6; ++c) bcs.push_back({"xmin", c, {0.0}});
  const Eigen::VectorXd f =
      fem::micropolar_loads(m, {{"xmax", {1e6, 2e5, -1e5}, {1.0}}}, {{"xmax", {1e3, -2e3, 5e2}, {1.0}}}, 0);
  const Eigen::VectorXd q0 = fem::prescribed_displacements(m, bcs, 0, 6);
  const std::vector<int64_t> fixed = fem::constrained_dofs(m, bcs, 6);
  const MicropolarModuli mod{1.2e9, 0.8e9, 0.3e9, 1e5, 2e5, 3e5};
  const MicropolarElasticSolution ref =
      solve_micropolar_elastic(mp, mod, PlaneCondition::Strain, fixed, f, q0);
  std::vector<double> d = ref.states;
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k < 100; ++k)
    for (int c = 0; c < 36; ++c) d.push_back(ref.states[static_cast<size_t>(c)] * (1 + U(rng)));
  ScanAssigner data(MicropolarLayout::of(MicropolarDimension::Spatial), MicropolarDimension::Spatial, d,
                    [&](int64_t) { return mod; });
  MicropolarSolverOptions o;
  o.initial = InitialAssignment::ElasticPredictor;
  o.initial_metric = mod;
  MicropolarSolver solver(mp, fixed, data, o);
  const StepResult r = solver.solve_step(0, f, q0);
  ASSERT_TRUE(r.converged) << r.reason;
  EXPECT_EQ(r.iterations, 1);
  // Round-off of the solves, relative to the largest value of each half.
  double ek = 0, es = 0, nk = 0, ns = 0;
  for (size_t i = 0; i < ref.states.size(); ++i) {
    const double diff = std::abs(solver.states()[i] - ref.states[i]);
    if (i % 36 < 18)
      ek = std::max(ek, diff), nk = std::max(nk, std::abs(ref.states[i]));
    else
      es = std::max(es, diff), ns = std::max(ns, std::abs(ref.states[i]));
  }
  EXPECT_LT(ek / nk, 1e-9);
  EXPECT_LT(es / ns, 1e-9);
  ASSERT_EQ(solver.rotation_field().size(), static_cast<size_t>(3 * m.node_count()));
  ASSERT_EQ(solver.displacement_field().size(), static_cast<size_t>(3 * m.node_count()));
}

TEST(MicropolarSolver, point_dependent_metric_refactorizes_only_when_it_changes) {
  const Plate p = make_plate(4);
  const MicropolarModuli mm = material_metric();
  // Metric depending on the candidate (as the parameter-free one does): 1.5x on odd rows.
  auto metric_of = [&](int64_t id) {
    MicropolarModuli m = mm;
    const double s = id % 2 ? 1.5 : 1.0;
    m.lambda *= s, m.mu *= s, m.kappa *= s, m.beta *= s, m.gamma *= s;
    return m;
  };
  ScanAssigner data(MicropolarLayout::of(MicropolarDimension::Plane), MicropolarDimension::Plane,
                    exact_fit_data(p, 400, 7), metric_of);
  // Given classical points with their own metrics: one refactorization (odd points differ
  // from the constructor's metric), then the classical solution in one iteration.
  {
    MicropolarSolverOptions o;
    o.initial = InitialAssignment::Given;
    o.initial_metric = mm;
    MicropolarSolver solver(p.mp, p.fixed, data, o);
    std::vector<int64_t> ids(static_cast<size_t>(p.mp.count()));
    std::vector<MicropolarModuli> metric(ids.size());
    for (size_t e = 0; e < ids.size(); ++e) ids[e] = static_cast<int64_t>(e), metric[e] = metric_of(ids[e]);
    solver.set_initial_assignment(ids, metric);
    const StepResult r = solver.solve_step(0, p.f, p.q0);
    ASSERT_TRUE(r.converged) << r.reason;
    EXPECT_EQ(r.iterations, 1);
    EXPECT_EQ(solver.iterations()[0].metric_changed, p.mp.count() / 2);
    EXPECT_EQ(solver.factorization_count(), 2);
    // Heterogeneous metric: same round-off bound as with the fixed one.
    EXPECT_LT(state_error(solver, p), 1e-9);
  }
  // From the elastic predictor: factorized again exactly in the iterations that follow a
  // metric change (the converged state may be a local minimum: not checked here).
  MicropolarSolverOptions o;
  o.initial = InitialAssignment::ElasticPredictor;
  o.initial_metric = metric_of(1);
  MicropolarSolver solver(p.mp, p.fixed, data, o);
  const StepResult r = solver.solve_step(0, p.f, p.q0);
  ASSERT_TRUE(r.converged) << r.reason;
  int expected = 1;
  for (const IterationRecord& it : solver.iterations()) {
    EXPECT_EQ(it.factorizations, it.metric_changed > 0 ? 1 : 0) << "iteration " << it.iteration;
    expected += it.factorizations;
  }
  EXPECT_EQ(solver.factorization_count(), expected);
  EXPECT_EQ(r.factorizations, expected - 1);
  std::printf(
      "point-dependent metric from the predictor: %d iterations, %d factorizations (%.2f ms in all)\n",
      r.iterations, solver.factorization_count(), solver.factorization_ms());
}

namespace {

/// Uniform grid over (sigma11, sigma12, sigma21, sigma22, mu31, mu32) with `n` points per
/// dimension covering +-`span` x the reference's largest values; strains and curvatures
/// from the plane-stress law.
std::vector<double> grid_data(const Plate& p, int n, double span) {
  double smax[6] = {};
  for (size_t i = 0; i < p.reference.states.size(); ++i)
    if (i % 12 >= 6) smax[i % 12 - 6] = std::max(smax[i % 12 - 6], std::abs(p.reference.states[i]));
  const Eigen::MatrixXd Minv =
      micropolar_block(kMaterial, MicropolarDimension::Plane, PlaneCondition::Stress).inverse();
  std::vector<double> d;
  int idx[6] = {0, 0, 0, 0, 0, 0};
  const int total = static_cast<int>(std::pow(n, 6));
  for (int k = 0; k < total; ++k) {
    int r = k;
    for (int c = 0; c < 6; ++c) idx[c] = r % n, r /= n;
    Eigen::VectorXd s(6);
    for (int c = 0; c < 6; ++c) s[c] = span * smax[c] * (n == 1 ? 0.0 : -1.0 + 2.0 * idx[c] / (n - 1));
    const Eigen::VectorXd e = Minv * s;
    for (int c = 0; c < 6; ++c) d.push_back(e[c]);
    for (int c = 0; c < 6; ++c) d.push_back(s[c]);
  }
  return d;
}

}  // namespace

TEST(MicropolarSolver, uniform_grid_data_distance_never_increases_and_converges) {
  const Plate p = make_plate(3);
  const MicropolarModuli mm = material_metric();
  ScanAssigner data(MicropolarLayout::of(MicropolarDimension::Plane), MicropolarDimension::Plane,
                    grid_data(p, 5, 1.2), [&](int64_t) { return mm; });
  MicropolarSolverOptions o;
  o.initial = InitialAssignment::Random;
  o.initial_metric = mm;
  o.seed = 3;
  MicropolarSolver solver(p.mp, p.fixed, data, o);
  const StepResult r = solver.solve_step(0, p.f, p.q0);
  ASSERT_TRUE(r.converged) << r.reason;
  const auto& its = solver.iterations();
  // Alternating projections with a fixed metric: d(z_{j+1}, y_{j+2}) <= d(z_{j+1}, y_{j+1})
  // <= d(z_j, y_{j+1}); only round-off (relative 1e-12) may break the order.
  for (size_t i = 1; i < its.size(); ++i)
    EXPECT_LE(its[i].global_distance, its[i - 1].global_distance * (1 + 1e-12)) << "iteration " << i + 1;
  EXPECT_LT(its.back().global_distance, its.front().global_distance);
  const MicropolarErrors err = micropolar_errors(p.mp.weight, kMaterial, MicropolarDimension::Plane,
                                                 PlaneCondition::Stress, solver.states(), p.reference.states);
  std::printf(
      "grid 5^6: %d iterations, distance %.4e -> %.4e, RMS_W %.3f (eps %.3f kappa %.3f) RMS_W* %.3f\n",
      r.iterations, its.front().global_distance, its.back().global_distance, err.strain, err.strain_eps,
      err.strain_kappa, err.stress);
  // Split consistency: the parts add up in quadrature (exact arithmetic identity).
  EXPECT_NEAR(err.strain * err.strain, err.strain_eps * err.strain_eps + err.strain_kappa * err.strain_kappa,
              1e-12);
  EXPECT_NEAR(err.stress * err.stress, err.stress_sigma * err.stress_sigma + err.stress_mu * err.stress_mu,
              1e-12);

  // Iteration cap 1: the same start reports "not converged".
  o.max_iterations = 1;
  MicropolarSolver capped(p.mp, p.fixed, data, o);
  const StepResult rc = capped.solve_step(0, p.f, p.q0);
  EXPECT_FALSE(rc.converged);
  EXPECT_NE(rc.reason.find("not converged: iteration cap 1"), std::string::npos) << rc.reason;
  EXPECT_EQ(rc.iterations, 1);
}

TEST(MicropolarSolver, load_stepping_and_field_accessors) {
  const Plate p = make_plate(3);
  const MicropolarModuli mm = material_metric();
  ScanAssigner data(MicropolarLayout::of(MicropolarDimension::Plane), MicropolarDimension::Plane,
                    exact_fit_data(p, 50, 9), [&](int64_t) { return mm; });
  MicropolarSolverOptions o;
  o.initial = InitialAssignment::ElasticPredictor;
  o.initial_metric = mm;
  MicropolarSolver solver(p.mp, p.fixed, data, o);
  const RunResult run = run_load_steps(solver, p.mesh, p.bcs, p.loads, {}, 2);
  ASSERT_TRUE(run.converged);
  ASSERT_EQ(run.steps.size(), 2u);
  const std::vector<double> u = solver.displacement_field(), t = solver.rotation_field();
  ASSERT_EQ(u.size(), static_cast<size_t>(2 * p.mesh.node_count()));
  ASSERT_EQ(t.size(), static_cast<size_t>(p.mesh.node_count()));
  const double scale = p.reference.dofs.cwiseAbs().maxCoeff();
  for (int64_t n = 0; n < p.mesh.node_count(); ++n) {
    EXPECT_NEAR(u[static_cast<size_t>(2 * n)], p.reference.dofs[3 * n], 1e-9 * scale);
    EXPECT_NEAR(t[static_cast<size_t>(n)], p.reference.dofs[3 * n + 2], 1e-9 * scale);
  }
  // Equilibrium: internal forces and moments balance the loads at the free dofs (round-off).
  const Eigen::VectorXd r = solver.internal_forces() - p.f;
  std::vector<char> fixed(static_cast<size_t>(p.mp.n_dofs), 0);
  for (int64_t d : p.fixed) fixed[static_cast<size_t>(d)] = 1;
  for (int64_t d = 0; d < p.mp.n_dofs; ++d)
    if (!fixed[static_cast<size_t>(d)]) {
      EXPECT_NEAR(r[d], 0.0, 1e-8 * p.f.cwiseAbs().maxCoeff()) << "dof " << d;
    }
}

TEST(MicropolarSolver, bad_input_is_refused) {
  const Plate p = make_plate(2);
  // A Cauchy-size state (6 strain + 6 stress values, no couple-stress columns): same width
  // as a plane micropolar state, refused by its layout.
  ScanAssigner cauchy(MicropolarLayout{6, 0}, MicropolarDimension::Plane, std::vector<double>(24, 0.0),
                      [](int64_t) { return kMaterial; });
  MicropolarSolverOptions o;
  o.initial_metric = material_metric();
  try {
    MicropolarSolver s(p.mp, p.fixed, cauchy, o);
    ADD_FAILURE() << "Cauchy-size data accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("couple-stress"), std::string::npos) << e.what();
  }
  const MicropolarModuli mm = material_metric();
  ScanAssigner good(MicropolarLayout::of(MicropolarDimension::Plane), MicropolarDimension::Plane,
                    exact_fit_data(p, 5, 1), [&](int64_t) { return mm; });
  MicropolarSolverOptions bad = o;
  bad.max_iterations = 0;
  EXPECT_THROW(MicropolarSolver(p.mp, p.fixed, good, bad), Error);
  bad = o;
  bad.initial_metric.kappa = 0;  // at the constraint boundary
  EXPECT_THROW(MicropolarSolver(p.mp, p.fixed, good, bad), Error);
  bad = o;
  bad.initial = InitialAssignment::Given;
  MicropolarSolver given(p.mp, p.fixed, good, bad);
  EXPECT_THROW(given.solve_step(0, p.f, p.q0), Error);  // no assignment given
  EXPECT_THROW(given.set_initial_assignment(std::vector<int64_t>(static_cast<size_t>(p.mp.count()), 99999)),
               Error);
  // No Dirichlet condition: singular matrix.
  EXPECT_THROW(MicropolarSolver(p.mp, {}, good, o), Error);
}

namespace {

/// Free energy 1/2 (sigma . eps + mu . kappa) of an elastic state (state layout, 12 values).
double elastic_energy(const double* z) {
  double a = 0;
  for (int k = 0; k < 6; ++k) a += 0.5 * z[k] * z[6 + k];
  return a;
}

}  // namespace

TEST(MicropolarSolver, energy_history_elastic_load_ramp_dissipates_nothing) {
  // Exact-fit data at load factors 0.5 and 1 with A = elastic energy, D = 0: the
  // trapezoidal work of Eq. 6.31 is exact for a linear symmetric law, so every increment
  // vanishes to round-off, and the history admits the path.
  const Plate p = make_plate(3);
  std::vector<double> d;
  for (double s : {0.5, 1.0})
    for (double v : p.reference.states) d.push_back(s * v);
  const std::vector<double> noise = exact_fit_data(p, 40, 13);
  d.insert(d.end(), noise.begin() + static_cast<std::ptrdiff_t>(p.reference.states.size()), noise.end());
  const int64_t n = static_cast<int64_t>(d.size() / 12);
  std::vector<double> A(static_cast<size_t>(n)), D(static_cast<size_t>(n), 0.0);
  for (int64_t i = 0; i < n; ++i) A[static_cast<size_t>(i)] = elastic_energy(&d[static_cast<size_t>(12 * i)]);
  const MicropolarModuli mm = material_metric();
  ScanAssigner data(MicropolarLayout::of(MicropolarDimension::Plane), MicropolarDimension::Plane, d,
                    [&](int64_t) { return mm; });
  HistorySpec spec;
  spec.mode = HistoryMode::Energy;
  MicropolarEnergyHistory history(spec, data.layout(), A, D, p.mp.count());
  data.history = &history;
  MicropolarSolverOptions o;
  o.initial = InitialAssignment::ElasticPredictor;
  o.initial_metric = mm;
  MicropolarSolver solver(p.mp, p.fixed, data, o);
  solver.set_history(&history);
  std::vector<fem::NeumannCondition> ramp = p.loads;
  for (auto& c : ramp) c.factors = {0.5, 1.0};
  double worst = 0;
  const RunResult run =
      run_load_steps(solver, p.mesh, p.bcs, ramp, {}, 2, [&](const StepResult& r, const MicropolarSolver& s) {
        // (No check of the states: from step 0's half-load points, the first local states
        // (eps_half, sigma_full) are equidistant from the half- and full-load points, and the
        // warm start keeps the former; either way the data are elastic.)
        (void)r;
        for (int64_t e = 0; e < s.material_point_count(); ++e)
          worst = std::max(worst, std::abs(history.last_increment()[static_cast<size_t>(e)]) /
                                      std::max(history.state(e).A, 1e-300));
      });
  ASSERT_TRUE(run.converged);
  std::printf("elastic ramp: largest |dD| / A = %.3e\n", worst);
  // Round-off of (sigma0 + sigma1)/2 : (eps1 - eps0) - (A1 - A0) relative to A.
  EXPECT_LT(worst, 1e-10);
}

TEST(MicropolarSolver, energy_history_dissipation_never_decreases_over_a_cycle) {
  // Synthetic elastoplastic micropolar data: symmetric shear gamma (e12 = e21 = gamma/2)
  // with a plastic part gp, tau = sigma12 = sigma21 = mu (gamma - gp), |tau| <= tau_y; elastic
  // curvature k31 = c gamma, m31 = (beta + gamma_c) k31. A = 1/2 (sigma . eps_e + m . k),
  // D = tau_y gp. States reached: the trial-state predictor at one material point
  // (z_trial = (eps_t, sigma_prev + C (eps_t - eps_prev))) projected onto the admissible data.
  const double G = 1e9, beta_gamma = 1e7, c = 0.5, tau_y = 1e6;
  const double dg = 2e-5, dgp = 2e-5;
  std::vector<double> d, A, D;
  for (int j = 0; j <= 40; ++j)
    for (int i = -80; i <= 80; ++i) {
      const double g = i * dg, gp = j * dgp, tau = G * (g - gp);
      if (std::abs(tau) > tau_y * (1 + 1e-12)) continue;
      const double k = c * g, m = beta_gamma * k;
      const double z[12] = {0, g / 2, g / 2, 0, k, 0, 0, tau, tau, 0, m, 0};
      d.insert(d.end(), z, z + 12);
      A.push_back(0.5 * (tau * (g - gp) + m * k));
      D.push_back(tau_y * gp);
    }
  const MicropolarLayout L = MicropolarLayout::of(MicropolarDimension::Plane);
  HistorySpec spec;
  spec.mode = HistoryMode::Energy;
  MicropolarEnergyHistory history(spec, L, A, D, 1);
  const MicropolarModuli metric{0.0, G / 2, G / 2, 0.0, beta_gamma / 2, beta_gamma / 2};  // 2 mu e12 = tau
  const Eigen::MatrixXd M = micropolar_block(metric, MicropolarDimension::Plane), Minv = M.inverse();
  std::vector<double> path;  // gamma targets: load to 1.2e-3 (yield at 1e-3), unload to 0
  for (int s = 0; s <= 60; ++s) path.push_back(s * dg);
  for (int s = 59; s >= 0; --s) path.push_back(s * dg);
  std::vector<double> prev(12, 0.0);
  double Dprev = 0;
  for (double gt : path) {
    Eigen::VectorXd zt(12);
    zt << 0, gt / 2, gt / 2, 0, c * gt, 0, 0, 0, 0, 0, 0, 0;
    const Eigen::Map<const Eigen::VectorXd> zp(prev.data(), 12);
    zt.tail(6) = zp.tail(6) + M * (zt.head(6) - zp.head(6));
    int64_t best = -1;
    double bd = 1e300;
    for (int64_t i = 0; i < static_cast<int64_t>(A.size()); ++i) {
      const double* y = &d[static_cast<size_t>(12 * i)];
      if (!history.admissible(0, y, i)) continue;
      const Eigen::Map<const Eigen::VectorXd> yv(y, 12);
      const Eigen::VectorXd dz = zt - yv;
      const double dist = dz.head(6).dot(M * dz.head(6)) + dz.tail(6).dot(Minv * dz.tail(6));
      if (dist < bd * (1 - 1e-12)) bd = dist, best = i;
    }
    ASSERT_GE(best, 0);
    const std::vector<double> y(d.begin() + 12 * best, d.begin() + 12 * best + 12);
    history.commit({best}, y);
    const double Dacc = history.state(0).D_accumulated;
    // Eq. 6.31 never negative beyond the admissibility tolerance (1e-3 of the work terms).
    EXPECT_GE(history.last_increment()[0], -1e-3 * std::abs(tau_y * dg)) << "gamma " << gt;
    EXPECT_GE(Dacc, Dprev - 1e-3 * tau_y * dg) << "gamma " << gt;
    Dprev = Dacc;
    prev = y;
  }
  // Plastic flow from gamma = 1e-3 to 1.2e-3 at tau_y: dissipated tau_y * 2e-4 = 200 Pa,
  // equal to the data's D column of the final point; unloading is elastic (residual gp).
  const double gp_final = history.state(0).D / tau_y;
  std::printf("cycle: accumulated D %.4f Pa, data D %.4f Pa, residual plastic shear %.3e\n",
              history.state(0).D_accumulated, history.state(0).D, gp_final);
  EXPECT_NEAR(history.state(0).D_accumulated, 200.0, 200.0 * 1e-6);
  EXPECT_NEAR(history.state(0).D, 200.0, 1e-6);
  EXPECT_NEAR(history.state(0).z[1], 0.0, 1e-12);           // back at gamma = 0
  EXPECT_NEAR(history.state(0).z[7], -G * gp_final, 1e-3);  // residual stress -mu gp
  // The virgin point is no longer attainable (its D column is lower).
  int64_t virgin = -1;
  for (int64_t i = 0; i < static_cast<int64_t>(A.size()) && virgin < 0; ++i)
    if (D[static_cast<size_t>(i)] == 0 && d[static_cast<size_t>(12 * i + 1)] == 0) virgin = i;
  ASSERT_GE(virgin, 0);
  EXPECT_FALSE(history.admissible(0, &d[static_cast<size_t>(12 * virgin)], virgin));
}
