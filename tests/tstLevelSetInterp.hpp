/// \file tstLevelSetInterp.hpp
/// \brief kernels/LevelSetInterp.hpp run in Kokkos kernels against analytic signed
///        distances: values, gradient directions at surface nodes and in the band,
///        early exits, the concatenated-array offset, both gradient schemes.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "host/morphology/GrainBuilder.hpp"
#include "host/morphology/GridInterp.hpp"
#include "host/morphology/Random.hpp"
#include "host/morphology/ShapeSdf.hpp"
#include "kernels/LevelSetInterp.hpp"

namespace {

using grainlab::LevelSetGradient;
using grainlab::morphology::LevelSetGrain;
using grainlab::LevelSetHeader;
using grainlab::LevelSetInterp;
using grainlab::LevelSetSample;
using grainlab::Vec3d;

constexpr double kPi = 3.14159265358979323846;
constexpr int kPadding = 1000;  // values of another "morphology" stored before this grid

struct Probed {
  std::vector<int> hit;
  std::vector<std::array<double, 4>> sample;  // value, grad x, y, z
};

/// Probe `points` (grain body frame) on the device; the grid is stored after kPadding
/// unrelated values so that the header offset is exercised.
template <LevelSetGradient Scheme>
Probed probe_on_device(const LevelSetGrain& g, const std::vector<Vec3d>& points, double threshold) {
  using exec = TEST_EXECSPACE;
  using mem = TEST_MEMSPACE;
  const int n = static_cast<int>(points.size());
  Kokkos::View<float*, mem> phi("phi", kPadding + g.phi.size());
  Kokkos::View<double* [3], mem> x("x", n);
  Kokkos::View<double* [4], mem> out("out", n);
  Kokkos::View<int*, mem> hit("hit", n);
  {
    auto h_phi = Kokkos::create_mirror_view(phi);
    for (int i = 0; i < kPadding; ++i) h_phi(i) = -1e6f;  // would poison any wrong offset
    for (size_t i = 0; i < g.phi.size(); ++i) h_phi(kPadding + i) = g.phi[i];
    Kokkos::deep_copy(phi, h_phi);
    auto h_x = Kokkos::create_mirror_view(x);
    for (int i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) h_x(i, a) = points[i][a];
    Kokkos::deep_copy(x, h_x);
  }
  const LevelSetHeader header = grainlab::morphology::make_level_set_header(g.grid, kPadding);
  Kokkos::parallel_for(
      "grainlab::test::level_set_probe", Kokkos::RangePolicy<exec>(0, n), KOKKOS_LAMBDA(const int i) {
        LevelSetSample s;
        s.value = 12345.0;
        s.grad[0] = s.grad[1] = s.grad[2] = 12345.0;
        const bool ok = LevelSetInterp::probe<Scheme>(phi, header, x(i, 0), x(i, 1), x(i, 2), threshold, s);
        hit(i) = ok ? 1 : 0;
        out(i, 0) = s.value;
        out(i, 1) = s.grad[0];
        out(i, 2) = s.grad[1];
        out(i, 3) = s.grad[2];
      });
  auto h_out = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
  auto h_hit = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), hit);
  Probed r;
  r.hit.resize(n);
  r.sample.resize(n);
  for (int i = 0; i < n; ++i) {
    r.hit[i] = h_hit(i);
    for (int c = 0; c < 4; ++c) r.sample[i][c] = h_out(i, c);
  }
  return r;
}

double angle_degrees(const std::array<double, 4>& s, const Vec3d& normal) {
  const double g = std::sqrt(s[1] * s[1] + s[2] * s[2] + s[3] * s[3]);
  const double n = std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
  const double c = (s[1] * normal[0] + s[2] * normal[1] + s[3] * normal[2]) / (g * n);
  return std::acos(std::min(1.0, c)) * 180.0 / kPi;
}

