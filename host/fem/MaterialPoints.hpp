/// \file MaterialPoints.hpp
/// \brief Gauss points of a mesh as the material points of the data-driven problem:
///        integration weights w_e and discrete compatibility operators B_e (Cauchy: strain
///        in Mandel notation; micropolar: strain and curvature, MicropolarPoints.hpp).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "host/fem/Mesh.hpp"

namespace grainlab {
namespace fem {

/// \brief Symmetric tensor in Mandel notation (11, 22, 33, sqrt2*23, sqrt2*13, sqrt2*12).
using Mandel6 = Eigen::Matrix<double, 6, 1>;

/// \brief Material points: point e has weight w_e (volume element; unit thickness in 2D)
///        and a rows() x n_e compatibility operator B_e acting on the element's dofs, so
///        that the kinematic part of the local state is B_e u_e and equilibrium is
///        sum_e w_e B_e^T (kinetic part)_e. Two continua share this form:
///        - Cauchy (build_material_points): strain eps_e = B_e u_e in Mandel notation
///          (Eq. 4.1), 6 rows, dofs node * dim + component; in 2D (plane strain) rows 33,
///          23 and 13 are zero.
///        - micropolar (build_micropolar_points, MicropolarPoints.hpp): (eps, kappa)_e
///          with the non-symmetric strain and the curvature (Eqs. 6.5-6.8),
///          strain_rows + curvature_rows rows, dofs node * dofs_per_node + component.
struct MaterialPoints {
  int dim = 2;                         ///< mesh dimension
  int dofs_per_node = 2;               ///< Cauchy: dim; micropolar: 3 (u1, u2, theta3) or 6 (u, theta)
  int strain_rows = 6;                 ///< rows of the strain: 6 (Mandel); micropolar 4 (2D) or 9 (3D)
  int curvature_rows = 0;              ///< rows of the curvature: 0; micropolar 2 (2D) or 9 (3D)
  int64_t n_dofs = 0;                  ///< node_count * dofs_per_node
  std::vector<double> weight;          ///< w_e [m^3] (2D: m^2 x 1 m)
  std::vector<double> position;        ///< 3 coordinates per point [m]
  std::vector<int64_t> element;        ///< owning element
  std::vector<int64_t> dof_offset{0};  ///< point e's dofs: dofs[dof_offset[e] .. dof_offset[e+1])
  std::vector<int64_t> dofs;           ///< global dof ids
  std::vector<double> B;               ///< per point rows() x n_e, row-major, at rows() * dof_offset[e]

  /// \brief Rows of B_e: strain_rows + curvature_rows.
  int rows() const { return strain_rows + curvature_rows; }
  /// \brief Number of material points.
  int64_t count() const { return static_cast<int64_t>(weight.size()); }
  /// \brief Total volume (sum of weights).
  double volume() const;
  /// \brief Cauchy points (rows() == 6): eps_e = B_e u (u: global dof vector).
  Mandel6 strain(int64_t e, const Eigen::VectorXd& u) const;
  /// \brief Cauchy points (rows() == 6): f += scale * B_e^T s (global dof vector f).
  void add_transpose(int64_t e, const Mandel6& s, double scale, Eigen::VectorXd& f) const;
  /// \brief out[0 .. rows()) = B_e q (q: global dof vector).
  void kinematics(int64_t e, const Eigen::VectorXd& q, double* out) const;
  /// \brief f += scale * B_e^T s, s: rows() values (f: global dof vector).
  void add_transpose(int64_t e, const double* s, double scale, Eigen::VectorXd& f) const;
};

/// \brief Cauchy material points at the Gauss points of every element of the mesh.
MaterialPoints build_material_points(const Mesh& mesh);

}  // namespace fem
}  // namespace grainlab
