/// \file tstDemPeriodic.hpp
/// \brief Periodic cell of the LS-DEM engine: a pair across the boundary equals the same
///        pair inside the cell (also under an imposed velocity gradient), a pair crossing
///        the boundary keeps its force and tangential history, simple shear of a simple
///        cubic lattice against the stiffness assembled from a two-grain test, energy
///        balance under an imposed velocity gradient, bitwise restart, refused setups.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "host/dem/DemCheckpoint.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/dem/PeriodicStress.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "support/DemPackingSupport.hpp"
#include "support/DemTestSupport.hpp"

namespace {

using namespace grainlab;

constexpr double kR = 1.0e-3;  // sphere radius [m]

morphology::LevelSetGrain sphere(int nodes) {
  morphology::BuildOptions opt;
  opt.cells_per_diameter = 20;
  opt.nodes = nodes;
  return morphology::make_sphere(kR, opt);
}

/// Sphere whose only surface nodes are its six poles (+-x, +-y, +-z): every lattice
/// contact of a simple cubic packing is then carried by exactly one node.
morphology::LevelSetGrain pole_sphere() {
  morphology::LevelSetGrain g = sphere(50);
  g.nodes = {{kR, 0, 0}, {-kR, 0, 0}, {0, kR, 0}, {0, -kR, 0}, {0, 0, kR}, {0, 0, -kR}};
  return g;
}

dem::Mat3d diag(double a, double b, double c) { return {a, 0, 0, 0, b, 0, 0, 0, c}; }

dem::DemSpecimen periodic_specimen(const dem::Mat3d& h, const dem::Mat3d& L) {
  dem::DemSpecimen s;
  s.periodic = true;
  s.cell = h;
  s.velocity_gradient = L;
  return s;
}

dem::DemGrain grain_at(const Vec3d& x, const Vec3d& v, const Vec3d& w = {0, 0, 0}) {
  dem::DemGrain g;
  g.position = x;
  g.velocity = v;
  g.angular_velocity = w;
  return g;
}

Vec3d affine(const dem::Mat3d& L, const Vec3d& x) {
  return {L[0] * x[0] + L[1] * x[1] + L[2] * x[2], L[3] * x[0] + L[4] * x[1] + L[5] * x[2],
          L[6] * x[0] + L[7] * x[1] + L[8] * x[2]};
}
Vec3d add(const Vec3d& a, const Vec3d& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
using test::norm3;
double dist3(const Vec3d& a, const Vec3d& b) { return norm3({a[0] - b[0], a[1] - b[1], a[2] - b[2]}); }

TEST(TEST_CATEGORY, dem_periodic_pair_across_boundary_equals_pair_inside) {
  const std::vector<morphology::LevelSetGrain> morph = {sphere(300)};
  const double Lc = 8.0 * kR;
  const dem::Mat3d h = diag(Lc, Lc, Lc);
  // Simple shear; the pair crosses the y faces, so its image moves with the extra
  // velocity L h n = -L_xy Lc e_x. (L^2 = 0 keeps L h(t) n constant, so the inside pair,
  // whose velocity offset is fixed at t = 0, stays equivalent over the whole run; a
  // compression would make the two drift apart physically, by O(|L|^2 t).)
  const dem::Mat3d L = {0, 40.0, 0, 0, 0, 0, 0, 0, 0};
  const Vec3d w0{0.01, -0.02, 0.0}, w1{-0.015, 0.01, 0.005};  // fluctuation velocities [m/s]
  const Vec3d om0{0, 0, 30.0}, om1{10.0, 0, -20.0};
  // A: grain 0 near y = 0, grain 1 near y = Lc, its image at y1 - Lc.
  const Vec3d x0{4.0 * kR, 0.5 * kR, 4.0 * kR}, x1{4.3 * kR, Lc - 1.4 * kR, 4.0 * kR};
  // B: the same pair inside the cell (grain 1 at its image position, both raised by 4R).
  const Vec3d t{0, 4.0 * kR, 0};
  const Vec3d y0 = add(x0, t), y1 = add(add(x1, {0, -Lc, 0}), t);
  auto make = [&](const Vec3d& a, const Vec3d& b) {
    dem::DemSetup s;
    s.materials = {test::material(2650.0, 3.0e4, 2.7e4, 0.5, 0.7)};
    s.specimens = {periodic_specimen(h, L)};
    s.grains = {grain_at(a, add(w0, affine(L, a)), om0), grain_at(b, add(w1, affine(L, b)), om1)};
    return s;
  };
  dem::DemEngine<TEST_EXECSPACE> A(morph, make(x0, x1)), B(morph, make(y0, y1));
  ASSERT_EQ(A.dt(), B.dt());
  double fmax = 0.0, err = 0.0, terr = 0.0;
  int touching = 0;
  for (int k = 0; k <= 30; ++k) {
    const auto ga = A.grains_to_host(), gb = B.grains_to_host();
    for (int g = 0; g < 2; ++g) {
      fmax = std::max(fmax, norm3(gb.force[g]));
      err = std::max(err, dist3(ga.force[g], gb.force[g]));
      terr = std::max(terr, dist3(ga.torque[g], gb.torque[g]));
    }
    if (!A.contacts_to_host().first.empty()) ++touching;
    A.step();
    B.step();
  }
  ASSERT_GT(touching, 5);
  ASSERT_GT(fmax, 0.0);
  // Same relative positions and velocities up to the round-off of translating by ~Lc:
  // forces agree to ~1e-12 of their size after 30 steps; 1e-8 leaves room for the
  // round-off growth, far below any physical difference (e.g. the image velocity
  // L h n = 0.32 m/s omitted would change the damping force by O(1)).
  std::printf("pair across the boundary: force difference %.3g of %.3g N\n", err, fmax);
  EXPECT_LT(err, 1e-8 * fmax);
  EXPECT_LT(terr, 1e-8 * fmax * kR);
  // The pair's shift in A is the cell vector along -y.
  const auto ca = A.contacts_to_host();
  if (!ca.first.empty()) {
    EXPECT_NEAR(ca.shift[0][1], -Lc, 1e-12 * Lc);
  }
}

TEST(TEST_CATEGORY, dem_periodic_pair_crossing_boundary_keeps_force_and_history) {
  const std::vector<morphology::LevelSetGrain> morph = {sphere(300)};
  const double Lc = 8.0 * kR;
  // Two spheres in contact (overlap 0.05 R, tangential relative velocity: frictional
  // history builds up), moving together along +x fast enough to carry grain 0 through
  // the x face while they touch. Reference: the same pair in a wall-free, non-periodic
  // specimen, far from everything.
  const double V = 8.0;  // [m/s]
  const Vec3d v0{V, 0.0, 0.0}, v1{V - 0.02, 0.05, 0.0};
  const Vec3d x0{Lc - 0.03 * kR, 4.0 * kR, 4.0 * kR};
  const Vec3d x1{x0[0] + 1.95 * kR - Lc, 4.0 * kR, 4.0 * kR};  // wrapped: its image is at +Lc
  auto make = [&](bool periodic) {
    dem::DemSetup s;
    s.materials = {test::material(2650.0, 3.0e4, 2.7e4, 0.5, 1.0)};
    if (periodic) {
      s.config.wrap_interval = 10;  // wrapped within the 40 steps of the crossing
      s.specimens = {periodic_specimen(diag(Lc, Lc, Lc), diag(0, 0, 0))};
      s.grains = {grain_at(x0, v0), grain_at(x1, v1)};
    } else {
      s.grains = {grain_at({0, 0, 0}, v0), grain_at({1.95 * kR, 0, 0}, v1)};
    }
    return s;
  };
  dem::DemEngine<TEST_EXECSPACE> A(morph, make(true)), B(morph, make(false));
  ASSERT_EQ(A.dt(), B.dt());
  double fmax = 0.0, ftmax = 0.0, err = 0.0;
  int wraps = 0, images_seen = 0;
  double x_prev = x0[0];
  for (int k = 0; k < 40; ++k) {
    A.step();
    B.step();
    const auto ga = A.grains_to_host(), gb = B.grains_to_host();
    if (ga.position[0][0] < x_prev - 0.5 * Lc) ++wraps;
    x_prev = ga.position[0][0];
    for (int g = 0; g < 2; ++g) err = std::max(err, dist3(ga.force[g], gb.force[g]));
    fmax = std::max(fmax, norm3(gb.force[0]));
    ftmax = std::max(ftmax, std::fabs(gb.force[0][1]));  // tangential (y) part: history
    auto img = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), A.pairs().image);
    for (int p = 0; p < A.n_pairs(); ++p) images_seen |= img(p, 0) != 0 ? 1 : 2;
  }
  EXPECT_EQ(wraps, 1);            // grain 0 was wrapped back into the cell ...
  EXPECT_EQ(images_seen, 3);      // ... and the pair's shift changed from n_x = 1 to 0
  ASSERT_GT(ftmax, 1e-3 * fmax);  // a real tangential force from the carried history
  // Force continuous through the wrap: equal to the reference pair to round-off of the
  // ~Lc translation (1e-12 relative; 1e-8 for its growth over 40 steps). A lost history
  // would drop the tangential force (>= 1e-3 fmax) at once.
  std::printf("pair crossing the boundary: force difference %.3g of %.3g N (tangential %.3g N)\n", err, fmax,
              ftmax);
  EXPECT_LT(err, 1e-8 * fmax);
}

