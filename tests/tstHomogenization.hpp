/// \file tstHomogenization.hpp
/// \brief Per-region homogenization (kernels/Homogenization.hpp, host/homog): hand-built
///        contact configurations against an independent host computation, the force-fit
///        formulas on constructed normal sets, Love-Weber stress against the wall stress
///        of a static packing, fabric under axial compression, region additivity (boxes
///        and 8 Gauss points), per-grain stress, determinism, material data set rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/dem/PeriodicStress.hpp"
#include "host/homog/Homogenizer.hpp"
#include "host/homog/MaterialRows.hpp"
#include "host/homog/NodeContacts.hpp"
#include "host/io/MaterialDataSet.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "support/DemTestSupport.hpp"

namespace {

using namespace grainlab;

using Mem = TEST_MEMSPACE;
using Exec = TEST_EXECSPACE;

// ---------------------------------------------------------------- host reference

struct RefContact {
  int a = -1, b = -1;   // b = -1: wall contact of grain a
  Vec3d f{}, x{}, n{};  // force on a, mean contact point, normal acting on a
  Vec3d ta{}, tb{};     // torques about a's and b's centroids (the pair's node sums)
  Vec3d shift{};        // h n of b's image (periodic)
  double wa[9] = {};    // first moment sum_k f_k (x) (x_k - x_a) on a, row-major
  double energy = 0, slip = 0, mu = 0;
};

// The full first moment from its symmetric part s (xx, yy, zz, yz, xz, xy) and the torque
// t: w - w^T = -eps . t (w_xy - w_yx = -t_z, ...), written out independently of the kernel.
void full_moment(const double* s, const Vec3d& t, double* w) {
  const double sym[3][3] = {{s[0], s[5], s[4]}, {s[5], s[1], s[3]}, {s[4], s[3], s[2]}};
  const double skew[3][3] = {{0, -0.5 * t[2], 0.5 * t[1]}, {0.5 * t[2], 0, -0.5 * t[0]}, {-0.5 * t[1], 0.5 * t[0], 0}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) w[3 * i + j] = sym[i][j] + skew[i][j];
}

Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3d crossd(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dotd(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Contacts of the engine's last evaluation, read from host copies of its views.
std::vector<RefContact> reference_contacts(const dem::DemEngine<Exec>& e) {
  std::vector<RefContact> out;
  const auto law = dem::dem_law_table(e.setup());
  const int nm = static_cast<int>(e.setup().materials.size());
  const auto gm = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e.grains().material);
  const auto wm = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e.walls().material);
  const auto c = e.contacts_to_host();
  const auto pr = e.pair_results();
  auto slip = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pr.friction_increment);
  auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pr.node_count);
  auto mom = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pr.moment_first);
  auto tf = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pr.torque_first);
  auto ts = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pr.torque_second);
  std::vector<int> in_contact;
  for (int p = 0; p < e.n_pairs(); ++p)
    if (cnt(p) > 0) in_contact.push_back(p);
  for (size_t k = 0; k < c.first.size(); ++k) {
    const int p = in_contact[k];
    RefContact r;
    r.a = c.first[k];
    r.b = c.second[k];
    r.f = c.force[k];
    r.x = c.point[k];
    r.n = c.normal[k];
    r.shift = c.shift[k];
    r.ta = {tf(p, 0), tf(p, 1), tf(p, 2)};
    r.tb = {ts(p, 0), ts(p, 1), ts(p, 2)};
    const double sm[6] = {mom(p, 0), mom(p, 1), mom(p, 2), mom(p, 3), mom(p, 4), mom(p, 5)};
    full_moment(sm, r.ta, r.wa);
    r.energy = c.elastic_energy[k];
    r.slip = slip(p);
    r.mu = law[gm(r.a) * nm + gm(r.b)].mu;
    out.push_back(r);
  }
  const auto wr = e.wall_pair_results();
  const auto wl = e.wall_pairs();
  auto wg = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wl.grain);
  auto ww = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wl.wall);
  auto wc = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wr.node_count);
  auto wf = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wr.force);
  auto wp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wr.point);
  auto wn = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wr.normal);
  auto we = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wr.elastic_energy);
  auto ws = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wr.friction_increment);
  auto wmo = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wr.moment_first);
  auto wt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wr.torque_first);
  for (int p = 0; p < wl.count; ++p) {
    if (wc(p) == 0) continue;
    RefContact r;
    r.a = wg(p);
    r.f = {wf(p, 0), wf(p, 1), wf(p, 2)};
    r.x = {wp(p, 0), wp(p, 1), wp(p, 2)};
    r.n = {wn(p, 0), wn(p, 1), wn(p, 2)};
    r.ta = {wt(p, 0), wt(p, 1), wt(p, 2)};
    const double sm[6] = {wmo(p, 0), wmo(p, 1), wmo(p, 2), wmo(p, 3), wmo(p, 4), wmo(p, 5)};
    full_moment(sm, r.ta, r.wa);
    r.energy = we(p);
    r.slip = ws(p);
    r.mu = law[gm(r.a) * nm + wm(ww(p))].mu;
    out.push_back(r);
  }
  return out;
}

// Per-region quantities computed directly from the contact list (per-grain form): each
// side's first moment (a: the pair's; b: f (x) l - w_a, l = x_b + h n - x_a), its moment
// about the region centroid (x_g - c) x f + t with the mean contact point as the body-form
// arm, and its torque t for the boundary form.
struct RefRegion {
  double grains = 0, contacts = 0, walls = 0, energy = 0, slip = 0, sliding = 0, mob = 0, mob_n = 0, fn = 0,
         dissipated = 0, solid = 0;
  double stress[9] = {}, couple[9] = {}, fabric[9] = {}, boundary_couple[9] = {};
};

