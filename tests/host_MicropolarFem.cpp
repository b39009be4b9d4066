/// \file host_MicropolarFem.cpp
/// \brief Micropolar (Cosserat) FEM (thesis Eqs. 6.5-6.8): the isotropic tensors of
///        Eqs. 6.10-6.11, patch tests (homogeneous states and a linear microrotation with
///        constant curvature reproduced exactly on irregular meshes, 2D and 3D), reduction
///        to the Cauchy FEM for vanishing coupling, mesh convergence of the micropolar plate
///        with a hole (section 6.3.2), and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ddsolver/core/Mandel.hpp"
#include "ddsolver/micropolar/MicropolarElasticity.hpp"
#include "host/common/Error.hpp"
#include "host/fem/BoundaryConditions.hpp"
#include "host/fem/ConstrainedSystem.hpp"
#include "host/fem/Element.hpp"
#include "host/fem/MaterialPoints.hpp"
#include "host/fem/MicropolarLoads.hpp"
#include "host/fem/MicropolarPoints.hpp"
#include "host/fem/StructuredMesh.hpp"
#include "support/ErrorTestSupport.hpp"

using namespace grainlab;
using namespace grainlab::fem;
using dd::MicropolarDimension;
using dd::MicropolarModuli;
using dd::PlaneCondition;

namespace {

/// Generic moduli with all coefficients distinct so that no index mix-up cancels [Pa, N].
const MicropolarModuli kModuli{1.3e9, 0.9e9, 0.35e9, 2.0e5, 0.7e5, 1.1e5};

int levi(int i, int j, int k) {
  if (i == j || j == k || i == k) return 0;
  return ((i + 1) % 3 == j) ? 1 : -1;
}

/// Interior nodes jittered (boundary nodes stay) and the boundary-node flags.
std::vector<char> jitter_interior(Mesh& m, double jitter) {
  std::vector<char> on_boundary(static_cast<size_t>(m.node_count()), 0);
  for (const auto& kv : m.boundaries)
    for (int64_t n : m.boundary_nodes(kv.first)) on_boundary[static_cast<size_t>(n)] = 1;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-jitter, jitter);
  for (int64_t n = 0; n < m.node_count(); ++n)
    if (!on_boundary[static_cast<size_t>(n)])
      for (int c = 0; c < m.dim; ++c) m.coords[static_cast<size_t>(n * m.dim + c)] += U(rng);
  m.validate("patch mesh");
  return on_boundary;
}

