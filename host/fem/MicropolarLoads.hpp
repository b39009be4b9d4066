/// \file MicropolarLoads.hpp
/// \brief Applied nodal forces and moments of a micropolar mesh (the right-hand sides
///        f, m of Eqs. 6.7-6.8) from the Neumann conditions of host/fem/BoundaryConditions.hpp.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "host/fem/BoundaryConditions.hpp"
#include "host/fem/Mesh.hpp"

namespace grainlab {
namespace fem {

/// \brief Consistent nodal load vector (micropolar_dofs_per_node(dim) values per node) at
///        load step `step`: `forces` are tractions [Pa] (concentrated forces on point facets)
///        as in neumann_forces(); `couples` are couple tractions [N/m] (2D: per unit
///        thickness, only traction[2] = m3 is used; 3D: (m1, m2, m3)), concentrated moments
///        [N m] on point facets, integrated with the same facet rule.
Eigen::VectorXd micropolar_loads(const Mesh& mesh, const std::vector<NeumannCondition>& forces,
                                 const std::vector<NeumannCondition>& couples, int step);

}  // namespace fem
}  // namespace grainlab