grainlab::morphology::BuildOptions forty_cells(int nodes) {
  grainlab::morphology::BuildOptions o;
  o.cells_per_diameter = 40;
  o.nodes = nodes;
  return o;
}

TEST(TEST_CATEGORY, level_set_sphere_nodes_value_and_normal) {
  const double radius = 0.5e-3;
  const LevelSetGrain g = grainlab::morphology::make_sphere(radius, forty_cells(1000));
  const double h = g.grid.spacing;
  // Contact-style threshold: a surface point's nearest corner is within sqrt(3)/2 h, so
  // threshold h never rejects it.
  const Probed p = probe_on_device<LevelSetGradient::Smooth>(g, g.nodes, h);
  double worst_angle = 0, worst_value = 0;
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    ASSERT_EQ(p.hit[i], 1) << "node " << i;
    worst_angle = std::max(worst_angle, angle_degrees(p.sample[i], g.nodes[i]));
    worst_value = std::max(worst_value, std::fabs(p.sample[i][0] - grainlab::morphology::sphere_sdf(g.nodes[i], radius)));
  }
  // Acceptance: within 1 degree of the analytic normal at 40 cells per diameter
  // (the second-order gradient gives ~0.03 degree here).
  EXPECT_LT(worst_angle, 1.0);
  // The default (trilinear-derivative) scheme is first order: its error is bounded by
  // sqrt(2) h / (2 R) radians (two tangential components, each off by up to h / (2R)).
  const Probed t = probe_on_device<LevelSetGradient::Trilinear>(g, g.nodes, h);
  double trilinear_angle = 0;
  for (size_t i = 0; i < g.nodes.size(); ++i)
    trilinear_angle = std::max(trilinear_angle, angle_degrees(t.sample[i], g.nodes[i]));
  EXPECT_LT(trilinear_angle, std::sqrt(2.0) * h / (2 * radius) * 180 / kPi * 1.05);
  EXPECT_GT(trilinear_angle, worst_angle);
  // Trilinear interpolation error bound h^2/8 * |sum of second derivatives| = h^2/8 * 2/R
  // = h/80 at R = 20 h; plus float storage.
  EXPECT_LT(worst_value, h / 80.0 * 1.05 + 1e-6 * radius);
}

TEST(TEST_CATEGORY, level_set_ellipsoid_nodes_value_and_normal) {
  const double a = 1.5e-3, b = 1.0e-3, c = 0.75e-3;
  const LevelSetGrain g = grainlab::morphology::make_ellipsoid(a, b, c, forty_cells(1000));
  const double h = g.grid.spacing;
  // make_ellipsoid with a > b > c keeps the ellipsoid's own axes as the body frame; its
  // centroid offset is a round-off-level grid shift, so body points are tested directly.
  const Probed p = probe_on_device<LevelSetGradient::Smooth>(g, g.nodes, h);
  double worst_angle = 0, worst_value = 0;
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    ASSERT_EQ(p.hit[i], 1) << "node " << i;
    const Vec3d& x = g.nodes[i];
    const Vec3d normal{x[0] / (a * a), x[1] / (b * b), x[2] / (c * c)};
    worst_angle = std::max(worst_angle, angle_degrees(p.sample[i], normal));
    worst_value = std::max(worst_value, std::fabs(p.sample[i][0] - grainlab::morphology::ellipsoid_sdf(x, a, b, c)));
  }
  // Acceptance: 1 degree (no edges on an ellipsoid; smallest radius of curvature
  // c^2/a = 7.2 h here; measured ~0.3 degree).
  EXPECT_LT(worst_angle, 1.0);
  // h^2/8 * (a/c^2 + a/b^2) bounds the trilinear value error at the sharpest point.
  EXPECT_LT(worst_value, h * h / 8 * (a / (c * c) + a / (b * b)) * 1.05 + 1e-6 * a);
}