std::vector<RefRegion> reference_regions(const dem::DemEngine<Exec>& e, const homog::RegionSet& rs,
                                         const std::vector<RefContact>& cs,
                                         std::vector<std::array<double, 9>>* w) {
  const auto h = e.grains_to_host();
  const auto vol = homog::grain_volumes(e);
  auto df = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e.grains().dissipated_friction);
  std::vector<RefRegion> out(rs.size());
  if (w) w->assign(e.n_grains(), std::array<double, 9>{});
  for (int g = 0; g < e.n_grains(); ++g) {
    const int r = rs.grain_region[g];
    if (r < 0) continue;
    out[r].grains += 1;
    out[r].dissipated += df(g);
    out[r].solid += vol[g];
  }
  for (const RefContact& c : cs) {
    const int sides = c.b < 0 ? 1 : 2;
    for (int s = 0; s < sides; ++s) {
      const int g = s == 0 ? c.a : c.b;
      const double sign = s == 0 ? 1.0 : -1.0;
      const Vec3d f{sign * c.f[0], sign * c.f[1], sign * c.f[2]};
      double ws[9];
      if (s == 0) {
        for (int k = 0; k < 9; ++k) ws[k] = c.wa[k];
      } else {
        const Vec3d lab{h.position[c.b][0] + c.shift[0] - h.position[c.a][0],
                        h.position[c.b][1] + c.shift[1] - h.position[c.a][1],
                        h.position[c.b][2] + c.shift[2] - h.position[c.a][2]};
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) ws[3 * i + j] = c.f[i] * lab[j] - c.wa[3 * i + j];
      }
      const Vec3d t = s == 0 ? c.ta : c.tb;
      const Vec3d xc = s == 0 ? c.x : sub(c.x, c.shift);
      const Vec3d arm = sub(xc, h.position[g]);
      if (w)
        for (int k = 0; k < 9; ++k) (*w)[g][k] += ws[k];
      const int r = rs.grain_region[g];
      if (r < 0) continue;
      RefRegion& R = out[r];
      const Vec3d mc = crossd(sub(h.position[g], rs.centroid[r]), f);
      const Vec3d m{mc[0] + t[0], mc[1] + t[1], mc[2] + t[2]};
      // Boundary contact of region r: the other side is a wall or a grain outside r.
      const bool boundary = c.b < 0 || rs.grain_region[s == 0 ? c.b : c.a] != r;
      const Vec3d xp = sub(h.position[g], rs.centroid[r]);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          R.stress[3 * i + j] += ws[3 * i + j];
          R.couple[3 * i + j] += 0.5 * m[i] * arm[j];
          if (boundary) R.boundary_couple[3 * i + j] += t[i] * xp[j];
        }
      const double share = c.b < 0 ? 1.0 : 0.5;
      R.energy += share * c.energy;
      R.slip += share * c.slip;
      if (c.b < 0) {
        R.walls += 1;
        continue;
      }
      const double fn = dotd(c.f, c.n);
      R.contacts += 0.5;
      R.fn += 0.5 * fn;
      if (c.slip > 0) R.sliding += 0.5;
      if (c.mu > 0 && fn > 0) {
        const Vec3d ft{c.f[0] - fn * c.n[0], c.f[1] - fn * c.n[1], c.f[2] - fn * c.n[2]};
        R.mob += 0.5 * std::sqrt(dotd(ft, ft)) / (c.mu * fn);
        R.mob_n += 0.5;
      }
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) R.fabric[3 * i + j] += 0.5 * c.n[i] * c.n[j];
    }
  }
  return out;
}

double max_abs(const double* a, int n) {
  double m = 0;
  for (int k = 0; k < n; ++k) m = std::max(m, std::fabs(a[k]));
  return m;
}

// ---------------------------------------------------------------- configurations

std::vector<morphology::LevelSetGrain> sphere_library(double radius, int nodes) {
  morphology::BuildOptions opt;
  opt.cells_per_diameter = 20;
  opt.nodes = nodes;
  return {morphology::make_sphere(radius, opt)};
}

dem::DemWall axis_wall(int axis, double sign, double position) {
  dem::DemWall w;
  w.normal = {0, 0, 0};
  w.normal[axis] = sign;
  w.point = {0, 0, 0};
  w.point[axis] = position;
  return w;
}

// Four overlapping spheres (R 0.5 mm), two walls; lateral velocities and spins so that
// tangential forces build up and some contacts slide (mu 0.05).
dem::DemSetup hand_built_setup() {
  const double R = 0.5e-3;
  dem::DemSetup s;
  s.materials = {test::material(2500.0, 1.0e4, 0.8e4, 0.05, 0.5)};
  // Overlaps of ~15-20 um (cap radius ~0.1 mm: several of the ~90 um spaced nodes engage).
  const double a = 2 * R - 20e-6, zc = R - 15e-6;
  const Vec3d pos[4] = {
      {0, 0, zc}, {a, 0, zc}, {0.5 * a, 0, zc + std::sqrt(a * a - 0.25 * a * a)}, {-a, 0, zc}};
  for (int k = 0; k < 4; ++k) {
    dem::DemGrain g;
    g.position = pos[k];
    s.grains.push_back(g);
  }
  // Fast sideways motion (y: tangential to every contact, which lie in the x-z plane) for
  // only a few steps, so that the overlaps barely change while tangential forces grow to
  // the Coulomb cap on some contacts.
  s.grains[2].velocity = {0.0, 2.0, 0.0};
  s.grains[3].angular_velocity = {0, 0, 3000.0};
  s.grains[1].velocity = {0.0, -1.5, 0.0};
  s.walls = {axis_wall(2, 1.0, 0.0), axis_wall(0, 1.0, -a - R + 15e-6)};
  s.specimens[0].gravity = {0, 0, 0};
  return s;
}

// n^3 spheres on a slightly perturbed simple cubic lattice in six walls (frictional,
// no gravity), walls pushed in by `squeeze` (fraction of the box size) on the axes in
// `axes` and relaxed with global damping.
struct Packing {
  std::vector<morphology::LevelSetGrain> morph;
  dem::DemSetup setup;
};

Packing lattice_packing(int n, uint64_t seed) {
  const double R = 0.5e-3;
  Packing p;
  p.morph = sphere_library(R, 150);
  dem::DemSetup& s = p.setup;
  // Frictionless walls (material 1): the wall stress is then the normal wall force per
  // area; with friction, side-wall shear tractions also carry part of the load.
  s.materials = {test::material(2500.0, 1.0e4, 0.8e4, 0.3, 0.3),
                 test::material(2500.0, 1.0e4, 0.8e4, 0.0, 0.3)};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double a = 2.0 * R + 2e-6;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        dem::DemGrain g;
        g.position = {i * a + 0.02 * R * u(rng), j * a + 0.02 * R * u(rng), k * a + 0.02 * R * u(rng)};
        s.grains.push_back(g);
      }
  for (int d = 0; d < 3; ++d) {
    s.walls.push_back(axis_wall(d, 1.0, -R - 0.03 * R));
    s.walls.push_back(axis_wall(d, -1.0, (n - 1) * a + R + 0.03 * R));
  }
  for (dem::DemWall& w : s.walls) w.material = 1;
  s.specimens[0].gravity = {0, 0, 0};
  return p;
}

// Move walls (2 axis, 2 axis + 1) inward by `shift` on every axis flagged in `axes`.
void squeeze(dem::DemEngine<Exec>& e, const bool axes[3], double shift) {
  for (int d = 0; d < 3; ++d) {
    if (!axes[d]) continue;
    Vec3d lo = e.wall_position(2 * d), hi = e.wall_position(2 * d + 1);
    lo[d] += shift;
    hi[d] -= shift;
    e.set_wall_position(2 * d, lo);
    e.set_wall_position(2 * d + 1, hi);
  }
}

