#include "ddsolver/micropolar/MicropolarElasticity.hpp"

#include <cmath>

#include "host/common/Error.hpp"
#include "host/fem/ConstrainedSystem.hpp"

namespace grainlab {
namespace dd {
namespace {

/// Isotropic fourth-order tensor a d_ij d_kl + b d_ik d_jl + c d_il d_jk on the non-symmetric
/// n x n tensors (row-major, index i*n + j).
Eigen::MatrixXd isotropic_tensor(int n, double a, double b, double c) {
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n * n, n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (int l = 0; l < n; ++l)
          T(i * n + j, k * n + l) = a * (i == j && k == l) + b * (i == k && j == l) + c * (i == l && j == k);
  return T;
}

void require_above(double value, double bound, const char* name, const char* bound_text,
                   const std::string& where) {
  require(std::isfinite(value), where, ": micropolar coefficient ", name, " is not finite");
  require(value > bound, where, ": micropolar coefficient ", name, " = ", value, " must be > ", bound_text,
          " (= ", bound, "; strict: C and D must be positive definite)");
}

}  // namespace

Eigen::MatrixXd micropolar_C(const MicropolarModuli& m, MicropolarDimension d, PlaneCondition plane) {
  if (d == MicropolarDimension::Spatial) return isotropic_tensor(3, m.lambda, m.mu + m.kappa, m.mu - m.kappa);
  const double lambda =
      plane == PlaneCondition::Stress ? 2.0 * m.lambda * m.mu / (m.lambda + 2.0 * m.mu) : m.lambda;
  return isotropic_tensor(2, lambda, m.mu + m.kappa, m.mu - m.kappa);
}

Eigen::MatrixXd micropolar_D(const MicropolarModuli& m, MicropolarDimension d) {
  if (d == MicropolarDimension::Spatial)
    return isotropic_tensor(3, m.alpha, m.gamma + m.beta, m.gamma - m.beta);
  // Only k31, k32 are non-zero in plane problems: mu_3j = (gamma + beta) k_3j.
  return (m.gamma + m.beta) * Eigen::MatrixXd::Identity(2, 2);
}

Eigen::MatrixXd micropolar_block(const MicropolarModuli& m, MicropolarDimension d, PlaneCondition plane) {
  const MicropolarLayout L = MicropolarLayout::of(d);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(L.half(), L.half());
  M.topLeftCorner(L.strain, L.strain) = micropolar_C(m, d, plane);
  M.bottomRightCorner(L.curvature, L.curvature) = micropolar_D(m, d);
  return M;
}

void validate_micropolar_moduli(const MicropolarModuli& m, MicropolarDimension d, const std::string& where) {
  require_above(m.kappa, 0.0, "kappa", "0", where);
  require_above(m.mu, 0.0, "mu", "0", where);
  require_above(m.lambda, -2.0 * m.mu / 3.0, "lambda", "-2 mu / 3", where);
  if (d == MicropolarDimension::Plane) {
    require_above(m.beta + m.gamma, 0.0, "beta + gamma",
                  "0 (the only couple-stress combination of a plane problem)", where);
    return;
  }
  require_above(m.beta, 0.0, "beta", "0", where);
  require_above(m.gamma, 0.0, "gamma", "0", where);
  require_above(m.alpha, -2.0 * m.gamma / 3.0, "alpha", "-2 gamma / 3", where);
}

MicropolarDimension micropolar_dimension(int mesh_dim) {
  require(mesh_dim == 2 || mesh_dim == 3, "micropolar problem: mesh dimension ", mesh_dim,
          " (2 or 3 expected)");
  return mesh_dim == 2 ? MicropolarDimension::Plane : MicropolarDimension::Spatial;
}

namespace {
Eigen::MatrixXd validated_block(const fem::MaterialPoints& mp, const MicropolarModuli& moduli,
                                PlaneCondition plane) {
  const MicropolarDimension d = micropolar_dimension(mp.dim);
  validate_micropolar_moduli(moduli, d, "micropolar elastic solve");
  return micropolar_block(moduli, d, plane);
}
}  // namespace

MicropolarElasticReference::MicropolarElasticReference(const fem::MaterialPoints& mp,
                                                       const MicropolarModuli& moduli, PlaneCondition plane,
                                                       std::vector<int64_t> fixed_dofs)
    : mp_(mp),
      M_(validated_block(mp, moduli, plane)),
      sys_(fem::assemble_micropolar_matrix(mp, {M_}), std::move(fixed_dofs)) {}

MicropolarElasticSolution solve_micropolar_elastic(const fem::MaterialPoints& mp,
                                                   const MicropolarModuli& moduli, PlaneCondition plane,
                                                   std::vector<int64_t> fixed_dofs,
                                                   const Eigen::VectorXd& loads,
                                                   const Eigen::VectorXd& prescribed) {
  return MicropolarElasticReference(mp, moduli, plane, std::move(fixed_dofs)).solve(loads, prescribed);
}

MicropolarElasticSolution MicropolarElasticReference::solve(const Eigen::VectorXd& loads,
                                                            const Eigen::VectorXd& prescribed) const {
  const fem::MaterialPoints& mp = mp_;
  const Eigen::MatrixXd& M = M_;
  require(loads.size() == mp.n_dofs && prescribed.size() == mp.n_dofs,
          "micropolar elastic solve: load vectors of size ", loads.size(), "/", prescribed.size(), " for ",
          mp.n_dofs, " dofs");
  MicropolarElasticSolution sol;
  sol.setup_ms = sys_.setup_ms();
  sol.dofs = sys_.solve(loads, prescribed);
  const int H = mp.rows();
  sol.states.assign(static_cast<size_t>(mp.count() * 2 * H), 0.0);
  for (int64_t e = 0; e < mp.count(); ++e) {
    double* z = &sol.states[static_cast<size_t>(e * 2 * H)];
    mp.kinematics(e, sol.dofs, z);
    Eigen::Map<Eigen::VectorXd>(z + H, H) = M * Eigen::Map<const Eigen::VectorXd>(z, H);
  }
  return sol;
}

MicropolarErrors micropolar_errors(const std::vector<double>& weights,
                                   const MicropolarModuli& reference_moduli, MicropolarDimension d,
                                   PlaneCondition plane, const std::vector<double>& states,
                                   const std::vector<double>& reference) {
  const MicropolarLayout L = MicropolarLayout::of(d);
  const size_t m = weights.size(), S = static_cast<size_t>(L.state());
  require(states.size() == m * S && reference.size() == m * S, "micropolar errors: ", states.size(), " and ",
          reference.size(), " state values for ", m, " material points of ", S, " values");
  const Eigen::MatrixXd C = micropolar_C(reference_moduli, d, plane), D = micropolar_D(reference_moduli, d);
  const Eigen::MatrixXd Ci = C.inverse(), Di = D.inverse();
  // Numerators (eps, kappa, sigma, mu) and denominators (W, W*) with the factor 1/2 dropped.
  double n[4] = {0, 0, 0, 0}, den_w = 0, den_ws = 0;
  const int o[4] = {0, L.strain, L.half(), L.half() + L.strain};
  const int len[4] = {L.strain, L.curvature, L.strain, L.curvature};
  const Eigen::MatrixXd* A[4] = {&C, &D, &Ci, &Di};
  for (size_t e = 0; e < m; ++e) {
    const double* z = &states[e * S];
    const double* r = &reference[e * S];
    for (int b = 0; b < 4; ++b) {
      Eigen::VectorXd diff(len[b]), ref(len[b]);
      for (int k = 0; k < len[b]; ++k) {
        diff[k] = z[o[b] + k] - r[o[b] + k];
        ref[k] = r[o[b] + k];
      }
      n[b] += weights[e] * diff.dot(*A[b] * diff);
      (b < 2 ? den_w : den_ws) += weights[e] * ref.dot(*A[b] * ref);
    }
  }
  require(den_w > 0 && den_ws > 0, "micropolar errors: the reference solution has zero energy");
  MicropolarErrors err;
  err.strain = std::sqrt((n[0] + n[1]) / den_w);
  err.stress = std::sqrt((n[2] + n[3]) / den_ws);
  err.strain_eps = std::sqrt(n[0] / den_w);
  err.strain_kappa = std::sqrt(n[1] / den_w);
  err.stress_sigma = std::sqrt(n[2] / den_ws);
  err.stress_mu = std::sqrt(n[3] / den_ws);
  return err;
}

}  // namespace dd
}  // namespace grainlab
