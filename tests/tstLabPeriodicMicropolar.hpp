/// \file tstLabPeriodicMicropolar.hpp
/// \brief DEM -> micropolar data -> micropolar boundary value problem, end to end (thesis 6.5.1,
///        "Data from DEM"): a periodic lab run (tests/data/lab_periodic_micropolar.toml: 64
///        spheres, consolidated to 50 kPa, simple shear to 1% at 50 kPa normal stress) writes
///        material_data.h5 with the kinematic strain and curvature columns (gam_*, kap_*, since
///        the shear's start) and the full stress and couple stress (tau_*, mu_*); the shear's
///        rows become the micropolar data set (gather_micropolar_points, plane components) of a
///        toy problem solved by the micropolar data-driven solver (Algorithm 5).
///
/// What it shows: the columns are wired from the DEM run to the solver; the shear rows start
/// from zero kinematic strain and follow the cell's shear; the solve converges; every material
/// point is assigned a DEM row (bit for bit); the solution's strain lies within one data spacing
/// of the prescribed one, its stress within one data spacing of the DEM stress at the nearest
/// sampled strain, and the global distance is bounded by the data spacing. What it does not
/// show: that 64 grains make a representative volume, that the data span a useful strain space
/// (one shear path: only homogeneous problems close to it are meaningful), or anything about
/// curvature and couple stress beyond their being carried along (the microrotation is held).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "ddsolver/micropolar/MicropolarAssigners.hpp"
#include "ddsolver/micropolar/MicropolarData.hpp"
#include "ddsolver/micropolar/MicropolarMetric.hpp"
#include "ddsolver/micropolar/MicropolarSolver.hpp"
#include "host/app/lab/LabRun.hpp"
#include "host/common/Error.hpp"
#include "host/fem/MicropolarPoints.hpp"
#include "host/fem/StructuredMesh.hpp"
#include "host/homog/CheckpointSampling.hpp"
#include "host/io/MaterialDataSet.hpp"
#include "support/TestData.hpp"

