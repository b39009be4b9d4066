/// \file host_LabInsertion.cpp
/// \brief Random sequential insertion (wall box and periodic cell) tests level sets where
///        bounding spheres overlap: elongated grains reach solid fractions their bounding
///        spheres cannot (an ellipsoid of aspect 1.5 failed at 0.14), without overlaps,
///        checked by an independent volumetric test; spheres keep the bounding-sphere rule.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "host/common/Error.hpp"
#include "host/lab/PeriodicLab.hpp"
#include "host/lab/Preparation.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "host/morphology/GrainOverlap.hpp"
#include "host/morphology/GridInterp.hpp"
#include "kernels/LevelSetInterp.hpp"
#include "kernels/Quaternion.hpp"

namespace {

using namespace grainlab;

constexpr double kR = 0.5e-3;

morphology::LevelSetGrain ellipsoid(double aspect) {
  morphology::BuildOptions o;
  o.cells_per_diameter = 20;
  o.nodes = 150;
  return morphology::make_ellipsoid(aspect * kR, kR, kR, o);
}

/// Deepest common depth of two placed grains: the largest min(-phi_a, -phi_b) over the
/// grid points of a inside a (phi_a < 0), phi_b trilinear in b's frame. Volumetric and
/// independent of the surface nodes that the insertion tests.
double common_depth(const morphology::LevelSetGrain& a, const std::array<double, 4>& qa,
                    const morphology::LevelSetGrain& b, const std::array<double, 4>& qb, const Vec3d& b_minus_a) {
  const LevelSetHeader hb = morphology::make_level_set_header(b.grid);
  const Quat ua{qa[0], qa[1], qa[2], qa[3]}, ub{qb[0], qb[1], qb[2], qb[3]};
  double deepest = -1.0;
  for (int k = 0; k < a.grid.dims[2]; ++k)
    for (int j = 0; j < a.grid.dims[1]; ++j)
      for (int i = 0; i < a.grid.dims[0]; ++i) {
        const double pa = a.phi[a.grid.index(i, j, k)];
        if (pa >= 0) continue;
        const Vec3d x = a.grid.point(i, j, k);
        const Vec3 w = rotate(ua, Vec3{x[0], x[1], x[2]}) - Vec3{b_minus_a[0], b_minus_a[1], b_minus_a[2]};
        const Vec3 p = rotate_inverse(ub, w);
        LevelSetSample s;
        if (!LevelSetInterp::probe(b.phi.data(), hb, p.x, p.y, p.z, 1e300, s)) continue;
        deepest = std::max(deepest, std::min(-pa, -s.value));
      }
  return deepest;
}

/// Largest common depth over all pairs of `s` (centre differences through `image`).
template <class Image>
double worst_common_depth(const dem::DemSetup& s, const std::vector<morphology::LevelSetGrain>& m, Image image) {
  double worst = -1.0;
  for (size_t i = 0; i < s.grains.size(); ++i)
    for (size_t j = 0; j < s.grains.size(); ++j) {
      if (i == j) continue;
      const auto& a = s.grains[i];
      const auto& b = s.grains[j];
      const Vec3d d = image(Vec3d{b.position[0] - a.position[0], b.position[1] - a.position[1],
                                  b.position[2] - a.position[2]});
      const double reach = m[a.morphology].bounding_radius + m[b.morphology].bounding_radius;
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] >= reach * reach) continue;
      worst = std::max(worst, common_depth(m[a.morphology], a.orientation, m[b.morphology], b.orientation, d));
    }
  return worst;
}

TEST(LabInsertion, overlap_test_sees_overlap_and_contact_free_neighbours) {
  const morphology::LevelSetGrain e = ellipsoid(1.5);
  const std::array<double, 4> id{1, 0, 0, 0};
  const double c = std::cos(M_PI / 4), sn = std::sin(M_PI / 4);
  const std::array<double, 4> turned{c, 0, 0, sn};  // long axis along y
  // Side by side along y, both long axes along x: 2.1 R apart (short semi-axes R): free,
  // although their bounding spheres (radius ~1.5 R) overlap.
  EXPECT_FALSE(morphology::level_sets_overlap(e, id, e, id, {0, 2.1 * kR, 0}));
  // 1.8 R apart: the surfaces cross (common depth ~0.1 R).
  EXPECT_TRUE(morphology::level_sets_overlap(e, id, e, id, {0, 1.8 * kR, 0}));
  // End to end along x: tips at 1.5 R, so 2.9 R apart overlap, 3.1 R do not.
  EXPECT_TRUE(morphology::level_sets_overlap(e, id, e, id, {2.9 * kR, 0, 0}));
  EXPECT_FALSE(morphology::level_sets_overlap(e, id, e, id, {3.1 * kR, 0, 0}));
  // A tip against a flank: the second grain turned, 2.4 R apart along x (1.5 R + R = 2.5 R).
  EXPECT_TRUE(morphology::level_sets_overlap(e, id, e, turned, {2.4 * kR, 0, 0}));
  EXPECT_FALSE(morphology::level_sets_overlap(e, id, e, turned, {2.6 * kR, 0, 0}));
  // The independent volumetric check agrees on the overlapping and the free placements.
  EXPECT_GT(common_depth(e, id, e, id, {0, 1.8 * kR, 0}), 0.05 * kR);
  EXPECT_LT(common_depth(e, id, e, id, {0, 2.1 * kR, 0}), 0.0);
}

