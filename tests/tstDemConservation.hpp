/// \file tstDemConservation.hpp
/// \brief Conservation checks: energy of an undamped frictionless packing, kinetic
///        energy and angular momentum of a torque-free asymmetric grain, and static
///        equilibrium (wall reactions = weight) of a column settled in a box.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "host/dem/DemEngine.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "support/DemTestSupport.hpp"

namespace {

using namespace grainlab;

// Six walls of the box [lo, hi] (normals pointing inwards), frictionless material 0.
void add_box(dem::DemSetup& s, const Vec3d& lo, const Vec3d& hi, int material) {
  for (int d = 0; d < 3; ++d) {
    dem::DemWall a, b;
    a.material = b.material = material;
    a.point = lo;
    b.point = hi;
    a.normal = {0, 0, 0};
    b.normal = {0, 0, 0};
    a.normal[d] = 1.0;
    b.normal[d] = -1.0;
    s.walls.push_back(a);
    s.walls.push_back(b);
  }
}

TEST(TEST_CATEGORY, dem_energy_conserved_without_damping_or_friction) {
  // Dense packing: 3 x 3 x 2 ellipsoids (semi-axes 1.2, 1.0, 0.8 mm) on the lattice
  // where face neighbours overlap by ~5 um, each turned by a random ~3 degree rotation,
  // in a box of six frictionless walls that also overlap the outer grains; random
  // velocities (0.1 m/s) and spins (100 rad/s) make the contacts open and close.
  morphology::BuildOptions opt;
  opt.cells_per_diameter = 20;
  opt.nodes = 200;
  const Vec3d semi{1.2e-3, 1.0e-3, 0.8e-3};
  const std::vector<morphology::LevelSetGrain> morph = {morphology::make_ellipsoid(semi[0], semi[1], semi[2], opt)};
  dem::DemSetup s;
  s.materials = {test::material(2650.0, 1.0e4, 0.8e4, 0.0, 1.0)};
  const double overlap = 5e-6;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n[3] = {3, 3, 2};
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        dem::DemGrain g;
        const int idx[3] = {i, j, k};
        for (int d = 0; d < 3; ++d) g.position[d] = idx[d] * (2.0 * semi[d] - overlap);
        Vec3d ax{u(rng), u(rng), u(rng)};
        const double an = std::sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
        g.orientation = test::axis_angle({ax[0] / an, ax[1] / an, ax[2] / an}, 3.0 * M_PI / 180.0 * u(rng));
        g.velocity = {0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)};
        g.angular_velocity = {100 * u(rng), 100 * u(rng), 100 * u(rng)};
        s.grains.push_back(g);
      }
  Vec3d lo, hi;
  for (int d = 0; d < 3; ++d) {
    lo[d] = -semi[d] + 0.5 * overlap;
    hi[d] = (n[d] - 1) * (2.0 * semi[d] - overlap) + semi[d] - 0.5 * overlap;
  }
  add_box(s, lo, hi, 0);
  // Verlet's energy error per contact event is ~(omega dt)^2 x its energy, plus O(dt)
  // where a node crosses a cell face (the trilinear gradient jumps there): dt_safety
  // 0.005 (omega dt ~ 0.015 for a two-node contact) keeps the sum below 1e-5 of the
  // total; with 0.01 single events of ~1e-4 occur.
  s.config.dt_safety = 0.005;
  dem::DemEngine<TEST_EXECSPACE> e(morph, s);
  const double e0 = e.energies()[0].balance();
  ASSERT_GE(e.contact_node_count(), 9) << "set-up error: the packing should start in contact";
  double worst = 0.0;
  int64_t contacts = 0;
  for (int block = 0; block < 100; ++block) {
    e.run(100);
    worst = std::max(worst, std::fabs(e.energies()[0].residual) / e0);
    contacts += e.contact_node_count();
  }
  const auto r = e.energies()[0];
  EXPECT_GT(contacts, 100 * 9) << "the packing should stay in contact";
  EXPECT_EQ(r.friction, 0.0);
  EXPECT_EQ(r.contact_damping, 0.0);
  // Conservative per-node potential (force = exact gradient of k delta^2 / 2 of the
  // trilinear level set) and a symplectic integrator. Required: below 1e-4 of the
  // total energy over 10^4 steps, at the end and all along.
  EXPECT_LT(std::fabs(r.residual) / e0, 1e-4) << "worst along the run " << worst;
  EXPECT_LT(worst, 1e-4);
}

