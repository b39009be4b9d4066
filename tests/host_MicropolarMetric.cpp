/// \file host_MicropolarMetric.cpp
/// \brief The micropolar metric of Eq. 6.9: the block decomposition of the isotropic C, D
///        (Eqs. 6.10-6.11) against dense tensors assembled in the test and against the
///        solver's micropolar_C / micropolar_D; the parameter-free distance on random
///        pairs never above a brute-force scan of fixed isotropic metrics within the same
///        bounds, with coefficients strictly inside the constraints; bad input refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "ddsolver/micropolar/MicropolarElasticity.hpp"
#include "ddsolver/micropolar/MicropolarMetric.hpp"
#include "support/MicropolarTestSupport.hpp"

using namespace grainlab;
using namespace grainlab::dd;
using grainlab::test::dense_C;
using grainlab::test::dense_D;
using grainlab::test::dense_distance;

namespace {

struct Case {
  MicropolarDimension dim;
  PlaneCondition plane;
  const char* name;
};
const Case kCases[] = {{MicropolarDimension::Spatial, PlaneCondition::Strain, "3D"},
                       {MicropolarDimension::Plane, PlaneCondition::Strain, "2D plane strain"},
                       {MicropolarDimension::Plane, PlaneCondition::Stress, "2D plane stress"}};

std::vector<double> random_state(std::mt19937_64& rng, const MicropolarLayout& L, double stress_scale) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> s(static_cast<size_t>(L.state()));
  for (int i = 0; i < L.state(); ++i)
    s[static_cast<size_t>(i)] = (i < L.half() ? 1e-3 : 1e-3 * stress_scale) * n(rng);
  return s;
}

/// Zero some blocks of the difference y - z (degenerate pairs: the infimum of a block
/// with a zero strain or stress part is not attained and the safeguard bound is active).
void make_degenerate(std::mt19937_64& rng, const MicropolarLayout& L, const std::vector<double>& z,
                     std::vector<double>& y) {
  const int pattern = static_cast<int>(rng() % 5);
  for (int i = 0; i < L.state(); ++i) {
    const bool kin = i < L.half();
    if ((pattern == 1 && kin) || (pattern == 2 && !kin) || pattern >= 3)
      y[static_cast<size_t>(i)] = z[static_cast<size_t>(i)];
  }
  // 3: spherical strain and deviatoric stress difference only (pushes c_sph / c_dev
  // down, against the plane-strain limit); 4: the opposite (against the plane-stress one).
  const size_t h = static_cast<size_t>(L.half());
  const bool three = L.strain == 9;
  const size_t sph[3] = {0, three ? 4u : 3u, three ? 8u : 3u}, dev[2] = {1, three ? 3u : 2u};
  const double t = 1e-3;
  if (pattern >= 3) {
    const size_t off_sph = pattern == 3 ? 0 : h, off_dev = pattern == 3 ? h : 0;
    const double s_sph = pattern == 3 ? 1.0 : 1e9, s_dev = pattern == 3 ? 1e9 : 1.0;
    for (int i = 0; i < (three ? 3 : 2); ++i) y[off_sph + sph[i]] += s_sph * t;
    for (size_t i : dev) y[off_dev + i] += s_dev * t;
  }
}

}  // namespace