TEST(TEST_CATEGORY, level_set_sphere_band_points) {
  const double radius = 0.5e-3;
  const LevelSetGrain g = grainlab::morphology::make_sphere(radius, forty_cells(200));
  const double h = g.grid.spacing;
  // Random points within one cell of the surface.
  grainlab::morphology::Rng rng(7);
  std::vector<Vec3d> pts;
  for (int i = 0; i < 2000; ++i) {
    Vec3d d{rng.normal(), rng.normal(), rng.normal()};
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double r = radius + (2 * rng.uniform() - 1) * h;
    pts.push_back({d[0] / n * r, d[1] / n * r, d[2] / n * r});
  }
  const Probed p = probe_on_device<LevelSetGradient::Smooth>(g, pts, 2 * h);
  for (size_t i = 0; i < pts.size(); ++i) {
    ASSERT_EQ(p.hit[i], 1) << "point " << i;
    // Bound h^2/8 * 2/r with r >= R - h = 19 h, plus float storage.
    EXPECT_NEAR(p.sample[i][0], grainlab::morphology::sphere_sdf(pts[i], radius), h / 76.0 + 1e-6 * radius)
        << "point " << i;
    EXPECT_LT(angle_degrees(p.sample[i], pts[i]), 1.0) << "point " << i;
  }
}

TEST(TEST_CATEGORY, level_set_early_exits_leave_sample_untouched) {
  const double radius = 0.5e-3;
  const LevelSetGrain g = grainlab::morphology::make_sphere(radius, forty_cells(100));
  const double h = g.grid.spacing;
  const Vec3d o = g.grid.origin;
  const Vec3d top{o[0] + h * (g.grid.dims[0] - 1), o[1] + h * (g.grid.dims[1] - 1),
                  o[2] + h * (g.grid.dims[2] - 1)};
  const std::vector<Vec3d> pts{
      {o[0] - 1e-3 * h, 0, 0},                           // just outside the box (below)
      {top[0], 0, 0},                                    // on the upper face: outside [0, dims-1)
      {0, 0, 10 * radius},                               // far outside
      {o[0] + 0.2 * h, o[1] + 0.2 * h, o[2] + 0.2 * h},  // grid corner: phi ~ 0.9 R > threshold
      {0, 0, 0},                                         // centre: phi = -R <= threshold
  };
  const Probed p = probe_on_device<LevelSetGradient::Smooth>(g, pts, 0.5 * h);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(p.hit[i], 0) << "point " << i;
    EXPECT_EQ(p.sample[i][0], 12345.0) << "point " << i;
    EXPECT_EQ(p.sample[i][1], 12345.0) << "point " << i;
  }
  EXPECT_EQ(p.hit[4], 1);
  // Deep inside, the stored value is the exact distance of the grid point (float).
  EXPECT_NEAR(p.sample[4][0], -radius, 1e-3 * h);
  // With an infinite threshold the grid corner is reported.
  const Probed q =
      probe_on_device<LevelSetGradient::Smooth>(g, {pts[3]}, std::numeric_limits<double>::infinity());
  EXPECT_EQ(q.hit[0], 1);
}

TEST(TEST_CATEGORY, level_set_trilinear_gradient_is_derivative_of_value) {
  const LevelSetGrain g = grainlab::morphology::make_ellipsoid(1.2e-3, 1.0e-3, 0.8e-3, forty_cells(100));
  const double h = g.grid.spacing, d = 1e-4 * h;
  grainlab::morphology::Rng rng(3);
  std::vector<Vec3d> base, pts;
  for (int i = 0; i < 200; ++i) {
    // Keep x +- d inside one cell so the trilinear polynomial is smooth there.
    Vec3d x;
    for (int a = 0; a < 3; ++a) {
      const double f = std::floor((0.9 * (2 * rng.uniform() - 1) * 1e-3 - g.grid.origin[a]) / h);
      x[a] = g.grid.origin[a] + h * (f + 0.01 + 0.98 * rng.uniform());
    }
    base.push_back(x);
  }
  for (const auto& x : base) {
    pts.push_back(x);
    for (int a = 0; a < 3; ++a) {
      Vec3d xp = x, xm = x;
      xp[a] += d;
      xm[a] -= d;
      pts.push_back(xp);
      pts.push_back(xm);
    }
  }
  const Probed p =
      probe_on_device<LevelSetGradient::Trilinear>(g, pts, std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < base.size(); ++i) {
    const auto& s = p.sample[7 * i];
    ASSERT_EQ(p.hit[7 * i], 1);
    for (int a = 0; a < 3; ++a) {
      const double fd = (p.sample[7 * i + 1 + 2 * a][0] - p.sample[7 * i + 2 + 2 * a][0]) / (2 * d);
      // Central differences are exact for a polynomial of degree 1 in each variable,
      // up to round-off of values ~1e-3 m over 2e-4 h.
      EXPECT_NEAR(s[1 + a], fd, 1e-7) << "point " << i << " axis " << a;
    }
  }
}