// Wall stress per axis: -(|F_lo| + |F_hi|) / 2 / (face area) (compression negative).
std::array<double, 3> wall_stress(const dem::DemEngine<Exec>& e) {
  const homog::RegionBox b = homog::specimen_wall_box(e, 0);
  const auto f = e.wall_forces();
  std::array<double, 3> s{};
  for (int d = 0; d < 3; ++d) {
    const double area = (b.hi[(d + 1) % 3] - b.lo[(d + 1) % 3]) * (b.hi[(d + 2) % 3] - b.lo[(d + 2) % 3]);
    s[d] = -0.5 * (std::fabs(f[2 * d][d]) + std::fabs(f[2 * d + 1][d])) / area;
  }
  return s;
}

// ---------------------------------------------------------------- tests

TEST(TEST_CATEGORY, homog_hand_built_configuration_matches_host_computation) {
  const auto morph = sphere_library(0.5e-3, 400);
  dem::DemEngine<Exec> e(morph, hand_built_setup());
  e.run(3);
  const auto cs = reference_contacts(e);
  int walls = 0, grain_pairs = 0, sliding = 0;
  for (const auto& c : cs) (c.b < 0 ? walls : grain_pairs) += 1;
  for (const auto& c : cs) sliding += c.slip > 0;
  EXPECT_GT(sliding, 0) << "set-up: some contacts should slide";
  ASSERT_EQ(grain_pairs, 4) << "set-up: pairs (0,1), (0,2), (1,2), (0,3) should touch";
  ASSERT_GE(walls, 4) << "set-up: grains 0, 1, 3 on the floor and 3 on the x wall";
  // Regions: {0, 1} -> 0, {2} -> 1, grain 3 in none (its contacts still count for 0).
  homog::RegionSet rs;
  rs.grain_region = {0, 0, 1, -1};
  rs.volume = {1.0e-9, 2.5e-9};
  rs.centroid = {{1e-4, -2e-4, 3e-4}, {5e-4, 1e-4, 1e-3}};
  homog::HomogenizerOptions opt;
  opt.grain_stress = true;
  homog::Homogenizer<Exec> hz(e, rs, opt);
  const auto ms = hz.compute(e);
  std::vector<std::array<double, 9>> w;
  const auto ref = reference_regions(e, rs, cs, &w);
  ASSERT_EQ(ms.size(), 2u);
  // Tolerance: 1e-12 relative. The kernel and this loop add the same terms in different
  // orders (OpenMP partial sums; the fabric weight path), so results agree to a few ulps.
  const double tol = 1e-12;
  for (int r = 0; r < 2; ++r) {
    const homog::MicroState& m = ms[r];
    const RefRegion& R = ref[r];
    const double V = rs.volume[r];
    const double ss = max_abs(R.stress, 9) / V, cc = max_abs(R.couple, 9) / V,
                 bc = max_abs(R.boundary_couple, 9) / V;
    ASSERT_GT(bc, 0.0);
    ASSERT_GT(ss, 0.0);
    for (int k = 0; k < 9; ++k) {
      EXPECT_NEAR(m.stress[k], R.stress[k] / V, tol * ss) << "region " << r << " stress " << k;
      EXPECT_NEAR(m.couple_stress[k], R.couple[k] / V, tol * cc) << "region " << r << " couple " << k;
      EXPECT_NEAR(m.couple_stress_boundary[k], R.boundary_couple[k] / V, tol * bc)
          << "region " << r << " mu " << k;
    }
    EXPECT_EQ(m.grains, static_cast<int>(R.grains));
    EXPECT_EQ(m.contacts, R.contacts);
    EXPECT_EQ(m.wall_contacts, R.walls);
    EXPECT_NEAR(m.coordination, 2.0 * R.contacts / R.grains, 1e-15);
    EXPECT_NEAR(m.free_energy, R.energy / V, tol * R.energy / V);
    EXPECT_NEAR(m.dissipation_increment, R.slip / V, tol * std::max(R.slip / V, 1e-300));
    EXPECT_NEAR(m.dissipation, R.dissipated / V, tol * std::max(R.dissipated / V, 1e-300));
    EXPECT_NEAR(m.solid_volume, R.solid, 1e-15 * R.solid);
    EXPECT_NEAR(m.void_ratio, V / R.solid - 1.0, 1e-12);
    EXPECT_NEAR(m.mean_normal_force, R.fn / R.contacts, tol * std::fabs(R.fn / R.contacts));
    EXPECT_NEAR(m.sliding_fraction, R.sliding / R.contacts, 1e-15);
    if (R.mob_n > 0) {
      EXPECT_NEAR(m.mobilized_friction, R.mob / R.mob_n, tol);
    }
    const double F[6] = {R.fabric[0], R.fabric[4], R.fabric[8], R.fabric[5], R.fabric[2], R.fabric[1]};
    const double tr = (F[0] + F[1] + F[2]) / R.contacts;
    for (int k = 0; k < 6; ++k) {
      EXPECT_NEAR(m.fabric[k], F[k] / R.contacts, 1e-14);
      EXPECT_NEAR(m.alpha_n[k], 7.5 * (F[k] / R.contacts - (k < 3 ? tr / 3.0 : 0.0)), 1e-13);
    }
    // Strong network: the per-grain terms of contacts (walls included) with f_n above the
    // region's mean grain-grain normal force; weak = total - strong.
    const double mean_fn = R.fn / R.contacts;
    double strong[9] = {}, n_strong = 0;
    const auto h = e.grains_to_host();
    for (const auto& c : cs) {
      const double fn = dotd(c.f, c.n);
      for (int s = 0; s < (c.b < 0 ? 1 : 2); ++s) {
        const int g = s == 0 ? c.a : c.b;
        if (rs.grain_region[g] != r || !(fn > mean_fn)) continue;
        if (c.b >= 0) n_strong += 0.5;
        // The side's first moment: the pair's (a), f (x) l - w_a (b).
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) {
            const double lab = s == 0 ? 0.0 : h.position[c.b][j] + c.shift[j] - h.position[c.a][j];
            strong[3 * i + j] += (s == 0 ? c.wa[3 * i + j] : c.f[i] * lab - c.wa[3 * i + j]) / V;
          }
      }
    }
    EXPECT_NEAR(m.strong_fraction, n_strong / R.contacts, 1e-15);
    // Force anisotropies: weights 1 / max(1 + n.alpha^n n, 0.1) with the region's alpha^n,
    // chi^n = <w f_n n n>, chi^t = <w sym(f_t n)>, alpha^fn = 15/2 dev chi^n / tr chi^n,
    // alpha^ft = 5 dev chi^t / tr chi^n.
    double an[3][3], chin[3][3] = {}, chit[3][3] = {};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        an[i][j] = 7.5 * (R.fabric[3 * i + j] / R.contacts - (i == j ? tr / 3.0 : 0.0));
    for (const auto& c : cs) {
      if (c.b < 0) continue;
      const double share = 0.5 * ((rs.grain_region[c.a] == r) + (rs.grain_region[c.b] == r));
      if (share == 0) continue;
      double q = 1.0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) q += c.n[i] * an[i][j] * c.n[j];
      const double wgt = share / std::max(q, 0.1), fn = dotd(c.f, c.n);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          chin[i][j] += wgt * fn * c.n[i] * c.n[j] / R.contacts;
          chit[i][j] +=
              wgt * 0.5 * ((c.f[i] - fn * c.n[i]) * c.n[j] + (c.f[j] - fn * c.n[j]) * c.n[i]) / R.contacts;
        }
    }
    const double f0 = chin[0][0] + chin[1][1] + chin[2][2], trt = chit[0][0] + chit[1][1] + chit[2][2];
    EXPECT_NEAR(m.force_scale, f0, tol * f0);
    const int I[6] = {0, 1, 2, 1, 0, 0}, J[6] = {0, 1, 2, 2, 2, 1};
    for (int k = 0; k < 6; ++k) {
      const double dn = chin[I[k]][J[k]] - (k < 3 ? f0 / 3.0 : 0.0),
                   dt = chit[I[k]][J[k]] - (k < 3 ? trt / 3.0 : 0.0);
      EXPECT_NEAR(m.alpha_fn[k], 7.5 * dn / f0, 1e-12) << k;
      EXPECT_NEAR(m.alpha_ft[k], 5.0 * dt / f0, 1e-12) << k;
    }
    for (int k = 0; k < 9; ++k) {
      EXPECT_NEAR(m.strong_stress[k], strong[k], tol * ss) << k;
      EXPECT_NEAR(m.strong_stress[k] + m.weak_stress[k], m.stress[k], tol * ss) << k;
    }
  }
  EXPECT_GT(ms[0].free_energy, 0.0);
  EXPECT_GT(ms[0].mobilized_friction, 0.0) << "the test needs tangential forces";
  // Per-grain stress moments.
  auto gs = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), hz.grain_stress());
  for (int g = 0; g < 4; ++g) {
    const double s = max_abs(w[g].data(), 9);
    for (int k = 0; k < 9; ++k)
      EXPECT_NEAR(gs(g, k), w[g][k], tol * s) << "grain " << g << " component " << k;
  }
  // Rattlers: every grain has >= 2 contacts (grain 2: grains 0, 1; grain 3: grain 0 + 2 walls).
  EXPECT_EQ(ms[0].rattler_fraction, 0.0);
  EXPECT_NEAR(ms[0].mechanical_coordination, (3.0 + 2.0) / 2.0, 1e-15);  // grain 0: 1, 2, 3; grain 1: 0, 2
  // Whole specimen: the per-grain form equals the pair form sum F_first (x) (x_second -
  // x_first) plus the wall terms (their first moments), to round-off: the grain-grain
  // contacts' arms cancel.
  const double V = 1e-8;
  const auto whole = homog::homogenize(e, homog::regions_whole_specimens(e, {V}));
  const auto h = e.grains_to_host();
  double pair_form[9] = {};
  for (const auto& c : cs) {
    const Vec3d l = c.b < 0 ? Vec3d{0, 0, 0} : sub(h.position[c.b], h.position[c.a]);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) pair_form[3 * i + j] += (c.b < 0 ? c.wa[3 * i + j] : c.f[i] * l[j]) / V;
  }
  const double sc = max_abs(pair_form, 9);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(whole[0].stress[k], pair_form[k], tol * sc) << "component " << k;
}

