/// \file host_CauchyParameterFree.cpp
/// \brief The parameter-free isotropic metric of the Cauchy continuum (thesis Eq. 6.9
///        with C = 3K P_vol + 2G P_dev, K and G within a factor r of the reference): the
///        closed-form minimiser against a brute-force minimisation over the bounded (K, G)
///        box with dense Mandel matrices; r = 1 assigns exactly as the fixed metric; the
///        certified search equals an exhaustive scan (no history, internal variables,
///        energy history; several index kinds); a plate-with-a-hole solve converges to the
///        elastic solution as the data grid is refined; bad input refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "ddsolver/cauchy/DataAssigner.hpp"
#include "ddsolver/cauchy/FixedPointSolver.hpp"
#include "ddsolver/cauchy/IsotropicMetric.hpp"
#include "ddsolver/core/ErrorNorms.hpp"
#include "ddsolver/core/LoadStepping.hpp"
#include "ddsolver/synthetic/Synthetic.hpp"
#include "host/fem/StructuredMesh.hpp"
#include "support/ErrorTestSupport.hpp"

using namespace grainlab;
using namespace grainlab::dd;

namespace {

const double kE = 100e6, kNu = 0.3;

/// Random Cauchy state: strain ~1e-3, stress ~1e-3 E; `plane`: plane strain
/// (eps_33 = eps_23 = eps_13 = 0, sigma_23 = sigma_13 = 0, sigma_33 free), as the 2D solver's states.
void random_state(std::mt19937_64& rng, bool plane, Vec6& eps, Vec6& sig) {
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 6; ++i) {
    eps[i] = 1e-3 * g(rng);
    sig[i] = 1e-3 * kE * g(rng);
  }
  if (plane) {
    eps[2] = eps[3] = eps[4] = 0;
    sig[3] = sig[4] = 0;
  }
}

/// Dense, independent evaluation of Eq. 4.5 under C = lambda I(x)I + 2 mu I_sym
/// (isotropic_stiffness_mandel) with lambda = K - 2G / 3, mu = G; inverse by LU.
double dense_distance(double K, double G, const Vec6& de, const Vec6& ds) {
  const Mat6 C = isotropic_stiffness_mandel(K - 2.0 * G / 3.0, G);
  return de.dot(C * de) + ds.dot(C.partialPivLu().solve(ds));
}

/// Brute-force minimum of dense_distance over K in [K0 / r, K0 r], G in [G0 / r, G0 r]:
/// a 41 x 41 grid in (log K, log G), zoomed 6 times by a factor 8 around the best node
/// (the function is convex in the logarithms, so zooming keeps the minimiser).
double brute_force_minimum(double K0, double G0, double r, const Vec6& de, const Vec6& ds) {
  const double lk0 = std::log(K0 / r), lk1 = std::log(K0 * r), lg0 = std::log(G0 / r), lg1 = std::log(G0 * r);
  double ck = 0.5 * (lk0 + lk1), cg = 0.5 * (lg0 + lg1), hk = 0.5 * (lk1 - lk0), hg = 0.5 * (lg1 - lg0);
  double best = std::numeric_limits<double>::infinity();
  const int n = 41;
  for (int level = 0; level < 7; ++level) {
    double bk = ck, bg = cg;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double lk = std::min(lk1, std::max(lk0, ck + hk * (-1.0 + 2.0 * i / (n - 1))));
        const double lg = std::min(lg1, std::max(lg0, cg + hg * (-1.0 + 2.0 * j / (n - 1))));
        const double d = dense_distance(std::exp(lk), std::exp(lg), de, ds);
        if (d < best) best = d, bk = lk, bg = lg;
      }
    ck = bk, cg = bg, hk /= 8, hg /= 8;
  }
  return best;
}

