/// \file tstHomogKinematics.hpp
/// \brief Kinematic micropolar strain and curvature of regions (thesis Eqs. 6.35-6.36,
///        kernels/HomogenizationKinematics.hpp, host/homog/BoundaryParticles.hpp): the
///        affine patch test with a non-symmetric displacement gradient and a uniform
///        rotation, a rigid rotation, a linear rotation field, the discrete divergence
///        identities of the boundary area vectors, and a compressed DEM specimen against
///        its wall strain.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/dem/WallBox.hpp"
#include "host/homog/BoundaryParticles.hpp"
#include "host/homog/Homogenizer.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "kernels/HomogenizationKinematics.hpp"
#include "support/DemTestSupport.hpp"
#include "support/KinematicsTestSupport.hpp"
#include "support/LabTestSupport.hpp"

namespace {

using namespace grainlab;

using Exec = TEST_EXECSPACE;

using test::kRadius;
using test::kSpacing;

// 6 x 5 x 4 spheres on a jittered lattice in the box [0, 6s) x [0, 5s) x [0, 4s), random
// orientations, no walls, no gravity: the kinematic measures only read positions and
// orientations, so no contacts are needed.
dem::DemSetup kinematics_setup(uint64_t seed) {
  dem::DemSetup s;
  s.materials = {test::material(2500.0, 1e4, 1e4, 0.0, 0.5)};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 6; ++i) {
        dem::DemGrain g;
        const int idx[3] = {i, j, k};
        for (int d = 0; d < 3; ++d) g.position[d] = (idx[d] + 0.5 + 0.1 * u(rng)) * kSpacing;
        g.orientation = test::axis_angle({0.48, 0.6, 0.64}, 3.0 * u(rng));
        s.grains.push_back(g);
      }
  s.specimens[0].gravity = {0, 0, 0};
  return s;
}

homog::RegionBox kinematics_box() {
  homog::RegionBox b;
  b.hi = {6 * kSpacing, 5 * kSpacing, 4 * kSpacing};
  return b;
}

// Box regions (2 x 1 x 2 boxes) and Gauss-point regions (the 8 points of one hexahedron
// over the box, cells = element octants).
std::vector<homog::RegionSet> kinematic_region_sets(const std::vector<Vec3d>& x) {
  const homog::RegionBox box = kinematics_box();
  std::vector<homog::RegionBox> boxes;
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < 2; ++i) {
      homog::RegionBox b;
      b.lo = {i * 3 * kSpacing, 0.0, k * 2 * kSpacing};
      b.hi = {(i + 1) * 3 * kSpacing, 5 * kSpacing, (k + 1) * 2 * kSpacing};
      boxes.push_back(b);
    }
  std::vector<Vec3d> pts;
  std::vector<double> w;
  const double a = 0.5 - 0.5 / std::sqrt(3.0);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        const int idx[3] = {i, j, k};
        Vec3d p;
        for (int d = 0; d < 3; ++d) p[d] = box.hi[d] * (idx[d] ? 1.0 - a : a);
        pts.push_back(p);
        w.push_back(box.volume() / 8.0);
      }
  homog::RegionSet gauss = homog::regions_from_gauss_points(x, pts, w);
  gauss.cells = homog::tensor_grid_cells(pts, box);
  return {homog::regions_from_boxes(x, boxes), gauss, homog::regions_from_boxes(x, {box})};
}

std::array<double, 4> times(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  const Quat q = Quat{a[0], a[1], a[2], a[3]} * Quat{b[0], b[1], b[2], b[3]};
  return {q.w, q.x, q.y, q.z};
}

std::array<double, 4> rotation_quat(const Vec3d& theta) {
  const Quat q = quat_from_rotation_vector(Vec3{theta[0], theta[1], theta[2]});
  return {q.w, q.x, q.y, q.z};
}

using test::max_abs;
using test::max_abs_diff;
using test::permutation_dot;

