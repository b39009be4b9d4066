/// \file host_MorphologyMassProperties.cpp
/// \brief Smoothed-Heaviside mass properties against analytic volumes and inertia.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "host/common/Error.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "host/morphology/MassProperties.hpp"
#include "host/morphology/ShapeSdf.hpp"

namespace {

using grainlab::morphology::GridGeometry;
using grainlab::Vec3d;
constexpr double kPi = 3.14159265358979323846;

grainlab::morphology::BuildOptions cells(double cpd, int nodes = 100) {
  grainlab::morphology::BuildOptions o;
  o.cells_per_diameter = cpd;
  o.nodes = nodes;
  return o;
}

double rel(double got, double want) { return std::fabs(got / want - 1.0); }

TEST(MorphologyMassProperties, sphere_at_40_cells_per_diameter) {
  const double r = 0.5e-3;
  const auto g = grainlab::morphology::make_sphere(r, cells(40));
  const double v = 4.0 / 3.0 * kPi * r * r * r, i = 0.4 * v * r * r;
  // Acceptance: 0.5%. The curvature-corrected integration gives ~1e-5 here; the plain
  // smoothed Heaviside would be +0.22% (volume) and +0.73% (inertia).
  EXPECT_LT(rel(g.volume, v), 0.005);
  for (int a = 0; a < 3; ++a) EXPECT_LT(rel(g.principal_inertia[a], i), 0.005) << "axis " << a;
  EXPECT_LE(g.principal_inertia[0], g.principal_inertia[1]);
  EXPECT_LE(g.principal_inertia[1], g.principal_inertia[2]);
  EXPECT_LT(rel(g.descriptors.surface_area, 4 * kPi * r * r), 0.005);
}

TEST(MorphologyMassProperties, ellipsoid_at_40_cells_per_diameter) {
  const double a = 1.5e-3, b = 1.0e-3, c = 0.75e-3;
  const auto g = grainlab::morphology::make_ellipsoid(a, b, c, cells(40));
  const double v = 4.0 / 3.0 * kPi * a * b * c;
  // Principal moments sorted ascending: the long axis a has the smallest.
  const std::array<double, 3> want{v * (b * b + c * c) / 5, v * (a * a + c * c) / 5, v * (a * a + b * b) / 5};
  EXPECT_LT(rel(g.volume, v), 0.005);
  for (int k = 0; k < 3; ++k) EXPECT_LT(rel(g.principal_inertia[k], want[k]), 0.005) << "axis " << k;
  // Same shape given with its long axis along z and rotated about it: the builder finds
  // the principal frame and the same moments.
  const double t = 0.3;
  const auto rotated = grainlab::morphology::build_grain(
      [=](const Vec3d& x) {
        const Vec3d y{std::cos(t) * x[0] + std::sin(t) * x[1], -std::sin(t) * x[0] + std::cos(t) * x[1],
                      x[2]};
        return grainlab::morphology::ellipsoid_sdf(y, c, b, a);
      },
      {-b, -b, -a}, {b, b, a}, cells(40), "ellipsoid", "{}", "rotated ellipsoid");
  EXPECT_LT(rel(rotated.grain.volume, v), 0.005);
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(rel(rotated.grain.principal_inertia[k], want[k]), 0.005) << "axis " << k;
}

TEST(MorphologyMassProperties, bare_grid_of_a_rotated_shifted_ellipsoid) {
  // Sample by hand on an arbitrary grid: the routine the voxel importer uses.
  const double a = 1.2, b = 0.9, c = 0.6;
  const Vec3d shift{0.31, -0.17, 0.05};
  const double t = 0.4, co = std::cos(t), si = std::sin(t);
  // Body axes in the grid frame: rotation about x by t, R = [[1,0,0],[0,co,-si],[0,si,co]].
  auto sdf = [&](const Vec3d& x) {
    const Vec3d d{x[0] - shift[0], x[1] - shift[1], x[2] - shift[2]};
    const Vec3d y{d[0], co * d[1] + si * d[2], -si * d[1] + co * d[2]};
    return grainlab::morphology::ellipsoid_sdf(y, a, b, c);
  };
  GridGeometry grid;
  grid.spacing = 2 * std::cbrt(a * b * c) / 40;
  // At least eps = 1.5 h of padding around the body (the smoothing band).
  for (int k = 0; k < 3; ++k) {
    grid.origin[k] = -1.8 + 0.013 * k;
    grid.dims[k] = int(3.6 / grid.spacing) + 1;
  }
  std::vector<float> phi(grid.size());
  for (int k = 0; k < grid.dims[2]; ++k)
    for (int j = 0; j < grid.dims[1]; ++j)
      for (int i = 0; i < grid.dims[0]; ++i) phi[grid.index(i, j, k)] = float(sdf(grid.point(i, j, k)));
  const grainlab::morphology::MassProperties mp = grainlab::morphology::compute_mass_properties(grid, phi, "test grid");
  const double v = 4.0 / 3.0 * kPi * a * b * c;
  EXPECT_LT(rel(mp.volume, v), 0.005);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mp.centroid[k], shift[k], 1e-3 * grid.spacing) << "axis " << k;
  // Analytic tensor R diag(Ix, Iy, Iz) R^T.
  const double ix = v * (b * b + c * c) / 5, iy = v * (a * a + c * c) / 5, iz = v * (a * a + b * b) / 5;
  const std::array<double, 9> want{ix,
                                   0,
                                   0,
                                   0,
                                   co * co * iy + si * si * iz,
                                   co * si * (iy - iz),
                                   0,
                                   co * si * (iy - iz),
                                   si * si * iy + co * co * iz};
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(mp.inertia[k], want[k], 0.005 * ix) << "component " << k;
  const grainlab::morphology::PrincipalAxes axes = grainlab::morphology::principal_axes(mp.inertia);
  // Long axis (smallest moment) along grid x; the third axis along (0, -si, co).
  EXPECT_GT(std::fabs(axes.rotation[0]), std::cos(0.1 * kPi / 180));
  EXPECT_GT(std::fabs(-si * axes.rotation[5] + co * axes.rotation[8]), std::cos(0.1 * kPi / 180));
  // Right-handed.
  const auto& r = axes.rotation;
  const double det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
                     r[2] * (r[3] * r[7] - r[4] * r[6]);
  EXPECT_NEAR(det, 1.0, 1e-12);
}