/// Exact field u = G x, theta = t0 + K x (2D: only theta3 = t0[2] + K(2, :) x is used) and
/// its state at x: eps_ij = G_ij + e_ijk theta_k, kappa_ij = K_ij, sigma = C eps, mu = D kappa.
struct ExactField {
  int dim;
  Eigen::Matrix3d G, K;
  Eigen::Vector3d t0;
  Eigen::MatrixXd C, D;
  Eigen::Vector3d theta(const double* x) const {
    Eigen::Vector3d t = t0;
    for (int j = 0; j < dim; ++j) t += K.col(j) * x[j];
    if (dim == 2) t[0] = t[1] = 0;
    return t;
  }
  /// (eps, kappa, sigma, mu) in the state layout.
  Eigen::VectorXd state(const double* x) const {
    const Eigen::Vector3d t = theta(x);
    Eigen::VectorXd z;
    if (dim == 2) {
      Eigen::VectorXd e(4), k(2);
      e << G(0, 0), G(0, 1) + t[2], G(1, 0) - t[2], G(1, 1);
      k << K(2, 0), K(2, 1);
      z.resize(12);
      z << e, k, C * e, D * k;
    } else {
      Eigen::VectorXd e(9), k(9);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          double v = G(i, j);
          for (int l = 0; l < 3; ++l) v += levi(i, j, l) * t[l];
          e[3 * i + j] = v;
          k[3 * i + j] = K(i, j);
        }
      z.resize(36);
      z << e, k, C * e, D * k;
    }
    return z;
  }
  /// Nodal dofs (u, theta) at x.
  Eigen::VectorXd dofs(const double* x) const {
    const Eigen::Vector3d t = theta(x);
    Eigen::VectorXd q(dim == 2 ? 3 : 6);
    for (int i = 0; i < dim; ++i) {
      double v = 0;
      for (int j = 0; j < dim; ++j) v += G(i, j) * x[j];
      q[i] = v;
    }
    if (dim == 2)
      q[2] = t[2];
    else
      q.tail(3) = t;
    return q;
  }
  /// Body force b = -div sigma (constant: sigma is affine) and body couple
  /// c_i = e_ijk sigma_jk(x) - mu_ij,j = e_ijk sigma_jk(x) (mu is constant): the balance
  /// laws whose weak form is B^T, i.e. Eqs. 6.7-6.8 (see docs/micropolar.md on the sign of
  /// the e_ijk sigma_jk term of Eq. 6.4).
  void body_loads(const double* x, Eigen::Vector3d& b, Eigen::Vector3d& c) const {
    const int S = dim == 2 ? 4 : 9, H = S + (dim == 2 ? 2 : 9);
    auto sigma = [&](const double* p, int i, int j) { return state(p)[H + i * dim + j]; };
    const double o[3] = {0, 0, 0};
    b.setZero();
    for (int i = 0; i < dim; ++i)
      for (int j = 0; j < dim; ++j) {
        double ej[3] = {0, 0, 0};
        ej[j] = 1;
        b[i] -= sigma(ej, i, j) - sigma(o, i, j);
      }
    c.setZero();
    if (dim == 2) {
      c[2] = sigma(x, 0, 1) - sigma(x, 1, 0);
    } else {
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          for (int k = 0; k < 3; ++k) c[i] += levi(i, j, k) * sigma(x, j, k);
    }
  }
};

/// Prescribe the exact field on every boundary node, apply the body loads as nodal forces
/// and moments integrated with the material-point quadrature (sum_e w_e N_a(x_e) (b, c(x_e))),
/// solve, and compare every material point's state and every interior node's dofs.
void micropolar_patch_test(Mesh m, double jitter, PlaneCondition plane, const ExactField& ex_in, double tol) {
  const std::vector<char> on_boundary = jitter_interior(m, jitter);
  const MaterialPoints mp = build_micropolar_points(m);
  ExactField ex = ex_in;
  ex.dim = m.dim;
  const MicropolarDimension d = dd::micropolar_dimension(m.dim);
  ex.C = dd::micropolar_C(kModuli, d, plane);
  ex.D = dd::micropolar_D(kModuli, d);
  const int nd = mp.dofs_per_node;
  std::vector<int64_t> fixed;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(mp.n_dofs), loads = Eigen::VectorXd::Zero(mp.n_dofs);
  for (int64_t n = 0; n < m.node_count(); ++n) {
    if (!on_boundary[static_cast<size_t>(n)]) continue;
    double x[3] = {0, 0, 0};
    for (int c = 0; c < m.dim; ++c) x[c] = m.x(n, c);
    const Eigen::VectorXd qn = ex.dofs(x);
    for (int c = 0; c < nd; ++c) {
      fixed.push_back(n * nd + c);
      q0[n * nd + c] = qn[c];
    }
  }
  for (int64_t el = 0; el < m.element_count(); ++el) {
    const int64_t* nodes = &m.conn[static_cast<size_t>(m.offsets[static_cast<size_t>(el)])];
    const int npe = nodes_per_element(m.types[static_cast<size_t>(el)]);
    for (const PhysicalGaussPoint& p : physical_gauss_points(m, el)) {
      Eigen::Vector3d b, c;
      ex.body_loads(p.x, b, c);
      for (int a = 0; a < npe; ++a) {
        for (int i = 0; i < m.dim; ++i) loads[nodes[a] * nd + i] += p.weight * p.N[a] * b[i];
        if (m.dim == 2)
          loads[nodes[a] * nd + 2] += p.weight * p.N[a] * c[2];
        else
          for (int i = 0; i < 3; ++i) loads[nodes[a] * nd + 3 + i] += p.weight * p.N[a] * c[i];
      }
    }
  }
  const dd::MicropolarElasticSolution sol =
      dd::solve_micropolar_elastic(mp, kModuli, plane, fixed, loads, q0);
  const int S = 2 * mp.rows();
  for (int64_t e = 0; e < mp.count(); ++e) {
    const Eigen::VectorXd z = ex.state(&mp.position[static_cast<size_t>(3 * e)]);
    const Eigen::Map<const Eigen::VectorXd> zh(&sol.states[static_cast<size_t>(e * S)], S);
    // Kinematic half relative to the largest strain, kinetic half to the largest stress.
    const int H = mp.rows();
    EXPECT_LT((zh.head(H) - z.head(H)).norm(), tol * z.head(H).norm()) << "material point " << e;
    EXPECT_LT((zh.tail(H) - z.tail(H)).norm(), tol * z.tail(H).norm()) << "material point " << e;
  }
  double worst = 0;
  for (int64_t n = 0; n < m.node_count(); ++n) {
    double x[3] = {0, 0, 0};
    for (int c = 0; c < m.dim; ++c) x[c] = m.x(n, c);
    const Eigen::VectorXd qn = ex.dofs(x);
    for (int c = 0; c < nd; ++c) worst = std::max(worst, std::abs(sol.dofs[n * nd + c] - qn[c]) / qn.norm());
  }
  EXPECT_LT(worst, tol);
}

