/// \file MicropolarElasticity.hpp
/// \brief Isotropic micropolar elasticity tensors (thesis Eqs. 6.10-6.11) as dense
///        matrices in the state layout of MicropolarState.hpp, their admissibility
///        constraints, the classical linear-elastic micropolar solve (the reference
///        solution of the data-driven solver) and the RMS_W / RMS_W* errors (Eqs. 6.24-6.25).
///
/// In 2D (u1, u2, theta3) only these combinations enter: C on [e11, e12, e21, e22] uses
/// lambda (plane strain) or 2 lambda mu / (lambda + 2 mu) (plane stress: sigma33 = 0),
/// mu and kappa; D on [k31, k32] is (gamma + beta) I (alpha never enters since
/// kappa_kk = theta3,3 = 0, and gamma - beta multiplies k13, k23 which vanish).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "ddsolver/micropolar/MicropolarState.hpp"
#include "host/fem/ConstrainedSystem.hpp"
#include "host/fem/MicropolarPoints.hpp"

namespace grainlab {
namespace dd {

/// \brief C_ijkl = lambda d_ij d_kl + (mu + kappa) d_ik d_jl + (mu - kappa) d_il d_jk as a
///        strain x strain matrix (4x4 in 2D, 9x9 in 3D; row/col index i*dim + j). In 2D plane
///        stress lambda is replaced by 2 lambda mu / (lambda + 2 mu); `plane` is ignored in 3D.
Eigen::MatrixXd micropolar_C(const MicropolarModuli& m, MicropolarDimension d,
                             PlaneCondition plane = PlaneCondition::Strain);

/// \brief D_ijkl = alpha d_ij d_kl + (gamma + beta) d_ik d_jl + (gamma - beta) d_il d_jk as a
///        curvature x curvature matrix: (gamma + beta) I_2 in 2D, 9x9 in 3D.
Eigen::MatrixXd micropolar_D(const MicropolarModuli& m, MicropolarDimension d);

/// \brief The block-diagonal metric diag(C, D) acting on (eps, kappa) (layout().half() square).
Eigen::MatrixXd micropolar_block(const MicropolarModuli& m, MicropolarDimension d,
                                 PlaneCondition plane = PlaneCondition::Strain);

/// \brief Throw grainlab::Error naming `where` and the coefficient unless the moduli are
///        finite and strictly inside the thesis' constraints (C and D positive definite).
///        3D: kappa > 0, mu > 0, lambda > -2 mu / 3, beta > 0, gamma > 0, alpha > -2 gamma / 3.
///        2D: kappa > 0, mu > 0, lambda > -2 mu / 3 (sufficient for plane strain, exact for
///        plane stress), beta + gamma > 0; alpha, and beta and gamma separately, are not
///        checked (they do not enter). A value at the boundary is refused.
void validate_micropolar_moduli(const MicropolarModuli& m, MicropolarDimension d, const std::string& where);

/// \brief Dimension of a mesh's problem (2 -> Plane, 3 -> Spatial).
MicropolarDimension micropolar_dimension(int mesh_dim);

/// \brief A classical (linear-elastic) micropolar solution.
struct MicropolarElasticSolution {
  Eigen::VectorXd dofs;        ///< nodal (u, theta), build_micropolar_points dof ordering
  std::vector<double> states;  ///< per material point (eps, kappa, sigma, mu), layout().state() values
  double setup_ms = 0;         ///< assembly + factorization
};

/// \brief The classical micropolar problem of a mesh, assembled and factorized once, solved
///        for any number of load vectors (the reference solution of every load step).
class MicropolarElasticReference {
 public:
  /// \brief Validate the moduli, assemble sum_e w_e B_e^T diag(C, D) B_e and factorize it
  ///        with `fixed_dofs` eliminated. Throws as solve_micropolar_elastic.
  MicropolarElasticReference(const fem::MaterialPoints& mp, const MicropolarModuli& moduli,
                             PlaneCondition plane, std::vector<int64_t> fixed_dofs);
  /// \brief Solution for `loads` with q = `prescribed` on the fixed dofs (full dof vectors).
  MicropolarElasticSolution solve(const Eigen::VectorXd& loads, const Eigen::VectorXd& prescribed) const;

 private:
  const fem::MaterialPoints& mp_;
  Eigen::MatrixXd M_;
  fem::ConstrainedSystem sys_;
};

/// \brief Solve sum_e w_e B_e^T diag(C, D) B_e q = loads on the free dofs with q = prescribed
///        on `fixed_dofs` (loads, prescribed: full dof vectors; forces and moments). Throws
///        for moduli outside the constraints or a singular system (no Dirichlet condition).
MicropolarElasticSolution solve_micropolar_elastic(const fem::MaterialPoints& mp,
                                                   const MicropolarModuli& moduli, PlaneCondition plane,
                                                   std::vector<int64_t> fixed_dofs,
                                                   const Eigen::VectorXd& loads,
                                                   const Eigen::VectorXd& prescribed);

/// \brief RMS errors of Eqs. 6.24-6.25 and their split: W(eps, kappa) = 1/2 (C eps.eps +
///        D kappa.kappa), W*(sigma, mu) = 1/2 (C^-1 sigma.sigma + D^-1 mu.mu) with the
///        reference material's C, D. `strain` = RMS_W, `stress` = RMS_W*; the parts are the
///        eps-only, kappa-only, sigma-only and mu-only numerators over the same denominators
///        (strain^2 = strain_eps^2 + strain_kappa^2, likewise for the stress).
struct MicropolarErrors {
  double strain = 0;        ///< RMS_W
  double stress = 0;        ///< RMS_W*
  double strain_eps = 0;    ///< contribution of eps to RMS_W
  double strain_kappa = 0;  ///< contribution of kappa
  double stress_sigma = 0;  ///< contribution of sigma to RMS_W*
  double stress_mu = 0;     ///< contribution of mu
};

/// \brief Errors of `states` against `reference` (both M x layout().state(), weights w_e).
MicropolarErrors micropolar_errors(const std::vector<double>& weights,
                                   const MicropolarModuli& reference_moduli, MicropolarDimension d,
                                   PlaneCondition plane, const std::vector<double>& states,
                                   const std::vector<double>& reference);

}  // namespace dd
}  // namespace grainlab