// The block moduli are the eigenvalues of C and D on orthogonal invariant subspaces:
// for random tensors t, C t . t = sum_b c_b |P_b t|^2 and C^-1 t . t = sum_b |P_b t|^2 / c_b.
// Round-off tolerance 1e-12 relative (a handful of operations on O(1) numbers).
TEST(MicropolarMetric, BlockModuliAgreeWithDenseTensors) {
  std::mt19937_64 rng(7);
  for (const Case& c : kCases) {
    const MicropolarBlockBasis basis(c.dim, c.plane);
    const MicropolarLayout L = basis.layout();
    for (int trial = 0; trial < 50; ++trial) {
      const MicropolarModuli m = grainlab::test::random_moduli(rng, 1e9);
      const Eigen::MatrixXd C = dense_C(m, c.dim, c.plane), D = dense_D(m, c.dim);
      // The solver's tensors are the same matrices (Eqs. 6.10-6.11, plane-stress lambda).
      EXPECT_LE((C - micropolar_C(m, c.dim, c.plane)).cwiseAbs().maxCoeff(), 1e-12 * C.cwiseAbs().maxCoeff())
          << c.name;
      EXPECT_LE((D - micropolar_D(m, c.dim)).cwiseAbs().maxCoeff(), 1e-12 * D.cwiseAbs().maxCoeff())
          << c.name;
      const std::array<double, 6> a = basis.block_moduli(m);
      const std::vector<double> t = random_state(rng, L, 1.0), zero(t.size(), 0.0);
      std::vector<double> bt(t.size()), bz(t.size());
      basis.coordinates(t.data(), bt.data());
      basis.coordinates(zero.data(), bz.data());
      double x[6], y[6];
      basis.block_norms(bt.data(), bz.data(), x, y);
      const Eigen::Map<const Eigen::VectorXd> e(t.data(), L.strain), k(t.data() + L.strain, L.curvature);
      const Eigen::Map<const Eigen::VectorXd> s(t.data() + L.half(), L.strain),
          u(t.data() + L.half() + L.strain, L.curvature);
      double ce = 0, ci = 0, de = 0, di = 0, norm2 = 0;
      for (int b = 0; b < 3; ++b)
        ce += a[static_cast<size_t>(b)] * x[b], ci += y[b] / a[static_cast<size_t>(b)];
      for (int b = 3; b < basis.blocks(); ++b)
        de += a[static_cast<size_t>(b)] * x[b], di += y[b] / a[static_cast<size_t>(b)];
      for (int b = 0; b < basis.blocks(); ++b) norm2 += x[b] + y[b];
      EXPECT_NEAR(ce, e.dot(C * e), 1e-12 * std::abs(e.dot(C * e))) << c.name;
      EXPECT_NEAR(ci, s.dot(C.ldlt().solve(s)), 1e-12 * s.dot(C.ldlt().solve(s))) << c.name;
      EXPECT_NEAR(de, k.dot(D * k), 1e-12 * std::abs(k.dot(D * k))) << c.name;
      EXPECT_NEAR(di, u.dot(D.ldlt().solve(u)), 1e-12 * u.dot(D.ldlt().solve(u))) << c.name;
      // The basis is orthonormal: block norms add up to the Euclidean norm.
      double t2 = 0;
      for (double v : t) t2 += v * v;
      EXPECT_NEAR(norm2, t2, 1e-13 * t2) << c.name;
      // moduli -> block moduli -> moduli is the identity (2D: the identified gamma + beta).
      const MicropolarModuli back = basis.moduli_from_blocks(a.data(), m);
      EXPECT_NEAR(back.lambda, m.lambda, 1e-9 * m.mu) << c.name;
      EXPECT_NEAR(back.mu, m.mu, 1e-12 * m.mu) << c.name;
      EXPECT_NEAR(back.kappa, m.kappa, 1e-12 * m.kappa) << c.name;
      EXPECT_NEAR(back.beta + back.gamma, m.beta + m.gamma, 1e-12 * (m.beta + m.gamma)) << c.name;
      if (c.dim == MicropolarDimension::Spatial) {
        EXPECT_NEAR(back.alpha, m.alpha, 1e-9 * m.gamma);
        EXPECT_NEAR(back.beta, m.beta, 1e-12 * m.beta);
      }
    }
  }
}