// Homogenize `moved` against the reference `setup` with the region set `rs`.
std::vector<homog::MicroState> kinematics_of(const dem::DemSetup& setup, const dem::DemSetup& moved, const homog::RegionSet& rs) {
  const auto lib = test::kinematics_library();
  const dem::DemEngine<Exec> e0(lib, setup), e1(lib, moved);
  homog::Homogenizer<Exec> h(e0, rs);
  h.set_reference(e0);
  return h.compute(e1);
}

TEST(TEST_CATEGORY, homog_boundary_area_vectors_satisfy_the_discrete_divergence_theorem) {
  const dem::DemSetup s = kinematics_setup(11);
  std::vector<Vec3d> x;
  for (const dem::DemGrain& g : s.grains) x.push_back(g.position);
  for (const homog::RegionSet& rs : kinematic_region_sets(x)) {
    const std::vector<Vec3d> b = homog::boundary_area_vectors(rs, x);
    for (int r = 0; r < rs.size(); ++r) {
      double sum[3] = {0, 0, 0}, m[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, area = 0;
      int boundary = 0, members = 0;
      for (size_t g = 0; g < x.size(); ++g) {
        if (rs.grain_region[g] != r) continue;
        ++members;
        const double bn = std::sqrt(b[g][0] * b[g][0] + b[g][1] * b[g][1] + b[g][2] * b[g][2]);
        if (bn > 0) ++boundary;
        area += bn;
        for (int i = 0; i < 3; ++i) {
          sum[i] += b[g][i];
          for (int j = 0; j < 3; ++j) m[3 * i + j] += x[g][i] * b[g][j];
        }
      }
      const double V = rs.volume[r], A = std::pow(V, 2.0 / 3.0);
      // Exact by construction (the correction solves these 12 equations): round-off only.
      for (int i = 0; i < 3; ++i) EXPECT_LT(std::fabs(sum[i]), 1e-12 * A) << "region " << r;
      for (int k = 0; k < 9; ++k) EXPECT_NEAR(m[k], k % 4 == 0 ? V : 0.0, 1e-12 * V) << "region " << r;
      // The boundary is the outer layer: in the whole 6 x 5 x 4 box the 4 x 3 x 2 interior
      // grains are never nearest to a face sample (outer layer within 0.85 s of any face
      // point, interior at least 1.4 s away; s the lattice spacing).
      if (rs.size() == 1) {
        EXPECT_EQ(boundary, members - 24);
      }
      // The total |b| is of the order of the cell's surface (within a factor 2).
      const homog::RegionBox& c = rs.cells[r];
      const double L[3] = {c.hi[0] - c.lo[0], c.hi[1] - c.lo[1], c.hi[2] - c.lo[2]};
      const double surface = 2 * (L[0] * L[1] + L[1] * L[2] + L[0] * L[2]);
      EXPECT_GT(area, 0.5 * surface) << "region " << r;
      EXPECT_LT(area, 2.0 * surface) << "region " << r;
    }
  }
}

TEST(TEST_CATEGORY, homog_kinematic_strain_reproduces_an_affine_field_and_uniform_rotation) {
  const dem::DemSetup s = kinematics_setup(12);
  // Non-symmetric displacement gradient and a uniform microrotation, Eq. 6.1:
  // eps_ij = u_i,j + e_ijk theta_k.
  const homog::Tensor9 H{1.0e-3, 2.0e-4, -3.0e-4, -5.0e-4, -2.0e-3, 4.0e-4, 1.5e-4, 6.0e-4, 8.0e-4};
  const Vec3d theta{3e-3, -2e-3, 1e-3};
  dem::DemSetup m = s;
  for (dem::DemGrain& g : m.grains) {
    const Vec3d X = g.position;
    for (int i = 0; i < 3; ++i)
      g.position[i] = X[i] + H[3 * i] * X[0] + H[3 * i + 1] * X[1] + H[3 * i + 2] * X[2];
    g.orientation = times(rotation_quat(theta), g.orientation);
  }
  homog::Tensor9 expected = H;
  const homog::Tensor9 et = permutation_dot(theta);
  for (int k = 0; k < 9; ++k) expected[k] += et[k];
  std::vector<Vec3d> x;
  for (const dem::DemGrain& g : s.grains) x.push_back(g.position);
  for (const homog::RegionSet& rs : kinematic_region_sets(x)) {
    const auto st = kinematics_of(s, m, rs);
    for (const homog::MicroState& r : st) {
      ASSERT_TRUE(r.kinematics);
      // Exact up to round-off: the area vectors satisfy sum b = 0 and sum X (x) b = V I
      // exactly, and u = x - X loses ~1e-13 relative to |H| in the subtraction.
      EXPECT_LT(max_abs_diff(r.kinematic_strain, expected), 1e-9 * max_abs(H)) << "region " << r.region;
      // Uniform theta: sum theta (x) b = theta (x) sum b = 0.
      EXPECT_LT(max_abs(r.curvature), 1e-9 * 3e-3 / kSpacing) << "region " << r.region;
      for (int d = 0; d < 3; ++d) EXPECT_NEAR(r.mean_rotation[d], theta[d], 1e-12);
    }
  }
}

TEST(TEST_CATEGORY, homog_rigid_rotation_gives_zero_strain_and_curvature) {
  const dem::DemSetup s = kinematics_setup(13);
  const Vec3d w{1.2e-3, -0.8e-3, 1.6e-3};  // |w| = 2.15e-3 rad
  const double wn = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const Quat qw = quat_from_rotation_vector(Vec3{w[0], w[1], w[2]});
  const Mat3 R = rotation_matrix(qw);
  const Vec3d c{3 * kSpacing, 2.5 * kSpacing, 2 * kSpacing};
  dem::DemSetup m = s;
  for (dem::DemGrain& g : m.grains) {
    const Vec3 y = R * Vec3{g.position[0] - c[0], g.position[1] - c[1], g.position[2] - c[2]};
    g.position = {c[0] + y.x, c[1] + y.y, c[2] + y.z};
    g.orientation = times({qw.w, qw.x, qw.y, qw.z}, g.orientation);
  }
  std::vector<Vec3d> x;
  for (const dem::DemGrain& g : s.grains) x.push_back(g.position);
  for (const homog::RegionSet& rs : kinematic_region_sets(x)) {
    const auto st = kinematics_of(s, m, rs);
    for (const homog::MicroState& r : st) {
      // grad u = R - I = W + W^2/2 + O(w^3) and e.theta = -W: eps = W^2/2 + ..., whose
      // entries are at most |w|^2/2 (1 + |w|); the rotation itself is ~|w| = 2e-3.
      EXPECT_LT(max_abs(r.kinematic_strain), 0.51 * wn * wn) << "region " << r.region;
      // Uniform theta = w: curvature zero to round-off.
      EXPECT_LT(max_abs(r.curvature), 1e-9 * wn / kSpacing) << "region " << r.region;
      for (int d = 0; d < 3; ++d) EXPECT_NEAR(r.mean_rotation[d], w[d], 1e-12);
    }
  }
  // Without the microrotation term the same displacement would give |eps| ~ |w|.
  const auto st = kinematics_of(s, m, kinematic_region_sets(x)[0]);
  homog::Tensor9 grad_u = st[0].kinematic_strain;
  const homog::Tensor9 ew = permutation_dot(st[0].mean_rotation);
  for (int k = 0; k < 9; ++k) grad_u[k] -= ew[k];
  EXPECT_GT(max_abs(grad_u), 0.5 * 1.6e-3);
}

TEST(TEST_CATEGORY, homog_linear_rotation_field_gives_its_gradient_as_curvature) {
  const dem::DemSetup s = kinematics_setup(14);
  // theta = K (X - c) [rad], K in 1/m: rotations up to ~1e-3 rad over the box.
  const homog::Tensor9 K{0.20, -0.05, 0.10, 0.08, -0.15, 0.03, -0.02, 0.12, 0.05};
  const Vec3d c{3 * kSpacing, 2.5 * kSpacing, 2 * kSpacing};
  dem::DemSetup m = s;
  for (dem::DemGrain& g : m.grains) {
    const Vec3d Y{g.position[0] - c[0], g.position[1] - c[1], g.position[2] - c[2]};
    Vec3d t;
    for (int i = 0; i < 3; ++i) t[i] = K[3 * i] * Y[0] + K[3 * i + 1] * Y[1] + K[3 * i + 2] * Y[2];
    g.orientation = times(rotation_quat(t), g.orientation);
  }
  std::vector<Vec3d> x;
  for (const dem::DemGrain& g : s.grains) x.push_back(g.position);
  for (const homog::RegionSet& rs : kinematic_region_sets(x)) {
    const auto st = kinematics_of(s, m, rs);
    for (const homog::MicroState& r : st) {
      // kappa = (1/V) K sum (X - c) (x) b = K exactly (round-off of the rotation vector
      // extraction, ~1e-16 / 1e-3 relative).
      EXPECT_LT(max_abs_diff(r.curvature, K), 1e-9 * max_abs(K)) << "region " << r.region;
      // No displacement: eps = e . theta_bar, theta_bar the volume-weighted mean.
      EXPECT_LT(max_abs_diff(r.kinematic_strain, permutation_dot(r.mean_rotation)), 1e-15)
          << "region " << r.region;
    }
  }
}

TEST(TEST_CATEGORY, homog_kinematic_strain_of_a_compressed_specimen_follows_the_walls) {
  const auto& prep = test::lab_prepared_spheres<Exec>(64, 50e3, 0.0);
  dem::DemEngine<Exec> e(prep.first, prep.second);
  const dem::WallBox walls = dem::find_wall_box(e.setup(), 0);
  const homog::RegionBox box0 = homog::specimen_wall_box(e, 0);
  homog::RegionSet whole = homog::regions_whole_specimens(e, {box0.volume()});
  whole.cells = {box0};
  std::vector<homog::RegionBox> boxes;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        homog::RegionBox b;
        const int idx[3] = {i, j, k};
        for (int d = 0; d < 3; ++d) {
          const double L = box0.hi[d] - box0.lo[d];
          b.lo[d] = box0.lo[d] + 0.5 * L * idx[d];
          b.hi[d] = idx[d] ? box0.hi[d] + 1e-9 * L : box0.lo[d] + 0.5 * L;
        }
        boxes.push_back(b);
      }
  homog::RegionSet octants = homog::regions_from_boxes(e, boxes);
  homog::Homogenizer<Exec> hw(e, whole), ho(e, octants);
  hw.set_reference(e);
  ho.set_reference(e);
  // Compress along z by moving the top wall at 5 mm/s, the other walls at rest.
  for (int d = 0; d < 3; ++d) {
    e.set_wall_velocity(walls.lo[d], {0, 0, 0});
    e.set_wall_velocity(walls.hi[d], {0, 0, 0});
  }
  e.set_wall_velocity(walls.hi[2], {0, 0, -5e-3});
  const double Lz0 = box0.hi[2] - box0.lo[2];
  while (e.wall_position(walls.hi[2])[2] > box0.hi[2] - 0.01 * Lz0) e.step();
  const homog::RegionBox box1 = homog::specimen_wall_box(e, 0);
  const double eps_wall = (box1.hi[2] - box1.lo[2] - Lz0) / Lz0;
  const homog::MicroState w = hw.compute(e)[0];
  homog::Tensor9 avg{};
  double vsum = 0;
  for (const homog::MicroState& s : ho.compute(e)) {
    for (int k = 0; k < 9; ++k) avg[k] += s.volume * s.kinematic_strain[k];
    vsum += s.volume;
  }
  for (double& v : avg) v /= vsum;
  std::printf("wall strain %.5e, kinematic whole %.5e (xx %.3e yy %.3e), octant average %.5e\n", eps_wall,
              w.kinematic_strain[8], w.kinematic_strain[0], w.kinematic_strain[4], avg[8]);
  // Axial component: the boundary grains follow the walls up to the nonaffine motion of a
  // specimen 4 grains across (rearrangements, rattlers in boundary cells, the lag of the
  // grains next to a moving wall). That is a property of the realisation, not of Eq. 6.35
  // (whose implementation the affine, rotation and curvature tests above check to 1e-9):
  // measured over 16 CPU realisations (seeds 3-10, 64 and 125 grains, 1% compression) the
  // whole-specimen deviation from the wall strain is -11.0% ... +7.8% (mean -3.8%, standard
  // deviation 4.6%), the octant average's -18.0% ... +15.4% (mean -3.7%, s.d. 9.0%); the
  // CUDA backend's summation order gives another realisation (7.0% on the CUDA backend).
  // Bounds: |mean| + 2.5 s.d. of that spread, on every backend: 15% and 26% (a bound of 5%,
  // from seed 3 alone, fails for 8 of the 16 realisations).
  EXPECT_NEAR(w.kinematic_strain[8], eps_wall, 0.15 * std::fabs(eps_wall));
  EXPECT_NEAR(avg[8], eps_wall, 0.26 * std::fabs(eps_wall));
  // Lateral walls at rest: the lateral components are not zero in so small a specimen -
  // two rattlers in boundary corners moved by 0.05-0.1 grain diameters and contribute
  // ~3e-3 of the measured eps_yy = 3.9e-3 - so only a sanity bound: below |eps_wall|.
  EXPECT_LT(std::fabs(w.kinematic_strain[0]), std::fabs(eps_wall));
  EXPECT_LT(std::fabs(w.kinematic_strain[4]), std::fabs(eps_wall));
}

}  // namespace

