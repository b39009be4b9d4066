/// \file ShapeSdf.hpp
/// \brief Analytic signed-distance functions (negative inside) of the generator shapes,
///        each centred at the origin with its axes along x, y, z.
#pragma once

#include <vector>

#include "host/morphology/ConvexHull.hpp"
#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace morphology {

/// \brief Exact signed distance to a sphere of radius r centred at the origin.
double sphere_sdf(const Vec3d& x, double radius);

/// \brief Exact signed distance to the ellipsoid (x/a)^2 + (y/b)^2 + (z/c)^2 = 1, from
///        the closest-point equation solved by safeguarded Newton iteration (Eberly's
///        formulation, including the degenerate points on the symmetry planes).
///        When `closest` is not null it receives the closest surface point.
double ellipsoid_sdf(const Vec3d& x, double a, double b, double c, Vec3d* closest = nullptr);

/// \brief Signed "distance" to the superellipsoid
///        ((|x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1))^(e1/2) = 1 (Barr).
///        First-order estimate rho(x)-1 over |grad rho| with the degree-one homogeneous
///        inside-outside function rho: exact sign and zero set, exact distance to first
///        order near the surface. Exponents in [0.1, 2] (convex shapes).
double superellipsoid_sdf(const Vec3d& x, double a, double b, double c, double e1, double e2);

/// \brief Exact signed distance to the convex hull of a point set: inside, the largest
///        face-plane distance; outside, the distance to the closest point on a visible
///        face (which covers faces, edges and vertices).
class ConvexPolyhedronSdf {
 public:
  /// \brief Throws grainlab::Error naming `what` for a degenerate (flat) point set.
  explicit ConvexPolyhedronSdf(const std::vector<Vec3d>& points, const char* what = "convex polyhedron");
  double operator()(const Vec3d& x) const;
  const ConvexHull& hull() const { return hull_; }
  Vec3d bbox_min() const { return lo_; }
  Vec3d bbox_max() const { return hi_; }

 private:
  ConvexHull hull_;
  std::vector<Vec3d> normals_;
  std::vector<double> offsets_;
  Vec3d lo_{0, 0, 0}, hi_{0, 0, 0};
};

/// \brief Closest point to p on triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
Vec3d closest_point_on_triangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c);

}  // namespace morphology
}  // namespace grainlab