TEST(TEST_CATEGORY, homog_fabric_and_force_fits_on_constructed_normal_sets) {
  // Kernel alone on synthetic contacts: 4000 normals on a Fibonacci sphere (nearly
  // uniform), normal forces f0 (1 + n.A n), tangential forces f0 (B n - (n.B n) n), with
  // A, B deviatoric. The fits must return alpha^n ~ 0, alpha^fn = A, alpha^ft = B. The
  // Fibonacci set integrates the degree-4/6 polynomials involved with an error ~1/N
  // (measured ~2e-4 here): tolerance 2e-3.
  const int nc = 4000, ng = 2 * nc;
  const double f0 = 2.0;
  const double A[6] = {0.3, -0.1, -0.2, 0.05, -0.08, 0.12};
  const double B[6] = {-0.15, 0.25, -0.1, 0.07, 0.02, -0.09};
  HomogInputs<Mem> in;
  in.n_grains = ng;
  in.position = typename HomogInputs<Mem>::Vec3View("pos", ng);
  in.morphology = typename HomogInputs<Mem>::IntView("morph", ng);
  in.material = typename HomogInputs<Mem>::IntView("mat", ng);
  in.morphology_volume = typename HomogInputs<Mem>::ScalarView("mvol", 1);
  in.dissipated_friction = typename HomogInputs<Mem>::ScalarView("df", ng);
  // One material, mu = 0.5 (the other law parameters are not read by the homogenization).
  Kokkos::View<HookeanCoulomb::Params*, Mem> laws("laws", 1);
  auto laws_h = Kokkos::create_mirror_view(laws);
  laws_h(0) = HookeanCoulomb::Params{0.0, 0.0, 0.5, 0.0};
  Kokkos::deep_copy(laws, laws_h);
  in.laws = laws;
  in.n_materials = 1;
  in.region = typename HomogInputs<Mem>::IntView("region", ng);
  in.region_centroid = typename HomogInputs<Mem>::Vec3View("c", 1);
  in.active = Kokkos::View<uint8_t*, Mem>("active", ng);
  in.active_contacts = typename HomogInputs<Mem>::IntView("ac", ng);
  in.pairs.first = Kokkos::View<int32_t*, Mem>("first", nc);
  in.pairs.second = Kokkos::View<int32_t*, Mem>("second", nc);
  in.pairs.count = nc;
  in.pair_results = PairResults<Mem>(nc, false);
  in.wall_results = PairResults<Mem>(0, true);
  in.wall_pairs.grain = Kokkos::View<int32_t*, Mem>("wg", 0);
  in.wall_pairs.count = 0;
  Kokkos::deep_copy(in.morphology_volume, 1e-9);
  Kokkos::deep_copy(in.active, uint8_t(1));
  auto first = Kokkos::create_mirror_view(in.pairs.first);
  auto second = Kokkos::create_mirror_view(in.pairs.second);
  auto force = Kokkos::create_mirror_view(in.pair_results.force);
  auto normal = Kokkos::create_mirror_view(in.pair_results.normal);
  auto cnt = Kokkos::create_mirror_view(in.pair_results.node_count);
  auto pos = Kokkos::create_mirror_view(in.position);
  const double ga = M_PI * (3.0 - std::sqrt(5.0));
  auto quad = [](const double* T, const double n[3]) {
    return T[0] * n[0] * n[0] + T[1] * n[1] * n[1] + T[2] * n[2] * n[2] +
           2 * (T[3] * n[1] * n[2] + T[4] * n[0] * n[2] + T[5] * n[0] * n[1]);
  };
  for (int c = 0; c < nc; ++c) {
    const double z = 1.0 - (2.0 * c + 1.0) / nc, r = std::sqrt(1 - z * z);
    const double n[3] = {r * std::cos(ga * c), r * std::sin(ga * c), z};
    const double Bn[3] = {B[0] * n[0] + B[5] * n[1] + B[4] * n[2], B[5] * n[0] + B[1] * n[1] + B[3] * n[2],
                          B[4] * n[0] + B[3] * n[1] + B[2] * n[2]};
    const double fn = f0 * (1 + quad(A, n)), nbn = quad(B, n);
    first(c) = 2 * c;
    second(c) = 2 * c + 1;
    cnt(c) = 1;
    for (int d = 0; d < 3; ++d) {
      normal(c, d) = n[d];
      force(c, d) = fn * n[d] + f0 * (Bn[d] - nbn * n[d]);
      pos(2 * c, d) = 1e-3 * n[d];
      pos(2 * c + 1, d) = -1e-3 * n[d];
    }
  }
  Kokkos::deep_copy(in.pairs.first, first);
  Kokkos::deep_copy(in.pairs.second, second);
  Kokkos::deep_copy(in.pair_results.force, force);
  Kokkos::deep_copy(in.pair_results.normal, normal);
  Kokkos::deep_copy(in.pair_results.node_count, cnt);
  Kokkos::deep_copy(in.position, pos);
  std::vector<double> pre, main;
  Homogenization<Exec>::pre_pass(in, 1, pre);
  const auto ref = homog::homog_reference(pre.data());
  Kokkos::View<double**, Kokkos::LayoutRight, Mem> refd("ref", 1, 7);
  auto rh = Kokkos::create_mirror_view(refd);
  for (int k = 0; k < 7; ++k) rh(0, k) = ref[k];
  Kokkos::deep_copy(refd, rh);
  Homogenization<Exec>::main_pass(in, refd, 1, main);
  const homog::MicroState m = homog::finish_micro_state(0, 1e-6, {0, 0, 0}, pre.data(), main.data());
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(m.alpha_n[k], 0.0, 2e-3) << k;
    EXPECT_NEAR(m.alpha_fn[k], A[k], 2e-3) << k;
    EXPECT_NEAR(m.alpha_ft[k], B[k], 2e-3) << k;
  }
  EXPECT_NEAR(m.force_scale, f0, 2e-3 * f0);
  EXPECT_NEAR(m.mean_normal_force, f0, 2e-3 * f0);  // <f_n> = f0 (1 + <n.A n>) = f0 for deviatoric A
  EXPECT_EQ(m.contacts, nc);
  EXPECT_NEAR(m.coordination, 1.0, 1e-15);  // each grain has one contact
  // All normals along z: F = e_z (x) e_z, alpha^n = (15/2) dev F = diag(-5/2, -5/2, 5).
  double pz[homog::kPreFields] = {};
  pz[homog::kPreContacts] = 10;
  pz[homog::kPreNormalForce] = 10;
  pz[homog::kPreFabric + 2] = 10;
  double mz[homog::kMainFields] = {};
  mz[homog::kGrains] = 20;
  mz[homog::kContacts] = 10;
  mz[homog::kSolidVolume] = 1e-7;
  const homog::MicroState z = homog::finish_micro_state(0, 2e-7, {0, 0, 0}, pz, mz);
  const double expect_z[6] = {-2.5, -2.5, 5.0, 0, 0, 0};
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(z.alpha_n[k], expect_z[k], 1e-14) << k;
  // Six normals +-x, +-y, +-z with equal counts: F = I/3, alpha^n = 0 exactly.
  double pi[homog::kPreFields] = {};
  pi[homog::kPreContacts] = 6;
  pi[homog::kPreFabric + 0] = 2;
  pi[homog::kPreFabric + 1] = 2;
  pi[homog::kPreFabric + 2] = 2;
  const homog::MicroState iso = homog::finish_micro_state(0, 2e-7, {0, 0, 0}, pi, mz);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(iso.alpha_n[k], 0.0, 1e-15) << k;
  EXPECT_NEAR(z.void_ratio, 1.0, 1e-15);
  EXPECT_NEAR(z.packing_fraction, 0.5, 1e-15);
}