ExactField homogeneous_field() {
  ExactField f;
  f.G << 1e-3, 2e-4, -3e-4, 5e-4, -2e-3, 1e-4, 4e-4, 3e-4, 1.5e-3;
  f.t0 << 2e-4, -1e-4, 3e-4;
  f.K.setZero();
  return f;
}

ExactField curvature_field() {
  ExactField f = homogeneous_field();
  f.K << 2e-3, -1e-3, 5e-4, 1e-3, 3e-3, -2e-3, 1.5e-3, -2.5e-3, 1e-3;
  return f;
}

std::vector<Mesh> patch_meshes_2d() {
  PlateWithHoleSpec s;
  s.n_arc = 3;
  s.n_radial = 4;
  return {plate_with_hole_mesh(s), rectangle_mesh(1, 1, 4, 4, false), rectangle_mesh(1, 1, 4, 4, true)};
}

}  // namespace

TEST(MicropolarFem, isotropic_tensors_have_the_entries_of_eqs_6_10_6_11) {
  const MicropolarModuli& m = kModuli;
  const Eigen::MatrixXd C = dd::micropolar_C(m, MicropolarDimension::Plane, PlaneCondition::Strain);
  // Layout [e11, e12, e21, e22]; exact arithmetic on these entries.
  EXPECT_DOUBLE_EQ(C(0, 0), m.lambda + 2 * m.mu);
  EXPECT_DOUBLE_EQ(C(0, 3), m.lambda);
  EXPECT_DOUBLE_EQ(C(1, 1), m.mu + m.kappa);
  EXPECT_DOUBLE_EQ(C(1, 2), m.mu - m.kappa);
  EXPECT_DOUBLE_EQ(C(0, 1), 0.0);
  const Eigen::MatrixXd Cs = dd::micropolar_C(m, MicropolarDimension::Plane, PlaneCondition::Stress);
  const double ls = 2 * m.lambda * m.mu / (m.lambda + 2 * m.mu);
  EXPECT_DOUBLE_EQ(Cs(0, 3), ls);
  EXPECT_DOUBLE_EQ(Cs(0, 0), ls + 2 * m.mu);
  // Plane stress: sigma33 = lambda tr(eps) + (lambda + 2 mu) e33 = 0 eliminated from the 3D law.
  const Eigen::MatrixXd C3 = dd::micropolar_C(m, MicropolarDimension::Spatial);
  Eigen::VectorXd e(9);
  e << 1e-3, 2e-4, 0, -3e-4, -5e-4, 0, 0, 0, 0;
  e[8] = -m.lambda / (m.lambda + 2 * m.mu) * (e[0] + e[4]);
  const Eigen::VectorXd s3 = C3 * e;
  EXPECT_NEAR(s3[8], 0.0, 1e-9 * s3.norm());
  Eigen::VectorXd e2(4);
  e2 << e[0], e[1], e[3], e[4];
  const Eigen::VectorXd s2 = Cs * e2;
  const double s3v[4] = {s3[0], s3[1], s3[3], s3[4]};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(s2[k], s3v[k], 1e-12 * s3.norm());
  const Eigen::MatrixXd D = dd::micropolar_D(m, MicropolarDimension::Plane);
  EXPECT_DOUBLE_EQ(D(0, 0), m.gamma + m.beta);
  EXPECT_DOUBLE_EQ(D(0, 1), 0.0);
  const Eigen::MatrixXd D3 = dd::micropolar_D(m, MicropolarDimension::Spatial);
  EXPECT_DOUBLE_EQ(D3(0, 0), m.alpha + 2 * m.gamma);
  EXPECT_DOUBLE_EQ(D3(0, 4), m.alpha);
  EXPECT_DOUBLE_EQ(D3(1, 1), m.gamma + m.beta);
  EXPECT_DOUBLE_EQ(D3(1, 3), m.gamma - m.beta);
  // Symmetric and positive definite inside the constraints.
  EXPECT_LT((C3 - C3.transpose()).norm(), 1e-12 * C3.norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(C3).eigenvalues().minCoeff(), 0.0);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D3).eigenvalues().minCoeff(), 0.0);
}

