/// \file host_DemLatticePacking.cpp
/// \brief Cubic-lattice initial states (host/dem/LatticePacking): no initial overlaps
///        (checked over all pairs, independently of the implementation's neighbour
///        scan), the box, materials and loads, reproducibility, and refused options.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "host/common/Error.hpp"
#include "host/dem/DemSetup.hpp"
#include "host/dem/LatticePacking.hpp"
#include "host/morphology/GrainBuilder.hpp"

namespace {

using grainlab::dem::LatticePackingOptions;

// Two spheres (radii 0.5 mm and 0.3 mm) on coarse grids: the packing only needs volumes
// and bounding radii.
const std::vector<grainlab::morphology::LevelSetGrain>& spheres() {
  static const std::vector<grainlab::morphology::LevelSetGrain> m = [] {
    grainlab::morphology::BuildOptions b;
    b.cells_per_diameter = 8;
    b.nodes = 20;
    return std::vector<grainlab::morphology::LevelSetGrain>{grainlab::morphology::make_sphere(0.5e-3, b),
                                                grainlab::morphology::make_sphere(0.3e-3, b)};
  }();
  return m;
}

double distance(const grainlab::Vec3d& a, const grainlab::Vec3d& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

TEST(DemLatticePacking, densest_default_has_no_overlaps_and_a_closed_box) {
  const auto& m = spheres();
  LatticePackingOptions o;
  o.grains = 20;  // 3x3 in-plane, 3 layers, the last one partial
  o.seed = 5;
  o.global_damping = 30.0;
  o.gravity = {0, 0, -3.0};
  const grainlab::dem::DemSetup s = grainlab::dem::lattice_packing_setup(m, o);
  ASSERT_EQ(s.grains.size(), 20u);
  grainlab::dem::validate_dem_setup(s, m);
  const double rmax = std::max(m[0].bounding_radius, m[1].bounding_radius);
  const grainlab::dem::LatticeGeometry g = grainlab::dem::lattice_geometry(m, o);
  EXPECT_EQ(g.side, 3);
  EXPECT_EQ(g.layers, 3);
  // fraction 0: the densest lattice without overlaps, bounding spheres 0.1 % apart.
  EXPECT_NEAR(g.spacing, 2.0 * rmax * 1.001, 1e-15);
  // All pairs, not just lattice neighbours: bounding spheres apart (exact inequality).
  for (size_t i = 0; i < s.grains.size(); ++i)
    for (size_t j = i + 1; j < s.grains.size(); ++j)
      EXPECT_GE(distance(s.grains[i].position, s.grains[j].position),
                m[s.grains[i].morphology].bounding_radius + m[s.grains[j].morphology].bounding_radius)
          << "grains " << i << ", " << j;
  // Six walls, normals inward (+-x, +-y, +-z), each grain's bounding sphere inside all.
  ASSERT_EQ(s.walls.size(), 6u);
  for (size_t w = 0; w < 6; ++w) {
    double n2 = 0;
    for (int c = 0; c < 3; ++c) n2 += s.walls[w].normal[c] * s.walls[w].normal[c];
    EXPECT_EQ(n2, 1.0);
    EXPECT_EQ(s.walls[w].normal[w / 2], w % 2 ? -1.0 : 1.0);
    for (size_t k = 0; k < s.grains.size(); ++k) {
      double d = 0;
      for (int c = 0; c < 3; ++c) d += (s.grains[k].position[c] - s.walls[w].point[c]) * s.walls[w].normal[c];
      EXPECT_GE(d, m[s.grains[k].morphology].bounding_radius) << "grain " << k << ", wall " << w;
    }
  }
  // Unit quaternions (normalised to round-off: 1e-15), loads and Table 3.1 materials.
  for (const auto& gr : s.grains) {
    const auto& q = gr.orientation;
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-15);
  }
  EXPECT_EQ(s.specimens[0].gravity[2], -3.0);
  EXPECT_EQ(s.specimens[0].global_damping, 30.0);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].kn, 3.0e4);
  EXPECT_EQ(s.materials[0].kt, 2.7e4);
  EXPECT_EQ(s.materials[0].mu, 0.4);
  EXPECT_EQ(s.materials[0].restitution, 0.6);
  // Both morphologies drawn among 20 grains (probability of missing one: 2 * 2^-20).
  int small = 0;
  for (const auto& gr : s.grains) small += gr.morphology;
  EXPECT_GT(small, 0);
  EXPECT_LT(small, 20);
}

TEST(DemLatticePacking, fraction_sets_the_spacing_and_seed_reproduces) {
  const auto& m = spheres();
  LatticePackingOptions o;
  o.grains = 8;
  o.fraction = 0.05;
  o.walls = false;
  o.morphology_choice = grainlab::dem::LatticeMorphologyChoice::Cyclic;
  const grainlab::dem::DemSetup a = grainlab::dem::lattice_packing_setup(m, o),
                           b = grainlab::dem::lattice_packing_setup(m, o);
  const double v_mean = 0.5 * m[0].volume + 0.5 * m[1].volume;
  // Spacing^3 = mean volume / fraction (cbrt round-off: 1e-12 relative).
  EXPECT_NEAR(grainlab::dem::lattice_geometry(m, o).spacing, std::cbrt(v_mean / 0.05),
              1e-12 * std::cbrt(v_mean / 0.05));
  EXPECT_TRUE(a.walls.empty());
  o.grains = 27;  // a full cube, whatever the rounding of cbrt(27)
  EXPECT_EQ(grainlab::dem::lattice_geometry(m, o).side, 3);
  EXPECT_EQ(grainlab::dem::lattice_geometry(m, o).layers, 3);
  o.grains = 28;
  EXPECT_EQ(grainlab::dem::lattice_geometry(m, o).side, 4);
  o.grains = 8;
  for (size_t k = 0; k < a.grains.size(); ++k) {
    EXPECT_EQ(a.grains[k].morphology, int(k % 2));
    EXPECT_EQ(a.grains[k].orientation, b.grains[k].orientation);  // bit for bit
    EXPECT_EQ(a.grains[k].position, b.grains[k].position);
  }
  o.seed = 2;
  const grainlab::dem::DemSetup c = grainlab::dem::lattice_packing_setup(m, o);
  EXPECT_NE(a.grains[0].orientation, c.grains[0].orientation);
}

TEST(DemLatticePacking, refuses_overlapping_or_empty_input_with_named_option) {
  const auto& m = spheres();
  LatticePackingOptions o;
  o.grains = 8;
  o.fraction = 0.6;  // spheres: at most (pi/6) (V_mean / V_max-sphere) < 0.52 without overlap
  auto message = [&](const std::vector<grainlab::morphology::LevelSetGrain>& lib) {
    try {
      grainlab::dem::lattice_packing_setup(lib, o);
    } catch (const grainlab::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(m).find("--fraction 0.6 is too dense"), std::string::npos) << message(m);
  o.allow_overlap = true;  // a compressed start (the benchmark relaxes it)
  EXPECT_EQ(message(m), "no error");
  o.allow_overlap = false;
  o.fraction = 0;
  o.grains = 0;
  EXPECT_NE(message(m).find("--grains must be >= 1"), std::string::npos) << message(m);
  o.grains = 1;
  EXPECT_NE(message({}).find("library is empty"), std::string::npos) << message({});
}

}  // namespace