// On random pairs (thousands, 2D and 3D, including degenerate ones), the parameter-free
// distance is never larger than any fixed isotropic metric of a brute-force grid of
// coefficients within the same bounds (9 log-spaced values of every block modulus,
// combined, evaluated with the dense tensors and filtered by the thesis' constraints),
// equals the dense Eq. 6.9 at the coefficients it returns, lies in [d_ref / r, d_ref],
// and its coefficients satisfy the constraints strictly. Tolerance 1e-10 relative: the
// closed form and the dense evaluation differ by round-off only.
TEST(MicropolarMetric, ParameterFreeNeverAboveFixedGridAndInsideConstraints) {
  std::mt19937_64 rng(11);
  const int grid = 9;
  for (const Case& c : kCases) {
    MicropolarMetricOptions o;
    o.dimension = c.dim;
    o.plane = c.plane;
    o.reference = MicropolarModuli{1.2e9, 0.8e9, 0.3e9, 2e6, 1e6, 3e6};
    o.bound_ratio = 4.0;
    const MicropolarMetric metric(o);
    const MicropolarLayout L = metric.basis().layout();
    const std::array<double, 6> ref = metric.reference_blocks();
    // Grid of fixed metrics: C part over (c_sph, c_dev, c_skew), D part over its blocks.
    std::vector<MicropolarModuli> cgrid, dgrid;
    auto level = [&](int b, int i) {
      return ref[static_cast<size_t>(b)] * std::pow(o.bound_ratio, -1.0 + 2.0 * i / (grid - 1));
    };
    for (int i = 0; i < grid; ++i)
      for (int j = 0; j < grid; ++j)
        for (int k = 0; k < grid; ++k) {
          const double bc[6] = {level(0, i), level(1, j), level(2, k), ref[3], ref[4], ref[5]};
          const MicropolarModuli m = metric.basis().moduli_from_blocks(bc, o.reference);
          if (grainlab::test::inside_constraints(m)) cgrid.push_back(m);
          if (c.dim == MicropolarDimension::Spatial) {
            const double bd[6] = {ref[0], ref[1], ref[2], level(3, i), level(4, j), level(5, k)};
            dgrid.push_back(metric.basis().moduli_from_blocks(bd, o.reference));
          } else if (j == 0 && k == 0) {
            const double bd[6] = {ref[0], ref[1], ref[2], level(3, i), 0, 0};
            dgrid.push_back(metric.basis().moduli_from_blocks(bd, o.reference));
          }
        }
    ASSERT_GT(cgrid.size(), 100u) << c.name;
    std::vector<Eigen::MatrixXd> Cs, Cinvs, Ds, Dinvs;
    for (const auto& m : cgrid)
      Cs.push_back(dense_C(m, c.dim, c.plane)), Cinvs.push_back(Cs.back().inverse());
    for (const auto& m : dgrid) Ds.push_back(dense_D(m, c.dim)), Dinvs.push_back(Ds.back().inverse());
    const int pairs = c.dim == MicropolarDimension::Spatial ? 1000 : 2000;
    int ratio_active = 0;
    for (int p = 0; p < pairs; ++p) {
      const std::vector<double> z = random_state(rng, L, 1e9);
      std::vector<double> y = random_state(rng, L, 1e9);
      if (p % 3 == 0) make_degenerate(rng, L, z, y);
      MicropolarModuli best;
      const double d = metric.optimal_distance(z.data(), y.data(), &best);
      const double dref = metric.fixed_distance(z.data(), y.data());
      Eigen::VectorXd dz(L.state());
      for (int i = 0; i < L.state(); ++i) dz[i] = z[static_cast<size_t>(i)] - y[static_cast<size_t>(i)];
      const Eigen::VectorXd e = dz.segment(0, L.strain), k = dz.segment(L.strain, L.curvature);
      const Eigen::VectorXd s = dz.segment(L.half(), L.strain),
                            u = dz.segment(L.half() + L.strain, L.curvature);
      double cmin = std::numeric_limits<double>::infinity(), dmin = cmin;
      for (size_t g = 0; g < Cs.size(); ++g) cmin = std::min(cmin, e.dot(Cs[g] * e) + s.dot(Cinvs[g] * s));
      for (size_t g = 0; g < Ds.size(); ++g) dmin = std::min(dmin, k.dot(Ds[g] * k) + u.dot(Dinvs[g] * u));
      ASSERT_LE(d, (cmin + dmin) * (1 + 1e-10)) << c.name << " pair " << p;
      ASSERT_LE(d, dref * (1 + 1e-12)) << c.name << " pair " << p;
      ASSERT_GE(d, dref / o.bound_ratio * (1 - 1e-12)) << c.name << " pair " << p;
      ASSERT_NEAR(d, dense_distance(best, c.dim, c.plane, z.data(), y.data()), 1e-10 * d)
          << c.name << " pair " << p;
      ASSERT_TRUE(grainlab::test::inside_constraints(best)) << c.name << " pair " << p;
      EXPECT_NO_THROW(validate_micropolar_moduli(best, c.dim, "test"));
      const std::array<double, 6> a = metric.basis().block_moduli(best);
      for (int b = 0; b < metric.basis().blocks(); ++b) {
        ASSERT_GE(a[static_cast<size_t>(b)], ref[static_cast<size_t>(b)] / o.bound_ratio * (1 - 1e-12))
            << c.name;
        ASSERT_LE(a[static_cast<size_t>(b)], ref[static_cast<size_t>(b)] * o.bound_ratio * (1 + 1e-12))
            << c.name;
      }
      if (c.dim == MicropolarDimension::Plane &&
          std::abs(a[0] / a[1] - (c.plane == PlaneCondition::Strain ? 1.0 / 3 : 3.0)) < 1e-2)
        ++ratio_active;
    }
    // The 2D ratio constraint (lambda > -2 mu / 3) is active for some pairs (patterns 3 and 4 push it).
    if (c.dim == MicropolarDimension::Plane) {
      EXPECT_GT(ratio_active, 0) << c.name;
    }
  }
}

