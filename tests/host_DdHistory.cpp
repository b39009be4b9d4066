/// \file host_DdHistory.cpp
/// \brief History parametrizations on J2 elastoplastic synthetic data: a strain-driven
///        material point (Eq. 4.21) and a displacement-controlled boundary value problem
///        through a loading-unloading cycle follow the unloading branch with the
///        energy-based (Eq. 4.15) and internal-variable parametrizations, while without
///        history they return along the loading curve; dissipation never decreases.
#include <gtest/gtest.h>

#include <cmath>

#include "ddsolver/cauchy/DataAssigner.hpp"
#include "ddsolver/cauchy/FixedPointSolver.hpp"
#include "ddsolver/cauchy/MaterialPointDriver.hpp"
#include "ddsolver/core/LoadStepping.hpp"
#include "ddsolver/synthetic/Synthetic.hpp"
#include "host/common/Error.hpp"
#include "host/fem/StructuredMesh.hpp"

using namespace grainlab;
using namespace grainlab::dd;

namespace {

const double kStep = 2.5e-4;

J2Parameters j2() {
  J2Parameters p;
  p.young = 200e6;
  p.poisson = 0.3;
  p.yield_stress = 200e3;  // uniaxial-strain yield at eps11 = sigma_y / (2 mu) = 1.3e-3
  p.hardening = 20e6;
  return p;
}

Vec6 uniaxial() {
  Vec6 d = Vec6::Zero();
  d[0] = 1.0;
  return d;
}

/// Cycles to peaks 2, 4, 6, 8 x 1e-3 along uniaxial strain, steps of 2.5e-4.
io::MaterialDataSet cycles() { return j2_cycle_dataset(j2(), uniaxial(), {2e-3, 4e-3, 6e-3, 8e-3}, kStep); }

/// Stress of the J2 validation along a path (row k+1 of j2_rows is path step k).
std::vector<Vec6> validation(const std::vector<Vec6>& path) {
  const std::vector<double> rows = j2_rows(j2(), path);
  const size_t nc = j2_columns().size();
  std::vector<Vec6> s;
  for (size_t k = 0; k < path.size(); ++k) s.push_back(Eigen::Map<const Vec6>(&rows[(k + 1) * nc + 6]));
  return s;
}

std::vector<DriverStep> drive(const io::MaterialDataSet& ds, const HistorySpec& h,
                              const std::vector<Vec6>& path) {
  const Metric metric = Metric::isotropic(j2().young, j2().poisson);
  const DataPoints data = gather_data_points(ds, h, metric, "J2 data");
  DataAssigner a(data, metric, h, StateCoordinates::Strain, "flat");
  return drive_material_point(a, metric, DrivingMode::Strain, path);
}

HistorySpec energy() {
  HistorySpec h;
  h.mode = HistoryMode::Energy;
  return h;
}

}  // namespace

TEST(DdHistory, energy_based_material_point_follows_the_unloading_branch) {
  const io::MaterialDataSet ds = cycles();
  const std::vector<Vec6> path = j2_cycle_path(j2(), uniaxial(), 4e-3, kStep);
  const size_t n_load = 16;  // 4e-3 / 2.5e-4 loading steps, then unloading
  ASSERT_GT(path.size(), n_load + 4);
  const std::vector<Vec6> ref = validation(path);
  const std::vector<DriverStep> dd = drive(ds, energy(), path);
  const std::vector<DriverStep> plain = drive(ds, HistorySpec{}, path);
  double prev_D = 0, prev_Dcol = 0;
  int spurious = 0;
  for (size_t k = 0; k < path.size(); ++k) {
    // The data contain this exact cycle (same strain increments): the energy-based
    // selection must reproduce it to round-off (the selected rows are bit-identical).
    EXPECT_NEAR((dd[k].sig - ref[k]).norm(), 0.0, 1e-9 * j2().yield_stress) << "step " << k;
    EXPECT_NEAR(dd[k].distance, 0.0, 1e-9) << "step " << k;
    // Dissipation never decreases: neither the Eq. 4.15 sum (within its tolerance,
    // rel_tol x the magnitude of the terms) nor the data's dissipation column.
    EXPECT_GE(dd[k].D_accumulated, prev_D - 1e-3 * std::abs(prev_D) - 1e-9) << "step " << k;
    EXPECT_GE(dd[k].D, prev_Dcol) << "step " << k;
    prev_D = dd[k].D_accumulated;
    prev_Dcol = dd[k].D;
    // Without history the closest point in strain is ambiguous on unloading: it comes
    // back along the loading curve (spurious), with a higher stress.
    if (k > n_load && plain[k].sig[0] > ref[k][0] + 0.1 * j2().yield_stress) ++spurious;
  }
  EXPECT_GT(spurious, 3) << "without history the path should return along the loading curve";
}

