/// \file host_MorphologyGrains.cpp
/// \brief Grain construction: principal frame, surface nodes against the analytic
///        surface, node uniformity, the zero-set mesh, descriptors and error messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "host/common/Error.hpp"
#include "host/morphology/Descriptors.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "host/morphology/ShapeSdf.hpp"
#include "host/morphology/SurfaceMesh.hpp"

namespace {

using grainlab::Vec3d;
constexpr double kPi = 3.14159265358979323846;

grainlab::morphology::BuildOptions cells(double cpd, int nodes) {
  grainlab::morphology::BuildOptions o;
  o.cells_per_diameter = cpd;
  o.nodes = nodes;
  return o;
}

double norm(const Vec3d& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/// x_shape = centroid + R x_body
Vec3d to_shape(const grainlab::morphology::PrincipalFrame& f, const Vec3d& x) {
  const auto& r = f.rotation;
  return {f.centroid[0] + r[0] * x[0] + r[1] * x[1] + r[2] * x[2],
          f.centroid[1] + r[3] * x[0] + r[4] * x[1] + r[5] * x[2],
          f.centroid[2] + r[6] * x[0] + r[7] * x[1] + r[8] * x[2]};
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const grainlab::Error& e) {
    return e.what();
  }
  return "";
}

TEST(MorphologyGrains, sphere_nodes_on_the_analytic_surface_and_uniform) {
  const double r = 0.5e-3;
  const int n = 500;
  const auto g = grainlab::morphology::make_sphere(r, cells(40, n));
  const double h = g.grid.spacing;
  EXPECT_NEAR(h, 2 * r / 40, 1e-15);
  ASSERT_EQ(g.nodes.size(), size_t(n));
  for (const auto& x : g.nodes) EXPECT_LT(std::fabs(norm(x) - r), 0.05 * h);  // acceptance: 0.05 h
  // Near-uniform: nearest-neighbour distances against the hexagonal spacing of n points,
  // sqrt(2 A / (sqrt(3) n)); farthest-point sampling keeps them within ~0.68 .. 1.17 of it.
  const double ideal = std::sqrt(4 * kPi * r * r * 2 / (std::sqrt(3.0) * n));
  std::vector<double> nn(n, 1e300);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j) {
        const Vec3d d{g.nodes[i][0] - g.nodes[j][0], g.nodes[i][1] - g.nodes[j][1],
                      g.nodes[i][2] - g.nodes[j][2]};
        nn[i] = std::min(nn[i], norm(d));
      }
  EXPECT_GT(*std::min_element(nn.begin(), nn.end()), 0.6 * ideal);
  EXPECT_LT(*std::max_element(nn.begin(), nn.end()), 1.3 * ideal);
  // No clustering at poles or along grid planes: each polar cap |x_k| > 0.9 r holds 10%
  // of the area (a binomial count of 50 +- 7 for random points; FPS is more even).
  for (int k = 0; k < 3; ++k) {
    int cap = 0, plane = 0;
    for (const auto& x : g.nodes) {
      cap += std::fabs(x[k]) > 0.9 * r;
      plane += std::fabs(x[k]) < 0.05 * r;  // band of 5% of the area around a grid plane
    }
    EXPECT_NEAR(cap, 0.1 * n, 15) << "axis " << k;
    EXPECT_NEAR(plane, 0.05 * n, 12) << "axis " << k;
  }
}