namespace {

using namespace grainlab;

using test::test_data_file;

// Euclidean norm of a - b over components [k0, k1).
double norm_diff(const double* a, const double* b, int k0, int k1) {
  double s = 0;
  for (int k = k0; k < k1; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s);
}

TEST(TEST_CATEGORY, lab_periodic_shear_data_solve_a_micropolar_boundary_value_problem) {
  // 1. DEM: the periodic shear run.
  const lab::LabRecipe recipe = lab::parse_lab_recipe(test_data_file("lab_periodic_micropolar.toml"));
  lab::LabRunOptions o;
  o.directory =
      cat("lab_periodic_micropolar_",
          ::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name(), "_", getpid());
  o.progress = false;
  const lab::LabRunRecord rec = lab::run_lab_recipe<TEST_EXECSPACE>(recipe, o);
  ASSERT_EQ(rec.status, "completed");
  ASSERT_EQ(rec.stages.size(), 3u);
  ASSERT_TRUE(rec.stages[2].report.equilibrium_met) << rec.stages[2].report.summary;
  std::printf("DEM run %.3g s wall; shear: %s\n", rec.wall_seconds, rec.stages[2].report.summary.c_str());

  // 2. The material data set. The consolidation (a loading stage too) has its own trajectory; the data set is
  // the shear's.
  io::MaterialDataSet ds = io::read_material_dataset(o.directory + "/material_data.h5");
  ASSERT_EQ(ds.trajectories.size(), 2u);
  ASSERT_EQ(ds.trajectories[1].name, "shear");
  ds.trajectories.erase(ds.trajectories.begin());
  const int nc = static_cast<int>(ds.columns.size());
  const std::vector<double>& rows = ds.trajectories[0].values;
  const int64_t n = static_cast<int64_t>(rows.size()) / nc;
  ASSERT_GE(n, 20) << "too few shear samples for a data set";
  const int g11 = ds.column_index("gam_11"), k31 = ds.column_index("kap_31");
  ASSERT_GE(g11, 0);
  ASSERT_GE(k31, 0);
  // The reference of the kinematic columns is the shear's start: its first row (the sample at the
  // stage start) has u = 0 and theta = 0 up to the round-off of a cell wrap and unwrap (~1e-19 m on
  // ~1e-5 m^3 / m^2 of V / b: ~1e-18; bound 1e-12, far below one sample's strain of 1e-4).
  const double* first = &rows[0];
  for (int k = 0; k < 9; ++k) {
    EXPECT_LT(std::fabs(first[g11 + k]), 1e-12) << "gam component " << k;
    EXPECT_LT(std::fabs(first[k31 - 6 + k]), 1e-12) << "kap component " << k;  // kap_11 .. kap_33
  }
  // The kinematic shear strain follows the cell's: sym(gam)_12 at the last row against the affine
  // value F_xy / 2 = 0.005 of the stage's F_xy = 1% (the eps_* columns count from the first loading
  // stage, the consolidation, so they are not used here). The boundary-particle form sees the
  // non-affine motion of the boundary grains too, so only the order of magnitude is asserted
  // (within a factor 2; measured: printed).
  const double* last = &rows[static_cast<size_t>((n - 1) * nc)];
  const double gam_sym12 = 0.5 * (last[g11 + 1] + last[g11 + 3]), affine12 = 0.5 * 0.01;
  std::printf("last shear row: sym(gam)_12 %.4g (affine %.4g), gam_12 - gam_21 %.3g\n", gam_sym12, affine12,
              last[g11 + 1] - last[g11 + 3]);
  EXPECT_GT(gam_sym12, 0.5 * affine12);
  EXPECT_LT(gam_sym12, 2.0 * affine12);

  // 3. Micropolar data points (plane components: gam_11, 12, 21, 22, kap_31, kap_32, ...).
  const dd::MicropolarDataPoints data =
      dd::gather_micropolar_points(ds, dd::MicropolarDimension::Plane, "material_data.h5");
  ASSERT_EQ(data.n, n);
  const dd::MicropolarLayout lay = data.layout();
  const int H = lay.half();  // strain + curvature components; stresses follow
  // Data spacing along the path: the largest step between consecutive rows in strain
  // (Euclidean) and stress [Pa].
  double d_strain = 0, d_stress = 0;
  const std::vector<double> zero(static_cast<size_t>(lay.state()), 0.0);
  for (int64_t i = 0; i + 1 < n; ++i) {
    d_strain = std::max(d_strain, norm_diff(data.point(i), data.point(i + 1), 0, lay.strain));
    d_stress = std::max(d_stress, norm_diff(data.point(i), data.point(i + 1), H, H + lay.strain));
  }
  // Metric: one isotropic modulus Gm for lambda, mu and kappa, Gm l^2 for beta and gamma. Gm is
  // the ratio of the data's stress and strain spacings, so that one step along the path costs
  // about as much in stress as in strain: the DEM stress jumps between consecutive samples by
  // several times the secant increment G dgam (printed: G the secant shear modulus), and with
  // Gm = G the stress term would dominate and the fixed point (a local minimum of the alternating
  // projections) would stop many rows short of the prescribed strain (measured: 15 rows). The
  // length l = d_strain / max |kap| makes the largest curvature of the data cost no more than
  // one strain spacing: the toy problem's curvature is zero (a homogeneous strain is compatible
  // only with zero curvature), while the 64-grain cell's kinematic curvature is rotation noise
  // of order 1/m (printed) that no homogeneous solution can match (with l = 1 mm, the grain
  // diameter, that mismatch held the fixed point 15 rows short too: measured).
  double kap_max = 0;
  for (int64_t i = 0; i < n; ++i)
    kap_max = std::max(kap_max, norm_diff(data.point(i), zero.data(), lay.strain, H));
  const double l = kap_max > 0 ? d_strain / kap_max : 1e-3;
  double num = 0, den = 0;
  const double tau0 = 0.5 * (data.point(0)[H + 1] + data.point(0)[H + 2]);
  for (int64_t i = 0; i < n; ++i) {
    const double* z = data.point(i);
    const double gs = 0.5 * (z[1] + z[2]), ts = 0.5 * (z[H + 1] + z[H + 2]) - tau0;
    num += ts * gs;
    den += gs * gs;
  }
  ASSERT_GT(den, 0.0);
  ASSERT_GT(num, 0.0) << "the shear stress does not grow with the shear strain";
  const double Gm = d_stress / d_strain;
  std::printf(
      "data: %lld rows, secant G %.4g Pa, spacing %.3g (strain) %.3g Pa (stress), max |kap| %.3g 1/m\n",
      (long long)n, num / den, d_strain, d_stress, kap_max);
  std::printf("metric: Gm %.4g Pa, l %.3g m\n", Gm, l);
  dd::MicropolarMetricOptions mo;
  mo.dimension = dd::MicropolarDimension::Plane;
  mo.reference = {Gm, Gm, Gm, 0.0, Gm * l * l, Gm * l * l};
  dd::FixedMetricAssigner assigner(data, mo, "flat");

  // 4. The toy problem: a 4 x 4 mm square of 4 x 4 bilinear elements, u = A X prescribed on
  // the whole boundary, A the plane part of the mean of two consecutive rows' gam half-way along
  // the shear (inside the sampled range, between data points), the displacements of the nine
  // interior nodes free, and the microrotation held at theta = 0 at every node. Held rotations
  // leave the force balance: a uniform stress (one data row everywhere) is in equilibrium, and
  // the compatible homogeneous strain is eps = A, kappa = 0. Why theta is held: the data carry
  // no usable rotational information (curvature: rotation noise of the small cell, printed;
  // boundary-form couple stress: zero, a periodic cell has no boundary contacts), and with free
  // interior microrotations a first attempt (secant metric) converged to a non-homogeneous
  // state 15-20 rows short of A. The stress is nearly symmetric (printed: mean |tau_12 - tau_21|
  // against the shear stress).
  double skew = 0, shear = 0;
  for (int64_t i = 0; i < n; ++i) {
    skew += std::fabs(data.point(i)[H + 1] - data.point(i)[H + 2]) / n;
    shear += std::fabs(0.5 * (data.point(i)[H + 1] + data.point(i)[H + 2])) / n;
  }
  std::printf("data: mean |tau_12 - tau_21| %.4g Pa, mean |sym tau_12| %.4g Pa\n", skew, shear);
  const fem::Mesh mesh = fem::rectangle_mesh(4e-3, 4e-3, 4, 4);
  const fem::MaterialPoints mp = fem::build_micropolar_points(mesh);
  const int64_t k0 = n / 2;
  double A[4];
  for (int c = 0; c < 4; ++c) A[c] = 0.5 * (data.point(k0)[c] + data.point(k0 + 1)[c]);
  std::vector<int64_t> fixed;
  Eigen::VectorXd prescribed = Eigen::VectorXd::Zero(mp.n_dofs), loads = Eigen::VectorXd::Zero(mp.n_dofs);
  std::vector<int64_t> boundary;
  for (const char* side : {"xmin", "xmax", "ymin", "ymax"})
    for (int64_t v : mesh.boundary_nodes(side)) boundary.push_back(v);
  std::sort(boundary.begin(), boundary.end());
  boundary.erase(std::unique(boundary.begin(), boundary.end()), boundary.end());
  for (int64_t v : boundary) {
    const double x = mesh.coords[2 * v], y = mesh.coords[2 * v + 1];
    prescribed[3 * v] = A[0] * x + A[1] * y;
    prescribed[3 * v + 1] = A[2] * x + A[3] * y;
    fixed.push_back(3 * v);
    fixed.push_back(3 * v + 1);
  }
  for (int64_t v = 0; v < mesh.node_count(); ++v) fixed.push_back(3 * v + 2);
  std::sort(fixed.begin(), fixed.end());
  ASSERT_EQ(boundary.size(), 16u);
  dd::MicropolarSolverOptions so;
  so.initial = dd::InitialAssignment::ElasticPredictor;
  so.initial_metric = mo.reference;
  so.max_iterations = 100;
  dd::MicropolarSolver solver(mp, fixed, assigner, so);
  const dd::StepResult res = solver.solve_step(0, loads, prescribed);
  std::printf("micropolar solve: %s after %d iterations, global distance %.4g (bound %.4g), %.3g ms\n",
              res.reason.c_str(), res.iterations, res.global_distance,
              1.5 * std::sqrt(mp.volume() * Gm) * d_strain * std::sqrt(1.25), res.solve_ms + res.search_ms);
  ASSERT_TRUE(res.converged) << res.reason;

  // 5. Assertions on the solution.
  const int S = lay.state();
  for (int64_t e = 0; e < mp.count(); ++e) {
    const int64_t id = solver.assignment()[static_cast<size_t>(e)];
    ASSERT_GE(id, 0);
    ASSERT_LT(id, n);
    // The assigned data point is a DEM row, bit for bit.
    const std::vector<double> z = assigner.data_point(id);
    for (int k = 0; k < S; ++k) ASSERT_EQ(z[static_cast<size_t>(k)], data.point(id)[k]);
    const double* ze = &solver.states()[static_cast<size_t>(e * S)];
    // The DEM sample nearest the solution's strain (Euclidean in the strain components).
    int64_t near = 0;
    double best = 1e300;
    for (int64_t i = 0; i < n; ++i) {
      const double d = norm_diff(ze, data.point(i), 0, lay.strain);
      if (d < best) best = d, near = i;
    }
    // Strain: within one data spacing of the prescribed A (the homogeneous compatible strain;
    // the u-solve fits the assigned strains under the affine boundary).
    EXPECT_LT(norm_diff(ze, A, 0, 4), d_strain) << "point " << e;
    // Stress: within one data spacing of the DEM stress at the nearest sampled strain (the
    // solution's stress is that of its assigned row, which is the nearest or a neighbour).
    EXPECT_LE(norm_diff(ze, data.point(near), H, H + lay.strain), d_stress)
        << "point " << e << ", assigned row " << id << ", nearest row " << near;
  }
  // Global distance (sum_e w_e |z - z*|^2)^1/2 under the metric, bounded by the data spacing:
  // the homogeneous state (A, kappa = 0) with the stress of the row nearest A is admissible and
  // its distance is at most sqrt(V Gm) (|A - gam_near|^2 + l^2 |kap_near|^2)^1/2 <= sqrt(V Gm)
  // d_strain (1/4 + 1)^1/2 (A is the midpoint of two consecutive rows; l bounds the curvature
  // term by one spacing); the converged fixed point must not be farther than 1.5 of that.
  EXPECT_LT(res.global_distance, 1.5 * std::sqrt(mp.volume() * Gm) * d_strain * std::sqrt(1.25));

  // 6. `grainlab sample` on the run folder (periodic: the cell is the region): with the shear's
  // start (the consolidation's checkpoint) as the reference, the shear's checkpoint gives the
  // kinematic and stress columns of the run's last shear row (the same state and reference:
  // equal up to round-off, 1e-9 relative to the largest entry).
  const homog::SampleReport sr = homog::sample_checkpoints<TEST_EXECSPACE>(
      {o.directory + "/checkpoints/3_shear.h5"}, homog::parse_sample_regions("whole"), o.directory + "/sampled.h5",
      o.directory + "/checkpoints/2_consolidation.h5");
  ASSERT_EQ(sr.states, 1);
  const io::MaterialDataSet sampled = io::read_material_dataset(o.directory + "/sampled.h5");
  ASSERT_EQ(sampled.columns, ds.columns);
  ASSERT_EQ(sampled.trajectories.size(), 1u);
  ASSERT_EQ(static_cast<int>(sampled.trajectories[0].values.size()), nc);
  for (const char* prefix : {"gam_", "kap_", "tau_"}) {
    const int c0 = ds.column_index(std::string(prefix) + "11");
    double scale = 0;
    for (int k = 0; k < 9; ++k) scale = std::max(scale, std::fabs(last[c0 + k]));
    for (int k = 0; k < 9; ++k)
      EXPECT_NEAR(sampled.trajectories[0].values[static_cast<size_t>(c0 + k)], last[c0 + k], 1e-9 * scale)
          << prefix << k;
  }

  // 7. The same checkpoint in 2 x 2 x 1 sub-cells (`--regions boxes:2x2x1`): one trajectory
  // per sub-cell, and their mean Love-Weber stress (the sub-cells have equal volumes, det h / 4)
  // equals the cell's row (every grain in one sub-cell, the per-grain form is additive:
  // round-off, 1e-9 of the largest entry).
  const homog::SampleReport sb = homog::sample_checkpoints<TEST_EXECSPACE>(
      {o.directory + "/checkpoints/3_shear.h5"}, homog::parse_sample_regions("boxes:2x2x1"),
      o.directory + "/sampled_boxes.h5", o.directory + "/checkpoints/2_consolidation.h5");
  ASSERT_EQ(sb.regions, 4);
  const io::MaterialDataSet boxes = io::read_material_dataset(o.directory + "/sampled_boxes.h5");
  ASSERT_EQ(boxes.trajectories.size(), 4u);
  const int tau = boxes.column_index("tau_11");
  ASSERT_EQ(tau, ds.column_index("tau_11"));  // the sub-cells have kinematic columns too
  double avg[9] = {}, scale = 0;
  for (const auto& t : boxes.trajectories)
    for (int k = 0; k < 9; ++k) avg[k] += 0.25 * t.values[static_cast<size_t>(tau + k)];
  for (int k = 0; k < 9; ++k) scale = std::max(scale, std::fabs(last[tau + k]));
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(avg[k], last[tau + k], 1e-9 * scale) << "tau " << k;
}

}  // namespace