/// Random data points (no history columns unless added by the caller).
DataPoints random_points(int64_t n, uint64_t seed, bool plane) {
  std::mt19937_64 rng(seed);
  DataPoints p;
  p.n = n;
  for (int64_t i = 0; i < n; ++i) {
    Vec6 e, s;
    random_state(rng, plane, e, s);
    for (int c = 0; c < 6; ++c) p.eps.push_back(e[c]), p.sig.push_back(s[c]);
    p.trajectory.push_back(0);
    p.row.push_back(i);
  }
  p.trajectory_names = {"random"};
  return p;
}

struct Queries {
  std::vector<Vec6> eps, sig;
  std::vector<HistoryState> hist;
};

Queries random_queries(int64_t n, uint64_t seed, bool plane) {
  std::mt19937_64 rng(seed);
  Queries q;
  for (int64_t i = 0; i < n; ++i) {
    Vec6 e, s;
    random_state(rng, plane, e, s);
    q.eps.push_back(e);
    q.sig.push_back(s);
  }
  q.hist.assign(static_cast<size_t>(n), HistoryState());
  return q;
}

}  // namespace

// The closed form (per block a = clamp(sqrt(y / x)), bounds a_ref / r, a_ref r) against a
// brute-force minimisation of the dense Eq. 4.5 over the (K, G) box, on random pairs in
// 3D and plane strain, including degenerate ones (no strain difference, no stress
// difference, purely volumetric or purely deviatoric differences, where a bound is
// active). Tolerances: the closed form is never above the brute-force minimum by more
// than round-off (1e-12 relative), and below it by at most the final grid's resolution
// (log step ~7e-6: relative error of the quadratic minimum < 1e-9; 1e-8 asserted). At the
// moduli it returns, the dense distance equals it to 1e-10 (round-off of two forms).
TEST(CauchyParameterFree, ClosedFormMatchesBruteForceMinimisation) {
  const CauchyModuli ref = cauchy_moduli_young(kE, kNu);
  std::mt19937_64 rng(5);
  int at_bound = 0;
  for (double r : {1.5, 4.0}) {
    const CauchyIsotropicMetric metric({ref, r});
    for (int p = 0; p < 300; ++p) {
      const bool plane = p % 2 == 1;
      Vec6 ez, sz, ey, sy;
      random_state(rng, plane, ez, sz);
      random_state(rng, plane, ey, sy);
      const int pattern = p % 10;
      if (pattern == 2) ey = ez;                                  // stress difference only
      if (pattern == 3) sy = sz;                                  // strain difference only
      if (pattern == 4) ey = ez + 1e-3 * Vec6(1, 1, 1, 0, 0, 0);  // volumetric strain only,
      if (pattern == 4) sy = sz + deviator(sy - sz);              // deviatoric stress only
      CauchyModuli m;
      const double d = metric.optimal_distance(ez, sz, ey, sy, &m);
      const double bf = brute_force_minimum(ref.bulk, ref.shear, r, ez - ey, sz - sy);
      ASSERT_LE(d, bf * (1 + 1e-12)) << "r " << r << " pair " << p;
      ASSERT_GE(d, bf * (1 - 1e-8)) << "r " << r << " pair " << p;
      ASSERT_NEAR(dense_distance(m.bulk, m.shear, ez - ey, sz - sy), d, 1e-10 * d) << "pair " << p;
      ASSERT_GE(m.bulk, ref.bulk / r * (1 - 1e-12));
      ASSERT_LE(m.bulk, ref.bulk * r * (1 + 1e-12));
      ASSERT_GE(m.shear, ref.shear / r * (1 - 1e-12));
      ASSERT_LE(m.shear, ref.shear * r * (1 + 1e-12));
      const double dref = metric.fixed_distance(ez, sz, ey, sy);
      ASSERT_NEAR(dref, dense_distance(ref.bulk, ref.shear, ez - ey, sz - sy), 1e-10 * dref);
      ASSERT_LE(d, dref * (1 + 1e-12));
      ASSERT_GE(d, dref / r * (1 - 1e-12));
      at_bound += std::abs(m.bulk / ref.bulk - r) < 1e-12 * r || std::abs(m.bulk / ref.bulk - 1 / r) < 1e-12;
    }
  }
  EXPECT_GT(at_bound, 0) << "the degenerate pairs should put some K on a bound";
  // Interior closed form by hand: volumetric differences only, eps = t (1,1,1,0,0,0),
  // sigma = s (1,1,1,0,0,0): x = 3 t^2, y = 3 s^2, 3K* = s / t, d = 2 sqrt(x y) = 6 s t.
  const CauchyIsotropicMetric wide({ref, 10.0});
  const double t = 1e-3, s = 1.2 * 3.0 * ref.bulk * t;  // 3K* = 1.2 * 3 K_ref
  CauchyModuli m;
  const Vec6 one(1, 1, 1, 0, 0, 0), zero = Vec6::Zero();
  const double d = wide.optimal_distance(t * one, s * one, zero, zero, &m);
  EXPECT_NEAR(m.bulk, 1.2 * ref.bulk, 1e-12 * ref.bulk);
  EXPECT_EQ(m.shear, ref.shear);  // no deviatoric difference: the reference is kept
  EXPECT_NEAR(d, 6.0 * s * t, 1e-12 * d);
}