TEST(TEST_CATEGORY, homog_static_packing_love_weber_equals_wall_stress_and_regions_add_up) {
  Packing p = lattice_packing(3, 3);
  p.setup.config.dt_safety = 0.1;
  // Background damping at a rate of 0.02 / dt: the packing settles within a few hundred
  // steps after each wall move (quasi-static: kinetic energy << elastic energy).
  p.setup.specimens[0].global_damping = 0.02 / dem::dem_time_step(p.setup, p.morph);
  dem::DemEngine<Exec> e(p.morph, p.setup);
  // Isotropic compression: every wall moves in by 2% of a grain radius, four times.
  const bool all[3] = {true, true, true};
  const double R = 0.5e-3;
  for (int k = 0; k < 4; ++k) {
    squeeze(e, all, 0.02 * R);
    e.run(300);
  }
  e.run(1000);
  const auto en = e.energies()[0];
  ASSERT_GT(en.elastic, 0.0);
  EXPECT_LT(en.kinetic(), 1e-3 * en.elastic) << "not quasi-static";
  const homog::RegionBox box = homog::specimen_wall_box(e, 0);
  const double V = box.volume();
  const auto spec = homog::homogenize(e, homog::regions_whole_specimens(e, {V}));
  const auto ws = wall_stress(e);
  // Static equilibrium (sum_g F_g (x) x_g = 0): the per-grain sum equals the boundary
  // form (1/V) sum over the wall contacts' nodes f_k (x) x_k (= w + f (x) x_g, the wall
  // pair's first moment about the origin); tolerance 1e-9 of |sigma| (residual grain
  // forces are ~1e-11 of the contact forces after the relaxation).
  {
    const auto cs = reference_contacts(e);
    const auto hg = e.grains_to_host();
    double bf[9] = {};
    for (const auto& c : cs)
      if (c.b < 0)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) bf[3 * i + j] += (c.wa[3 * i + j] + c.f[i] * hg.position[c.a][j]) / V;
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(spec[0].stress[k], bf[k], 1e-9 * max_abs(bf, 9)) << k;
  }
  // Love-Weber stress = wall stress (static equilibrium) within 2%: residual unbalanced
  // forces and contact points lying a penetration depth inside the walls.
  for (int d = 0; d < 3; ++d) {
    EXPECT_LT(ws[d], 0.0);
    EXPECT_NEAR(spec[0].stress[4 * d], ws[d], 0.02 * std::fabs(ws[d])) << "axis " << d;
  }
  EXPECT_GT(spec[0].pressure, 0.0);
  // Fabric of the compressed lattice: all 54 lattice bonds in contact (three axis
  // families of equal size: dev F = 0 for exact axes); the +-2% position perturbations
  // tilt the normals by up to ~0.03 rad, which leaves |alpha^n| ~ 0.1 (measured 0.13):
  // bound 0.2. (A random isotropic packing is not cheap to make here; the formula's
  // isotropic limit is tested on the Fibonacci normal set above.)
  {
    const homog::Sym6& an = spec[0].alpha_n;
    const double norm_an = std::sqrt(an[0] * an[0] + an[1] * an[1] + an[2] * an[2] +
                                     2 * (an[3] * an[3] + an[4] * an[4] + an[5] * an[5]));
    EXPECT_EQ(spec[0].contacts, 54.0);
    EXPECT_LT(norm_an, 0.2);
    EXPECT_EQ(spec[0].coordination, 4.0);
  }
  // 2 x 2 x 2 boxes tiling the wall box: sum_r V_r sigma_r = sum over all grains of the
  // per-grain terms = V sigma; exact up to round-off because every grain lies in exactly
  // one box and the box volumes add up to V.
  std::vector<homog::RegionBox> boxes;
  const Vec3d mid{0.5 * (box.lo[0] + box.hi[0]), 0.5 * (box.lo[1] + box.hi[1]),
                  0.5 * (box.lo[2] + box.hi[2])};
  for (int k = 0; k < 8; ++k) {
    homog::RegionBox b;
    for (int d = 0; d < 3; ++d) {
      const bool upper = (k >> d) & 1;
      b.lo[d] = upper ? mid[d] : box.lo[d];
      b.hi[d] = upper ? box.hi[d] : mid[d];
    }
    boxes.push_back(b);
  }
  const auto byb = homog::homogenize(e, homog::regions_from_boxes(e, boxes));
  // The two ways of reducing the region sums (kernels/RegionReduction.hpp) agree: on CUDA
  // the team-scratch way (shared-memory atomics, any summation order) against the chunked
  // range reduction, to 1e-12 of each field's largest value (round-off of sums of a few
  // hundred terms); host backends use the range reduction for both.
  {
    homog::HomogenizerOptions range, team;
    range.reduction = RegionReductionMethod::range;
    team.reduction = RegionReductionMethod::team_scratch;
    homog::Homogenizer<Exec> hr(e, homog::regions_from_boxes(e, boxes), range), ht(e, homog::regions_from_boxes(e, boxes), team);
    hr.compute(e);
    ht.compute(e);
    const auto agree = [](const std::vector<double>& a, const std::vector<double>& b, const int fields) {
      ASSERT_EQ(a.size(), b.size());
      for (int f = 0; f < fields; ++f) {
        double scale = 0;
        for (size_t r = 0; r * fields < a.size(); ++r) scale = std::max(scale, std::fabs(a[r * fields + f]));
        for (size_t r = 0; r * fields < a.size(); ++r)
          EXPECT_NEAR(a[r * fields + f], b[r * fields + f], 1e-12 * scale)
              << "region " << r << " field " << f;
      }
    };
    agree(hr.main_sums(), ht.main_sums(), homog::kMainFields);
    agree(hr.pre_sums(), ht.pre_sums(), homog::kPreFields);
  }
  // 8 Gauss points of a trilinear hex covering the box: x = mid +- L / (2 sqrt 3), weight V/8.
  std::vector<Vec3d> gp;
  for (int k = 0; k < 8; ++k) {
    Vec3d x;
    for (int d = 0; d < 3; ++d)
      x[d] = mid[d] + ((k >> d) & 1 ? 1.0 : -1.0) * (box.hi[d] - box.lo[d]) / (2.0 * std::sqrt(3.0));
    gp.push_back(x);
  }
  const homog::RegionSet gauss = homog::regions_from_gauss_points(e, gp, std::vector<double>(8, V / 8));
  const auto byg = homog::homogenize(e, gauss);
  for (const auto* set : {&byb, &byg}) {
    double avg[9] = {}, vsum = 0, e_avg = 0;
    int grains = 0;
    for (const homog::MicroState& m : *set) {
      vsum += m.volume;
      grains += m.grains;
      e_avg += m.volume * m.free_energy;
      for (int k = 0; k < 9; ++k) avg[k] += m.volume * m.stress[k];
    }
    EXPECT_EQ(grains, e.n_grains());
    const double sc = max_abs(spec[0].stress.data(), 9);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(avg[k] / vsum, spec[0].stress[k], 1e-10 * sc) << k;
    EXPECT_NEAR(e_avg / vsum, spec[0].free_energy, 1e-10 * spec[0].free_energy);
  }
  // Per-grain stress moments add up to V sigma.
  homog::HomogenizerOptions opt;
  opt.grain_stress = true;
  homog::Homogenizer<Exec> hz(e, homog::regions_whole_specimens(e, {V}), opt);
  const auto again = hz.compute(e);
  auto gs = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), hz.grain_stress());
  double sum[9] = {};
  for (int g = 0; g < e.n_grains(); ++g)
    for (int k = 0; k < 9; ++k) sum[k] += gs(g, k) / V;
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(sum[k], spec[0].stress[k], 1e-10 * max_abs(sum, 9));
  // Determinism: the same computation twice gives the same bits.
  EXPECT_EQ(0, std::memcmp(&again[0].stress, &spec[0].stress, sizeof(homog::Tensor9)));
}

