/// \file tstHomogPeriodicKinematics.hpp
/// \brief Kinematic micropolar strain and curvature of a periodic cell (thesis Eqs. 6.35-6.36;
///        kernels/HomogenizationKinematics.hpp with the cell as the region: regions_periodic_cells,
///        boundary_area_vectors on the cell frame): an imposed homogeneous deformation of the cell
///        h1 = F h0 with affine grain motion x = o + F (X - o) + t, where the uniform translation t
///        carries about half of the grains across the cell faces and they are wrapped back into the
///        deformed cell, so the kinematic pass must unwrap their displacements by the cell image.
///        Orthogonal and sheared (parallelepiped) reference cells; uniform and linear
///        microrotation fields.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/homog/Homogenizer.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "support/DemTestSupport.hpp"
#include "support/KinematicsTestSupport.hpp"

namespace {

using namespace grainlab;

using Exec = TEST_EXECSPACE;

using test::kRadius;
using test::kSpacing;

using test::max_abs;
using test::max_abs_diff;
using test::permutation_dot;

Vec3d times(const homog::Tensor9& A, const Vec3d& x) {
  return {A[0] * x[0] + A[1] * x[1] + A[2] * x[2], A[3] * x[0] + A[4] * x[1] + A[5] * x[2],
          A[6] * x[0] + A[7] * x[1] + A[8] * x[2]};
}

homog::Tensor9 matmul(const homog::Tensor9& A, const homog::Tensor9& B) {
  homog::Tensor9 C{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) C[3 * i + j] += A[3 * i + k] * B[3 * k + j];
  return C;
}

/// The imposed motion: displacement gradient H (F = I + H), translation t, microrotation
/// theta = w0 + K (X - c) (c the reference cell centre), reference cell h0.
struct CellMotion {
  homog::Tensor9 H{};
  Vec3d t{0, 0, 0};
  Vec3d w0{0, 0, 0};
  homog::Tensor9 K{};
  homog::Tensor9 h0{6 * kSpacing, 0, 0, 0, 5 * kSpacing, 0, 0, 0, 4 * kSpacing};
};

const Vec3d kOrigin{-1e-3, 2e-3, 0.5e-3};

// 6 x 5 x 4 spheres on a jittered lattice filling the periodic cell h (fractional
// coordinates of the lattice sites mapped through h), random orientations, no gravity.
dem::DemSetup periodic_lattice(const homog::Tensor9& h) {
  dem::DemSetup s;
  s.materials = {test::material(2500.0, 1e4, 1e4, 0.0, 0.5)};
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n[3] = {6, 5, 4};
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const int idx[3] = {i, j, k};
        Vec3d f;
        for (int d = 0; d < 3; ++d) f[d] = (idx[d] + 0.5 + 0.1 * u(rng)) / n[d];
        const Vec3d y = times(h, f);
        dem::DemGrain g;
        for (int d = 0; d < 3; ++d) g.position[d] = kOrigin[d] + y[d];
        g.orientation = test::axis_angle({0.48, 0.6, 0.64}, 3.0 * u(rng));
        s.grains.push_back(g);
      }
  s.specimens[0].gravity = {0, 0, 0};
  s.specimens[0].periodic = true;
  s.specimens[0].cell = h;
  s.specimens[0].cell_origin = kOrigin;
  return s;
}

struct CellResult {
  homog::MicroState state;                ///< region 0 (the cell when split is 1 x 1 x 1)
  std::vector<homog::MicroState> states;  ///< every region
  int crossed = 0;                 ///< grains wrapped back across a face of the deformed cell
  std::vector<Vec3d> area;         ///< boundary area vectors of the reference
};