TEST(DdHistory, energy_based_intermediate_peak_never_returns_along_loading_curve) {
  const io::MaterialDataSet ds = cycles();
  // Peak 5e-3 lies between the data peaks 4e-3 and 6e-3: no data trajectory has this
  // unloading branch. The selection may stay at the peak state or jump to a
  // neighbouring unloading branch, but it must never take a loading-curve point below
  // the peak (those violate Eq. 4.15), and the stress must not increase on unloading.
  const std::vector<Vec6> path = j2_cycle_path(j2(), uniaxial(), 5e-3, kStep);
  const size_t n_load = 20;
  const std::vector<DriverStep> dd = drive(ds, energy(), path);
  const std::vector<DriverStep> plain = drive(ds, HistorySpec{}, path);
  const int64_t loading_rows[4] = {8, 16, 24, 32};  // rows 0..n_load of each trajectory are loading
  int plain_on_loading = 0;
  for (size_t k = n_load + 1; k < path.size(); ++k) {
    const bool on_loading = dd[k].row < loading_rows[dd[k].trajectory] && dd[k].eps[0] < 5e-3 - 1e-12;
    EXPECT_FALSE(on_loading) << "step " << k << " took loading row " << dd[k].row << " of trajectory "
                             << dd[k].trajectory;
    EXPECT_LE(dd[k].sig[0], dd[k - 1].sig[0] + 1e-9) << "step " << k;
    EXPECT_GE(dd[k].D, dd[k - 1].D) << "step " << k;
    EXPECT_GE(dd[k].dD, -1e-3 * (std::abs(dd[k].sig.dot(dd[k].eps)) + std::abs(dd[k].A)) - 1e-9)
        << "step " << k;
    if (plain[k].row < loading_rows[plain[k].trajectory] && plain[k].eps[0] < 5e-3 - 1e-12)
      ++plain_on_loading;
  }
  EXPECT_GT(plain_on_loading, 3);
}

TEST(DdHistory, internal_variable_material_point_follows_the_unloading_branch) {
  const io::MaterialDataSet ds = cycles();
  const std::vector<Vec6> path = j2_cycle_path(j2(), uniaxial(), 6e-3, kStep);
  const std::vector<Vec6> ref = validation(path);
  // Groups: the equivalent plastic strain alone, and with the plastic strain tensor
  // (Mandel, Frobenius norm). The tensor alone is not a sufficient history variable for
  // J2 with isotropic hardening: after reverse yielding, states of a higher cycle share
  // its plastic strain but not its yield radius, and the metric cannot tell them apart.
  const InternalVariableGroup alpha{"equivalent plastic strain", {"alpha"}, 0.0};
  const InternalVariableGroup epsp{
      "plastic strain tensor", {"epsp_1", "epsp_2", "epsp_3", "epsp_4", "epsp_5", "epsp_6"}, 0.0};
  for (const auto& groups :
       {std::vector<InternalVariableGroup>{alpha}, std::vector<InternalVariableGroup>{alpha, epsp}}) {
    HistorySpec h;
    h.mode = HistoryMode::InternalVariables;
    h.groups = groups;
    const std::vector<DriverStep> dd = drive(ds, h, path);
    for (size_t k = 0; k < path.size(); ++k)
      EXPECT_NEAR((dd[k].sig - ref[k]).norm(), 0.0, 1e-9 * j2().yield_stress)
          << groups.size() << " groups, step " << k;
  }
  HistorySpec bad;
  bad.mode = HistoryMode::InternalVariables;
  bad.groups = {{"fabric", {"fabric_n_1"}, 0.0}};
  EXPECT_THROW(drive(ds, bad, path), Error);
}

