/// \file tstDemCollision.hpp
/// \brief Head-on binary collisions of level-set spheres and ellipsoids: measured
///        coefficient of restitution and contact duration against the linear
///        spring-dashpot solution.
///
/// How the reference is obtained. With per-node Hookean springs (Kawamoto et al. 2016)
/// the pair stiffness is k_n times the number of penetrating nodes. Each collision is
/// set up so that exactly one node takes part: the node grain is oriented (sphere) or
/// given its exact axis tip as a node (ellipsoid) so that a node sits on the line of
/// centres, and the impact speed keeps the peak overlap below half of the overlap at
/// which the next node would engage (checked from the actual node set against the
/// other grain's level set). The engine must then behave as a linear spring k_n with
/// the dashpot derived from the requested restitution e, whose contact duration is
/// t_c = pi / (omega_0 sqrt(1 - zeta^2)), omega_0 = sqrt(k_n / m_eff), and whose
/// restitution is e. The test checks that only one node was ever in contact, so
/// neither number is an input echoed back: penetration from the level set, normal from
/// its gradient, the pair dashpot, the time integration and the force gather all enter.
#include <gtest/gtest.h>

#include <cmath>

#include "host/dem/DemEngine.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "support/DemTestSupport.hpp"

namespace {

using namespace grainlab;

struct CollisionOutcome {
  double restitution = 0;
  double duration = 0;
  double peak_overlap_estimate = 0;
  int max_nodes = 0;
  double dt = 0;
};

// Grains a (at the origin) and b (on +x, at `distance`) approach at relative speed v0.
CollisionOutcome collide(const morphology::LevelSetGrain& ga, const std::array<double, 4>& qa, const morphology::LevelSetGrain& gb,
                         const std::array<double, 4>& qb, double distance, double v0, const dem::DemMaterial& mat,
                         double dt_safety, bool symmetric) {
  dem::DemSetup s;
  s.materials = {mat};
  dem::DemGrain a, b;
  a.morphology = 0;
  a.orientation = qa;
  a.velocity = {0.5 * v0, 0, 0};
  b.morphology = 1;
  b.orientation = qb;
  b.position = {distance, 0, 0};
  b.velocity = {-0.5 * v0, 0, 0};
  s.grains = {a, b};
  s.config.dt_safety = dt_safety;
  s.config.symmetric_contacts = symmetric;
  dem::DemEngine<TEST_EXECSPACE> e({ga, gb}, s);
  CollisionOutcome out;
  out.dt = e.dt();
  int contact_steps = 0;
  bool started = false;
  for (int it = 0; it < 200000; ++it) {
    e.step();
    const int64_t n = e.contact_node_count();
    if (n > 0) {
      started = true;
      ++contact_steps;
      out.max_nodes = std::max<int>(out.max_nodes, static_cast<int>(n));
    } else if (started) {
      break;
    }
  }
  const auto h = e.grains_to_host();
  out.restitution = -(h.velocity[1][0] - h.velocity[0][0]) / (-v0);
  out.duration = contact_steps * e.dt();
  return out;
}

// Largest overlap (along the line of centres) before a second node of `ga` touches `gb`
// when both are posed as in collide() and just touching at the contact node.
double second_node_overlap(const morphology::LevelSetGrain& ga, const std::array<double, 4>& qa, const morphology::LevelSetGrain& gb,
                           double touch_distance, int contact_node) {
  const Quat q{qa[0], qa[1], qa[2], qa[3]};
  double gap = 1e300;
  for (size_t k = 0; k < ga.nodes.size(); ++k) {
    if (static_cast<int>(k) == contact_node) continue;
    const Vec3 p = rotate(q, Vec3{ga.nodes[k][0], ga.nodes[k][1], ga.nodes[k][2]});
    const double phi = test::grain_phi(gb, {p.x - touch_distance, p.y, p.z});
    gap = std::min(gap, phi);
  }
  return gap;
}

TEST(TEST_CATEGORY, dem_sphere_head_on_restitution_and_duration) {
  const double R = 1e-3, rho = 2650.0, kn = 1e4, e_req = 0.5;
  morphology::BuildOptions opt;
  opt.cells_per_diameter = 40;
  opt.nodes = 500;
  const morphology::LevelSetGrain sphere = morphology::make_sphere(R, opt);
  // Turn sphere a so that its node nearest to +x lies exactly on the line of centres.
  const int k0 = test::node_closest_to_direction(sphere, {1, 0, 0});
  const Vec3d& p0 = sphere.nodes[k0];
  const double r0 = std::sqrt(p0[0] * p0[0] + p0[1] * p0[1] + p0[2] * p0[2]);
  const auto qa = test::rotation_between({p0[0] / r0, p0[1] / r0, p0[2] / r0}, {1, 0, 0});
  const double touch = r0 + test::surface_point_along(sphere, {-1, 0, 0})[0] * -1.0;
  const double m = rho * sphere.volume, meff = 0.5 * m;
  const double v0 = 0.1;
  const double omega0 = std::sqrt(kn / meff);
  const double overlap_peak = v0 / omega0;  // undamped bound on the peak overlap
  const double second = second_node_overlap(sphere, qa, sphere, touch, k0);
  ASSERT_LT(overlap_peak, 0.5 * second) << "set-up error: a second node would engage";

  const auto mat = test::material(rho, kn, 0.8 * kn, 0.0, e_req);
  const CollisionOutcome c = collide(sphere, qa, sphere, {1, 0, 0, 0},
                                     touch + 20 * 0.005 * std::sqrt(m / kn) * v0, v0, mat, 0.005, false);
  EXPECT_EQ(c.max_nodes, 1);
  const double zeta = dem::damping_ratio_from_restitution(e_req);
  const double t_ref = M_PI / (omega0 * std::sqrt(1.0 - zeta * zeta));
  // Restitution: the pair dashpot is exact for a constant node count; Verlet with
  // half-step damping velocities is accurate to O(zeta omega dt) ~ 1e-3. Tolerance 1%.
  EXPECT_NEAR(c.restitution, e_req, 0.01 * e_req);
  // Duration: counted in whole steps (t_c / dt ~ 440, so +-1 step = 0.25%), level-set
  // gradient within ~0.2% of unit length. Tolerance 2%.
  EXPECT_NEAR(c.duration, t_ref, 0.02 * t_ref) << "dt=" << c.dt;
}

TEST(TEST_CATEGORY, dem_sphere_head_on_symmetric_mode_agrees) {
  // Validation mode: both grains supply nodes, each direction at half weight. With a
  // node of each sphere on the line of centres the pair is again one spring k_n
  // (two half springs), so restitution and duration must match the one-sided run.
  const double R = 1e-3, rho = 2650.0, kn = 1e4, e_req = 0.5;
  morphology::BuildOptions opt;
  opt.cells_per_diameter = 40;
  opt.nodes = 500;
  const morphology::LevelSetGrain sphere = morphology::make_sphere(R, opt);
  auto align = [&](const Vec3d& dir) {
    const Vec3d& p = sphere.nodes[test::node_closest_to_direction(sphere, dir)];
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return test::rotation_between({p[0] / r, p[1] / r, p[2] / r}, dir);
  };
  const auto qa = align({1, 0, 0}), qb = align({-1, 0, 0});
  const int ka = test::node_closest_to_direction(sphere, {1, 0, 0});
  const Vec3d& pa = sphere.nodes[ka];
  const double touch = 2.0 * std::sqrt(pa[0] * pa[0] + pa[1] * pa[1] + pa[2] * pa[2]);
  const double m = rho * sphere.volume, meff = 0.5 * m, v0 = 0.1;
  const double omega0 = std::sqrt(kn / meff);
  ASSERT_LT(v0 / omega0, 0.5 * second_node_overlap(sphere, qa, sphere, touch, ka));
  const auto mat = test::material(rho, kn, 0.8 * kn, 0.0, e_req);
  const double gap = 20 * 0.005 * std::sqrt(m / kn) * v0;
  const CollisionOutcome one = collide(sphere, qa, sphere, qb, touch + gap, v0, mat, 0.005, false);
  const CollisionOutcome sym = collide(sphere, qa, sphere, qb, touch + gap, v0, mat, 0.005, true);
  EXPECT_EQ(one.max_nodes, 1);
  EXPECT_EQ(sym.max_nodes, 2);
  // The two directions see slightly different interpolation errors (different grid
  // positions): agreement within 0.5% (restitution) and 1% (duration).
  EXPECT_NEAR(sym.restitution, one.restitution, 5e-3 * one.restitution);
  EXPECT_NEAR(sym.duration, one.duration, 1e-2 * one.duration);
  EXPECT_NEAR(sym.restitution, e_req, 0.01 * e_req);
}

TEST(TEST_CATEGORY, dem_ellipsoid_head_on_along_long_axis) {
  const double R = 1e-3, rho = 2650.0, kn = 1e4, e_req = 0.7;
  morphology::BuildOptions opt;
  opt.cells_per_diameter = 40;
  opt.nodes = 500;
  morphology::LevelSetGrain ell = morphology::make_ellipsoid(1.5 * R, 1.0 * R, 0.75 * R, opt);
  // Move the node nearest to the +x tip onto the tip of the level set's long axis.
  const int k0 = test::node_closest_to_direction(ell, {1, 0, 0});
  ell.nodes[k0] = test::surface_point_along(ell, {1, 0, 0});
  const double tip_plus = ell.nodes[k0][0];
  const double tip_minus = -test::surface_point_along(ell, {-1, 0, 0})[0];
  const double touch = tip_plus + tip_minus;
  const double m = rho * ell.volume, meff = 0.5 * m;
  const double v0 = 0.05;
  const double omega0 = std::sqrt(kn / meff);
  const double second = second_node_overlap(ell, {1, 0, 0, 0}, ell, touch, k0);
  ASSERT_LT(v0 / omega0, 0.5 * second) << "set-up error: a second node would engage";

  const auto mat = test::material(rho, kn, 0.8 * kn, 0.0, e_req);
  const CollisionOutcome c = collide(ell, {1, 0, 0, 0}, ell, {1, 0, 0, 0},
                                     touch + 20 * 0.005 * std::sqrt(m / kn) * v0, v0, mat, 0.005, false);
  EXPECT_EQ(c.max_nodes, 1);
  const double zeta = dem::damping_ratio_from_restitution(e_req);
  const double t_ref = M_PI / (omega0 * std::sqrt(1.0 - zeta * zeta));
  // Same error budget as for the spheres.
  EXPECT_NEAR(c.restitution, e_req, 0.01 * e_req);
  EXPECT_NEAR(c.duration, t_ref, 0.02 * t_ref) << "dt=" << c.dt;
}

}  // namespace
