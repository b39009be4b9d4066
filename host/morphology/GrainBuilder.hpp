/// \file GrainBuilder.hpp
/// \brief Build a level-set grain from a signed-distance function: sample it, find the
///        principal frame, resample there, place surface nodes, compute descriptors.
///        Also the analytic generators (sphere, ellipsoid, superellipsoid, polyhedron).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace morphology {

/// \brief Resolution and node options common to all generators.
struct BuildOptions {
  double cells_per_diameter = 40;  ///< grid spacing h = d_eq / cells_per_diameter
  int nodes = 500;                 ///< surface node count
  uint64_t seed = 1;               ///< for node placement randomness
  int margin_cells = 3;            ///< grid padding beyond the shape (at least 2)
};

/// \brief World (shape-frame) pose of the principal frame: x_shape = centroid + R * x_body,
///        R row-major 3x3.
struct PrincipalFrame {
  Vec3d centroid{0, 0, 0};
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
};

/// \brief A grain together with the pose of its body frame in the shape's own frame.
struct BuiltGrain {
  LevelSetGrain grain;
  PrincipalFrame frame;
};

/// \brief Signed distance (approximate away from the surface is fine; exact sign and
///        zero set required) in the shape frame.
using SignedDistanceFn = std::function<double(const Vec3d&)>;

/// \brief Build a grain from any signed-distance function with a shape-frame bounding
///        box: sample, compute mass properties, rotate into the principal frame
///        (resampling the function), place nodes, descriptors. `name` is used in error
///        messages (e.g. "grain 17" or "label 5"). The equivalent diameter that sets h
///        is estimated on a coarse pre-sampling (24 cells along the longest box side).
BuiltGrain build_grain(const SignedDistanceFn& sdf, const Vec3d& bbox_min, const Vec3d& bbox_max,
                       const BuildOptions& opt, const std::string& kind, const std::string& parameters_json,
                       const std::string& name);

/// \brief As build_grain, with the equivalent diameter that sets h known in advance
///        (skips the coarse pre-sampling; pass 0 to estimate it).
BuiltGrain build_grain_with_diameter(const SignedDistanceFn& sdf, const Vec3d& bbox_min,
                                     const Vec3d& bbox_max, const BuildOptions& opt, const std::string& kind,
                                     const std::string& parameters_json, const std::string& name,
                                     double equivalent_diameter);

/// \brief Sphere of the given radius [m].
LevelSetGrain make_sphere(double radius, const BuildOptions&);
/// \brief Ellipsoid with semi-axes a, b, c [m] (exact signed distance).
LevelSetGrain make_ellipsoid(double a, double b, double c, const BuildOptions&);
/// \brief Superellipsoid with semi-axes a, b, c [m] and exponents e1 (north-south),
///        e2 (east-west) in [0.1, 2].
LevelSetGrain make_superellipsoid(double a, double b, double c, double e1, double e2, const BuildOptions&);
/// \brief Convex hull of the points [m] (exact signed distance to faces, edges, vertices).
LevelSetGrain make_convex_polyhedron(const std::vector<Vec3d>& points, const BuildOptions&);

}  // namespace morphology
}  // namespace grainlab
