/// \file host_FemSolve.cpp
/// \brief Linear elastic FEM: patch tests (a linear displacement field is reproduced
///        exactly on distorted meshes of every element type), uniaxial traction against
///        the closed-form plane-strain / 3D answers, consistent Neumann forces, and the
///        refusal of under-constrained systems.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ddsolver/core/Mandel.hpp"
#include "host/common/Error.hpp"
#include "host/fem/BoundaryConditions.hpp"
#include "host/fem/ConstrainedSystem.hpp"
#include "host/fem/MaterialPoints.hpp"
#include "host/fem/StructuredMesh.hpp"

using namespace grainlab;
using namespace grainlab::fem;

namespace {

const double kE = 70e9, kNu = 0.3;

/// Every node on any boundary group gets the linear field u = G x.
void patch_test(Mesh m, double jitter) {
  const int d = m.dim;
  // Move interior nodes randomly (boundary nodes stay, so the mesh stays valid).
  std::vector<char> on_boundary(static_cast<size_t>(m.node_count()), 0);
  for (const auto& kv : m.boundaries)
    for (int64_t n : m.boundary_nodes(kv.first)) on_boundary[static_cast<size_t>(n)] = 1;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-jitter, jitter);
  for (int64_t n = 0; n < m.node_count(); ++n)
    if (!on_boundary[static_cast<size_t>(n)])
      for (int c = 0; c < d; ++c) m.coords[static_cast<size_t>(n * d + c)] += U(rng);
  m.validate("patch mesh");
  Eigen::Matrix3d G;
  G << 1e-3, 2e-4, -3e-4, 5e-4, -2e-3, 1e-4, 4e-4, 3e-4, 1.5e-3;
  const MaterialPoints mp = build_material_points(m);
  std::vector<int64_t> fixed;
  Eigen::VectorXd ub = Eigen::VectorXd::Zero(m.node_count() * d);
  for (int64_t n = 0; n < m.node_count(); ++n)
    if (on_boundary[static_cast<size_t>(n)])
      for (int c = 0; c < d; ++c) {
        fixed.push_back(n * d + c);
        double v = 0;
        for (int j = 0; j < d; ++j) v += G(c, j) * m.x(n, j);
        ub[n * d + c] = v;
      }
  const ConstrainedSystem sys(mp, dd::isotropic_stiffness_young(kE, kNu), m.node_count() * d, fixed);
  const Eigen::VectorXd u = sys.solve(Eigen::VectorXd::Zero(m.node_count() * d), ub);
  Eigen::Matrix3d Gd = Eigen::Matrix3d::Zero();
  Gd.topLeftCorner(d, d) = G.topLeftCorner(d, d);
  const dd::Vec6 exact = dd::to_mandel(0.5 * (Gd + Gd.transpose()));
  for (int64_t e = 0; e < mp.count(); ++e) {
    // Linear elements reproduce linear fields exactly: round-off of the solve only
    // (condition number ~1e3 for these small meshes times 1e-16, relative to 1e-3).
    EXPECT_LT((mp.strain(e, u) - exact).norm(), 1e-12) << "material point " << e;
  }
}

}  // namespace

TEST(FemSolve, patch_test_quads_on_distorted_plate_mesh) {
  PlateWithHoleSpec s;
  s.n_arc = 3;
  s.n_radial = 4;
  patch_test(plate_with_hole_mesh(s), 0.0);
}

TEST(FemSolve, patch_test_triangles_quads_hexes_tets_with_jittered_nodes) {
  patch_test(rectangle_mesh(1, 1, 4, 4, false), 0.05);
  patch_test(rectangle_mesh(1, 1, 4, 4, true), 0.05);
  patch_test(box_mesh(1, 1, 1, 3, 3, 3, false), 0.05);
  patch_test(box_mesh(1, 1, 1, 3, 3, 3, true), 0.05);
}