// The block form is the Mandel matrix: C v and C^-1 v of CauchyBlockBasis equal the dense
// isotropic stiffness and its inverse (1e-12 relative), and moduli_of recovers (K, G) from
// Metric::isotropic, refusing an anisotropic matrix.
TEST(CauchyParameterFree, BlockBasisIsTheIsotropicMandelMatrix) {
  const CauchyModuli ref = cauchy_moduli_young(kE, kNu);
  const Mat6 C = isotropic_stiffness_young(kE, kNu);
  EXPECT_LE((CauchyBlockBasis::matrix(ref) - C).cwiseAbs().maxCoeff(), 1e-12 * C.cwiseAbs().maxCoeff());
  std::mt19937_64 rng(1);
  for (int p = 0; p < 20; ++p) {
    Vec6 e, s;
    random_state(rng, false, e, s);
    EXPECT_LE((CauchyBlockBasis::apply(ref, e) - C * e).norm(), 1e-12 * (C * e).norm());
    EXPECT_LE((CauchyBlockBasis::apply_inverse(ref, s) - C.inverse() * s).norm(),
              1e-12 * (C.inverse() * s).norm());
    double c[12];
    CauchyBlockBasis::coordinates(e, s, c);
    double n2 = 0;
    for (double v : c) n2 += v * v;
    EXPECT_NEAR(n2, e.squaredNorm() + s.squaredNorm(), 1e-12 * n2);
  }
  const CauchyModuli back = CauchyIsotropicMetric::moduli_of(Metric::isotropic(kE, kNu), "test");
  EXPECT_NEAR(back.bulk, ref.bulk, 1e-9 * ref.bulk);
  EXPECT_NEAR(back.shear, ref.shear, 1e-9 * ref.shear);
  Mat6 aniso = C;
  aniso(0, 0) *= 1.5;
  test::expect_error_containing([&] { CauchyIsotropicMetric::moduli_of(Metric::from_matrix(aniso), "test"); },
                                "needs an isotropic reference");
}

