/// \file MaterialPoints.hpp
/// \brief Gauss points of a mesh as the material points of the data-driven problem:
///        integration weights w_e and discrete strain operators B_e in Mandel notation.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "host/fem/Mesh.hpp"

namespace grainlab {
namespace fem {

/// \brief Symmetric tensor in Mandel notation (11, 22, 33, sqrt2*23, sqrt2*13, sqrt2*12).
using Mandel6 = Eigen::Matrix<double, 6, 1>;

/// \brief Material points: point e has weight w_e (volume element; unit thickness in
///        plane strain) and a 6 x n_e strain operator B_e acting on the element's dofs,
///        so that eps_e = B_e u_e in Mandel notation (Eq. 4.1). In 2D (plane strain)
///        rows 33, 23 and 13 of B_e are zero.
struct MaterialPoints {
  int dim = 2;
  std::vector<double> weight;          ///< w_e [m^3] (2D: m^2 x 1 m)
  std::vector<double> position;        ///< 3 coordinates per point [m]
  std::vector<int64_t> element;        ///< owning element
  std::vector<int64_t> dof_offset{0};  ///< point e's dofs: dofs[dof_offset[e] .. dof_offset[e+1])
  std::vector<int64_t> dofs;           ///< global dof ids, node * dim + component
  std::vector<double> B;               ///< per point 6 x n_e, row-major, at 6 * dof_offset[e]

  /// \brief Number of material points.
  int64_t count() const { return static_cast<int64_t>(weight.size()); }
  /// \brief Total volume (sum of weights).
  double volume() const;
  /// \brief eps_e = B_e u (u: global dof vector).
  Mandel6 strain(int64_t e, const Eigen::VectorXd& u) const;
  /// \brief f += scale * B_e^T s (global dof vector f).
  void add_transpose(int64_t e, const Mandel6& s, double scale, Eigen::VectorXd& f) const;
};

/// \brief Material points at the Gauss points of every element of the mesh.
MaterialPoints build_material_points(const Mesh& mesh);

}  // namespace fem
}  // namespace grainlab