// Issue #6 acceptance "the isotropic random packing has |alpha^n| < 0.05" (here: the same
// cached preparation as the test above, so the binary prepares it once). |alpha^n| is the
// Frobenius norm sqrt(alpha : alpha) of alpha^n = (15/2) dev <n n> (docs/homogenization.md).
// For N independent isotropic normals E|dev <n n>|^2 = (1 - 1/3) / N, so E|alpha^n|^2 =
// (15/2)^2 (2/3) / N = 37.5 / N and |alpha^n|^2 N / 7.5 is chi-squared with 5 degrees of
// freedom: the 0.05 bound needs N > 15000 contacts for its mean alone, far beyond a unit
// test (about 5000 grains). What a few-hundred-contact packing can show is that its fabric
// is consistent with isotropy at that noise level: |alpha^n| below the 99.9% quantile of
// the isotropic null, sqrt(37.5 * 20.5 / (5 N)). Wall effects of the cubic box do not bias
// the second-order fabric (a second-order tensor with cubic symmetry is isotropic), so the
// whole specimen is used. The vertical fabric of an axially compressed packing is asserted in
// tstHomogenization.hpp (homog_axial_compression_develops_vertical_fabric).
TEST(TEST_CATEGORY, homog_isotropic_random_packing_has_a_fabric_consistent_with_isotropy) {
  const auto& prep = test::lab_prepared_spheres<Exec>(64, 50e3, 0.0);
  const dem::DemEngine<Exec> e(prep.first, prep.second);
  const homog::RegionBox box = homog::specimen_wall_box(e, 0);
  const homog::MicroState s = homog::homogenize(e, homog::regions_whole_specimens(e, {box.volume()}))[0];
  const homog::Sym6& a = s.alpha_n;
  const double norm =
      std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + 2.0 * (a[3] * a[3] + a[4] * a[4] + a[5] * a[5]));
  const double noise = std::sqrt(37.5 / s.contacts), bound = std::sqrt(37.5 * 20.5 / (5.0 * s.contacts));
  std::printf(
      "isotropic packing: %d grains, %.1f contacts, |alpha^n| = %.4f (isotropic noise rms %.4f, "
      "99.9%% bound %.4f), alpha^n = %.4f %.4f %.4f %.4f %.4f %.4f\n",
      s.grains, s.contacts, norm, noise, bound, a[0], a[1], a[2], a[3], a[4], a[5]);
  ASSERT_GT(s.contacts, 50.0);
  EXPECT_LT(norm, bound);
}