// bound_ratio = 1: the parameter-free assigner assigns exactly the data points of the fixed
// metric (ids equal, cold and warm), with the reference moduli for every point; distances
// agree to round-off of the two evaluations (1e-10 relative).
TEST(CauchyParameterFree, UnitRatioEqualsFixedMetricAssignment) {
  const Metric metric = Metric::isotropic(kE, kNu);
  const HistorySpec none;
  for (bool plane : {false, true}) {
    const DataPoints data = random_points(4000, 3, plane);
    const Queries q = random_queries(300, 4, plane);
    for (const char* spec : {"flat", "kdtree:leaf=8"}) {
      DataAssigner fixed(data, metric, none, StateCoordinates::StrainStress, spec);
      DataAssigner pf(data, metric, none, StateCoordinates::StrainStress, spec);
      pf.set_parameter_free({1.0, 4});
      std::vector<int64_t> a(q.eps.size(), -1), b(q.eps.size(), -1);
      std::vector<double> da, db;
      std::vector<CauchyModuli> m;
      for (int call = 0; call < 2; ++call) {
        fixed.assign(q.eps, q.sig, q.hist, a, da);
        pf.assign(q.eps, q.sig, q.hist, b, db, nullptr, &m);
        ASSERT_EQ(a, b) << spec << " call " << call;
        for (size_t e = 0; e < a.size(); ++e) {
          ASSERT_NEAR(da[e], db[e], 1e-10 * da[e]) << spec;
          ASSERT_EQ(m[e], pf.parameter_free_metric().options().reference);
        }
      }
      EXPECT_TRUE(pf.last_stats().certified);
    }
  }
}

// The certified search (candidate lists of the reference metric doubled until
// d_ref / r certifies them) returns the data point of an exhaustive scan of the
// parameter-free distance over all points (ties: lower id), r = 2 and 4, 3D and plane
// strain, exact index kinds; the moduli returned reproduce the distance (dense, 1e-10).
TEST(CauchyParameterFree, CertifiedSearchEqualsExhaustiveScan) {
  const Metric metric = Metric::isotropic(kE, kNu);
  const CauchyModuli ref = cauchy_moduli_young(kE, kNu);
  const HistorySpec none;
  for (bool plane : {false, true})
    for (double r : {2.0, 4.0}) {
      const DataPoints data = random_points(3000, 7, plane);
      const Queries q = random_queries(150, 8, plane);
      const CauchyIsotropicMetric pfm({ref, r});
      std::vector<int64_t> scan(q.eps.size(), -1);
      std::vector<double> scan_d(q.eps.size(), INFINITY);
      for (size_t e = 0; e < q.eps.size(); ++e)
        for (int64_t i = 0; i < data.n; ++i) {
          const double d = pfm.optimal_distance(q.eps[e], q.sig[e], data.strain(i), data.stress(i));
          if (d < scan_d[e]) scan_d[e] = d, scan[e] = i;
        }
      for (const char* spec : {"flat", "kdtree:leaf=8", "bruteforce"}) {
        DataAssigner a(data, metric, none, StateCoordinates::StrainStress, spec);
        a.set_parameter_free({r, 4});
        std::vector<int64_t> ids(q.eps.size(), -1);
        std::vector<double> d;
        std::vector<CauchyModuli> m;
        a.assign(q.eps, q.sig, q.hist, ids, d, nullptr, &m);
        ASSERT_EQ(ids, scan) << spec << " r " << r << (plane ? " plane" : " 3D");
        for (size_t e = 0; e < ids.size(); ++e) {
          ASSERT_NEAR(d[e], scan_d[e], 1e-12 * scan_d[e]);
          ASSERT_NEAR(dense_distance(m[e].bulk, m[e].shear, q.eps[e] - data.strain(ids[e]),
                                     q.sig[e] - data.stress(ids[e])),
                      d[e], 1e-10 * d[e]);
        }
        EXPECT_TRUE(a.last_stats().certified);
        EXPECT_GT(a.last_stats().rounds, 1) << "the initial 4 candidates should not suffice everywhere";
        std::vector<double> de;
        EXPECT_EQ(a.assign_exact(q.eps, q.sig, q.hist, de), scan) << spec;
        // A second call from the answer changes nothing.
        a.assign(q.eps, q.sig, q.hist, ids, d, nullptr, &m);
        EXPECT_EQ(a.last_stats().changed, 0) << spec;
      }
    }
}

