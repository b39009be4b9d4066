/// \file tstDemEngine.hpp
/// \brief DEM engine machinery: the contact law in isolation, the broad phase against
///        brute force, history carry-over across rebuilds, bitwise reproducibility,
///        independence of the specimens of a batch, and work done by a moving wall.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "host/dem/DemEngine.hpp"
#include "host/dem/NodeClusters.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "host/morphology/GridInterp.hpp"
#include "kernels/BroadPhase.hpp"
#include "kernels/LevelSetCubic.hpp"
#include "kernels/TeamNodeCandidates.hpp"
#include "support/DemPackingSupport.hpp"
#include "support/DemTestSupport.hpp"

namespace {

using namespace grainlab;

TEST(TEST_CATEGORY, dem_contact_law_spring_cap_and_history_rotation) {
  const HookeanCoulomb::Params p{1.0e4, 8.0e3, 0.5, 0.0};
  const Vec3 n{0, 0, 1};
  // Sticking: trial force below the cap; history = v_t dt, force -k_t ds.
  Vec3 shear{0, 0, 0};
  auto r = HookeanCoulomb::node(p, 1e-5, n, n, Vec3{1e-3, 0, 0}, 1e-3, shear);
  EXPECT_DOUBLE_EQ(r.force.z, 0.1);
  EXPECT_DOUBLE_EQ(shear.x, 1e-6);
  EXPECT_DOUBLE_EQ(r.force.x, -8.0e-3);
  EXPECT_DOUBLE_EQ(r.friction_dissipation, 0.0);
  EXPECT_DOUBLE_EQ(r.elastic_energy, 0.5 * 1e4 * 1e-10 + 0.5 * 8e3 * 1e-12);
  // Sliding: trial |f_t| = 8e3 * 2e-5 = 0.16 > mu f_n = 0.05: capped, slip work mu f_n |slip|.
  shear = Vec3{0, 0, 0};
  r = HookeanCoulomb::node(p, 1e-5, n, n, Vec3{2e-2, 0, 0}, 1e-3, shear);
  EXPECT_NEAR(r.force.x, -0.05, 1e-15);
  EXPECT_NEAR(shear.x, 0.05 / 8e3, 1e-18);
  EXPECT_NEAR(r.friction_dissipation, 0.05 * (2e-5 - 0.05 / 8e3), 1e-18);
  // A turned normal: the history is projected into the new tangent plane with its
  // length kept (no spurious elastic energy from the rotation).
  shear = Vec3{3e-6, 0, 0};
  const double a = 0.1;
  const Vec3 n2{std::sin(a), 0, std::cos(a)};
  r = HookeanCoulomb::node(p, 1e-5, n2, n2, Vec3{0, 0, 0}, 1e-3, shear);
  EXPECT_NEAR(norm(shear), 3e-6, 1e-20);
  EXPECT_NEAR(dot(shear, n2), 0.0, 1e-20);
  // Frictionless material: no tangential force, history cleared.
  const HookeanCoulomb::Params q{1.0e4, 8.0e3, 0.0, 0.0};
  shear = Vec3{1e-6, 0, 0};
  r = HookeanCoulomb::node(q, 1e-5, n, n, Vec3{1.0, 0, 0}, 1e-3, shear);
  EXPECT_EQ(r.force.x, 0.0);
  EXPECT_EQ(norm(shear), 0.0);
  // Pair dashpot: critical damping of the pair's total stiffness.
  EXPECT_DOUBLE_EQ(HookeanCoulomb::pair_damping_factor(HookeanCoulomb::Params{1, 1, 0, 0.5}, 2.0, 8.0),
                   2.0 * 0.5 * std::sqrt(2.0 / 8.0));
  EXPECT_NEAR(dem::damping_ratio_from_restitution(std::exp(-M_PI * 0.3 / std::sqrt(1 - 0.09))), 0.3, 1e-12);
}

TEST(TEST_CATEGORY, dem_tricubic_level_set_interpolates_is_c1_and_accurate) {
  // Sphere of radius R sampled exactly on a grid with R / h = 10.
  const double R = 1e-3, h = 1e-4;
  morphology::LevelSetGrain g;
  g.grid.spacing = h;
  g.grid.dims = {31, 31, 31};
  g.grid.origin = {-15 * h, -15 * h, -15 * h};
  g.phi.resize(g.grid.size());
  for (int k = 0; k < 31; ++k)
    for (int j = 0; j < 31; ++j)
      for (int i = 0; i < 31; ++i) {
        const Vec3d p = g.grid.point(i, j, k);
        g.phi[g.grid.index(i, j, k)] =
            static_cast<float>(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - R);
      }
  const LevelSetHeader hd = morphology::make_level_set_header(g.grid);
  LevelSetSample s, a, b;
  // Interpolates: exact at grid points.
  ASSERT_TRUE(LevelSetCubic::sample(g.phi.data(), hd, 3 * h, -2 * h, 7 * h, s));
  EXPECT_DOUBLE_EQ(s.value, double(g.phi[g.grid.index(18, 13, 22)]));
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double max_angle = 0.0, max_gap = 0.0;
  for (int t = 0; t < 200; ++t) {
    // Points on the sphere surface: value ~ 0, gradient ~ radial unit vector.
    Vec3 d{u(rng), u(rng), u(rng)};
    d = (1.0 / norm(d)) * d;
    const Vec3 x = R * d;
    ASSERT_TRUE(LevelSetCubic::sample(g.phi.data(), hd, x.x, x.y, x.z, s));
    max_gap = std::max(max_gap, std::fabs(s.value));
    const Vec3 gr{s.grad[0], s.grad[1], s.grad[2]};
    max_angle = std::max(max_angle, std::acos(std::min(1.0, dot(gr, d) / norm(gr))));
    // Exact derivative of the interpolated value (central differences, 1e-9 m).
    for (int c = 0; c < 3; ++c) {
      double p[3] = {x.x, x.y, x.z}, q[3] = {x.x, x.y, x.z};
      p[c] += 1e-9;
      q[c] -= 1e-9;
      LevelSetCubic::sample(g.phi.data(), hd, p[0], p[1], p[2], a);
      LevelSetCubic::sample(g.phi.data(), hd, q[0], q[1], q[2], b);
      EXPECT_NEAR((a.value - b.value) / 2e-9, s.grad[c], 1e-5);
    }
  }
  // Third-order value (float grid values limit it to ~1e-9 m here), second-order normal:
  // errors far below the trilinear ones (h^2/(8R) = 1.25 um, h/(2R) = 0.05 rad).
  EXPECT_LT(max_gap, 0.2e-6);
  EXPECT_LT(max_angle, 0.01);
  // C1: value and gradient continuous across a cell face (x = 2h).
  LevelSetCubic::sample(g.phi.data(), hd, 2 * h - 1e-12, 0.37 * h, 8.6 * h, a);
  LevelSetCubic::sample(g.phi.data(), hd, 2 * h + 1e-12, 0.37 * h, 8.6 * h, b);
  EXPECT_NEAR(a.value, b.value, 1e-11);  // the value itself changes by ~grad x 2e-12
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.grad[c], b.grad[c], 1e-7);
}