// Round-off bound for the patch tests: the solves have condition numbers ~1e6 (moduli
// spanning 1e5 .. 1e9 with element sizes ~0.1-0.25 m), times 1e-16, with margin.
const double kPatchTol = 1e-8;

TEST(MicropolarFem, patch_test_affine_u_uniform_theta_2d) {
  for (PlaneCondition plane : {PlaneCondition::Strain, PlaneCondition::Stress}) {
    int i = 0;
    for (const Mesh& m : patch_meshes_2d()) {
      SCOPED_TRACE(i++);
      micropolar_patch_test(m, i == 1 ? 0.0 : 0.05, plane, homogeneous_field(), kPatchTol);
    }
  }
}

TEST(MicropolarFem, patch_test_affine_u_uniform_theta_3d) {
  micropolar_patch_test(box_mesh(1, 1, 1, 3, 3, 3, false), 0.05, PlaneCondition::Strain, homogeneous_field(),
                        kPatchTol);
  micropolar_patch_test(box_mesh(1, 1, 1, 3, 3, 3, true), 0.05, PlaneCondition::Strain, homogeneous_field(),
                        kPatchTol);
}

TEST(MicropolarFem, patch_test_linear_theta_constant_curvature_2d_3d) {
  int i = 0;
  for (const Mesh& m : patch_meshes_2d()) {
    SCOPED_TRACE(i++);
    micropolar_patch_test(m, i == 1 ? 0.0 : 0.05, PlaneCondition::Strain, curvature_field(), kPatchTol);
  }
  micropolar_patch_test(box_mesh(1, 1, 1, 3, 3, 3, false), 0.05, PlaneCondition::Strain, curvature_field(),
                        kPatchTol);
  micropolar_patch_test(box_mesh(1, 1, 1, 3, 3, 3, true), 0.05, PlaneCondition::Strain, curvature_field(),
                        kPatchTol);
}

