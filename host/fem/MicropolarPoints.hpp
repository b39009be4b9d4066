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

#include "host/fem/MaterialPoints.hpp"
#include "host/fem/Mesh.hpp"

namespace grainlab {
namespace fem {

/// \brief Dofs per node of a micropolar mesh of dimension dim: 3 (2D) or 6 (3D).
int micropolar_dofs_per_node(int dim);

/// \brief Micropolar material points at the Gauss points of every element (the rules of
///        host/fem/Element.hpp): dofs_per_node = micropolar_dofs_per_node(dim), strain_rows
///        4 (2D) or 9 (3D), curvature_rows 2 or 9. Throws for an element with a
///        non-positive Jacobian.
MaterialPoints build_micropolar_points(const Mesh& mesh);

/// \brief K = sum_e w_e B_e^T M_e B_e with one rows() x rows() symmetric matrix per
///        material point (metric.size() == count()) or one for all (metric.size() == 1).
Eigen::SparseMatrix<double> assemble_micropolar_matrix(const MaterialPoints& mp,
                                                       const std::vector<Eigen::MatrixXd>& metric);

}  // namespace fem
}  // namespace grainlab