TEST(TEST_CATEGORY, dem_broad_phase_matches_brute_force) {
  using Exec = TEST_EXECSPACE;
  using Mem = typename Exec::memory_space;
  // Three specimens occupying the same region (one of them empty), grains of three sizes.
  const int n0 = 300, n1 = 250;
  const std::vector<int> spec = {0, n0, n0, n0 + n1};
  const int n = n0 + n1;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Kokkos::View<double* [3], Kokkos::LayoutRight, Mem> pos("pos", n);
  Kokkos::View<double*, Mem> rad("rad", n), vol("vol", n);
  auto hp = Kokkos::create_mirror_view(pos);
  auto hr = Kokkos::create_mirror_view(rad);
  auto hv = Kokkos::create_mirror_view(vol);
  for (int g = 0; g < n; ++g) {
    for (int d = 0; d < 3; ++d) hp(g, d) = 10.0 * u(rng);
    hr(g) = 0.3 + 0.3 * (g % 3);
    hv(g) = hr(g) * hr(g) * hr(g);
  }
  Kokkos::deep_copy(pos, hp);
  Kokkos::deep_copy(rad, hr);
  Kokkos::deep_copy(vol, hv);
  const double skin = 0.05;
  Kokkos::View<int32_t*, Mem> morph("morph", n);
  Kokkos::deep_copy(morph, 0);
  const auto pl = BroadPhase<Exec>::build_pairs(pos, rad, vol, morph, 1, spec, skin);
  std::set<std::pair<int, int>> ref;
  for (int s = 0; s + 1 < static_cast<int>(spec.size()); ++s)
    for (int i = spec[s]; i < spec[s + 1]; ++i)
      for (int j = i + 1; j < spec[s + 1]; ++j) {
        double d2 = 0;
        for (int d = 0; d < 3; ++d) d2 += (hp(i, d) - hp(j, d)) * (hp(i, d) - hp(j, d));
        const double reach = hr(i) + hr(j) + skin;
        if (d2 < reach * reach) ref.insert({i, j});
      }
  ASSERT_EQ(pl.count, static_cast<int>(ref.size()));
  auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pl.first);
  auto sc = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pl.second);
  auto fl = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pl.nodes_from_second);
  auto row = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pl.row_offset);
  auto col = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pl.col_offset);
  auto colp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pl.col_pair);
  int k = 0;
  for (const auto& pr : ref) {  // std::set order = (first, second) order
    EXPECT_EQ(f(k), pr.first);
    EXPECT_EQ(sc(k), pr.second);
    EXPECT_EQ(fl(k), hv(pr.second) < hv(pr.first) ? 1 : 0);
    ++k;
  }
  for (int g = 0; g < n; ++g) {
    for (int p = row(g); p < row(g + 1); ++p) EXPECT_EQ(f(p), g);
    for (int c = col(g); c < col(g + 1); ++c) {
      EXPECT_EQ(sc(colp(c)), g);
      if (c > col(g)) {
        EXPECT_LT(colp(c - 1), colp(c));
      }
    }
  }
  EXPECT_EQ(row(n), pl.count);
  EXPECT_EQ(col(n), pl.count);
}