namespace {

/// Plane-strain plate with a hole under traction sigma0 on x = L (symmetry on xmin, ymin).
const double kSigma0 = 1e6;

std::vector<DirichletCondition> symmetry_bcs(bool fix_theta) {
  std::vector<DirichletCondition> b{{"xmin", 0, {0.0}}, {"ymin", 1, {0.0}}};
  if (fix_theta) {
    // theta3 is odd under the reflections x -> -x and y -> -y: zero on both symmetry lines.
    b.push_back({"xmin", 2, {0.0}});
    b.push_back({"ymin", 2, {0.0}});
  }
  return b;
}

/// Largest nodal displacement difference between the micropolar solution with coupling
/// kappa = ratio * mu and the Cauchy solution, relative to the largest Cauchy displacement.
double coupling_difference(const Mesh& m, double ratio) {
  const double lambda = 1.2e9, mu = 0.8e9;
  const std::vector<NeumannCondition> loads{{"xmax", {kSigma0, 0, 0}, {1.0}}};
  const MaterialPoints mpc = build_material_points(m);
  const std::vector<DirichletCondition> bc = symmetry_bcs(false);
  const ConstrainedSystem cauchy(mpc, dd::isotropic_stiffness_mandel(lambda, mu), m.node_count() * 2,
                                 constrained_dofs(m, bc));
  const Eigen::VectorXd uc = cauchy.solve(neumann_forces(m, loads, 0), prescribed_displacements(m, bc, 0));
  const MaterialPoints mp = build_micropolar_points(m);
  const MicropolarModuli mod{lambda, mu, ratio * mu, 1e6, 2e6, 3e6};
  const dd::MicropolarElasticSolution s =
      dd::solve_micropolar_elastic(mp, mod, PlaneCondition::Strain, constrained_dofs(m, bc, 3),
                                   micropolar_loads(m, loads, {}, 0), prescribed_displacements(m, bc, 0, 3));
  double diff = 0, umax = 0;
  for (int64_t n = 0; n < m.node_count(); ++n)
    for (int c = 0; c < 2; ++c) {
      diff = std::max(diff, std::abs(s.dofs[n * 3 + c] - uc[n * 2 + c]));
      umax = std::max(umax, std::abs(uc[n * 2 + c]));
    }
  return diff / umax;
}

/// Nodal value of dof `comp` at the node nearest to (x, y).
double nodal_value(const Mesh& m, const Eigen::VectorXd& q, int nd, int comp, double x, double y) {
  int64_t best = 0;
  double bd = 1e300;
  for (int64_t n = 0; n < m.node_count(); ++n) {
    const double d = std::hypot(m.x(n, 0) - x, m.x(n, 1) - y);
    if (d < bd) bd = d, best = n;
  }
  EXPECT_LT(bd, 1e-9) << "no node at (" << x << ", " << y << ")";
  return q[best * nd + comp];
}

/// Micropolar plate with a hole (section 6.3.2): plane stress, isotropic tension sigma0 on
/// x = L and y = L, symmetry on xmin / ymin. Returns the strain energy 1/2 f.q, the
/// couple-stress energy 1/2 int mu . kappa (a global measure of the microrotation field,
/// which is small and changes sign along the hole) and u1 at (L, 0).
struct PlateResult {
  double energy, couple_energy, u_corner;
};

const MicropolarModuli kPlateModuli{1.0e9, 1.0e9, 0.5e9, 0.0, 0.5e7, 0.5e7};  // l = sqrt((b+g)/mu) = 0.1 m

PlateResult micropolar_plate(int n) {
  PlateWithHoleSpec s;
  s.half_width = 1.0;
  s.radius = 0.2;
  s.n_arc = n;
  s.n_radial = n;
  s.grading = 3.0;
  const Mesh m = plate_with_hole_mesh(s);
  const MaterialPoints mp = build_micropolar_points(m);
  const std::vector<DirichletCondition> bc = symmetry_bcs(true);
  const std::vector<NeumannCondition> loads{{"xmax", {kSigma0, 0, 0}, {1.0}},
                                            {"ymax", {0, kSigma0, 0}, {1.0}}};
  const Eigen::VectorXd f = micropolar_loads(m, loads, {}, 0);
  const dd::MicropolarElasticSolution sol =
      dd::solve_micropolar_elastic(mp, kPlateModuli, PlaneCondition::Stress, constrained_dofs(m, bc, 3), f,
                                   prescribed_displacements(m, bc, 0, 3));
  // Couple-stress energy 1/2 sum_e w_e mu . kappa (state layout: kappa at 4..5, mu at 10..11).
  double wc = 0;
  for (int64_t e = 0; e < mp.count(); ++e) {
    const double* z = &sol.states[static_cast<size_t>(12 * e)];
    wc += 0.5 * mp.weight[static_cast<size_t>(e)] * (z[4] * z[10] + z[5] * z[11]);
  }
  return {0.5 * f.dot(sol.dofs), wc, nodal_value(m, sol.dofs, 3, 0, 1.0, 0.0)};
}

/// Expect an Error whose message contains `needle`.
using test::expect_error_containing;

}  // namespace

