#include "ddsolver/Benchmark.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>

#include "ddsolver/DataAssigner.hpp"
#include "ddsolver/ErrorNorms.hpp"
#include "ddsolver/FixedPointSolver.hpp"
#include "ddsolver/LoadStepping.hpp"
#include "ddsolver/Synthetic.hpp"
#include "host/common/Error.hpp"
#include "host/fem/StructuredMesh.hpp"

namespace grainlab {
namespace dd {

DdBenchResult run_dd_benchmark(const DdBenchOptions& o) {
  require(o.data_points >= 8 && o.data_points <= 50000000, "bench dd: --data-points must be in [8, 5e7], got ",
          o.data_points);
  require(o.material_points >= 32 && o.material_points <= 10000000,
          "bench dd: --material-points must be in [32, 1e7], got ", o.material_points);
  const double E = 100e6, nu = 0.3, traction = 1e6;
  fem::PlateWithHoleSpec spec;
  spec.half_width = 1.0;
  spec.radius = 0.3;
  spec.n_arc = std::max(1, static_cast<int>(std::lround(std::sqrt(o.material_points / 8.0))));
  spec.n_radial = std::max(1, static_cast<int>(std::lround(o.material_points / (8.0 * spec.n_arc))));
  spec.grading = 2.0;
  const fem::Mesh mesh = fem::plate_with_hole_mesh(spec);
  const fem::MaterialPoints mp = fem::build_material_points(mesh);
  const std::vector<fem::DirichletCondition> bcs{{"xmin", 0, {0.0}}, {"ymin", 1, {0.0}}};
  const std::vector<fem::NeumannCondition> loads{{"xmax", {traction, 0, 0}, {1.0}}};
  const Metric metric = Metric::isotropic(E, nu);
  // FEM reference (metric = material stiffness) and the data range around it.
  const fem::ConstrainedSystem ref(mp, metric.C(), mesh.node_count() * 2, fem::constrained_dofs(mesh, bcs));
  const Eigen::VectorXd uref = ref.solve(fem::neumann_forces(mesh, loads, 0), fem::prescribed_displacements(mesh, bcs, 0));
  std::vector<Vec6> eref, sref;
  for (int64_t e = 0; e < mp.count(); ++e) {
    eref.push_back(mp.strain(e, uref));
    sref.push_back(metric.C() * eref.back());
  }
  const std::vector<int> comps{0, 1, 5};
  std::vector<double> lo, hi;
  for (int c : comps) {
    double a = 1e300, b = -1e300;
    for (const Vec6& e : eref) a = std::min(a, e[c]), b = std::max(b, e[c]);
    lo.push_back(a - 0.05 * (b - a));
    hi.push_back(b + 0.05 * (b - a));
  }
  const int n = std::max(2, static_cast<int>(std::lround(std::cbrt(static_cast<double>(o.data_points)))));
  const MaterialDataSet ds = elastic_grid_dataset(metric.C(), comps, lo, hi, n);
  const HistorySpec none;
  const DataPoints data = gather_data_points(ds, none, metric, "bench data");
  DataAssigner assigner(data, metric, none, StateCoordinates::StrainStress, o.index);
  SolverOptions so;
  so.max_iterations = o.max_iterations;
  so.seed = o.seed;
  FixedPointSolver solver(mp, mesh.node_count() * 2, fem::constrained_dofs(mesh, bcs), metric, assigner, so);
  double agree = 0, exact_ms = 0;
  int64_t compared = 0;
  solver.set_assignment_observer([&](const std::vector<Vec6>& eps, const std::vector<Vec6>& sig,
                                     const std::vector<HistoryState>& hist, const std::vector<int64_t>&,
                                     const std::vector<double>& sqd) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<double> dex;
    assigner.assign_exact(eps, sig, hist, dex);
    exact_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    for (size_t e = 0; e < sqd.size(); ++e) {
      // As close as the exact nearest point (ties count), within float search precision.
      if (sqd[e] <= dex[e] * (1 + 1e-5) + 1e-12) agree += 1;
      ++compared;
    }
  });
  const RunResult run = run_load_steps(solver, mesh, bcs, loads, 1);
  const StepResult& s = run.steps.back();
  DdBenchResult r;
  r.data_points = data.n;
  r.material_points = mp.count();
  r.dims = assigner.phase_space().dims();
  r.index = assigner.index().name();
  r.iterations = s.iterations;
  r.converged = s.converged;
  r.search_ms = s.search_ms / s.iterations;
  r.solve_ms = s.solve_ms / s.iterations;
  r.ms_per_iteration = r.search_ms + r.solve_ms;
  r.exact_search_ms = exact_ms / s.iterations;
  r.agreement_with_exact = compared > 0 ? agree / static_cast<double>(compared) : 0.0;
  r.index_build_ms = assigner.build_ms();
  r.setup_ms = solver.system().setup_ms();
  r.rms_stress_error = energy_errors(mp.weight, metric.C(), solver.strain(), solver.stress(), eref, sref).stress;
  return r;
}

std::string dd_bench_json(const DdBenchResult& r, int indent) {
  nlohmann::json j{{"data_points", r.data_points},
                   {"material_points", r.material_points},
                   {"dims", r.dims},
                   {"index", r.index},
                   {"iterations", r.iterations},
                   {"converged", r.converged},
                   {"ms_per_iteration", r.ms_per_iteration},
                   {"search_ms", r.search_ms},
                   {"solve_ms", r.solve_ms},
                   {"exact_search_ms", r.exact_search_ms},
                   {"agreement_with_exact", r.agreement_with_exact},
                   {"index_build_ms", r.index_build_ms},
                   {"setup_ms", r.setup_ms},
                   {"rms_stress_error", r.rms_stress_error}};
  return j.dump(indent);
}

}  // namespace dd
}  // namespace grainlab