// With a history the same certified search runs over the admissible points: internal
// variables (two copies of the data with q = 0 and 1: the copy matching the converged q
// wins, at the scan's state) and the energy history (Eq. 4.15 restriction and the
// dissipation coordinate), both against an exhaustive scan of the admissible points with
// the parameter-free distance plus the history term written out here.
TEST(CauchyParameterFree, HistoryAssignmentEqualsExhaustiveScan) {
  const Metric metric = Metric::isotropic(kE, kNu);
  const CauchyModuli ref = cauchy_moduli_young(kE, kNu);
  const double r = 3.0;
  const CauchyIsotropicMetric pfm({ref, r});
  const DataPoints base = random_points(1500, 11, true);
  Queries q = random_queries(80, 12, true);
  // Internal variables.
  {
    DataPoints data = base;
    data.n = 2 * base.n;
    data.eps.insert(data.eps.end(), base.eps.begin(), base.eps.end());
    data.sig.insert(data.sig.end(), base.sig.begin(), base.sig.end());
    data.trajectory.insert(data.trajectory.end(), base.trajectory.begin(), base.trajectory.end());
    data.row.insert(data.row.end(), base.row.begin(), base.row.end());
    data.nq = 1;
    data.q.assign(static_cast<size_t>(data.n), 0.0);
    std::fill(data.q.begin() + base.n, data.q.end(), 1.0);
    data.q_weight = {std::sqrt(metric.scale())};
    HistorySpec spec;
    spec.mode = HistoryMode::InternalVariables;
    for (double q0 : {0.0, 1.0}) {
      for (auto& h : q.hist) h.q = {q0};
      DataAssigner a(data, metric, spec, StateCoordinates::StrainStress, "flat");
      a.set_parameter_free({r, 4});
      std::vector<int64_t> ids(q.eps.size(), -1);
      std::vector<double> d;
      a.assign(q.eps, q.sig, q.hist, ids, d);
      for (size_t e = 0; e < ids.size(); ++e) {
        int64_t best = -1;
        double bd = INFINITY;
        for (int64_t i = 0; i < base.n; ++i) {
          const double v = pfm.optimal_distance(q.eps[e], q.sig[e], base.strain(i), base.stress(i));
          if (v < bd) bd = v, best = i;
        }
        ASSERT_EQ(ids[e], best + (q0 == 1.0 ? base.n : 0)) << "q0 " << q0 << " point " << e;
        ASSERT_NEAR(d[e], bd, 1e-12 * bd);
      }
    }
  }
  // Energy history: D in [0, 2e3] Pa, A = 0; converged state eps = sig = 0, D = 1e3:
  // admissible iff sigma_y . eps_y / 2 >= -tol and D_y >= D_0 - tol (Eq. 4.15, monotone D).
  {
    DataPoints data = base;
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> u(0.0, 2e3);
    data.A.assign(static_cast<size_t>(data.n), 0.0);
    for (int64_t i = 0; i < data.n; ++i) data.D.push_back(u(rng));
    HistorySpec spec;
    spec.mode = HistoryMode::Energy;
    spec.energy_weight = 1.0;
    for (auto& h : q.hist) h = HistoryState(), h.D = 1e3;
    const double w = spec.energy_weight / std::sqrt(metric.scale());
    for (const char* index : {"flat", "kdtree:leaf=8"}) {
      DataAssigner a(data, metric, spec, StateCoordinates::StrainStress, index);
      a.set_parameter_free({r, 4});
      std::vector<int64_t> ids(q.eps.size(), -1);
      std::vector<double> d;
      a.assign(q.eps, q.sig, q.hist, ids, d);
      int restricted = 0;
      for (size_t e = 0; e < ids.size(); ++e) {
        int64_t best = -1, nearest = -1;
        double bd = INFINITY, nd = INFINITY;
        for (int64_t i = 0; i < data.n; ++i) {
          const double mech = pfm.optimal_distance(q.eps[e], q.sig[e], data.strain(i), data.stress(i));
          const double h = w * (data.D[static_cast<size_t>(i)] - 1e3);
          if (mech + h * h < nd) nd = mech + h * h, nearest = i;
          if (!dissipation_admissible(spec, Vec6::Zero(), Vec6::Zero(), 0.0, 1e3, data.strain(i),
                                      data.stress(i), 0.0, data.D[static_cast<size_t>(i)]))
            continue;
          if (mech + h * h < bd) bd = mech + h * h, best = i;
        }
        restricted += nearest != best;
        ASSERT_EQ(ids[e], best) << index << " point " << e;
        ASSERT_NEAR(d[e], bd, 1e-12 * bd);
      }
      EXPECT_GT(restricted, 0) << "no query exercises the restriction";
      EXPECT_TRUE(a.last_stats().certified);
    }
  }
}