TEST(TEST_CATEGORY, dem_torque_free_asymmetric_grain_conserves_energy_and_momentum) {
  morphology::BuildOptions opt;
  opt.cells_per_diameter = 16;
  opt.nodes = 100;
  const morphology::LevelSetGrain ell = morphology::make_ellipsoid(1.5e-3, 1.0e-3, 0.6e-3, opt);
  dem::DemSetup s;
  s.materials = {test::material(2650.0, 1.0e4, 0.8e4, 0.4, 0.5)};
  dem::DemGrain g;
  g.orientation = test::axis_angle({0.6, 0.0, 0.8}, 0.3);
  // Spin mostly about the intermediate axis (unstable: the grain tumbles).
  const Vec3 wb{2.0, 100.0, 3.0};
  const Vec3 w = rotate(Quat{g.orientation[0], g.orientation[1], g.orientation[2], g.orientation[3]}, wb);
  g.angular_velocity = {w.x, w.y, w.z};
  s.grains = {g};
  s.config.dt = 1e-5;  // |omega| dt = 1e-3
  dem::DemEngine<TEST_EXECSPACE> e({ell}, s);
  auto momentum = [&](const dem::DemHostGrains& h) {
    const auto& q = h.orientation[0];
    const Quat qq{q[0], q[1], q[2], q[3]};
    const Vec3 wbody = rotate_inverse(
        qq, Vec3{h.angular_velocity[0][0], h.angular_velocity[0][1], h.angular_velocity[0][2]});
    const double rho = 2650.0;
    const Vec3 pi{rho * ell.principal_inertia[0] * wbody.x, rho * ell.principal_inertia[1] * wbody.y,
                  rho * ell.principal_inertia[2] * wbody.z};
    return rotate(qq, pi);
  };
  const Vec3 L0 = momentum(e.grains_to_host());
  const double K0 = e.energies()[0].kinetic_rotational;
  double min_share = 1.0;  // smallest share of the spin about the intermediate axis
  for (int chunk = 0; chunk < 100; ++chunk) {
    e.run(1000);
    const auto hc = e.grains_to_host();
    const Quat qc{hc.orientation[0][0], hc.orientation[0][1], hc.orientation[0][2], hc.orientation[0][3]};
    const Vec3 wc = rotate_inverse(
        qc, Vec3{hc.angular_velocity[0][0], hc.angular_velocity[0][1], hc.angular_velocity[0][2]});
    min_share = std::min(min_share, std::fabs(wc.y) / norm(wc));
  }
  const auto h = e.grains_to_host();
  const Vec3 L1 = momentum(h);
  const double K1 = e.energies()[0].kinetic_rotational;
  // NO_SQUISH: L conserved to round-off, kinetic energy error bounded O((omega dt)^2)
  // ~ 1e-6 x (inertia asymmetry). Required: 1e-6 relative after 10^5 steps.
  EXPECT_NEAR(norm(L1), norm(L0), 1e-6 * norm(L0));
  EXPECT_NEAR(K1, K0, 1e-6 * K0);
  // The vector too (not required, but NO_SQUISH gives it): 1e-9.
  EXPECT_LT(norm(L1 - L0), 1e-9 * norm(L0));
  // The grain really tumbled: the body-frame spin left the intermediate axis.
  EXPECT_LT(min_share, 0.5);
}

TEST(TEST_CATEGORY, dem_settled_column_wall_reactions_equal_weight) {
  // Five flat ellipsoids (semi-axes 1.2, 1.0, 0.6 mm), tilted by up to 5 degrees and
  // offset by up to 50 um, dropped from 0.15 mm gaps into a box 0.1 mm wider than
  // them (open top): they stack and touch the side walls.
  morphology::BuildOptions opt;
  opt.cells_per_diameter = 20;
  opt.nodes = 200;
  const std::vector<morphology::LevelSetGrain> morph = {morphology::make_ellipsoid(1.2e-3, 1.0e-3, 0.6e-3, opt)};
  dem::DemSetup s;
  s.materials = {test::material(2650.0, 1.0e3, 0.8e3, 0.5, 0.3)};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double weight = 0.0;
  for (int k = 0; k < 5; ++k) {
    dem::DemGrain g;
    g.position = {50e-6 * u(rng), 50e-6 * u(rng), 0.75e-3 + 1.35e-3 * k};
    Vec3d ax{u(rng), u(rng), u(rng)};
    const double an = std::sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
    g.orientation = test::axis_angle({ax[0] / an, ax[1] / an, ax[2] / an}, 5.0 * M_PI / 180.0 * u(rng));
    s.grains.push_back(g);
    weight += 2650.0 * morph[0].volume * 9.81;
  }
  add_box(s, {-1.3e-3, -1.1e-3, 0.0}, {1.3e-3, 1.1e-3, 30e-3}, 0);
  s.walls.pop_back();  // open top
  s.specimens[0].gravity = {0, 0, -9.81};
  // Background damping also removes the tangential-spring vibrations (there is no
  // tangential dashpot): gamma = 100/s.
  s.specimens[0].global_damping = 100.0;
  s.config.dt_safety = 0.05;
  dem::DemEngine<TEST_EXECSPACE> e(morph, s);
  // Landed by ~30 ms; wall reactions within 0.05% of the weight from ~110 ms on.
  e.run(static_cast<int64_t>(0.13 / e.dt()));
  const auto f = e.wall_forces();
  double fz = 0.0, fh = 0.0;
  for (const auto& w : f) {
    fz += w[2];
    fh += w[0] + w[1];
  }
  const auto r = e.energies()[0];
  // Settled: kinetic energy far below the potential energy released.
  EXPECT_LT(r.kinetic(), 1e-6 * std::fabs(r.work_body));
  // Momentum balance: the walls carry the weight (grains push down: fz = -weight).
  // At rest sum m a = 0 up to the residual motion; tolerance 0.5%.
  EXPECT_NEAR(-fz, weight, 5e-3 * weight);
  EXPECT_NEAR(fh, 0.0, 5e-3 * weight);
  // Energy balance (damped, frictional, gravity): residual a small fraction of the work.
  EXPECT_LT(r.relative_residual, 1e-2);
}

}  // namespace