TEST(MorphologyGrains, rotated_ellipsoid_frame_and_nodes) {
  const double a = 1.5e-3, b = 1.0e-3, c = 0.75e-3;
  // Ellipsoid axes in the shape frame: R0 = rotation about (1,1,1)/sqrt3 by 0.7 rad; centre c0.
  const Vec3d axis{1 / std::sqrt(3.0), 1 / std::sqrt(3.0), 1 / std::sqrt(3.0)};
  const double t = 0.7, co = std::cos(t), si = std::sin(t);
  std::array<double, 9> r0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double cross = (i == j) ? 0 : ((j == (i + 1) % 3) ? -axis[(i + 2) % 3] : axis[(i + 1) % 3]);
      r0[3 * i + j] = (i == j ? co : 0) + (1 - co) * axis[i] * axis[j] + si * cross;
    }
  const Vec3d c0{2e-4, -1e-4, 3e-4};
  auto local = [=](const Vec3d& x) {  // R0^T (x - c0)
    const Vec3d d{x[0] - c0[0], x[1] - c0[1], x[2] - c0[2]};
    return Vec3d{r0[0] * d[0] + r0[3] * d[1] + r0[6] * d[2], r0[1] * d[0] + r0[4] * d[1] + r0[7] * d[2],
                 r0[2] * d[0] + r0[5] * d[1] + r0[8] * d[2]};
  };
  const auto sdf = [=](const Vec3d& x) { return grainlab::morphology::ellipsoid_sdf(local(x), a, b, c); };
  const Vec3d lo{c0[0] - a, c0[1] - a, c0[2] - a}, hi{c0[0] + a, c0[1] + a, c0[2] + a};
  const auto built = grainlab::morphology::build_grain(sdf, lo, hi, cells(40, 800), "ellipsoid", "{}", "grain 17");
  const auto& g = built.grain;
  const double h = g.grid.spacing;
  EXPECT_NEAR(h, 2 * std::cbrt(a * b * c) / 40, 0.01 * h);  // d_eq estimated on the coarse pass
  // Centroid and axes recovered (columns of the frame rotation = columns of R0 up to sign).
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(built.frame.centroid[k], c0[k], 1e-3 * h);
  for (int k = 0; k < 3; ++k) {
    const double dot = built.frame.rotation[k] * r0[k] + built.frame.rotation[3 + k] * r0[3 + k] +
                       built.frame.rotation[6 + k] * r0[6 + k];
    EXPECT_GT(std::fabs(dot), std::cos(0.1 * kPi / 180)) << "axis " << k;  // within 0.1 degree
  }
  // Nodes on the analytic surface (acceptance 0.05 h) and within the bounding radius.
  ASSERT_EQ(g.nodes.size(), 800u);
  for (const auto& x : g.nodes) {
    EXPECT_LT(std::fabs(sdf(to_shape(built.frame, x))), 0.05 * h);
    EXPECT_LE(norm(x), g.bounding_radius);
  }
  EXPECT_NEAR(g.bounding_radius, a, 0.01 * h);
  // Descriptors: principal extents 2a, 2b, 2c; elongation b/a, flatness c/b.
  EXPECT_NEAR(g.descriptors.extents[0], 2 * a, 0.1 * h);
  EXPECT_NEAR(g.descriptors.extents[1], 2 * b, 0.1 * h);
  EXPECT_NEAR(g.descriptors.extents[2], 2 * c, 0.1 * h);
  EXPECT_NEAR(g.descriptors.elongation, b / a, 0.005 * b / a);
  EXPECT_NEAR(g.descriptors.flatness, c / b, 0.005 * c / b);
  EXPECT_GT(g.descriptors.convexity, 0.999);
  EXPECT_EQ(g.kind, "ellipsoid");
}

TEST(MorphologyGrains, surface_mesh_is_closed_and_outward) {
  const double r = 1.0;
  const auto g = grainlab::morphology::make_sphere(r, cells(20, 100));
  const grainlab::morphology::TriangleMesh mesh = grainlab::morphology::extract_surface(g);
  ASSERT_GT(mesh.triangles.size(), 1000u);
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  for (const auto& e : edges) {
    ASSERT_EQ(e.second, 1) << "directed edge used twice";
    ASSERT_EQ(edges.count({e.first.second, e.first.first}), 1u) << "edge without twin: mesh not closed";
  }
  // Outward: every non-degenerate triangle's normal points away from the centre.
  for (const auto& t : mesh.triangles) {
    const Vec3d& p = mesh.vertices[t[0]];
    const Vec3d u{mesh.vertices[t[1]][0] - p[0], mesh.vertices[t[1]][1] - p[1],
                  mesh.vertices[t[1]][2] - p[2]};
    const Vec3d v{mesh.vertices[t[2]][0] - p[0], mesh.vertices[t[2]][1] - p[1],
                  mesh.vertices[t[2]][2] - p[2]};
    const Vec3d n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    if (norm(n) < 1e-12) continue;
    EXPECT_GT(n[0] * p[0] + n[1] * p[1] + n[2] * p[2], 0.0);
  }
  // Vertices on the zero set of the per-tetrahedron linear interpolant: within the
  // chord error h^2/(8R) (plus a safety factor for the tetrahedral diagonals, 3x longer
  // in square) of the sphere.
  const double h = g.grid.spacing;
  for (const auto& v : mesh.vertices) EXPECT_NEAR(norm(v), r, 3 * h * h / (8 * r));
  // Enclosed volume of the inscribed mesh: slightly below the sphere's.
  const double vol = grainlab::morphology::mesh_volume(mesh);
  EXPECT_LT(vol, 4 * kPi / 3);
  EXPECT_GT(vol, 0.99 * 4 * kPi / 3);
}