// The reference lattice and its image under `m` (cell F h0, grains moved and wrapped into
// [0, 1)^3 of the deformed cell, orientations rotated by theta), homogenized with the
// reference's cell as the region.
CellResult deform_cell(const CellMotion& m, const std::array<int, 3>& split = {1, 1, 1}) {
  const std::vector<morphology::LevelSetGrain> lib = test::kinematics_library();
  const dem::DemSetup s0 = periodic_lattice(m.h0);
  homog::Tensor9 F = m.H;
  for (int d = 0; d < 3; ++d) F[4 * d] += 1.0;
  dem::DemSetup s1 = s0;
  s1.specimens[0].cell = matmul(F, m.h0);
  homog::RegionFrame deformed;
  deformed.origin = kOrigin;
  deformed.h = s1.specimens[0].cell;
  const Vec3d half = times(m.h0, {0.5, 0.5, 0.5});
  CellResult r;
  for (dem::DemGrain& g : s1.grains) {
    const Vec3d Y{g.position[0] - kOrigin[0], g.position[1] - kOrigin[1], g.position[2] - kOrigin[2]};
    const Vec3d FY = times(F, Y);
    Vec3d x;
    for (int d = 0; d < 3; ++d) x[d] = kOrigin[d] + FY[d] + m.t[d];
    Vec3d f = deformed.fractional(x);
    bool wrapped = false;
    for (int d = 0; d < 3; ++d) {
      const double n = std::floor(f[d]);
      wrapped = wrapped || n != 0.0;
      f[d] -= n;
    }
    r.crossed += wrapped ? 1 : 0;
    const Vec3d y = times(deformed.h, f);
    for (int d = 0; d < 3; ++d) g.position[d] = kOrigin[d] + y[d];
    const Vec3d KY = times(m.K, {Y[0] - half[0], Y[1] - half[1], Y[2] - half[2]});
    const Quat q = quat_from_rotation_vector(Vec3{m.w0[0] + KY[0], m.w0[1] + KY[1], m.w0[2] + KY[2]}) *
                   Quat{g.orientation[0], g.orientation[1], g.orientation[2], g.orientation[3]};
    g.orientation = {q.w, q.x, q.y, q.z};
  }
  const dem::DemEngine<Exec> e0(lib, s0), e1(lib, s1);
  const bool whole = split[0] * split[1] * split[2] == 1;
  homog::Homogenizer<Exec> h(e0, whole ? homog::regions_periodic_cells(e0) : homog::regions_periodic_sub_cells(e0, split));
  h.set_reference(e0);
  if (whole) {
    const auto geo = homog::periodic_cell_geometry(e1, 0);
    h.set_region_geometry(0, geo.first, geo.second);
  } else {
    const std::vector<homog::RegionFrame> frames = homog::periodic_sub_cell_frames(e1, split);
    for (size_t k = 0; k < frames.size(); ++k) {
      const auto geo = homog::frame_geometry(frames[k]);
      h.set_region_geometry(static_cast<int>(k), geo.first, geo.second);
    }
  }
  r.states = h.compute(e1);
  r.state = r.states[0];
  r.area = h.boundary_areas();
  return r;
}

// A non-symmetric H with entries up to 1.6e-2 (simple shear 1e-2 plus stretch and spin)
// and a translation of 0.35 and -0.2 cell widths along x and y: about half of the 120
// grains end up wrapped.
CellMotion shear_and_translation() {
  CellMotion m;
  m.H = {4e-3, 1e-2, -2e-3, -4e-3, -6e-3, 3e-3, 1e-3, 1.6e-2, 8e-3};
  m.t = {0.35 * 6 * kSpacing, -0.2 * 5 * kSpacing, 0.0};
  return m;
}

// The expected kinematic strain H + e.theta_bar (theta_bar the volume-weighted mean).
homog::Tensor9 strain_of(const homog::Tensor9& H, const homog::MicroState& s) {
  homog::Tensor9 e = H;
  const homog::Tensor9 spin = permutation_dot(s.mean_rotation);
  for (int k = 0; k < 9; ++k) e[k] += spin[k];
  return e;
}

TEST(TEST_CATEGORY, homog_periodic_cell_kinematic_strain_equals_the_imposed_gradient_across_faces) {
  CellMotion m = shear_and_translation();
  m.w0 = {3e-3, -2e-3, 1e-3};  // uniform microrotation [rad]
  const CellResult r = deform_cell(m);
  // The translation must carry a good part of the grains across the faces, or the unwrap
  // is not tested.
  EXPECT_GT(r.crossed, 30);
  std::printf("periodic kinematics: %d of 120 grains wrapped across a face\n", r.crossed);
  ASSERT_TRUE(r.state.kinematics);
  // Unwrapped, u = (F - I)(X - o) + t for every grain, so (1/V0) sum u (x) b = H by the
  // identities sum b = 0 and sum (X - c) (x) b = V0 I of the cell-frame area vectors; the
  // microrotation adds e.theta_bar. Exact up to round-off: the wrap and the unwrap add and
  // subtract a cell vector (~1e-16 of the 7.5 mm cell, 1e-18 m) to displacements of
  // ~1e-4 m; 1e-9 |H| leaves a wide margin (measured: printed).
  const double err = max_abs_diff(r.state.kinematic_strain, strain_of(m.H, r.state));
  std::printf("strain error %.3g (|H| %.3g)\n", err, max_abs(m.H));
  EXPECT_LT(err, 1e-9 * max_abs(m.H));
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(r.state.mean_rotation[d], m.w0[d], 1e-12);
  // Uniform microrotation: curvature (1/V0) theta (x) sum b = 0 to round-off.
  EXPECT_LT(max_abs(r.state.curvature), 1e-9 * 3e-3 / kSpacing);
}