namespace {

/// The plate with a hole of host_DdSolver.cpp (plane strain, traction 1 MPa on xmax).
struct Plate {
  fem::Mesh mesh;
  fem::MaterialPoints mp;
  std::vector<fem::DirichletCondition> bcs{{"xmin", 0, {0.0}}, {"ymin", 1, {0.0}}};
  std::vector<fem::NeumannCondition> loads{{"xmax", {1e6, 0, 0}, {1.0}}};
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
      for (const Vec6& e : eps_ref) a = std::min(a, e[c]), b = std::max(b, e[c]);
      lo.push_back(a - 0.05 * (b - a));
      hi.push_back(b + 0.05 * (b - a));
    }
    return elastic_grid_dataset(C, comps, lo, hi, n);
  }

  struct Outcome {
    StepResult step;
    EnergyErrors err;
    std::vector<int64_t> assignment;
    int factorizations = 0;
    std::vector<CauchyModuli> metric;
  };

  /// bound_ratio <= 0: the fixed metric.
  Outcome solve(const io::MaterialDataSet& ds, double bound_ratio) const {
    const Metric metric = Metric::isotropic(kE, kNu);
    const HistorySpec none;
    const DataPoints data = gather_data_points(ds, none, metric, "test data");
    DataAssigner assigner(data, metric, none, StateCoordinates::StrainStress, "kdtree");
    if (bound_ratio > 0) assigner.set_parameter_free({bound_ratio, 16});
    SolverOptions opt;  // random initial assignment (Algorithm 1, step i)
    FixedPointSolver solver(mp, mesh.node_count() * 2, fem::constrained_dofs(mesh, bcs), metric, assigner,
                            opt);
    const RunResult run = run_load_steps(solver, mesh, bcs, loads, 1);
    return {run.steps.back(), energy_errors(mp.weight, C, solver.strain(), solver.stress(), eps_ref, sig_ref),
            solver.assignment(), solver.factorization_count(), solver.point_metric()};
  }
};

double log_slope(const std::vector<double>& h, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (size_t i = 0; i < h.size(); ++i) mx += std::log(h[i]) / h.size(), my += std::log(y[i]) / h.size();
  double num = 0, den = 0;
  for (size_t i = 0; i < h.size(); ++i)
    num += (std::log(h[i]) - mx) * (std::log(y[i]) - my),
        den += (std::log(h[i]) - mx) * (std::log(h[i]) - mx);
  return num / den;
}

}  // namespace