TEST(MorphologyGrains, sphere_and_box_descriptors) {
  const auto s = grainlab::morphology::make_sphere(0.5e-3, cells(40, 200));
  EXPECT_NEAR(s.descriptors.equivalent_diameter, 1e-3, 5e-6);
  EXPECT_NEAR(s.descriptors.sphericity, 1.0, 0.005);
  EXPECT_NEAR(s.descriptors.elongation, 1.0, 0.005);
  EXPECT_NEAR(s.descriptors.flatness, 1.0, 0.005);
  EXPECT_GT(s.descriptors.convexity, 0.999);
  EXPECT_NEAR(s.bounding_radius, 0.5e-3, 1e-3 * 0.5e-3);
  EXPECT_EQ(s.kind, "sphere");
  EXPECT_NE(s.parameters.find("radius"), std::string::npos);

  std::vector<Vec3d> pts;
  for (int i = 0; i < 8; ++i) pts.push_back({1.0 * (i & 1), 0.7 * ((i >> 1) & 1), 0.4 * ((i >> 2) & 1)});
  const auto box = grainlab::morphology::make_convex_polyhedron(pts, cells(40, 200));
  // Extents of the grid zero set: the box edges are rounded within ~h, the faces exact.
  const double h = box.grid.spacing;
  EXPECT_NEAR(box.descriptors.extents[0], 1.0, 0.1 * h);
  EXPECT_NEAR(box.descriptors.extents[1], 0.7, 0.1 * h);
  EXPECT_NEAR(box.descriptors.extents[2], 0.4, 0.1 * h);
  EXPECT_GT(box.descriptors.convexity, 0.99);
  // Wadell sphericity of the box: pi^(1/3) (6V)^(2/3) / A, with A within ~2% (rounded edges).
  const double want = std::cbrt(kPi) * std::pow(6 * 0.28, 2.0 / 3.0) / (2 * (0.7 + 0.4 + 0.28));
  EXPECT_NEAR(box.descriptors.sphericity, want, 0.03 * want);
  // Principal frame of the box: centroid at the body origin, nodes on its surface.
  for (const auto& x : box.nodes) {
    const Vec3d y{std::fabs(x[0]), std::fabs(x[1]), std::fabs(x[2])};
    const double d = std::max(y[0] - 0.5, std::max(y[1] - 0.35, y[2] - 0.2));
    EXPECT_LT(std::fabs(d), 0.05 * h);  // exact sdf: Newton projection converges to the faces
  }
}

TEST(MorphologyGrains, generation_is_reproducible) {
  const auto a = grainlab::morphology::make_superellipsoid(1.0, 0.8, 0.6, 0.4, 1.2, cells(20, 100));
  const auto b = grainlab::morphology::make_superellipsoid(1.0, 0.8, 0.6, 0.4, 1.2, cells(20, 100));
  EXPECT_EQ(a.phi, b.phi);
  EXPECT_EQ(a.nodes, b.nodes);
  auto o = cells(20, 100);
  o.seed = 2;
  const auto c = grainlab::morphology::make_superellipsoid(1.0, 0.8, 0.6, 0.4, 1.2, o);
  EXPECT_EQ(a.phi, c.phi);      // the grid does not depend on the node seed
  EXPECT_NE(a.nodes, c.nodes);  // the nodes do
}