TEST(TEST_CATEGORY, homog_axial_compression_develops_vertical_fabric) {
  // The lattice with its lateral walls left 15 um away from the grains: pushing only the
  // z walls in loads the vertical grain columns, while lateral contacts (2 um gaps on the
  // perturbed lattice) mostly stay open: the contact normals concentrate around z and
  // alpha^n_zz must be clearly positive (5 for normals exactly along z), and so must the
  // normal-force anisotropy's zz part or the fabric's.
  Packing p = lattice_packing(3, 5);
  p.setup.config.dt_safety = 0.1;
  p.setup.specimens[0].global_damping = 0.02 / dem::dem_time_step(p.setup, p.morph);
  dem::DemEngine<Exec> e(p.morph, p.setup);
  const bool z_only[3] = {false, false, true};
  const double R = 0.5e-3;
  for (int k = 0; k < 3; ++k) {
    squeeze(e, z_only, 0.02 * R);
    e.run(300);
  }
  const homog::RegionBox box = homog::specimen_wall_box(e, 0);
  const auto m = homog::homogenize(e, homog::regions_whole_specimens(e, {box.volume()}))[0];
  ASSERT_GT(m.contacts, 5.0);
  EXPECT_GT(m.alpha_n[2], 1.0);
  EXPECT_GT(m.alpha_n[2], m.alpha_n[0]);
  EXPECT_GT(m.alpha_n[2], m.alpha_n[1]);
  EXPECT_LT(m.stress_sym[2], m.stress_sym[0]);  // vertical stress the most compressive
  EXPECT_GT(m.deviatoric, 0.0);
}