TEST(TEST_CATEGORY, level_set_smooth_gradient_is_continuous_across_cells) {
  const LevelSetGrain g = grainlab::morphology::make_sphere(0.5e-3, forty_cells(100));
  const double h = g.grid.spacing;
  std::vector<Vec3d> pts;
  // Pairs straddling the cell face x = origin + h * i, near the surface.
  for (int i = 0; i < 20; ++i) {
    const double xf = g.grid.origin[0] + h * (g.grid.dims[0] / 2 + i - 10);
    const double yz = std::sqrt(std::max(0.0, 0.25e-6 - xf * xf) / 2);
    pts.push_back({xf - 1e-9 * h, yz, yz});
    pts.push_back({xf + 1e-9 * h, yz, yz});
  }
  const Probed s = probe_on_device<LevelSetGradient::Smooth>(g, pts, std::numeric_limits<double>::infinity());
  const Probed t =
      probe_on_device<LevelSetGradient::Trilinear>(g, pts, std::numeric_limits<double>::infinity());
  double smooth_jump = 0, trilinear_jump = 0;
  for (size_t i = 0; i < pts.size(); i += 2)
    for (int a = 1; a < 4; ++a) {
      smooth_jump = std::max(smooth_jump, std::fabs(s.sample[i][a] - s.sample[i + 1][a]));
      trilinear_jump = std::max(trilinear_jump, std::fabs(t.sample[i][a] - t.sample[i + 1][a]));
    }
  // The blended corner gradients are C0: the jump is the 2e-9 h offset times the
  // gradient's variation (~1/h), i.e. ~1e-8.
  EXPECT_LT(smooth_jump, 1e-6);
  // The trilinear derivative jumps across faces by O(h / R) ~ 0.05; the test shows the
  // contrast is real.
  EXPECT_GT(trilinear_jump, 1e-3);
}

TEST(TEST_CATEGORY, level_set_smooth_falls_back_to_trilinear_at_grid_boundary) {
  const LevelSetGrain g = grainlab::morphology::make_sphere(0.5e-3, forty_cells(100));
  const double h = g.grid.spacing;
  const Vec3d o = g.grid.origin;
  // Cells touching the boundary layer (i = 0 or i = dims - 2) have no outer neighbour.
  const std::vector<Vec3d> pts{{o[0] + 0.3 * h, 0.1 * h, 0.2 * h},
                               {o[0] + h * (g.grid.dims[0] - 1.7), 0.1 * h, 0.2 * h}};
  const Probed s = probe_on_device<LevelSetGradient::Smooth>(g, pts, std::numeric_limits<double>::infinity());
  const Probed t =
      probe_on_device<LevelSetGradient::Trilinear>(g, pts, std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < pts.size(); ++i) {
    ASSERT_EQ(s.hit[i], 1);
    for (int a = 0; a < 4; ++a)
      EXPECT_EQ(s.sample[i][a], t.sample[i][a]) << "point " << i << " component " << a;
  }
}

}  // namespace
