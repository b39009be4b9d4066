/// \file BoundaryConditions.hpp
/// \brief Dirichlet (prescribed displacement) and Neumann (traction) conditions on named
///        boundary groups, with histories over load steps; consistent nodal forces.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "host/fem/Mesh.hpp"

namespace grainlab {
namespace fem {

/// \brief Displacement component `component` (0 = x, 1 = y, 2 = z) of every node of
///        boundary group `boundary` is prescribed: values[k] [m] at load step k; a single
///        value holds at every step.
struct DirichletCondition {
  std::string boundary;
  int component = 0;
  std::vector<double> values{0.0};
  /// \brief Prescribed value at load step k (0-based); throws if the history is too short.
  double value(int step) const;
};

/// \brief Traction `traction` [Pa] (force per unit area in 3D, per unit length and unit
///        thickness in 2D) on boundary group `boundary`, scaled by factors[k] at load step
///        k (a single factor holds at every step). On a point facet (one node) it is a
///        concentrated force [N] (2D: N per unit thickness).
struct NeumannCondition {
  std::string boundary;
  std::array<double, 3> traction{0, 0, 0};
  std::vector<double> factors{1.0};
  /// \brief Load factor at step k; throws if the history is too short.
  double factor(int step) const;
};

/// \brief Consistent nodal force vector (dim per node) of the Neumann conditions at a step.
Eigen::VectorXd neumann_forces(const Mesh& mesh, const std::vector<NeumannCondition>& loads, int step);

/// \brief Sorted unique constrained dofs (node * dofs_per_node + component); throws for an
///        unknown boundary group or a component outside [0, dofs_per_node). dofs_per_node
///        <= 0 means mesh.dim (displacements only); a micropolar mesh passes
///        micropolar_dofs_per_node(dim) (components after the displacements are rotations).
std::vector<int64_t> constrained_dofs(const Mesh& mesh, const std::vector<DirichletCondition>& bcs,
                                      int dofs_per_node = 0);

/// \brief Full dof vector holding the prescribed values of step k (zero at free dofs).
///        A dof named by several conditions takes the last one. dofs_per_node as above.
Eigen::VectorXd prescribed_displacements(const Mesh& mesh, const std::vector<DirichletCondition>& bcs,
                                         int step, int dofs_per_node = 0);

}  // namespace fem
}  // namespace grainlab