bool same_state(const dem::DemHostGrains& a, const dem::DemHostGrains& b, int first, int count, int b_first) {
  for (int g = 0; g < count; ++g)
    for (int d = 0; d < 3; ++d) {
      if (a.position[first + g][d] != b.position[b_first + g][d]) return false;
      if (a.velocity[first + g][d] != b.velocity[b_first + g][d]) return false;
      if (a.angular_velocity[first + g][d] != b.angular_velocity[b_first + g][d]) return false;
    }
  return true;
}

TEST(TEST_CATEGORY, dem_rebuilds_carry_history_exactly_and_runs_are_reproducible) {
  const morphology::LevelSetGrain ell = test::packing_ellipsoid();
  const dem::DemSetup s = test::dense_frictional_packing(11);
  dem::DemSetup tight = s;
  tight.config.skin = 1e-12;  // rebuild after every step in which anything moved
  dem::DemEngine<TEST_EXECSPACE> a({ell}, s), b({ell}, s), c({ell}, tight);
  for (int k = 0; k < 150; ++k) {
    a.step();
    b.step();
    c.step();
  }
  ASSERT_GT(c.rebuilds(), 100);
  const auto ha = a.grains_to_host(), hb = b.grains_to_host(), hc = c.grains_to_host();
  EXPECT_GT(a.energies()[0].friction, 0.0) << "the test needs sliding contacts";
  if (test::bitwise_backend<TEST_EXECSPACE>()) {
    // Bitwise: a repeated run (fixed thread count) and a run whose lists are rebuilt every
    // step (history carried over by merge, candidate sets differ only by pairs without
    // contact, whose zero contributions do not change any sum).
    EXPECT_TRUE(same_state(ha, hb, 0, a.n_grains(), 0));
    EXPECT_TRUE(same_state(ha, hc, 0, a.n_grains(), 0));
    const auto wa = a.wall_forces(), wc = c.wall_forces();
    for (size_t w = 0; w < wa.size(); ++w)
      for (int d = 0; d < 3; ++d) EXPECT_EQ(wa[w][d], wc[w][d]);
  } else {
    // Atomic force scatter: the three runs agree to rounding (test::expect_close_to_rounding).
    const dem::DemEngineState sa = a.save_state();
    test::expect_close_to_rounding(sa, b.save_state());
    test::expect_close_to_rounding(sa, c.save_state());
  }
}