// A plate-with-a-hole solve with the parameter-free metric (r = 2) on linear elastic
// grid data converges to the FEM elastic solution as the grid is refined: every step
// converges, both energy errors decrease monotonically with the data density, at a rate of
// at least 0.7 in the grid spacing (Kirchdoerfer & Ortiz 2016 report linear convergence;
// the criterion of host_DdSolver.cpp's fixed-metric test). The per-point metric is
// factorized again (it differs from the reference) and stays within the bounds. With r = 1
// the solver assigns exactly as with the fixed metric.
TEST(CauchyParameterFree, PlateConvergesToElasticSolutionWithDataDensity) {
  const Plate p;
  const CauchyModuli ref = cauchy_moduli_young(kE, kNu);
  std::vector<double> h, es, ss;
  double prev_e = 1e300, prev_s = 1e300;
  for (int n : {5, 9, 17, 25}) {
    const io::MaterialDataSet ds = p.grid(n);
    const Plate::Outcome f = p.solve(ds, 0);
    const Plate::Outcome o = p.solve(ds, 2.0);
    ASSERT_TRUE(o.step.converged) << "n=" << n << ": " << o.step.reason;
    std::printf(
        "[plate, parameter-free r=2] n=%2d |D|=%6d iterations=%3d factorizations=%2d RMS_W=%.4e RMS_W*=%.4e "
        "(fixed metric: iterations=%3d RMS_W=%.4e RMS_W*=%.4e)\n",
        n, n * n * n, o.step.iterations, o.factorizations, o.err.strain, o.err.stress, f.step.iterations,
        f.err.strain, f.err.stress);
    EXPECT_LT(o.err.strain, prev_e) << "n=" << n;
    EXPECT_LT(o.err.stress, prev_s) << "n=" << n;
    prev_e = o.err.strain;
    prev_s = o.err.stress;
    h.push_back(1.0 / (n - 1));
    es.push_back(o.err.strain);
    ss.push_back(o.err.stress);
    EXPECT_GT(o.factorizations, 1) << "n=" << n << ": the per-point metric never left the reference";
    for (const CauchyModuli& m : o.metric) {
      ASSERT_GE(m.bulk, ref.bulk / 2 * (1 - 1e-12));
      ASSERT_LE(m.bulk, ref.bulk * 2 * (1 + 1e-12));
      ASSERT_GE(m.shear, ref.shear / 2 * (1 - 1e-12));
      ASSERT_LE(m.shear, ref.shear * 2 * (1 + 1e-12));
    }
    if (n == 9) {
      const Plate::Outcome one = p.solve(ds, 1.0);
      EXPECT_EQ(one.assignment, f.assignment);
      EXPECT_EQ(one.step.iterations, f.step.iterations);
      EXPECT_EQ(one.factorizations, 1);
    }
  }
  std::printf("[plate, parameter-free r=2] convergence rate in grid spacing: RMS_W %.2f, RMS_W* %.2f\n",
              log_slope(h, es), log_slope(h, ss));
  EXPECT_GT(log_slope(h, es), 0.7);
  EXPECT_GT(log_slope(h, ss), 0.7);
}

// Bad input: r < 1, a non-isotropic reference, one half of the state only, the tracker.
TEST(CauchyParameterFree, BadInputRefused) {
  using test::expect_error_containing;
  const HistorySpec none;
  const DataPoints data = random_points(100, 1, false);
  const Metric metric = Metric::isotropic(kE, kNu);
  expect_error_containing(
      [&] {
        CauchyIsotropicMetric m({cauchy_moduli_young(kE, kNu), 0.5});
      },
      "bound ratio r must be finite and >= 1");
  expect_error_containing(
      [&] {
        CauchyIsotropicMetric m({CauchyModuli{0.0, 1.0}, 2.0});
      },
      "must be positive and finite");
  {
    DataAssigner a(data, metric, none, StateCoordinates::StrainStress, "flat");
    expect_error_containing([&] { a.set_parameter_free({0.9, 16}); }, "bound ratio r");
    a.set_parameter_free({2.0, 16});
    expect_error_containing([&] { a.set_tracker(true); },
                            "the certified tracker serves the fixed metric only");
  }
  {
    DataAssigner a(data, metric, none, StateCoordinates::StrainStress, "flat");
    a.set_tracker(true);
    expect_error_containing([&] { a.set_parameter_free({2.0, 16}); }, "disable it");
  }
  {
    DataAssigner a(data, metric, none, StateCoordinates::Strain, "flat");
    expect_error_containing([&] { a.set_parameter_free({2.0, 16}); }, "needs the full state");
  }
  {
    Mat6 aniso = isotropic_stiffness_young(kE, kNu);
    aniso(1, 1) *= 2;
    DataAssigner a(data, Metric::from_matrix(aniso), none, StateCoordinates::StrainStress, "flat");
    expect_error_containing([&] { a.set_parameter_free({2.0, 16}); }, "needs an isotropic reference");
  }
}
