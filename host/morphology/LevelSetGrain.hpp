/// \file LevelSetGrain.hpp
/// \brief A grain's "DNA": signed-distance level set on a regular grid in the grain's
///        principal frame, surface nodes, mass properties and shape descriptors.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "host/common/Vec3d.hpp"

namespace grainlab {
namespace morphology {

/// \brief Regular grid: point (i,j,k) sits at origin + h*(i,j,k); values stored
///        x-fastest, index = i + nx*(j + ny*k).
struct GridGeometry {
  Vec3d origin{0.0, 0.0, 0.0};  ///< body-frame position of grid point (0,0,0) [m]
  double spacing = 0.0;         ///< h [m]
  std::array<int, 3> dims{0, 0, 0};
  int64_t size() const { return int64_t(dims[0]) * dims[1] * dims[2]; }
  int64_t index(int i, int j, int k) const { return i + int64_t(dims[0]) * (j + int64_t(dims[1]) * k); }
  Vec3d point(int i, int j, int k) const {
    return {origin[0] + spacing * i, origin[1] + spacing * j, origin[2] + spacing * k};
  }
};

/// \brief Shape descriptors (thesis 3.2.1; Wadell sphericity, Zingg-style aspect ratios).
struct ShapeDescriptors {
  double equivalent_diameter = 0;  ///< d_eq = (6V/pi)^(1/3) [m]
  double surface_area = 0;         ///< [m^2]
  double sphericity = 0;           ///< Wadell: pi^(1/3) (6V)^(2/3) / A, 1 for a sphere
  double elongation = 0;           ///< I/L (intermediate / long principal extent), <= 1
  double flatness = 0;             ///< S/I (short / intermediate principal extent), <= 1
  double convexity = 0;            ///< V / V(convex hull), <= 1
  Vec3d extents{0, 0, 0};          ///< principal extents L >= I >= S (full lengths) [m]
};

/// \brief A level-set grain in its principal frame: centroid at the body origin, body
///        axes along the principal axes of inertia (sorted so that I_xx <= I_yy <= I_zz,
///        i.e. x is the long axis).
struct LevelSetGrain {
  GridGeometry grid;
  std::vector<float> phi;            ///< signed distance [m], negative inside, size grid.size()
  std::vector<Vec3d> nodes;          ///< body-frame surface nodes (phi = 0) [m]
  double volume = 0;                 ///< [m^3]
  Vec3d principal_inertia{0, 0, 0};  ///< principal moments per unit density [m^5]
  double bounding_radius = 0;        ///< max |node| (and of the zero set) [m]
  ShapeDescriptors descriptors;
  std::string kind;        ///< generator name: sphere, ellipsoid, superellipsoid, polyhedron, sand, voxel
  std::string parameters;  ///< generator parameters as JSON text (provenance)
};

}  // namespace morphology
}  // namespace grainlab
