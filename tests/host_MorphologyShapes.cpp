/// \file host_MorphologyShapes.cpp
/// \brief Analytic signed distances (sphere, ellipsoid, superellipsoid, convex
///        polyhedron) and the convex hull, against independent computations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "host/common/Error.hpp"
#include "host/morphology/ConvexHull.hpp"
#include "host/morphology/Random.hpp"
#include "host/morphology/ShapeSdf.hpp"
#include "host/morphology/SurfaceMesh.hpp"

namespace {

using grainlab::Vec3d;
constexpr double kPi = 3.14159265358979323846;

double norm(const Vec3d& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

/// Brute-force distance to the ellipsoid surface: dense parametric sampling, then the
/// best sample refined by coordinate search in (theta, phi).
double brute_ellipsoid_distance(const Vec3d& p, double a, double b, double c) {
  auto point = [&](double t, double f) {
    return Vec3d{a * std::sin(t) * std::cos(f), b * std::sin(t) * std::sin(f), c * std::cos(t)};
  };
  double bt = 0, bf = 0, best = 1e300;
  const int nt = 200, nf = 400;
  for (int i = 0; i <= nt; ++i)
    for (int j = 0; j < nf; ++j) {
      const double t = kPi * i / nt, f = 2 * kPi * j / nf;
      const double d = norm(sub(point(t, f), p));
      if (d < best) best = d, bt = t, bf = f;
    }
  for (double step = kPi / nt; step > 1e-13; step *= 0.5)
    for (bool improved = true; improved;) {
      improved = false;
      for (int k = 0; k < 4; ++k) {
        const double t = bt + (k == 0   ? step
                               : k == 1 ? -step
                                        : 0),
                     f = bf + (k == 2   ? step
                               : k == 3 ? -step
                                        : 0);
        const double d = norm(sub(point(t, f), p));
        if (d < best) best = d, bt = t, bf = f, improved = true;
      }
    }
  return best;
}

TEST(MorphologyShapes, sphere_sdf_is_exact) {
  EXPECT_DOUBLE_EQ(grainlab::morphology::sphere_sdf({0, 0, 0}, 2.0), -2.0);
  EXPECT_DOUBLE_EQ(grainlab::morphology::sphere_sdf({3, 4, 0}, 2.0), 3.0);
}

TEST(MorphologyShapes, ellipsoid_sdf_matches_brute_force) {
  const double a = 1.5, b = 1.0, c = 0.6;
  grainlab::morphology::Rng rng(11);
  std::vector<Vec3d> pts;
  for (int i = 0; i < 40; ++i)
    pts.push_back({3 * (2 * rng.uniform() - 1), 2 * (2 * rng.uniform() - 1), 1.5 * (2 * rng.uniform() - 1)});
  for (int i = 0; i < 20; ++i)
    pts.push_back(
        {1.4 * (2 * rng.uniform() - 1), 0.9 * (2 * rng.uniform() - 1), 0.5 * (2 * rng.uniform() - 1)});
  // Degenerate points: symmetry planes, axes, centre (handled by dedicated branches).
  pts.insert(pts.end(), {{0.3, 0.2, 0},
                         {0.3, 0, 0.1},
                         {0, 0.2, 0.1},
                         {0.5, 0, 0},
                         {0, 0.5, 0},
                         {0, 0, 0.3},
                         {0, 0, 0},
                         {2.0, 0, 0},
                         {0, 0, 1.0},
                         {1.2, 0.3, 0},
                         {0.1, 0.05, 0}});
  for (const auto& p : pts) {
    Vec3d q;
    const double s = grainlab::morphology::ellipsoid_sdf(p, a, b, c, &q);
    // Closest point on the surface, at distance |s|, and the sign of the level function.
    EXPECT_NEAR((q[0] / a) * (q[0] / a) + (q[1] / b) * (q[1] / b) + (q[2] / c) * (q[2] / c), 1.0, 1e-12);
    EXPECT_NEAR(norm(sub(p, q)), std::fabs(s), 1e-12);
    const double level = (p[0] / a) * (p[0] / a) + (p[1] / b) * (p[1] / b) + (p[2] / c) * (p[2] / c);
    EXPECT_EQ(s < 0, level < 1) << p[0] << " " << p[1] << " " << p[2];
    // Global optimality against the brute force (refined to ~1e-12).
    EXPECT_NEAR(std::fabs(s), brute_ellipsoid_distance(p, a, b, c), 1e-9)
        << p[0] << " " << p[1] << " " << p[2];
  }
  // Centre: the nearest surface point is the end of the shortest semi-axis.
  EXPECT_NEAR(grainlab::morphology::ellipsoid_sdf({0, 0, 0}, a, b, c), -c, 1e-15);
  // Equal axes reduce to the sphere.
  EXPECT_NEAR(grainlab::morphology::ellipsoid_sdf({0.3, -0.4, 1.2}, 1, 1, 1), std::sqrt(0.09 + 0.16 + 1.44) - 1, 1e-14);
}

TEST(MorphologyShapes, superellipsoid_zero_set_sign_and_unit_gradient) {
  const double a = 1.2, b = 1.0, c = 0.8;
  // e1 = e2 = 1 is the ellipsoid: same sign everywhere, distances agree to first order.
  grainlab::morphology::Rng rng(5);
  for (int i = 0; i < 500; ++i) {
    const Vec3d p{2 * (2 * rng.uniform() - 1), 2 * (2 * rng.uniform() - 1), 2 * (2 * rng.uniform() - 1)};
    const double se = grainlab::morphology::superellipsoid_sdf(p, a, b, c, 1.0, 1.0),
                 el = grainlab::morphology::ellipsoid_sdf(p, a, b, c);
    EXPECT_EQ(se < 0, el < 0);
    // First-order estimate near the surface: the error is O(d^2 / rho) with rho the
    // smallest radius of curvature c^2/a; bound 2 d^2 / rho.
    if (std::fabs(el) < 0.05) {
      EXPECT_NEAR(se, el, 2.0 * el * el / (c * c / a)) << i;
    }
  }
  for (double e1 : {0.2, 0.6, 1.0, 1.6}) {
    for (double e2 : {0.3, 1.0, 1.8}) {
      for (int i = 0; i < 50; ++i) {
        // Parametric surface point (Barr): signed powers of sin/cos.
        const double eta = kPi * (rng.uniform() - 0.5) * 0.98, om = 2 * kPi * rng.uniform();
        auto sp = [](double v, double e) { return std::copysign(std::pow(std::fabs(v), e), v); };
        const Vec3d x{a * sp(std::cos(eta), e1) * sp(std::cos(om), e2),
                      b * sp(std::cos(eta), e1) * sp(std::sin(om), e2), c * sp(std::sin(eta), e1)};
        EXPECT_NEAR(grainlab::morphology::superellipsoid_sdf(x, a, b, c, e1, e2), 0.0, 1e-12);
        // Inside along the ray, outside beyond it.
        EXPECT_LT(grainlab::morphology::superellipsoid_sdf({0.9 * x[0], 0.9 * x[1], 0.9 * x[2]}, a, b, c, e1, e2), 0.0);
        EXPECT_GT(grainlab::morphology::superellipsoid_sdf({1.1 * x[0], 1.1 * x[1], 1.1 * x[2]}, a, b, c, e1, e2), 0.0);
        // phi = f/|grad f| has a unit gradient on the zero set (away from the
        // non-smooth e = 2 creases and the parametric poles).
        if (e1 < 1.9 && e2 < 1.9 && std::fabs(x[0]) > 0.05 && std::fabs(x[1]) > 0.05 &&
            std::fabs(x[2]) > 0.05) {
          const double d = 1e-6;
          double g2 = 0;
          for (int k = 0; k < 3; ++k) {
            Vec3d xp = x, xm = x;
            xp[k] += d;
            xm[k] -= d;
            const double gk = (grainlab::morphology::superellipsoid_sdf(xp, a, b, c, e1, e2) -
                               grainlab::morphology::superellipsoid_sdf(xm, a, b, c, e1, e2)) /
                              (2 * d);
            g2 += gk * gk;
          }
          EXPECT_NEAR(std::sqrt(g2), 1.0, 1e-4) << "e1 " << e1 << " e2 " << e2;
        }
      }
    }
  }
}

/// Exact signed distance to the axis-aligned box [0, sx] x [0, sy] x [0, sz].
double box_sdf(const Vec3d& p, const Vec3d& size) {
  double outside2 = 0, inside = -1e300;
  for (int k = 0; k < 3; ++k) {
    const double q = std::fabs(p[k] - 0.5 * size[k]) - 0.5 * size[k];
    outside2 += q > 0 ? q * q : 0;
    inside = std::max(inside, q);
  }
  return inside > 0 ? std::sqrt(outside2) : inside;
}

TEST(MorphologyShapes, convex_polyhedron_sdf_matches_exact_box_distance) {
  const Vec3d size{1.0, 0.7, 0.4};
  std::vector<Vec3d> pts;
  for (int i = 0; i < 8; ++i)
    pts.push_back({size[0] * (i & 1), size[1] * ((i >> 1) & 1), size[2] * ((i >> 2) & 1)});
  grainlab::morphology::Rng rng(2);
  // Interior and face points must not change the hull.
  for (int i = 0; i < 50; ++i)
    pts.push_back({size[0] * rng.uniform(), size[1] * rng.uniform(), size[2] * rng.uniform()});
  for (int i = 0; i < 20; ++i) pts.push_back({size[0] * rng.uniform(), size[1] * rng.uniform(), 0.0});
  const grainlab::morphology::ConvexPolyhedronSdf poly(pts);
  EXPECT_NEAR(poly.hull().volume, size[0] * size[1] * size[2], 1e-14);
  for (int i = 0; i < 3000; ++i) {
    // Points in all regions: inside, near faces, edges and vertices.
    const Vec3d p{3 * rng.uniform() - 1, 2.7 * rng.uniform() - 1, 2.4 * rng.uniform() - 1};
    EXPECT_NEAR(poly(p), box_sdf(p, size), 1e-14) << p[0] << " " << p[1] << " " << p[2];
  }
}

TEST(MorphologyShapes, closest_point_on_triangle_regions) {
  const Vec3d a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  auto eq = [](const Vec3d& u, const Vec3d& v) { return norm(sub(u, v)) < 1e-15; };
  EXPECT_TRUE(eq(grainlab::morphology::closest_point_on_triangle({0.2, 0.2, 3}, a, b, c), {0.2, 0.2, 0}));  // face
  EXPECT_TRUE(eq(grainlab::morphology::closest_point_on_triangle({-1, -1, 0}, a, b, c), a));                // vertex
  EXPECT_TRUE(eq(grainlab::morphology::closest_point_on_triangle({2, -0.5, 1}, a, b, c), b));               // vertex
  EXPECT_TRUE(eq(grainlab::morphology::closest_point_on_triangle({0.5, -2, 0}, a, b, c), {0.5, 0, 0}));     // edge ab
  EXPECT_TRUE(eq(grainlab::morphology::closest_point_on_triangle({1, 1, 0}, a, b, c), {0.5, 0.5, 0}));      // edge bc
  EXPECT_TRUE(eq(grainlab::morphology::closest_point_on_triangle({-3, 0.25, 0}, a, b, c), {0, 0.25, 0}));   // edge ca
}

/// Every directed edge has its reverse exactly once (closed, consistently oriented).
void expect_closed_oriented(const std::vector<std::array<int, 3>>& tris) {
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  for (const auto& e : edges) {
    EXPECT_EQ(e.second, 1) << "edge " << e.first.first << "-" << e.first.second << " repeated";
    const auto rev = edges.find({e.first.second, e.first.first});
    ASSERT_NE(rev, edges.end()) << "edge " << e.first.first << "-" << e.first.second << " has no twin";
  }
}

TEST(MorphologyShapes, convex_hull_of_sphere_points) {
  grainlab::morphology::Rng rng(9);
  std::vector<Vec3d> pts;
  for (int i = 0; i < 4000; ++i) {
    Vec3d d{rng.normal(), rng.normal(), rng.normal()};
    const double n = norm(d);
    const double r = i % 4 == 0 ? rng.uniform() : 1.0;  // a quarter strictly inside
    pts.push_back({d[0] / n * r, d[1] / n * r, d[2] / n * r});
  }
  const grainlab::morphology::ConvexHull hull = grainlab::morphology::convex_hull(pts);
  expect_closed_oriented(hull.triangles);
  // Euler: V - E + F = 2 with E = 3F/2.
  EXPECT_EQ(int(hull.vertices.size()) - int(hull.triangles.size()) * 3 / 2 + int(hull.triangles.size()), 2);
  // Every point on the unit sphere is extreme; a few interior points just below the
  // sphere can stick out of the inscribed polytope too.
  EXPECT_GE(hull.vertices.size(), 3000u);
  EXPECT_LT(hull.vertices.size(), 3020u);
  grainlab::morphology::TriangleMesh mesh{hull.vertices, hull.triangles};
  EXPECT_NEAR(grainlab::morphology::mesh_volume(mesh), hull.volume, 1e-12);
  EXPECT_LT(hull.volume, 4 * kPi / 3);
  EXPECT_GT(hull.volume, 0.99 * 4 * kPi / 3);  // inscribed polytope of 3000 points
  // All points on or inside every face plane.
  for (const auto& t : hull.triangles) {
    const Vec3d& a = hull.vertices[t[0]];
    const Vec3d u = sub(hull.vertices[t[1]], a), v = sub(hull.vertices[t[2]], a);
    Vec3d n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double len = norm(n);
    for (const auto& p : pts) {
      const Vec3d r = sub(p, a);
      EXPECT_LE((n[0] * r[0] + n[1] * r[1] + n[2] * r[2]) / len, 1e-10);
    }
  }
}

TEST(MorphologyShapes, convex_hull_rejects_degenerate_input) {
  EXPECT_THROW(grainlab::morphology::convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), grainlab::Error);
  EXPECT_THROW(grainlab::morphology::convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.2, 0}}),
               grainlab::Error);
  EXPECT_THROW(grainlab::morphology::convex_hull({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}), grainlab::Error);
  try {
    grainlab::morphology::ConvexPolyhedronSdf flat({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, "grain 3");
    FAIL() << "a flat point set must be rejected";
  } catch (const grainlab::Error& e) {
    EXPECT_NE(std::string(e.what()).find("grain 3"), std::string::npos) << e.what();
  }
}

}  // namespace
