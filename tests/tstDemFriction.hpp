/// \file tstDemFriction.hpp
/// \brief A rectangular block on an inclined frictional wall: it sticks when
///        tan(theta) < mu and slides with a = g (sin(theta) - mu cos(theta)) otherwise.
#include <gtest/gtest.h>

#include <cmath>

#include "host/dem/DemEngine.hpp"
#include "support/DemTestSupport.hpp"

namespace {

using namespace grainlab;

struct InclineRun {
  double x1 = 0, x2 = 0, v1 = 0, v2 = 0, t1 = 0, t2 = 0;
  int rebuilds = 0;
};

// Block (half-extents 1.5 x 1 x 0.5 mm, its large face down) resting on a plane through
// the origin tilted by theta about y; gravity -z. Positions/velocities along the
// downhill tangent at t1 and t2.
InclineRun incline(double theta, double mu, double t1, double t2) {
  const double hx = 1.5e-3, hy = 1.0e-3, hz = 0.5e-3;
  const morphology::LevelSetGrain block = test::make_box_grain(hx, hy, hz, 1.0e-4, 2.5e-4);
  const Vec3d n{std::sin(theta), 0.0, std::cos(theta)};
  const Vec3d t{std::cos(theta), 0.0, -std::sin(theta)};
  dem::DemSetup s;
  s.materials = {test::material(2650.0, 1.0e3, 0.8e3, mu, 0.3)};
  dem::DemGrain g;
  g.position = {hz * n[0], hz * n[1], hz * n[2]};
  g.orientation = test::axis_angle({0, 1, 0}, theta);
  s.grains = {g};
  dem::DemWall w;
  w.normal = n;
  s.walls = {w};
  s.specimens[0].gravity = {0, 0, -9.81};
  // ~117 nodes of the bottom face carry the block: pair stiffness ~117 k_n, so the
  // safety factor on sqrt(m / k_n) must be ~0.1 / sqrt(117).
  s.config.dt_safety = 0.01;
  dem::DemEngine<TEST_EXECSPACE> e({block}, s);
  InclineRun r;
  auto along = [&](const Vec3d& v) { return v[0] * t[0] + v[1] * t[1] + v[2] * t[2]; };
  e.run(static_cast<int64_t>(std::ceil(t1 / e.dt())));
  auto h = e.grains_to_host();
  r.t1 = e.time();
  r.x1 = along(h.position[0]);
  r.v1 = along(h.velocity[0]);
  e.run(static_cast<int64_t>(std::ceil((t2 - t1) / e.dt())));
  h = e.grains_to_host();
  r.t2 = e.time();
  r.x2 = along(h.position[0]);
  r.v2 = along(h.velocity[0]);
  r.rebuilds = e.rebuilds();
  return r;
}

TEST(TEST_CATEGORY, dem_block_slides_with_coulomb_acceleration) {
  const double theta = 30.0 * M_PI / 180.0, mu = 0.3, g = 9.81;
  const InclineRun r = incline(theta, mu, 2e-3, 10e-3);
  const double a_ref = g * (std::sin(theta) - mu * std::cos(theta));
  const double a = (r.v2 - r.v1) / (r.t2 - r.t1);
  // Every bottom node slides at its Coulomb cap, so the friction is mu times the total
  // normal force; normal and rocking transients are damped (e = 0.3) within ~0.1 ms of
  // the 2 ms lead-in. Tolerance 1%.
  EXPECT_NEAR(a, a_ref, 0.01 * a_ref) << "rebuilds=" << r.rebuilds;
  EXPECT_GT(r.v1, 0.0);
}

TEST(TEST_CATEGORY, dem_block_sticks_below_friction_angle) {
  const double theta = 30.0 * M_PI / 180.0, mu = 0.8, g = 9.81;  // tan(theta) = 0.58 < 0.8
  const InclineRun r = incline(theta, mu, 2e-3, 10e-3);
  // Sticking: only elastic tangential deflection (~nm) and its oscillation remain. A
  // frictionless block would travel 0.5 g sin(theta) (t2 - t1)^2 = 157 um in the window;
  // a block that sticks must move less than 0.1% of that.
  const double free_travel = 0.5 * g * std::sin(theta) * (r.t2 - r.t1) * (r.t2 - r.t1);
  EXPECT_LT(std::fabs(r.x2 - r.x1), 1e-3 * free_travel);
  EXPECT_LT(std::fabs(r.v2), 1e-3 * g * std::sin(theta) * (r.t2 - r.t1));
}

}  // namespace