TEST(MorphologyMassProperties, polyhedron_and_superellipsoid) {
  // Box 1 x 0.7 x 0.4: edges and corners are not smooth, and the curvature correction
  // only sees them through finite differences; 0.5% still holds at 40 cells.
  std::vector<Vec3d> pts;
  for (int i = 0; i < 8; ++i) pts.push_back({1.0 * (i & 1), 0.7 * ((i >> 1) & 1), 0.4 * ((i >> 2) & 1)});
  const auto box = grainlab::morphology::make_convex_polyhedron(pts, cells(40));
  const double v = 0.28;
  EXPECT_LT(rel(box.volume, v), 0.005);
  EXPECT_LT(rel(box.principal_inertia[0], v * (0.49 + 0.16) / 12), 0.005);
  EXPECT_LT(rel(box.principal_inertia[1], v * (1.0 + 0.16) / 12), 0.005);
  EXPECT_LT(rel(box.principal_inertia[2], v * (1.0 + 0.49) / 12), 0.005);
  // Superellipsoid (first-order distance field) against V = 2abc e1 e2 B(e1/2+1, e1) B(e2/2, e2/2).
  const double a = 1.2, b = 1.0, c = 0.8, e1 = 0.5, e2 = 0.7;
  auto beta = [](double x, double y) {
    return std::exp(std::lgamma(x) + std::lgamma(y) - std::lgamma(x + y));
  };
  const double vs = 2 * a * b * c * e1 * e2 * beta(e1 / 2 + 1, e1) * beta(e2 / 2, e2 / 2);
  const auto se = grainlab::morphology::make_superellipsoid(a, b, c, e1, e2, cells(40));
  EXPECT_LT(rel(se.volume, vs), 0.005);
}

TEST(MorphologyMassProperties, converges_with_resolution) {
  // The corrected integration is far better than first order: at 10 cells per diameter
  // the sphere's inertia is already within 0.5%.
  const auto g = grainlab::morphology::make_sphere(1.0, cells(10, 20));
  const double v = 4.0 / 3.0 * kPi;
  EXPECT_LT(rel(g.volume, v), 0.005);
  EXPECT_LT(rel(g.principal_inertia[2], 0.4 * v), 0.005);
}

TEST(MorphologyMassProperties, rejects_a_body_touching_the_grid_boundary) {
  GridGeometry grid;
  grid.spacing = 0.1;
  grid.dims = {10, 10, 10};
  std::vector<float> phi(grid.size());
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i)
        phi[grid.index(i, j, k)] = float(grainlab::morphology::sphere_sdf(grid.point(i, j, k), 0.5));
  try {
    grainlab::morphology::compute_mass_properties(grid, phi, "label 5");
    FAIL() << "the sphere at the grid corner must be rejected";
  } catch (const grainlab::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("label 5"), std::string::npos) << m;
    EXPECT_NE(m.find("boundary"), std::string::npos) << m;
  }
  phi.resize(10);
  EXPECT_THROW(grainlab::morphology::compute_mass_properties(grid, phi, "label 5"), grainlab::Error);
}

}  // namespace