TEST(TEST_CATEGORY, dem_specimens_of_a_batch_do_not_interact) {
  const morphology::LevelSetGrain ell = test::packing_ellipsoid();
  const dem::DemSetup one = test::dense_frictional_packing(11);
  // Batch: the same packing twice at the same place (specimen 1 with other velocities
  // and gravity), plus an empty specimen in between.
  dem::DemSetup batch = one;
  batch.specimens = {one.specimens[0], dem::DemSpecimen{}, dem::DemSpecimen{}};
  batch.specimens[2].gravity = {0, 0, 9.81};
  const dem::DemSetup other = test::dense_frictional_packing(12);
  for (dem::DemGrain g : other.grains) {
    g.specimen = 2;
    batch.grains.push_back(g);
  }
  for (dem::DemWall w : other.walls) {
    w.specimen = 2;
    batch.walls.push_back(w);
  }
  dem::DemEngine<TEST_EXECSPACE> e1({ell}, one), eb({ell}, batch);
  for (int k = 0; k < 150; ++k) {
    e1.step();
    eb.step();
  }
  const int n = e1.n_grains();
  const auto h1 = e1.grains_to_host(), hb = eb.grains_to_host();
  const auto r1 = e1.energies()[0];
  const auto rb = eb.energies();
  ASSERT_EQ(rb.size(), 3u);
  EXPECT_EQ(rb[1].kinetic(), 0.0);
  const auto w1 = e1.wall_forces(), wb = eb.wall_forces();
  if (test::bitwise_backend<TEST_EXECSPACE>()) {
    // Specimen 0 of the batch evolves bit for bit like the packing alone.
    EXPECT_TRUE(same_state(h1, hb, 0, n, 0));
    EXPECT_EQ(r1.kinetic(), rb[0].kinetic());
    EXPECT_EQ(r1.elastic, rb[0].elastic);
    for (size_t w = 0; w < w1.size(); ++w)
      for (int d = 0; d < 3; ++d) EXPECT_EQ(w1[w][d], wb[w][d]);
  } else {
    // Atomic force scatter (the order of the additions varies from run to run, so even two
    // runs of the packing alone differ by rounding on the CUDA backend): specimen 0 agrees to
    // rounding with the bounds of test::expect_close_to_rounding (1e-12 m, 1e-8 m/s, and
    // 1e-8 m/s over the 0.5 mm grain radius for the spin); energies and wall forces to
    // 1e-6 relative (the 1e-12 m position bound over contact overlaps of ~1e-6 m).
    double dx = 0, dv = 0, dw = 0;
    for (int g = 0; g < n; ++g)
      for (int d = 0; d < 3; ++d) {
        dx = std::max(dx, std::fabs(h1.position[g][d] - hb.position[g][d]));
        dv = std::max(dv, std::fabs(h1.velocity[g][d] - hb.velocity[g][d]));
        dw = std::max(dw, std::fabs(h1.angular_velocity[g][d] - hb.angular_velocity[g][d]));
      }
    EXPECT_LT(dx, 1e-12);
    EXPECT_LT(dv, 1e-8);
    EXPECT_LT(dw, 1e-8 / 0.5e-3);
    EXPECT_NEAR(r1.kinetic(), rb[0].kinetic(), 1e-6 * r1.kinetic());
    EXPECT_NEAR(r1.elastic, rb[0].elastic, 1e-6 * r1.elastic);
    double wmax = 0;
    for (const auto& f : w1)
      for (int d = 0; d < 3; ++d) wmax = std::max(wmax, std::fabs(f[d]));
    for (size_t w = 0; w < w1.size(); ++w)
      for (int d = 0; d < 3; ++d) EXPECT_NEAR(w1[w][d], wb[w][d], 1e-6 * wmax);
  }
  // Specimen 2 (upward gravity, other velocities) differs.
  EXPECT_FALSE(same_state(hb, hb, n, n, 0));
}