TEST(DdHistory, energy_based_boundary_value_problem_unloads_along_the_data_branch) {
  // Homogeneous uniaxial strain of a plane-strain square: ux = 0 on xmin, uy = 0 on
  // ymin and ymax, ux prescribed on xmax through a loading-unloading history.
  const fem::Mesh mesh = fem::rectangle_mesh(1.0, 1.0, 2, 2);
  const fem::MaterialPoints mp = fem::build_material_points(mesh);
  const std::vector<Vec6> path = j2_cycle_path(j2(), uniaxial(), 4e-3, kStep);
  std::vector<double> ux;
  for (const Vec6& e : path) ux.push_back(e[0] * 1.0);
  const std::vector<fem::DirichletCondition> bcs{
      {"xmin", 0, {0.0}}, {"ymin", 1, {0.0}}, {"ymax", 1, {0.0}}, {"xmax", 0, ux}};
  const std::vector<Vec6> ref = validation(path);
  // Metric twice as stiff as the material: with the metric equal to the elastic
  // stiffness, elastic branches are at exactly 45 degrees in the metric and the
  // unloading point and the previous state are equidistant (a tie that stalls).
  const Metric metric = Metric::isotropic(2 * j2().young, j2().poisson);
  auto run = [&](const HistorySpec& h) {
    const DataPoints data = gather_data_points(cycles(), h, metric, "J2 data");
    DataAssigner a(data, metric, h, StateCoordinates::StrainStress, "flat");
    // Elastic-predictor start: from a random start the first step of this homogeneous
    // problem settles in an inhomogeneous local minimum of the distance (the data lie on
    // a 1-D path in the 12-D phase space), and later steps inherit it.
    SolverOptions opt;
    opt.initial = InitialAssignment::ElasticPredictor;
    FixedPointSolver solver(mp, mesh.node_count() * 2, fem::constrained_dofs(mesh, bcs), metric, a, opt);
    std::vector<Vec6> s;
    std::vector<double> D;
    const RunResult r = run_load_steps(solver, mesh, bcs, {}, static_cast<int>(path.size()),
                                       [&](const StepResult&, const FixedPointSolver& fp) {
                                         s.push_back(fp.stress()[0]);
                                         D.push_back(fp.history()[0].D_accumulated);
                                       });
    EXPECT_TRUE(r.converged);
    return std::make_pair(s, D);
  };
  const auto with = run(energy());
  const auto without = run(HistorySpec{});
  ASSERT_EQ(with.first.size(), path.size());
  int spurious = 0;
  for (size_t k = 0; k < path.size(); ++k) {
    EXPECT_NEAR((with.first[k] - ref[k]).norm(), 0.0, 1e-6 * j2().yield_stress) << "step " << k;
    if (k > 0) {
      EXPECT_GE(with.second[k], with.second[k - 1] - 1e-3 * std::abs(with.second[k - 1]) - 1e-9)
          << "step " << k;
    }
    if (k > 16 && without.first[k][0] > ref[k][0] + 0.1 * j2().yield_stress) ++spurious;
  }
  EXPECT_GT(spurious, 3);
}

