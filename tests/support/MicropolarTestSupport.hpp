/// \file MicropolarTestSupport.hpp
/// \brief Helpers of the micropolar metric and assigner tests: error-message checks,
///        random moduli and states, and the dense isotropic tensors of Eqs. 6.10-6.11
///        assembled here from the index formula (independently of the library), with the
///        2D restrictions (plane strain: in-plane block; plane stress: sigma33 = 0 by static
///        condensation of the 3D tensor; D: the (31, 32) block).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <functional>
#include <random>
#include <string>

#include "ddsolver/micropolar/MicropolarData.hpp"
#include "ddsolver/micropolar/MicropolarState.hpp"
#include "host/common/Error.hpp"
#include "support/ErrorTestSupport.hpp"

namespace grainlab {
namespace test {

/// \brief a d_ij d_kl + b d_ik d_jl + c d_il d_jk on 3x3 tensors, row-major index 3 i + j.
inline Eigen::Matrix<double, 9, 9> isotropic_tensor3(double a, double b, double c) {
  Eigen::Matrix<double, 9, 9> T;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l)
          T(3 * i + j, 3 * k + l) = a * (i == j && k == l) + b * (i == k && j == l) + c * (i == l && j == k);
  return T;
}

/// \brief Dense C (Eq. 6.10) of a state's strain block: 9x9 in 3D; in 2D the in-plane
///        [11, 12, 21, 22] block (plane strain) or its condensation with sigma33 = 0.
inline Eigen::MatrixXd dense_C(const dd::MicropolarModuli& m, dd::MicropolarDimension d,
                               dd::PlaneCondition pc) {
  const Eigen::Matrix<double, 9, 9> C3 = isotropic_tensor3(m.lambda, m.mu + m.kappa, m.mu - m.kappa);
  if (d == dd::MicropolarDimension::Spatial) return C3;
  const int in[4] = {0, 1, 3, 4};
  Eigen::Matrix4d C;
  Eigen::Vector4d c33;
  for (int i = 0; i < 4; ++i) {
    c33[i] = C3(in[i], 8);
    for (int j = 0; j < 4; ++j) C(i, j) = C3(in[i], in[j]);
  }
  if (pc == dd::PlaneCondition::Stress) C -= c33 * c33.transpose() / C3(8, 8);
  return C;
}

/// \brief Dense D (Eq. 6.11): 9x9 in 3D, the [31, 32] block in 2D.
inline Eigen::MatrixXd dense_D(const dd::MicropolarModuli& m, dd::MicropolarDimension d) {
  const Eigen::Matrix<double, 9, 9> D3 = isotropic_tensor3(m.alpha, m.gamma + m.beta, m.gamma - m.beta);
  if (d == dd::MicropolarDimension::Spatial) return D3;
  Eigen::Matrix2d D;
  D << D3(6, 6), D3(6, 7), D3(7, 6), D3(7, 7);
  return D;
}

/// \brief Eq. 6.9 evaluated with the dense tensors for a state difference dz.
inline double dense_distance(const dd::MicropolarModuli& m, dd::MicropolarDimension d, dd::PlaneCondition pc,
                             const double* z, const double* y) {
  const dd::MicropolarLayout L = dd::MicropolarLayout::of(d);
  Eigen::VectorXd dz(L.state());
  for (int i = 0; i < L.state(); ++i) dz[i] = z[i] - y[i];
  const Eigen::MatrixXd C = dense_C(m, d, pc), D = dense_D(m, d);
  const Eigen::VectorXd e = dz.segment(0, L.strain), k = dz.segment(L.strain, L.curvature);
  const Eigen::VectorXd s = dz.segment(L.half(), L.strain), u = dz.segment(L.half() + L.strain, L.curvature);
  return e.dot(C * e) + k.dot(D * k) + s.dot(C.ldlt().solve(s)) + u.dot(D.ldlt().solve(u));
}

/// \brief Random moduli strictly inside the constraints, of order `scale`.
inline dd::MicropolarModuli random_moduli(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(0.2, 2.0), v(-0.6, 2.0);
  dd::MicropolarModuli m;
  m.mu = scale * u(rng);
  m.kappa = scale * u(rng);
  m.lambda = v(rng) * m.mu;  // > -2 mu / 3
  m.gamma = 1e-2 * scale * u(rng);
  m.beta = 1e-2 * scale * u(rng);
  m.alpha = v(rng) * m.gamma;
  return m;
}

/// \brief Whether the moduli satisfy the thesis' constraints strictly (3D form).
inline bool inside_constraints(const dd::MicropolarModuli& m) {
  return m.kappa > 0 && m.mu > 0 && m.beta > 0 && m.gamma > 0 && 3 * m.lambda + 2 * m.mu > 0 &&
         3 * m.alpha + 2 * m.gamma > 0;
}

/// \brief Random states whose strain/curvature and stress/couple parts are independent
///        (the metric matters: no point lies on one elastic law), of realistic magnitudes
///        (Gaussian, sd 1e-3 strain, 1e-1 1/m curvature, 1e6 Pa stress, 1e5 Pa m couple stress).
inline dd::MicropolarDataPoints random_micropolar_points(dd::MicropolarDimension d, int64_t n,
                                                         uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  dd::MicropolarDataPoints p;
  p.dimension = d;
  p.n = n;
  const dd::MicropolarLayout L = p.layout();
  for (int64_t i = 0; i < n * L.state(); ++i) {
    const int c = static_cast<int>(i % L.state());
    const bool kin = c < L.half(), curv = (c % L.half()) >= L.strain;
    const double scale = kin ? (curv ? 1e-1 : 1e-3) : (curv ? 1e5 : 1e6);
    p.values.push_back(scale * g(rng));
  }
  return p;
}

}  // namespace test
}  // namespace grainlab
