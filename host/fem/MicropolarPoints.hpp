/// \file MicropolarPoints.hpp
/// \brief Material points of a micropolar (Cosserat) mesh (thesis Eqs. 6.5-6.8):
///        integration weights w_e and the discrete compatibility operator B_e with
///        (eps, kappa)_e = B_e [u; theta]_e, including the e_ijk N theta_k term of the
///        non-symmetric strain; equilibrium (forces and moments) is sum_e w_e B_e^T (sigma, mu)_e.
///
/// Dofs: node * dofs_per_node + c with, in 2D, c = 0: u1, 1: u2, 2: theta3 and, in 3D,
/// c = 0..2: u1..u3, 3..5: theta1..theta3. Rows of B_e (row-major non-symmetric tensors,
/// the layout of ddsolver/micropolar/MicropolarState.hpp): 2D eps = [e11, e12, e21, e22],
/// kappa = [k31, k32]; 3D eps and kappa with 9 components each.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <cstdint>
#include <vector>

#include "host/fem/Mesh.hpp"

namespace grainlab {
namespace fem {

/// \brief Dofs per node of a micropolar mesh of dimension dim: 3 (2D) or 6 (3D).
int micropolar_dofs_per_node(int dim);

/// \brief Material points of a micropolar problem at the Gauss points of every element.
struct MicropolarPoints {
  int dim = 2;                         ///< mesh dimension
  int dofs_per_node = 3;               ///< 3 (u1, u2, theta3) or 6 (u, theta)
  int strain_rows = 4;                 ///< components of eps: 4 (2D) or 9 (3D)
  int curvature_rows = 2;              ///< components of kappa: 2 (2D) or 9 (3D)
  int64_t n_dofs = 0;                  ///< node_count * dofs_per_node
  std::vector<double> weight;          ///< w_e [m^3] (2D: m^2 x unit thickness)
  std::vector<double> position;        ///< 3 coordinates per point [m]
  std::vector<int64_t> element;        ///< owning element
  std::vector<int64_t> dof_offset{0};  ///< point e's dofs: dofs[dof_offset[e] .. dof_offset[e+1])
  std::vector<int64_t> dofs;           ///< global dof ids
  std::vector<double> B;               ///< per point rows() x n_e, row-major, at rows() * dof_offset[e]

  /// \brief Rows of B_e: strain_rows + curvature_rows (6 in 2D, 18 in 3D).
  int rows() const { return strain_rows + curvature_rows; }
  /// \brief Number of material points.
  int64_t count() const { return static_cast<int64_t>(weight.size()); }
  /// \brief Total volume (sum of weights).
  double volume() const;
  /// \brief out[0 .. rows()) = (eps, kappa)_e = B_e q (q: global dof vector).
  void kinematics(int64_t e, const Eigen::VectorXd& q, double* out) const;
  /// \brief f += scale * B_e^T s, s: rows() values (sigma, mu) (f: global dof vector).
  void add_transpose(int64_t e, const double* s, double scale, Eigen::VectorXd& f) const;
};

/// \brief Material points at the Gauss points of every element (the rules of
///        host/fem/Element.hpp). Throws for an element with a non-positive Jacobian.
MicropolarPoints build_micropolar_points(const Mesh& mesh);

/// \brief K = sum_e w_e B_e^T M_e B_e with one rows() x rows() symmetric matrix per
///        material point (metric.size() == count()) or one for all (metric.size() == 1).
Eigen::SparseMatrix<double> assemble_micropolar_matrix(const MicropolarPoints& mp,
                                                       const std::vector<Eigen::MatrixXd>& metric);

}  // namespace fem
}  // namespace grainlab
