/// \file SurfaceMesh.hpp
/// \brief Zero level set of a grid as a closed, outward-oriented triangle mesh
///        (marching tetrahedra on the Freudenthal six-tetrahedron split of each cell).
#pragma once

#include <array>
#include <vector>

#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace morphology {

/// \brief Indexed triangle mesh; triangles are counter-clockwise seen from outside.
struct TriangleMesh {
  std::vector<Vec3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// \brief Zero level set of the piecewise-linear (per-tetrahedron) interpolant of the
///        grid values; closed when phi > 0 on the grid boundary. Points with phi == 0
///        count as outside. Vertices are shared between neighbouring cells.
TriangleMesh extract_surface(const GridGeometry& grid, const std::vector<float>& phi);

/// \brief Zero level set of the grain's grid (body frame).
TriangleMesh extract_surface(const LevelSetGrain& grain);

/// \brief Enclosed volume of a closed oriented mesh (divergence theorem).
double mesh_volume(const TriangleMesh& mesh);

}  // namespace morphology
}  // namespace grainlab
