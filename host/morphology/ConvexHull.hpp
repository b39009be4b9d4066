/// \file ConvexHull.hpp
/// \brief 3-D convex hull (Quickhull) of a point set: outward triangles, volume.
#pragma once

#include <array>
#include <vector>

#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace morphology {

/// \brief Convex hull as a closed triangle mesh. `triangles` index `vertices`
///        counter-clockwise seen from outside (outward normals); coplanar facets are
///        left triangulated.
struct ConvexHull {
  std::vector<Vec3d> vertices;                ///< hull vertices (a subset of the input)
  std::vector<std::array<int, 3>> triangles;  ///< outward-oriented faces
  double volume = 0.0;                        ///< enclosed volume
};

/// \brief Quickhull with a relative tolerance: points closer than
///        `relative_tolerance * (bounding-box diagonal)` to a face count as on it.
///        Throws grainlab::Error (naming `what`) for fewer than four points or a
///        (nearly) coplanar set.
ConvexHull convex_hull(const std::vector<Vec3d>& points, const char* what = "convex hull",
                       double relative_tolerance = 1e-11);

}  // namespace morphology
}  // namespace grainlab