TEST(LabInsertion, elongated_grains_fill_a_box_beyond_their_bounding_spheres) {
  lab::LabInputs in;
  in.morphologies = {ellipsoid(1.5)};
  in.seed = 7;
  lab::InsertStage st;
  st.grains = 64;
  st.solid_fraction = 0.25;  // bounding spheres alone: none of 5 seeds placed 64 from 0.14 on
  const dem::DemSetup s = lab::insertion_setup(in, st, "insert");
  ASSERT_EQ(s.grains.size(), 64u);
  // Every surface node inside the box of the six walls.
  const double side = s.walls[1].point[0];
  for (const dem::DemGrain& g : s.grains) {
    const Quat q{g.orientation[0], g.orientation[1], g.orientation[2], g.orientation[3]};
    for (const Vec3d& n : in.morphologies[0].nodes) {
      const Vec3 w = rotate(q, Vec3{n[0], n[1], n[2]});
      const double p[3] = {g.position[0] + w.x, g.position[1] + w.y, g.position[2] + w.z};
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(p[a], 0.0);
        EXPECT_LE(p[a], side);
      }
    }
  }
  // No two grains share a point deeper than one grid spacing inside both: the node test
  // (LS-DEM's contact criterion) cannot see a sliver thinner than the node spacing, whose
  // depth (~(node spacing)^2 / 8 R, about 0.01 R here) is below h = 0.1 R.
  const double h = in.morphologies[0].grid.spacing;
  EXPECT_LT(worst_common_depth(s, in.morphologies, [](const Vec3d& d) { return d; }), h);
  // At least one pair sits closer than its bounding spheres allow, else this tests nothing.
  int close = 0;
  const double r = in.morphologies[0].bounding_radius;
  for (size_t i = 0; i < s.grains.size(); ++i)
    for (size_t j = i + 1; j < s.grains.size(); ++j) {
      double d2 = 0;
      for (int a = 0; a < 3; ++a) d2 += std::pow(s.grains[i].position[a] - s.grains[j].position[a], 2);
      close += d2 < 4 * r * r;
    }
  EXPECT_GT(close, 0);
}

TEST(LabInsertion, elongated_grains_fill_a_periodic_cell) {
  const std::vector<morphology::LevelSetGrain> m = {ellipsoid(1.5), ellipsoid(2.0)};
  lab::PeriodicSpecimenOptions o;
  o.grains = 64;
  o.solid_fraction = 0.3;
  o.seed = 3;
  const dem::DemSetup s = lab::periodic_random_setup(m, o);
  ASSERT_EQ(s.grains.size(), 64u);
  const double side = s.specimens[0].cell[0];
  const auto image = [side](const Vec3d& d) {
    Vec3d x = d;
    for (int a = 0; a < 3; ++a) x[a] -= side * std::round(d[a] / side);
    return x;
  };
  EXPECT_LT(worst_common_depth(s, m, image), m[0].grid.spacing);
}

TEST(LabInsertion, spheres_keep_the_bounding_sphere_rule) {
  morphology::BuildOptions o;
  o.cells_per_diameter = 20;
  o.nodes = 150;
  lab::LabInputs in;
  in.morphologies = {morphology::make_sphere(0.45e-3, o), morphology::make_sphere(0.55e-3, o)};
  ASSERT_TRUE(morphology::fills_bounding_sphere(in.morphologies[0]));
  ASSERT_FALSE(morphology::fills_bounding_sphere(ellipsoid(1.5)));
  lab::InsertStage st;
  st.grains = 64;
  st.solid_fraction = 0.22;
  const dem::DemSetup s = lab::insertion_setup(in, st, "insert");
  ASSERT_EQ(s.grains.size(), 64u);
  for (size_t i = 0; i < s.grains.size(); ++i)
    for (size_t j = i + 1; j < s.grains.size(); ++j) {
      double d2 = 0;
      for (int a = 0; a < 3; ++a) d2 += std::pow(s.grains[i].position[a] - s.grains[j].position[a], 2);
      const double reach = in.morphologies[s.grains[i].morphology].bounding_radius +
                           in.morphologies[s.grains[j].morphology].bounding_radius;
      EXPECT_GE(d2, reach * reach) << "grains " << i << " and " << j;
    }
}

}  // namespace
