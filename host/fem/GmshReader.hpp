/// \file GmshReader.hpp
/// \brief Import of Gmsh meshes (.msh format 4.x, ASCII) with physical groups.
#pragma once

#include <string>

#include "host/fem/Mesh.hpp"

namespace grainlab {
namespace fem {

/// \brief Read a Gmsh .msh 4.x ASCII file. The mesh dimension is the highest element
///        dimension present (2: plane strain, z coordinates must be constant; 3: solid).
///        Elements of that dimension become the domain (linear types only: 3-node
///        triangle, 4-node quadrangle, 4-node tetrahedron, 8-node hexahedron); lower-
///        dimensional elements (points, 2-node lines, triangles, quadrangles) that belong to
///        a physical group become boundary facets of the group named by $PhysicalNames
///        (or "physical_<tag>" when unnamed). Elements with reversed orientation are
///        reordered. Binary files, other versions and higher-order elements are refused.
Mesh read_gmsh(const std::string& path);

}  // namespace fem
}  // namespace grainlab