TEST(DdHistory, dissipation_increment_of_the_j2_generator_is_consistent) {
  // Eq. 4.15 along the generator's own path: elastic steps give 0 exactly (quadratic
  // free energy, trapezoidal work exact for linear paths); plastic steps are positive and
  // match the exact increment sigma_y d alpha to second order in the step.
  const std::vector<Vec6> path = j2_cycle_path(j2(), uniaxial(), 4e-3, kStep);
  const std::vector<double> rows = j2_rows(j2(), path);
  const size_t nc = j2_columns().size();
  for (size_t k = 0; k + 1 < rows.size() / nc; ++k) {
    const double* a = &rows[k * nc];
    const double* b = &rows[(k + 1) * nc];
    const double dD = dissipation_increment(Eigen::Map<const Vec6>(a), Eigen::Map<const Vec6>(a + 6), a[12],
                                            Eigen::Map<const Vec6>(b), Eigen::Map<const Vec6>(b + 6), b[12]);
    const double exact = b[13] - a[13];
    EXPECT_GE(dD, -1e-9 * j2().yield_stress * kStep) << "row " << k;
    EXPECT_NEAR(dD, exact, 0.1 * std::abs(exact) + 1e-6 * j2().yield_stress * kStep) << "row " << k;
  }
}

TEST(DdHistory, stress_driven_material_point_finds_the_strain_of_the_data) {
  // Elastic grid data; the imposed stress path passes through data stresses: the
  // stress-driven search (stress coordinates only) returns their strains exactly.
  const Mat6 C = isotropic_stiffness_young(j2().young, j2().poisson);
  const io::MaterialDataSet ds = elastic_grid_dataset(C, {0, 5}, {-2e-3, -2e-3}, {2e-3, 2e-3}, 9);
  const Metric metric = Metric::isotropic(j2().young, j2().poisson);
  const HistorySpec none;
  const DataPoints data = gather_data_points(ds, none, metric, "elastic data");
  DataAssigner a(data, metric, none, StateCoordinates::Stress, "flat");
  std::vector<Vec6> path;
  for (int i = -4; i <= 4; ++i) {
    Vec6 e = Vec6::Zero();
    e[0] = 5e-4 * i;
    e[5] = -5e-4 * i;
    path.push_back(C * e);
  }
  const std::vector<DriverStep> r = drive_material_point(a, metric, DrivingMode::Stress, path);
  for (size_t k = 0; k < path.size(); ++k) {
    EXPECT_NEAR((C * r[k].eps - path[k]).norm(), 0.0, 1e-9 * path[k].norm() + 1e-6) << "step " << k;
    EXPECT_NEAR(r[k].distance, 0.0, 1e-6) << "step " << k;  // exact hit (float search, double re-check)
  }
}

TEST(DdHistory, energy_based_path_never_returns_to_a_less_dissipated_state) {
  // Strain-driven cycle to 4e-3 and back to zero strain: past the zero-stress end of the
  // data's unloading branch the closest point in strain is the virgin state (distance 0,
  // and Eq. 4.15 admits it because it releases free energy). With the default
  // monotone_dissipation_column the data's dissipation cannot decrease, so the path stays
  // on the unloaded branch; without it, it jumps back to the less dissipated state.
  const io::MaterialDataSet ds = cycles();
  const std::vector<Vec6> path = linear_cycle_path(uniaxial(), 4e-3, 0.0, kStep);
  HistorySpec strict = energy();
  HistorySpec loose = energy();
  loose.monotone_dissipation_column = false;
  const std::vector<DriverStep> a = drive(ds, strict, path);
  const std::vector<DriverStep> b = drive(ds, loose, path);
  int drops = 0;
  for (size_t k = 1; k < path.size(); ++k) {
    EXPECT_GE(a[k].D, a[k - 1].D) << "step " << k;
    if (b[k].D < b[k - 1].D) ++drops;
  }
  EXPECT_GT(drops, 0) << "Eq. 4.15 alone should admit the return to the virgin state";
}