TEST(TEST_CATEGORY, homog_is_bitwise_reproducible) {
  // Two engines run identically (fixed thread count) and the same Homogenizer twice: the
  // raw per-region sums and the per-grain stress moments agree bit for bit.
  const auto morph = sphere_library(0.5e-3, 400);
  dem::DemEngine<Exec> a(morph, hand_built_setup()), b(morph, hand_built_setup());
  a.run(3);
  b.run(3);
  homog::RegionSet rs;
  rs.grain_region = {0, 1, 1, 0};
  rs.volume = {1e-9, 1e-9};
  rs.centroid = {{0, 0, 0}, {1e-3, 0, 0}};
  homog::HomogenizerOptions opt;
  opt.grain_stress = true;
  homog::Homogenizer<Exec> ha(a, rs, opt), hb(b, rs, opt);
  ha.compute(a);
  const std::vector<double> first_main = ha.main_sums(), first_pre = ha.pre_sums();
  ha.compute(a);
  hb.compute(b);
  const auto same = [](const std::vector<double>& x, const std::vector<double>& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0;
  };
  EXPECT_TRUE(same(first_main, ha.main_sums()));
  EXPECT_TRUE(same(first_pre, ha.pre_sums()));
  EXPECT_TRUE(same(ha.main_sums(), hb.main_sums()));
  EXPECT_TRUE(same(ha.pre_sums(), hb.pre_sums()));
  auto ga = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ha.grain_stress());
  auto gb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), hb.grain_stress());
  EXPECT_EQ(0, std::memcmp(ga.data(), gb.data(), sizeof(double) * 9 * a.n_grains()));
}

TEST(TEST_CATEGORY, homog_rows_append_to_a_material_data_set) {
  const auto morph = sphere_library(0.5e-3, 400);
  dem::DemEngine<Exec> e(morph, hand_built_setup());
  e.run(3);
  const auto ms = homog::homogenize(e, homog::regions_whole_specimens(e, {1e-8}));
  const std::string path = ::testing::TempDir() + "homog_rows_" + std::string(Exec::name()) + ".h5";
  std::remove(path.c_str());
  const std::array<double, 6> eps{-1e-3, -1e-3, -2e-3, 0, 0, 1e-4};
  EXPECT_EQ(homog::append_dem_material_rows(path, "stage0", ms, {eps}, {{"region", "0"}}, {{"recipe", "test"}}), 1);
  EXPECT_EQ(homog::append_dem_material_rows(path, "stage0", {ms[0], ms[0]}, {eps, eps}), 3);
  const io::MaterialDataSet ds = io::read_material_dataset(path);
  ASSERT_EQ(ds.columns, homog::dem_material_columns());
  ASSERT_EQ(ds.trajectories.size(), 1u);
  ASSERT_EQ(ds.rows(0), 3);
  const auto row = homog::dem_material_row(ms[0], eps);
  for (size_t k = 0; k < row.size(); ++k) EXPECT_EQ(ds.trajectories[0].values[k], row[k]) << ds.columns[k];
  const int sig3 = ds.require_column("sig_3", "test"), sig4 = ds.require_column("sig_4", "test");
  EXPECT_EQ(ds.trajectories[0].values[sig3], ms[0].stress_sym[2]);
  EXPECT_DOUBLE_EQ(ds.trajectories[0].values[sig4], std::sqrt(2.0) * ms[0].stress_sym[3]);
  EXPECT_EQ(ds.trajectories[0].values[ds.require_column("A", "test")], ms[0].free_energy);
  // A region without grains has no void ratio: refused, naming the region and the column.
  homog::MicroState empty;
  empty.region = 7;
  empty.volume = 1e-9;
  empty.void_ratio = INFINITY;
  try {
    homog::dem_material_row(empty, eps);
    ADD_FAILURE() << "expected a refusal";
  } catch (const Error& ex) {
    EXPECT_NE(std::string(ex.what()).find("region 7"), std::string::npos) << ex.what();
    EXPECT_NE(std::string(ex.what()).find("void_ratio"), std::string::npos) << ex.what();
  }
  std::remove(path.c_str());
}

TEST(TEST_CATEGORY, homog_cumulative_dissipation_is_the_sum_of_increments) {
  // D (from the grains' dissipated_friction tallies, which the integrator feeds with the
  // same per-pair friction_increment, split half/half) must equal the sum of the per-step
  // dD over the run, per region, to round-off (1e-12 relative: different summation order).
  const auto morph = sphere_library(0.5e-3, 400);
  dem::DemEngine<Exec> e(morph, hand_built_setup());
  homog::RegionSet rs;
  rs.grain_region = {0, 1, 1, 0};
  rs.volume = {1e-9, 2e-9};
  rs.centroid = {{0, 0, 0}, {1e-3, 0, 0}};
  homog::Homogenizer<Exec> h(e, rs);
  double sum[2] = {0, 0};
  for (int k = 0; k < 5; ++k) {
    e.step();
    const auto ms = h.compute(e);
    for (int r = 0; r < 2; ++r) sum[r] += ms[r].dissipation_increment;
  }
  const auto ms = h.compute(e);
  EXPECT_GT(sum[0] + sum[1], 0.0) << "set-up: contacts should slide";
  for (int r = 0; r < 2; ++r) EXPECT_NEAR(ms[r].dissipation, sum[r], 1e-12 * (sum[0] + sum[1])) << r;
  // Whole specimen: D x V equals the engine's friction tally.
  const auto whole = homog::homogenize(e, homog::regions_whole_specimens(e, {1e-8}));
  EXPECT_NEAR(whole[0].dissipation * 1e-8, e.energies()[0].friction, 1e-12 * e.energies()[0].friction);
}

TEST(TEST_CATEGORY, homog_mobilized_friction_follows_a_change_of_the_engine_friction) {
  // A consolidation at another friction (lab target void ratio, [stage] friction) changes the
  // engine's mu after the Homogenizer was built: the mobilized friction |f_t| / (mu f_n) must
  // use the current mu. Halving mu (0.05 -> 0.025, exact in binary) with the forces unchanged
  // (no step between the two computes) doubles every term, so the mean doubles exactly;
  // EXPECT_DOUBLE_EQ (4 ulp) only guards the division of the mean.
  const auto morph = sphere_library(0.5e-3, 400);
  dem::DemEngine<Exec> e(morph, hand_built_setup());
  e.run(3);
  homog::Homogenizer<Exec> h(e, homog::regions_whole_specimens(e, {1e-8}));
  const double before = h.compute(e)[0].mobilized_friction;
  ASSERT_GT(before, 0.0) << "set-up: frictional contacts should carry tangential force";
  e.set_material_friction(0, 0.5 * e.setup().materials[0].mu);
  const double after = h.compute(e)[0].mobilized_friction;
  EXPECT_DOUBLE_EQ(after, 2.0 * before);
}