/// Two fixed pole-node spheres along y with overlap delta; the upper one is moved along
/// x by `u`: returns the normal force and the tangential stiffness of the single-node contact.
void two_grain_contact(double delta, double u, double& fn, double& kt) {
  const std::vector<morphology::LevelSetGrain> morph = {pole_sphere()};
  dem::DemSetup s;
  s.materials = {test::material(2650.0, 3.0e4, 2.7e4, 0.5, 1.0)};
  s.config.dt = 1.0e-6;  // both grains fixed: no automatic time step
  dem::DemGrain a = grain_at({0, 0, 0}, {0, 0, 0}), b = grain_at({0, 2.0 * kR - delta, 0}, {0, 0, 0});
  a.flags = b.flags = kGrainFixed;
  s.grains = {a, b};
  dem::DemEngine<TEST_EXECSPACE> e(morph, s);
  fn = -e.grains_to_host().force[0][1];
  const int steps = 200;
  dem::DemSetup s2 = s;
  s2.grains[1].velocity = {u / (steps * e.dt()), 0, 0};
  dem::DemEngine<TEST_EXECSPACE> m(morph, s2);
  m.run(steps);
  const auto gh = m.grains_to_host();
  const double moved = gh.position[1][0];
  kt = gh.force[0][0] / moved;  // grain 0 is dragged along +x
}