TEST(TEST_CATEGORY, dem_every_node_of_a_grain_with_many_clusters_is_tested) {
  // The contact kernels compact a grain's nodes in rounds of kCandidateClusters clusters
  // (kernels/TeamNodeCandidates.hpp). A 2000-node sphere has 128 clusters: four rounds per
  // grain-grain direction and per grain-wall pair. A second pair of 300-node spheres far
  // away needs one round; on devices a team takes several pairs at once
  // (ForceAccumulationTraits::pairs_per_team), so the two pairs, with their different
  // numbers of rounds, may share a team. The contacting nodes counted by the kernels
  // must equal a direct count over all nodes with the same level-set test
  // (contact_sample) and the same wall test, computed here in the same arithmetic: exact.
  morphology::BuildOptions many, few;
  many.cells_per_diameter = few.cells_per_diameter = 20;
  many.nodes = 2000;
  few.nodes = 300;
  const morphology::LevelSetGrain a = morphology::make_sphere(0.8e-3, many), b = morphology::make_sphere(1.0e-3, few),
                      c = morphology::make_sphere(0.9e-3, few);
  ASSERT_GT(dem::cluster_nodes(a.nodes, kMaxClusterNodes).center.size(), size_t(3 * kCandidateClusters));
  ASSERT_LE(dem::cluster_nodes(c.nodes, kMaxClusterNodes).center.size(), size_t(kCandidateClusters));
  dem::DemSetup s;
  s.materials = {test::material(2650.0, 1.0e4, 0.8e4, 0.0, 0.5)};
  // Pair A-B: A (a) supplies the nodes, the smaller grain. Pair C-D: C (c) in D (b).
  const Vec3 xa{1.7e-3, 0.1e-3, -0.05e-3}, xb{0.0, 0.0, 0.0}, xd{-5.0e-3, 0.0, 0.0},
      xc{-5.0e-3 + 1.82e-3, 0.05e-3, 0.02e-3};
  auto grain = [](int morphology, const Vec3& x) {
    dem::DemGrain g;
    g.morphology = morphology;
    g.position = {x.x, x.y, x.z};
    return g;
  };
  s.grains = {grain(1, xb), grain(0, xa), grain(1, xd), grain(2, xc)};
  dem::DemWall w;
  w.normal = {-1, 0, 0};
  w.point = {xa.x + 0.8e-3 - 0.06e-3, 0, 0};
  s.walls = {w};
  dem::DemEngine<TEST_EXECSPACE> e({a, b, c}, s);
  e.rebuild();

  // Direct count: the node grain's nodes in the other's level set, and A's nodes below the
  // wall's plane; identity orientations, so y = p + (x_node_grain - x_other) exactly.
  const LevelSetHeader hb = morphology::make_level_set_header(b.grid);
  const Kokkos::View<const float*, Kokkos::HostSpace, Kokkos::MemoryUnmanaged> phi_b(b.phi.data(),
                                                                                     b.phi.size());
  auto nodes_inside_b = [&](const morphology::LevelSetGrain& g, const Vec3& offset) {
    int64_t n = 0;
    for (const Vec3d& q : g.nodes) {
      const Vec3 pk{static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2])};
      LevelSetSample smp;
      if (contact_sample<ContactInterpolation::Cubic>(phi_b, hb, pk + offset, smp)) ++n;
    }
    return n;
  };
  const int64_t a_in_b = nodes_inside_b(a, xa - xb), c_in_d = nodes_inside_b(c, xc - xd);
  const Vec3 wn{w.normal[0], w.normal[1], w.normal[2]}, wp{w.point[0], w.point[1], w.point[2]};
  const double dist = dot(xa - wp, wn);
  int64_t below_wall = 0;
  for (const Vec3d& q : a.nodes) {
    const Vec3 pk{static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2])};
    if (dist + dot(wn, pk) < 0.0) ++below_wall;
  }
  ASSERT_GT(a_in_b, 20) << "set-up error: spheres A and B should overlap over many nodes";
  ASSERT_GT(c_in_d, 5) << "set-up error: spheres C and D should overlap over several nodes";
  ASSERT_GT(below_wall, 20) << "set-up error: the wall should cut sphere A over many nodes";
  EXPECT_EQ(e.contact_node_count(), a_in_b + c_in_d + below_wall);
}

TEST(TEST_CATEGORY, dem_moving_wall_does_work_and_reflects_a_sphere) {
  // A wall moving at V hits a resting sphere head-on (frictionless, e = 1): in the wall
  // frame the sphere bounces elastically, so it leaves at 2V, and the wall did work
  // 1/2 m (2V)^2 on it.
  morphology::BuildOptions opt;
  opt.cells_per_diameter = 20;
  opt.nodes = 300;
  const morphology::LevelSetGrain sph = morphology::make_sphere(1.0e-3, opt);
  dem::DemSetup s;
  s.materials = {test::material(2650.0, 1.0e4, 0.8e4, 0.0, 1.0)};
  dem::DemGrain g;
  // Put the node nearest to -x exactly on the line of motion.
  const int k0 = test::node_closest_to_direction(sph, {-1, 0, 0});
  const Vec3d& p0 = sph.nodes[k0];
  const double r0 = std::sqrt(p0[0] * p0[0] + p0[1] * p0[1] + p0[2] * p0[2]);
  g.orientation = test::rotation_between({p0[0] / r0, p0[1] / r0, p0[2] / r0}, {-1, 0, 0});
  s.grains = {g};
  const double V = 0.05;
  dem::DemWall w;
  w.normal = {1, 0, 0};
  w.point = {-r0 - 2e-6, 0, 0};
  w.velocity = {V, 0, 0};
  s.walls = {w};
  s.config.dt_safety = 0.005;
  dem::DemEngine<TEST_EXECSPACE> e({sph}, s);
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    e.step();
    const bool c = e.contact_node_count() > 0;
    if (c) touched = true;
    if (touched && !c) break;
  }
  ASSERT_TRUE(touched);
  const auto h = e.grains_to_host();
  const auto r = e.energies()[0];
  const double m = 2650.0 * sph.volume;
  // Verlet over a ~400-step contact: 1e-3.
  EXPECT_NEAR(h.velocity[0][0], 2 * V, 1e-3 * 2 * V);
  EXPECT_NEAR(r.work_boundary, 0.5 * m * 4 * V * V, 2e-3 * 0.5 * m * 4 * V * V);
  EXPECT_LT(r.relative_residual, 2e-3);
}

}  // namespace