TEST(MicropolarFem, vanishing_coupling_reduces_to_cauchy_solution) {
  PlateWithHoleSpec s;
  s.n_arc = 6;
  s.n_radial = 6;
  for (bool tri : {false, true}) {
    s.triangles = tri;
    const Mesh m = plate_with_hole_mesh(s);
    const double d2 = coupling_difference(m, 1e-2), d4 = coupling_difference(m, 1e-4),
                 d6 = coupling_difference(m, 1e-6);
    std::printf("%s: relative |u_micropolar - u_cauchy|: kappa/mu=1e-2: %.3e  1e-4: %.3e  1e-6: %.3e\n",
                tri ? "tri3" : "quad4", d2, d4, d6);
    // The coupling enters the displacement solution at first order in kappa / mu (measured:
    // 1.96e-3, 2.30e-5, 2.30e-7 on quads; 1.49e-3, 1.71e-5, 1.71e-7 on triangles): a 100x
    // smaller kappa must shrink the difference by at least 50x, and at kappa / mu = 1e-6 the
    // displacements agree to 1e-6 (first-order coefficient measured ~0.2, margin 4x).
    EXPECT_LT(d4, d2 / 50);
    EXPECT_LT(d6, d4 / 50);
    EXPECT_LT(d6, 1e-6);
  }
}

TEST(MicropolarFem, plate_with_hole_converges_under_mesh_refinement) {
  const PlateResult ref = micropolar_plate(64);
  const int ns[4] = {4, 8, 16, 32};
  double ee[4], et[4], eu[4];
  for (int i = 0; i < 4; ++i) {
    const PlateResult r = micropolar_plate(ns[i]);
    ee[i] = std::abs(r.energy - ref.energy) / ref.energy;
    et[i] = std::abs(r.couple_energy - ref.couple_energy) / std::abs(ref.couple_energy);
    eu[i] = std::abs(r.u_corner - ref.u_corner) / std::abs(ref.u_corner);
    std::printf("n=%2d energy %.6e (err %.3e)  couple energy %.6e (err %.3e)  u1(L,0) %.6e (err %.3e)\n",
                ns[i], r.energy, ee[i], r.couple_energy, et[i], r.u_corner, eu[i]);
  }
  std::printf("n=64 reference: energy %.6e couple energy %.6e u1 %.6e\n", ref.energy, ref.couple_energy,
              ref.u_corner);
  for (int i = 0; i < 3; ++i) {
    const double rate_e = std::log2(ee[i] / ee[i + 1]), rate_t = std::log2(et[i] / et[i + 1]),
                 rate_u = std::log2(eu[i] / eu[i + 1]);
    std::printf("rates %d->%d: energy %.2f couple energy %.2f u %.2f\n", ns[i], ns[i + 1], rate_e, rate_t,
                rate_u);
    // Monotone decrease of every error against the finest mesh.
    EXPECT_LT(ee[i + 1], ee[i]);
    EXPECT_LT(et[i + 1], et[i]);
    EXPECT_LT(eu[i + 1], eu[i]);
    // Energy errors of linear elements decay as h^2 (measured rates 1.80, 1.98, 2.28: the
    // last one is inflated by the reference's own error); require at least 1.5 once the
    // mesh resolves the hole (n >= 8).
    if (i >= 1) {
      EXPECT_GT(rate_e, 1.5);
      EXPECT_GT(rate_t, 1.5);
    }
  }
}