TEST(TEST_CATEGORY, dem_periodic_simple_shear_of_cubic_lattice_matches_contact_stiffness) {
  const std::vector<morphology::LevelSetGrain> morph = {pole_sphere()};
  const double delta = 1.0e-3 * kR, d = 2.0 * kR - delta;
  const double gamma_total = 1.0e-4;
  // Independent single-contact stiffness: two grains, the same overlap, a tangential
  // displacement of the size the lattice contacts see (gamma d / 2).
  double fn = 0.0, kt = 0.0;
  two_grain_contact(delta, 0.5 * gamma_total * d, fn, kt);
  ASSERT_GT(fn, 0.0);
  ASSERT_GT(kt, 0.0);
  // Simple cubic lattice, 3 x 3 x 3 in a periodic cube of side 3 d; simple shear
  // L = gamma_dot e_x (x) e_y. By symmetry every grain moves affinely and spins at
  // -gamma_dot / 2 (torque balance of the tangential forces), so each y- and x-contact
  // carries the tangential displacement gamma d / 2: sigma_xy = sigma_yx = k_t gamma / (2 d).
  // The pre-stress (normal force f_n on tilting branch vectors) changes it by
  // -f_n / d^2, 2 f_n / (k_t d) ~ 1e-3 relative. Starting at the steady rates makes the
  // run quasi-static from step 0.
  const double side = 3.0 * d;
  const double gdot = 100.0;  // [1/s]
  dem::DemSetup s;
  s.materials = {test::material(2650.0, 3.0e4, 2.7e4, 0.5, 1.0)};
  s.specimens = {periodic_specimen(diag(side, side, side), diag(0, 0, 0))};
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        s.grains.push_back(
            grain_at({(i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d}, {0, 0, 0}, {0, 0, -0.5 * gdot}));
  dem::DemEngine<TEST_EXECSPACE> e(morph, s);
  const auto c0 = e.contacts_to_host();
  ASSERT_EQ(c0.first.size(), size_t(81));  // 3 contacts per grain
  for (int n : c0.node_count) ASSERT_EQ(n, 1);
  const dem::Mat3d s0 = dem::love_weber_stress(c0, e.grains_to_host(), 0, e.cell_volume(0));
  e.set_cell_velocity_gradient(0, {0, gdot, 0, 0, 0, 0, 0, 0, 0});
  const int steps = static_cast<int>(std::ceil(gamma_total / (gdot * e.dt())));
  e.run(steps);
  const auto c1 = e.contacts_to_host();
  for (int n : c1.node_count) ASSERT_EQ(n, 1);
  const dem::Mat3d s1 = dem::love_weber_stress(c1, e.grains_to_host(), 0, e.cell_volume(0));
  const PeriodicCell& cell = e.cell(0);
  const double gamma = cell.h[0][1] / cell.h[1][1];
  EXPECT_NEAR(gamma, gdot * steps * e.dt(), 1e-9 * gamma);
  const double G_xy = (s1[1] - s0[1]) / gamma, G_yx = (s1[3] - s0[3]) / gamma;
  const double G_ref = kt / (2.0 * d) - fn / (d * d);
  // 2% (issue #5); the neglected terms (tilted normals of the rotated single-node
  // contacts, O(gamma^2), dynamic transients) are ~0.1-0.3%.
  std::printf("simple shear: G_xy %.6g, G_yx %.6g, reference %.6g Pa (k_t %.6g N/m, f_n %.6g N)\n", G_xy,
              G_yx, G_ref, kt, fn);
  EXPECT_NEAR(G_xy, G_ref, 0.02 * G_ref) << "kt=" << kt << " fn=" << fn;
  EXPECT_NEAR(G_yx, G_ref, 0.02 * G_ref);
  // The grains turned with the vorticity of the shear.
  const auto g1 = e.grains_to_host();
  EXPECT_NEAR(g1.angular_velocity[13][2], -0.5 * gdot, 0.05 * gdot);
}

/// 27 spheres on a slightly perturbed lattice in a periodic cube, frictional and damped,
/// with random velocities plus a common `drift` [m/s].
dem::DemSetup agitated_periodic_setup(const Vec3d& drift = {0, 0, 0}) {
  dem::DemSetup s;
  s.materials = {test::material(2650.0, 3.0e4, 2.7e4, 0.4, 0.5)};
  const double d = 1.98 * kR, side = 3.0 * d;
  s.specimens = {periodic_specimen(diag(side, side, side), diag(0, 0, 0))};
  unsigned seed = 7;
  auto rnd = [&]() {
    seed = seed * 1103515245u + 12345u;
    return ((seed >> 8) & 0xffff) / 65535.0 - 0.5;
  };
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        s.grains.push_back(grain_at(
            {(i + 0.5 + 0.01 * rnd()) * d, (j + 0.5 + 0.01 * rnd()) * d, (k + 0.5 + 0.01 * rnd()) * d},
            {drift[0] + 0.02 * rnd(), drift[1] + 0.02 * rnd(), drift[2] + 0.02 * rnd()}));
  return s;
}

TEST(TEST_CATEGORY, dem_periodic_energy_balance_under_imposed_velocity_gradient) {
  const std::vector<morphology::LevelSetGrain> morph = {sphere(200)};
  dem::DemEngine<TEST_EXECSPACE> e(morph, agitated_periodic_setup());
  // Compression along z with shear in xz, then a change of L half way.
  e.set_cell_velocity_gradient(0, {0, 0, 30.0, 0, 0, 0, 0, 0, -20.0});
  e.run(150);
  e.set_cell_velocity_gradient(0, {-10.0, 0, 0, 0, 15.0, 0, 20.0, 0, -20.0});
  e.run(150);
  const dem::DemEnergyReport r = e.energies()[0];
  ASSERT_GT(std::fabs(r.work_boundary), 0.0);
  ASSERT_GT(r.elastic, 0.0);
  ASSERT_GT(r.friction + r.contact_damping, 0.0);
  // Velocity Verlet conserves the balance to O(dt^2) of the contact energy; the wall
  // tests reach ~1e-4 of the exchanged energy. Same bound here: an omitted cell work
  // (or the affine kicks of set_cell_velocity_gradient) would leave O(1).
  const double scale = std::fabs(r.work_boundary) + r.kinetic() + r.elastic + r.friction + r.contact_damping;
  std::printf("periodic energy balance: residual %.3g J of %.3g J exchanged (cell work %.3g J)\n", r.residual,
              scale, r.work_boundary);
  EXPECT_LT(std::fabs(r.residual), 1e-3 * scale)
      << "residual " << r.residual << " work " << r.work_boundary << " elastic " << r.elastic << " kinetic "
      << r.kinetic() << " friction " << r.friction << " damping " << r.contact_damping;
}

TEST(TEST_CATEGORY, dem_periodic_restart_continues_bitwise) {
  const std::vector<morphology::LevelSetGrain> morph = {sphere(200)};
  // The drift carries the last column of grains through the x faces after the restart.
  dem::DemEngine<TEST_EXECSPACE> e(morph, agitated_periodic_setup({5.0, 0, 0}));
  e.set_cell_velocity_gradient(0, {0, 40.0, 0, 0, 0, 0, 0, 0, -20.0});
  e.run(60);
  const dem::DemEngineState st = e.save_state();
  const std::string path = ::testing::TempDir() + "grainlab_periodic_restart.h5";
  dem::write_dem_checkpoint(path, st, morph);
  const dem::DemCheckpoint ck = dem::read_dem_checkpoint(path);
  std::remove(path.c_str());
  e.run(80);
  dem::DemEngine<TEST_EXECSPACE> r1(morph, st), r2(ck.morphologies, ck.state);
  r1.run(80);
  r2.run(80);
  const dem::DemEngineState a = e.save_state(), b = r1.save_state(), c = r2.save_state();
  EXPECT_GT(a.rebuilds, st.rebuilds);  // list rebuilds (and wraps) happened after the restart
  for (const dem::DemEngineState* x : {&b, &c}) {
    // The cell follows the prescribed L alone: bitwise on every backend.
    EXPECT_TRUE(test::same_bits(a.cell_h, x->cell_h));
    EXPECT_EQ(a.pairs.image, x->pairs.image);
    if (!test::bitwise_backend<TEST_EXECSPACE>()) {  // atomic force scatter: rounding only
      test::expect_close_to_rounding(a, *x);
      continue;
    }
    EXPECT_TRUE(test::same_bits(a.grains.position, x->grains.position));
    EXPECT_TRUE(test::same_bits(a.grains.velocity, x->grains.velocity));
    EXPECT_TRUE(test::same_bits(a.grains.angular_velocity, x->grains.angular_velocity));
    EXPECT_TRUE(test::same_bits(a.grains.force, x->grains.force));
    EXPECT_TRUE(test::same_bits(a.cell_work, x->cell_work));
  }
  if (test::bitwise_backend<TEST_EXECSPACE>()) {
    EXPECT_EQ(e.energies()[0].residual, r2.energies()[0].residual);
  }
}

// The premise of batched campaigns (issue #25 item 7): specimens of one batch, each on
// its own path of the cell velocity gradient, evolve as each would alone: bit for bit on
// host backends; on others within the rounding bounds of the restart test above (atomic
// force scatter).
TEST(TEST_CATEGORY, dem_periodic_batch_on_different_paths_equals_each_alone) {
  const std::vector<morphology::LevelSetGrain> morph = {sphere(200)};
  dem::DemEngine<TEST_EXECSPACE> prep(morph, agitated_periodic_setup({2.0, 0, 0}));
  prep.run(40);
  const dem::DemEngineState base = prep.save_state();
  // Two legs of 100 steps each: compression along z; simple shear there and back;
  // expansion, then a deviatoric path.
  const std::vector<std::array<dem::Mat3d, 2>> paths = {
      {diag(0, 0, -20.0), diag(0, 0, -20.0)},
      {dem::Mat3d{0, 40.0, 0, 0, 0, 0, 0, 0, 0}, dem::Mat3d{0, -40.0, 0, 0, 0, 0, 0, 0, 0}},
      {diag(10.0, 10.0, 10.0), diag(-15.0, 5.0, 5.0)}};
  const int copies = static_cast<int>(paths.size());
  dem::DemEngine<TEST_EXECSPACE> batch(morph, dem::clone_specimen(base, 0, copies));
  for (int leg = 0; leg < 2; ++leg) {
    for (int s = 0; s < copies; ++s) batch.set_cell_velocity_gradient(s, paths[s][leg]);
    batch.run(100);
  }
  const dem::DemEngineState b = batch.save_state();
  const std::vector<dem::DemEnergyReport> eb = batch.energies();
  const size_t n = static_cast<size_t>(base.n_grains());
  const auto part = [](const std::vector<double>& v, size_t per, size_t s) {
    return std::vector<double>(v.begin() + s * per, v.begin() + (s + 1) * per);
  };
  for (int s = 0; s < copies; ++s) {
    dem::DemEngine<TEST_EXECSPACE> alone(morph, base);
    for (int leg = 0; leg < 2; ++leg) {
      alone.set_cell_velocity_gradient(0, paths[s][leg]);
      alone.run(100);
    }
    const dem::DemEngineState a = alone.save_state();
    std::printf("specimen %d: %d list rebuilds alone, %d in the batch\n", s, a.rebuilds, b.rebuilds);
    EXPECT_TRUE(test::same_bits(a.cell_h, part(b.cell_h, 9, s))) << "specimen " << s;
    const std::vector<double> x = part(b.grains.position, 3 * n, s), v = part(b.grains.velocity, 3 * n, s);
    ASSERT_GT(test::max_abs_difference(a.grains.position, base.grains.position), 1e-6 * kR);  // it moved
    if (s > 0) {  // and the paths took the copies apart
      ASSERT_GT(test::max_abs_difference(part(b.grains.position, 3 * n, 0), x), 1e-6 * kR);
    }
    if (!test::bitwise_backend<TEST_EXECSPACE>()) {
      EXPECT_LT(test::max_abs_difference(a.grains.position, x), 1e-12) << "specimen " << s;
      EXPECT_LT(test::max_abs_difference(a.grains.velocity, v), 1e-8) << "specimen " << s;
      continue;
    }
    EXPECT_TRUE(test::same_bits(a.grains.position, x)) << "specimen " << s;
    EXPECT_TRUE(test::same_bits(a.grains.velocity, v)) << "specimen " << s;
    EXPECT_TRUE(test::same_bits(a.grains.angular_velocity, part(b.grains.angular_velocity, 3 * n, s)));
    EXPECT_TRUE(test::same_bits(a.grains.force, part(b.grains.force, 3 * n, s))) << "specimen " << s;
    EXPECT_TRUE(test::same_bits(a.cell_work, part(b.cell_work, 1, s))) << "specimen " << s;
    EXPECT_EQ(alone.energies()[0].residual, eb[s].residual) << "specimen " << s;
  }
}

TEST(TEST_CATEGORY, dem_periodic_setup_refusals) {
  const std::vector<morphology::LevelSetGrain> morph = {sphere(50)};
  dem::DemSetup s;
  s.materials = {test::material(2650.0, 3.0e4, 2.7e4, 0.4, 0.5)};
  s.specimens = {periodic_specimen(diag(8 * kR, 8 * kR, 8 * kR), diag(0, 0, 0))};
  s.grains = {grain_at({4 * kR, 4 * kR, 4 * kR}, {0, 0, 0})};
  dem::DemSetup walls = s;
  walls.walls = {dem::DemWall{}};
  try {
    dem::DemEngine<TEST_EXECSPACE> e(morph, walls);
    ADD_FAILURE() << "walls of a periodic specimen accepted";
  } catch (const Error& x) {
    EXPECT_NE(std::string(x.what()).find("specimen 0 is periodic"), std::string::npos) << x.what();
  }
  dem::DemSetup thin = s;
  thin.specimens[0].cell = diag(8 * kR, 3 * kR, 8 * kR);  // below 2 (2 r + skin) = 4.2 R
  try {
    dem::DemEngine<TEST_EXECSPACE> e(morph, thin);
    ADD_FAILURE() << "too thin a cell accepted";
  } catch (const Error& x) {
    EXPECT_NE(std::string(x.what()).find("periodic cell of specimen 0 is too thin"), std::string::npos)
        << x.what();
  }
  dem::DemEngine<TEST_EXECSPACE> e(morph, s);
  EXPECT_THROW(e.set_cell_velocity_gradient(1, diag(0, 0, 0)), Error);
  EXPECT_NEAR(e.cell_volume(0), 512 * kR * kR * kR, 1e-12 * 512 * kR * kR * kR);
}

}  // namespace