// r = 1 is the fixed metric; the closed form of one block is sqrt(y / x) inside the bounds.
TEST(MicropolarMetric, UnitRatioIsFixedMetricAndInteriorClosedForm) {
  MicropolarMetricOptions o;
  o.dimension = MicropolarDimension::Spatial;
  o.reference = MicropolarModuli{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  o.bound_ratio = 1.0;
  const MicropolarMetric fixed(o);
  std::mt19937_64 rng(3);
  for (int p = 0; p < 100; ++p) {
    const std::vector<double> z = random_state(rng, MicropolarLayout::of(o.dimension), 1.0);
    const std::vector<double> y = random_state(rng, MicropolarLayout::of(o.dimension), 1.0);
    EXPECT_NEAR(fixed.optimal_distance(z.data(), y.data()), fixed.fixed_distance(z.data(), y.data()),
                1e-14 * fixed.fixed_distance(z.data(), y.data()));
  }
  o.bound_ratio = 100.0;
  const MicropolarMetric free(o);
  const double x[6] = {4.0, 1.0, 1.0, 1.0, 1.0, 1.0}, y[6] = {9.0, 1.0, 1.0, 1.0, 1.0, 0.0};
  double a[6];
  // Block 0 (reference 3 lambda + 2 mu = 5): a = sqrt(9/4) = 1.5, value 2 sqrt(x y) = 12;
  // blocks 1-4: a = 1, value 2 each; block 5 (reference 2 beta = 2): y = 0 -> lower
  // bound 2/100, value 0.02.
  const double d = free.optimal_from_norms(x, y, a);
  EXPECT_DOUBLE_EQ(a[0], 1.5);
  EXPECT_DOUBLE_EQ(a[5], 0.02);
  EXPECT_NEAR(d, 12.0 + 4 * 2.0 + 0.02, 1e-12);
}

// Bad input: r < 1 or non-finite, reference coefficients at or beyond the constraint boundary.
TEST(MicropolarMetric, BadInputRefused) {
  using grainlab::test::expect_error_containing;
  MicropolarMetricOptions o;
  o.dimension = MicropolarDimension::Spatial;
  o.reference = MicropolarModuli{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  o.bound_ratio = 0.5;
  expect_error_containing([&] { MicropolarMetric m(o); }, "bound ratio r must be finite and >= 1");
  o.bound_ratio = std::nan("");
  expect_error_containing([&] { MicropolarMetric m(o); }, "bound ratio r");
  o.bound_ratio = 2.0;
  o.reference.kappa = 0.0;
  expect_error_containing([&] { MicropolarMetric m(o); }, "kappa");
  o.reference.kappa = 1.0;
  o.reference.lambda = -2.0 / 3.0;  // exactly at the boundary lambda = -2 mu / 3
  expect_error_containing([&] { MicropolarMetric m(o); }, "lambda");
  o.reference.lambda = 1.0;
  o.reference.gamma = std::numeric_limits<double>::infinity();
  expect_error_containing([&] { MicropolarMetric m(o); }, "gamma");
}