TEST(MorphologyGrains, too_coarse_grid_for_the_node_count_names_the_grain) {
  // 8 cells per diameter: A = pi d^2 = 201 h^2 supports 4 A / h^2 = 804 nodes.
  const std::string m = error_of([] {
    grainlab::morphology::build_grain([](const Vec3d& x) { return grainlab::morphology::sphere_sdf(x, 1.0); }, {-1, -1, -1},
                          {1, 1, 1}, cells(8, 5000), "sphere", "{}", "grain 17");
  });
  EXPECT_NE(m.find("grain 17"), std::string::npos) << m;
  EXPECT_NE(m.find("5000 surface nodes"), std::string::npos) << m;
  EXPECT_NE(m.find("cells_per_diameter"), std::string::npos) << m;
  // The same request is accepted once the grid is fine enough (40 cells: ~20000 nodes).
  EXPECT_NO_THROW(grainlab::morphology::make_sphere(1.0, cells(40, 5000)));
  EXPECT_NE(error_of([] { grainlab::morphology::make_sphere(1.0, cells(8, 5000)); }).find("sphere"), std::string::npos);
}

TEST(MorphologyGrains, invalid_input_is_reported) {
  auto sphere = [](const Vec3d& x) { return grainlab::morphology::sphere_sdf(x, 1.0); };
  EXPECT_NE(error_of([&] {
              grainlab::morphology::build_grain(sphere, {-1, -1, -1}, {1, 1, 1}, cells(2, 50), "s", "{}", "grain 4");
            }).find("grain 4: cells_per_diameter"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              grainlab::morphology::build_grain(sphere, {-1, -1, -1}, {1, 1, 1}, cells(20, 0), "s", "{}", "grain 4");
            }).find("grain 4"),
            std::string::npos);
  auto o = cells(20, 50);
  o.margin_cells = 1;
  EXPECT_NE(error_of([&] {
              grainlab::morphology::build_grain(sphere, {-1, -1, -1}, {1, 1, 1}, o, "s", "{}", "grain 4");
            }).find("margin_cells"),
            std::string::npos);
  // A bounding box that cuts the shape.
  const std::string cut = error_of([&] {
    grainlab::morphology::build_grain(sphere, {-0.5, -1, -1}, {0.5, 1, 1}, cells(20, 50), "s", "{}", "grain 4");
  });
  EXPECT_NE(cut.find("grain 4"), std::string::npos) << cut;
  EXPECT_NE(cut.find("bounding box"), std::string::npos) << cut;
  EXPECT_THROW(grainlab::morphology::make_sphere(-1.0, cells(20, 50)), grainlab::Error);
  EXPECT_THROW(grainlab::morphology::make_superellipsoid(1, 1, 1, 3.0, 1.0, cells(20, 50)), grainlab::Error);
}

TEST(MorphologyGrains, library_statistics) {
  std::vector<grainlab::morphology::LevelSetGrain> lib;
  lib.push_back(grainlab::morphology::make_sphere(1.0, cells(16, 50)));
  lib.push_back(grainlab::morphology::make_ellipsoid(1.5, 1.0, 0.75, cells(16, 50)));
  lib.push_back(grainlab::morphology::make_ellipsoid(1.2, 1.0, 0.9, cells(16, 50)));
  const grainlab::morphology::LibraryStatistics s = grainlab::morphology::library_statistics(lib);
  EXPECT_EQ(s.count, 3);
  double mean = 0;
  for (const auto& g : lib) mean += g.descriptors.elongation / 3;
  EXPECT_NEAR(s.elongation.mean, mean, 1e-14);
  double ss = 0;
  for (const auto& g : lib) ss += std::pow(g.descriptors.elongation - mean, 2);
  EXPECT_NEAR(s.elongation.std, std::sqrt(ss / 2), 1e-14);
  EXPECT_NEAR(s.elongation.min, lib[1].descriptors.elongation, 1e-15);
  EXPECT_NEAR(s.elongation.max, lib[0].descriptors.elongation, 1e-15);
  EXPECT_EQ(s.nodes.mean, 50.0);
  const std::string json = grainlab::morphology::to_json(s);
  EXPECT_NE(json.find("\"flatness\""), std::string::npos);
  EXPECT_NE(json.find("\"count\":3"), std::string::npos);
  EXPECT_THROW(grainlab::morphology::library_statistics({}), grainlab::Error);
}

}  // namespace