TEST(TEST_CATEGORY, homog_periodic_cell_stress_uses_image_branch_vectors) {
  // 27 frictional spheres on a perturbed simple cubic lattice (spacing 1.96 R: every
  // lattice neighbour overlaps, a third of the contacts cross the cell faces), sheared and
  // compressed through the cell for 40 steps: tangential forces, forces across the
  // boundary with pair shifts h n != 0 and a non-orthogonal cell.
  const double R = 0.5e-3, d = 1.96 * R, side = 3.0 * d;
  morphology::BuildOptions opt;
  opt.cells_per_diameter = 20;
  opt.nodes = 200;
  const std::vector<morphology::LevelSetGrain> morph = {morphology::make_sphere(R, opt)};
  dem::DemSetup s;
  s.materials = {test::material(2650.0, 3.0e4, 2.7e4, 0.4, 0.5)};
  s.specimens[0].periodic = true;
  s.specimens[0].cell = {side, 0, 0, 0, side, 0, 0, 0, side};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        dem::DemGrain g;
        g.position = {(i + 0.5 + 0.01 * u(rng)) * d, (j + 0.5 + 0.01 * u(rng)) * d,
                      (k + 0.5 + 0.01 * u(rng)) * d};
        g.velocity = {0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)};
        s.grains.push_back(g);
      }
  dem::DemEngine<Exec> e(morph, s);
  e.set_cell_velocity_gradient(0, {-5.0, 40.0, 0, 0, -5.0, 0, 10.0, 0, -5.0});
  e.run(40);
  const auto c = e.contacts_to_host();
  const auto g = e.grains_to_host();
  int crossing = 0;
  for (const Vec3d& sh : c.shift) crossing += (sh[0] != 0 || sh[1] != 0 || sh[2] != 0) ? 1 : 0;
  ASSERT_GT(crossing, 10) << "set-up: contacts across the cell faces expected";
  const double V = e.cell_volume(0);
  const dem::Mat3d ref = dem::love_weber_stress(c, g, 0, V);
  homog::HomogenizerOptions o;
  o.grain_stress = true;
  homog::Homogenizer<Exec> h(e, homog::regions_periodic_cells(e), o);
  const homog::MicroState m = h.compute(e)[0];
  EXPECT_EQ(m.volume, V);
  double scale = 0;
  for (double x : ref) scale = std::max(scale, std::fabs(x));
  ASSERT_GT(scale, 0.0);
  // Same sums in another order (per grain side vs per pair): round-off, 1e-12 relative.
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(m.stress[k], ref[k], 1e-12 * scale) << k;
  // Per-grain moments add up to V sigma (the second grain's moment uses its image).
  auto W = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), h.grain_stress());
  for (int k = 0; k < 9; ++k) {
    double sum = 0;
    for (int q = 0; q < e.n_grains(); ++q) sum += W(q, k);
    EXPECT_NEAR(sum / V, ref[k], 1e-12 * scale) << k;
  }
  // Without the image correction the stress would be off by O(1): the crossing pairs'
  // naive branch vectors are ~ the cell size.
  dem::DemHostContacts naive = c;
  for (Vec3d& sh : naive.shift) sh = {0, 0, 0};
  const dem::Mat3d wrong = dem::love_weber_stress(naive, g, 0, V);
  double diff = 0;
  for (int k = 0; k < 9; ++k) diff = std::max(diff, std::fabs(wrong[k] - ref[k]));
  EXPECT_GT(diff, 0.1 * scale);
}

}  // namespace

namespace {

// Per-node records (kernels/HomogenizationNodes.hpp) re-evaluate the contacting nodes with
// the engine's narrow phase and law at dt = 0 with the stored tangential history. With
// restitution 1 (no viscous term) they must add up to each pair's aggregated force: the
// same node forces in another summation order (the engine reduces over team threads and
// vector lanes), so to round-off, 1e-12 of the largest pair force; the node count equals the
// engine's. With damping (restitution 0.5) the difference is the pair's viscous force, which
// the file keeps per pair: nonzero for the pairs that are closing or opening.
void check_node_contacts(const double restitution, const bool expect_damping) {
  const auto morph = sphere_library(0.5e-3, 400);
  dem::DemSetup s = hand_built_setup();
  s.materials[0].restitution = restitution;
  dem::DemEngine<Exec> e(morph, s);
  e.run(3);
  const homog::HostNodeContacts c = homog::node_contacts(e);
  ASSERT_EQ(c.first.size(), 4u) << "pairs (0,1), (0,2), (1,2), (0,3) touch";
  double fmax = 0, dmax = 0;
  int sliding = 0;
  for (size_t p = 0; p < c.first.size(); ++p) {
    EXPECT_EQ(c.node_offset[p + 1] - c.node_offset[p], c.engine_node_count[p]) << "pair " << p;
    for (int d = 0; d < 3; ++d) fmax = std::max(fmax, std::fabs(c.pair_force[3 * p + d]));
  }
  for (size_t p = 0; p < c.first.size(); ++p) {
    double sum[3] = {0, 0, 0};
    for (int64_t n = c.node_offset[p]; n < c.node_offset[p + 1]; ++n) {
      EXPECT_EQ(c.pair[n], static_cast<int>(p));
      for (int d = 0; d < 3; ++d) sum[d] += c.force[3 * n + d];
      // f = f_n n + f_t with f_t normal to n; |n| = 1.
      const double* f = &c.force[3 * n];
      const double* nn = &c.normal[3 * n];
      const double* ft = &c.tangential_force[3 * n];
      for (int d = 0; d < 3; ++d) EXPECT_NEAR(f[d], c.normal_force[n] * nn[d] + ft[d], 1e-12 * fmax);
      EXPECT_NEAR(ft[0] * nn[0] + ft[1] * nn[1] + ft[2] * nn[2], 0.0, 1e-12 * fmax);
      EXPECT_GT(c.normal_force[n], 0.0);
      EXPECT_LE(c.mobilized[n], 1.0 + 1e-9);
      if (c.sliding[n]) {
        ++sliding;
        EXPECT_NEAR(c.mobilized[n], 1.0, 1e-9);
      }
    }
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(sum[d] + c.damping_force[3 * p + d], c.pair_force[3 * p + d], 1e-12 * fmax);
      dmax = std::max(dmax, std::fabs(c.damping_force[3 * p + d]));
    }
  }
  EXPECT_GT(sliding, 0) << "set-up: some nodes at the Coulomb cap";
  if (expect_damping)
    EXPECT_GT(dmax, 1e-6 * fmax);
  else
    EXPECT_LT(dmax, 1e-12 * fmax) << "nodes must add up to the pair force without damping";
}

}  // namespace

TEST(TEST_CATEGORY, homog_node_contacts_add_up_to_the_pair_forces) {
  check_node_contacts(1.0, false);
  check_node_contacts(0.5, true);
}