TEST(TEST_CATEGORY, homog_periodic_cell_curvature_equals_an_imposed_linear_rotation_gradient) {
  CellMotion m = shear_and_translation();
  // theta = K (X - c) [rad], K in 1/m: rotations up to ~1e-3 rad at the cell faces.
  m.K = {0.20, -0.05, 0.10, 0.08, -0.15, 0.03, -0.02, 0.12, 0.05};
  const CellResult r = deform_cell(m);
  EXPECT_GT(r.crossed, 30);
  // kappa = (1/V0) sum theta (x) b = K (1/V0) sum (X - c) (x) b = K exactly; the rotation
  // vector extraction from the quaternions rounds at ~1e-16 / 1e-3 relative.
  const double err = max_abs_diff(r.state.curvature, m.K);
  std::printf("curvature error %.3g (|K| %.3g)\n", err, max_abs(m.K));
  EXPECT_LT(err, 1e-9 * max_abs(m.K));
  EXPECT_LT(max_abs_diff(r.state.kinematic_strain, strain_of(m.H, r.state)), 1e-9 * max_abs(m.H));
}

TEST(TEST_CATEGORY, homog_periodic_sheared_reference_cell_keeps_the_identities) {
  // A sheared and stretched reference cell (a parallelepiped frame, as at the start of a
  // loading stage after a shear stage): the same exactness.
  CellMotion m = shear_and_translation();
  m.h0 = {6 * kSpacing, 1.5 * kSpacing, -0.5 * kSpacing, 0.0, 5 * kSpacing, 0.8 * kSpacing, 0.3 * kSpacing,
          0.0,          4 * kSpacing};
  const CellResult r = deform_cell(m);
  EXPECT_GT(r.crossed, 30);
  EXPECT_LT(max_abs_diff(r.state.kinematic_strain, strain_of(m.H, r.state)), 1e-9 * max_abs(m.H));
  EXPECT_LT(max_abs(r.state.curvature), 1e-12 / kSpacing);  // no microrotation at all
  // Only grains near a face carry area: sum |b| is of the order of the cell surface (within
  // a factor 2; the surface is sampled on a grid and corrected).
  double area = 0;
  for (const Vec3d& b : r.area) area += test::norm3(b);
  const homog::Tensor9& h = m.h0;
  const auto face = [&](int a, int b) {  // |a_a x a_b|, a_k = column k of h
    const double x = h[3 + a] * h[6 + b] - h[6 + a] * h[3 + b], y = h[6 + a] * h[b] - h[a] * h[6 + b],
                 z = h[a] * h[3 + b] - h[3 + a] * h[b];
    return std::sqrt(x * x + y * y + z * z);
  };
  const double surface = 2 * (face(0, 1) + face(1, 2) + face(0, 2));
  EXPECT_GT(area, 0.5 * surface);
  EXPECT_LT(area, 2.0 * surface);
}

TEST(TEST_CATEGORY, homog_periodic_sub_cells_each_give_the_imposed_gradient) {
  // The 2 x 1 x 2 sub-cells of the sheared reference cell (Lagrangian regions: grains keep
  // the sub-cell of the reference; the translation carries grains of every sub-cell across
  // the cell faces): each sub-cell's own boundary-particle strain and curvature are exact
  // like the cell's (the identities hold per frame), the sub-cell volumes add up to the
  // cell's and every grain is in exactly one sub-cell.
  CellMotion m = shear_and_translation();
  m.h0 = {6 * kSpacing, 1.5 * kSpacing, -0.5 * kSpacing, 0.0, 5 * kSpacing, 0.8 * kSpacing, 0.3 * kSpacing,
          0.0,          4 * kSpacing};
  m.K = {0.20, -0.05, 0.10, 0.08, -0.15, 0.03, -0.02, 0.12, 0.05};
  const CellResult whole = deform_cell(m);
  const CellResult r = deform_cell(m, {2, 1, 2});
  ASSERT_EQ(r.states.size(), 4u);
  EXPECT_GT(r.crossed, 30);
  double volume = 0;
  int grains = 0;
  for (const homog::MicroState& s : r.states) {
    ASSERT_TRUE(s.kinematics) << "region " << s.region;
    EXPECT_GT(s.grains, 20) << "region " << s.region;
    volume += s.volume;
    grains += s.grains;
    EXPECT_LT(max_abs_diff(s.kinematic_strain, strain_of(m.H, s)), 1e-9 * max_abs(m.H))
        << "region " << s.region;
    EXPECT_LT(max_abs_diff(s.curvature, m.K), 1e-9 * max_abs(m.K)) << "region " << s.region;
  }
  EXPECT_EQ(grains, 120);
  EXPECT_NEAR(volume, whole.state.volume, 1e-12 * whole.state.volume);
}

}  // namespace