TEST(MicropolarFem, bad_input_is_refused_with_a_clear_message) {
  // Degenerate (zero-area) triangle: two nodes on top of each other.
  Mesh degenerate = rectangle_mesh(1, 1, 1, 1, true);
  degenerate.coords[2] = degenerate.coords[0];
  degenerate.coords[3] = degenerate.coords[1];
  expect_error_containing([&] { build_micropolar_points(degenerate); }, "non-positive Jacobian");
  // No Dirichlet condition: rigid-body motions (translations and the coupled rotation) remain.
  const Mesh r = rectangle_mesh(1, 1, 2, 2);
  const MaterialPoints mp = build_micropolar_points(r);
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(mp.n_dofs);
  expect_error_containing(
      [&] { dd::solve_micropolar_elastic(mp, kModuli, PlaneCondition::Strain, {}, z, z); }, "singular");
  // Rotation component outside the node's dofs.
  expect_error_containing([&] { constrained_dofs(r, {{"xmin", 3, {0.0}}}, 3); }, "component 3");
  // Moduli at the constraint boundary are refused, naming the coefficient.
  auto at = [](auto set) {
    MicropolarModuli out = kModuli;
    set(out);
    return out;
  };
  const auto Sp = MicropolarDimension::Spatial, Pl = MicropolarDimension::Plane;
  expect_error_containing([&] { dd::validate_micropolar_moduli(at([](auto& c) { c.kappa = 0; }), Sp, "t"); },
                          "kappa");
  expect_error_containing([&] { dd::validate_micropolar_moduli(at([](auto& c) { c.mu = 0; }), Pl, "t"); },
                          "mu");
  expect_error_containing(
      [&] { dd::validate_micropolar_moduli(at([](auto& c) { c.lambda = -2 * c.mu / 3; }), Sp, "t"); },
      "lambda");
  expect_error_containing([&] { dd::validate_micropolar_moduli(at([](auto& c) { c.beta = 0; }), Sp, "t"); },
                          "beta");
  expect_error_containing([&] { dd::validate_micropolar_moduli(at([](auto& c) { c.gamma = 0; }), Sp, "t"); },
                          "gamma");
  expect_error_containing(
      [&] { dd::validate_micropolar_moduli(at([](auto& c) { c.alpha = -2 * c.gamma / 3; }), Sp, "t"); },
      "alpha");
  expect_error_containing(
      [&] { dd::validate_micropolar_moduli(at([](auto& c) { c.beta = -c.gamma; }), Pl, "t"); },
      "beta + gamma");
  expect_error_containing(
      [&] { dd::validate_micropolar_moduli(at([](auto& c) { c.mu = std::nan(""); }), Pl, "t"); },
      "not finite");
  // Just inside the boundary is accepted; in 2D alpha does not enter.
  EXPECT_NO_THROW(dd::validate_micropolar_moduli(at([](auto& c) { c.lambda = -0.66 * c.mu; }), Sp, "t"));
  EXPECT_NO_THROW(dd::validate_micropolar_moduli(at([](auto& c) { c.alpha = -1e9; }), Pl, "t"));
  expect_error_containing(
      [&] {
        dd::solve_micropolar_elastic(mp, at([](auto& c) { c.kappa = 0; }), PlaneCondition::Strain,
                                     constrained_dofs(r, {{"xmin", 0}, {"xmin", 1}, {"xmin", 2}}, 3), z, z);
      },
      "kappa");
}
