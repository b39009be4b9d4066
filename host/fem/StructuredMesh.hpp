/// \file StructuredMesh.hpp
/// \brief Structured meshes: rectangles (quads or triangles), boxes (hexahedra or
///        tetrahedra), and a quarter plate with a circular hole.
#pragma once

#include "host/fem/Mesh.hpp"

namespace grainlab {
namespace fem {

/// \brief Rectangle [x0, x0+lx] x [y0, y0+ly] with nx x ny cells, quads or (triangles=true)
///        two triangles per cell. Boundary groups "xmin", "xmax", "ymin", "ymax".
Mesh rectangle_mesh(double lx, double ly, int nx, int ny, bool triangles = false, double x0 = 0,
                    double y0 = 0);

/// \brief Box [0,lx] x [0,ly] x [0,lz] with nx x ny x nz cells, hexahedra or
///        (tetrahedra=true) six Kuhn tetrahedra per cell (conforming). Boundary groups
///        "xmin", "xmax", "ymin", "ymax", "zmin", "zmax".
Mesh box_mesh(double lx, double ly, double lz, int nx, int ny, int nz, bool tetrahedra = false);

/// \brief Quarter of a square plate [0,L]^2 with a hole of radius a at the origin.
struct PlateWithHoleSpec {
  double half_width = 1.0;  ///< L [m]
  double radius = 0.2;      ///< a [m], 0 < a < L
  int n_arc = 8;            ///< elements along each half of the hole arc (0-45 deg, 45-90 deg)
  int n_radial = 8;         ///< elements from the hole to the outer edge
  double grading = 1.0;     ///< ratio of the outermost to the innermost radial element size
  bool triangles = false;   ///< split each quad into two triangles
};

/// \brief Mesh of the quarter plate: one mapped grid from the hole arc to the outer
///        edges. Boundary groups "hole", "xmin" (x = 0, symmetry), "ymin" (y = 0,
///        symmetry), "xmax" (x = L) and "ymax" (y = L).
Mesh plate_with_hole_mesh(const PlateWithHoleSpec& spec);

}  // namespace fem
}  // namespace grainlab