TEST(FemSolve, plane_strain_uniaxial_traction_matches_closed_form) {
  for (bool tri : {false, true}) {
    const Mesh m = rectangle_mesh(2.0, 1.0, 6, 3, tri);
    const MaterialPoints mp = build_material_points(m);
    const std::vector<DirichletCondition> bcs{{"xmin", 0, {0.0}}, {"ymin", 1, {0.0}}};
    const double t = 1e6;
    const std::vector<NeumannCondition> loads{{"xmax", {t, 0, 0}, {1.0}}};
    const Eigen::VectorXd f = neumann_forces(m, loads, 0);
    // Consistent forces: the total equals traction x edge length (x unit thickness).
    EXPECT_NEAR(f.sum(), t * 1.0, 1e-6);
    const dd::Mat6 C = dd::isotropic_stiffness_young(kE, kNu);
    const ConstrainedSystem sys(mp, C, m.node_count() * 2, constrained_dofs(m, bcs));
    const Eigen::VectorXd u = sys.solve(f, prescribed_displacements(m, bcs, 0));
    // Plane strain, sigma11 = t, sigma22 = 0: eps11 = t (1 - nu^2) / E, eps22 = -t nu (1 + nu) / E,
    // sigma33 = nu t. Homogeneous, so exact up to round-off (relative 1e-10).
    for (int64_t e = 0; e < mp.count(); ++e) {
      const dd::Vec6 eps = mp.strain(e, u), sig = C * eps;
      EXPECT_NEAR(eps[0], t * (1 - kNu * kNu) / kE, 1e-10 * t / kE);
      EXPECT_NEAR(eps[1], -t * kNu * (1 + kNu) / kE, 1e-10 * t / kE);
      EXPECT_NEAR(sig[0], t, 1e-8 * t);
      EXPECT_NEAR(sig[1], 0, 1e-8 * t);
      EXPECT_NEAR(sig[2], kNu * t, 1e-8 * t);
      EXPECT_NEAR(sig[5], 0, 1e-8 * t);
    }
  }
}

TEST(FemSolve, three_d_uniaxial_traction_with_load_history) {
  for (bool tet : {false, true}) {
    const Mesh m = box_mesh(2.0, 1.0, 1.0, 4, 2, 2, tet);
    const MaterialPoints mp = build_material_points(m);
    const std::vector<DirichletCondition> bcs{{"xmin", 0, {0.0}}, {"ymin", 1, {0.0}}, {"zmin", 2, {0.0}}};
    const std::vector<NeumannCondition> loads{{"xmax", {1e6, 0, 0}, {0.0, 0.5, -1.0}}};
    const dd::Mat6 C = dd::isotropic_stiffness_young(kE, kNu);
    const ConstrainedSystem sys(mp, C, m.node_count() * 3, constrained_dofs(m, bcs));
    for (int step = 0; step < 3; ++step) {
      const double t = 1e6 * loads[0].factor(step);
      const Eigen::VectorXd u =
          sys.solve(neumann_forces(m, loads, step), prescribed_displacements(m, bcs, step));
      for (int64_t e = 0; e < mp.count(); ++e) {
        const dd::Vec6 eps = mp.strain(e, u);
        // Uniaxial stress: eps11 = t/E, eps22 = eps33 = -nu t/E (round-off only).
        EXPECT_NEAR(eps[0], t / kE, 1e-10 * 1e6 / kE);
        EXPECT_NEAR(eps[1], -kNu * t / kE, 1e-10 * 1e6 / kE);
        EXPECT_NEAR(eps[2], -kNu * t / kE, 1e-10 * 1e6 / kE);
      }
    }
  }
}

TEST(FemSolve, prescribed_displacement_history_and_bad_conditions) {
  const Mesh m = rectangle_mesh(1.0, 1.0, 2, 2);
  const std::vector<DirichletCondition> bcs{
      {"xmin", 0, {0.0}}, {"ymin", 1, {0.0}}, {"xmax", 0, {0.0, 1e-3, -2e-3}}};
  const Eigen::VectorXd u2 = prescribed_displacements(m, bcs, 2);
  for (int64_t n : m.boundary_nodes("xmax")) EXPECT_EQ(u2[n * 2], -2e-3);
  EXPECT_THROW(prescribed_displacements(m, bcs, 3), Error);  // history too short
  EXPECT_THROW(constrained_dofs(m, {{"nowhere", 0, {0.0}}}), Error);
  EXPECT_THROW(constrained_dofs(m, {{"xmin", 2, {0.0}}}), Error);  // z in 2D
  const MaterialPoints mp = build_material_points(m);
  const dd::Mat6 C = dd::isotropic_stiffness_young(kE, kNu);
  // Only x fixed on one edge: rigid motion in y remains, K_ff singular.
  EXPECT_THROW(ConstrainedSystem(mp, C, m.node_count() * 2, constrained_dofs(m, {{"xmin", 0, {0.0}}})),
               Error);
}
