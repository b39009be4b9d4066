#include "host/app/dd/MicropolarRecipeRun.hpp"

#include <cmath>
#include <memory>

#include "ddsolver/micropolar/MicropolarAssigners.hpp"
#include "ddsolver/micropolar/MicropolarData.hpp"
#include "ddsolver/micropolar/MicropolarElasticity.hpp"
#include "ddsolver/micropolar/MicropolarSolver.hpp"
#include "host/app/dd/MicropolarOutput.hpp"
#include "host/app/dd/RecipeOutput.hpp"
#include "host/app/dd/SolutionOutput.hpp"
#include "host/common/Error.hpp"
#include "host/fem/MicropolarLoads.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/io/MaterialDataSet.hpp"

namespace grainlab {
namespace dd {
namespace {

std::unique_ptr<MicropolarIndexedAssigner> make_assigner(const DdRecipe& r, const MicropolarDataPoints& data,
                                                         const MicropolarMetricOptions& metric,
                                                         const MicropolarEnergyHistory* history,
                                                         const MicropolarInternalVariables* internal) {
  if (r.micropolar.metric_type == "parameter_free")
    return std::make_unique<ParameterFreeAssigner>(data, metric, r.index, r.warm_start, 16, history,
                                                   internal);
  return std::make_unique<FixedMetricAssigner>(data, metric, r.index, r.warm_start, history, internal);
}

}  // namespace

RecipeRunSummary run_micropolar_recipe(const DdRecipe& r, const std::string& output_dir, std::ostream* log) {
  require(r.is_micropolar(), "internal: run_micropolar_recipe on a ", r.continuum, " recipe");
  RecipeRunSummary sum;
  sum.output_dir = prepare_output_dir(output_dir.empty() ? r.output_dir : output_dir);
  const std::string where = "recipe '" + r.path + "'";

  const fem::Mesh mesh = build_recipe_mesh(r);
  const fem::MaterialPoints mp = fem::build_micropolar_points(mesh);
  const MicropolarDimension d = micropolar_dimension(mesh.dim);
  const int nd = fem::micropolar_dofs_per_node(mesh.dim);
  const MicropolarMetricOptions metric = build_recipe_micropolar_metric(r, mesh.dim);
  const std::vector<fem::DirichletCondition> bcs = micropolar_dirichlet(r.dirichlet, mesh.dim, where);
  const std::vector<int64_t> fixed = fem::constrained_dofs(mesh, bcs, nd);
  if (r.has_reference) validate_micropolar_moduli(r.micropolar.reference, d, where + " [reference]");
  const std::string data_where = cat(where, " [data] file '", r.data_file, "'");
  const io::MaterialDataSet ds = io::read_material_dataset(r.data_file);
  const MicropolarDataPoints data = gather_micropolar_points(ds, d, data_where);
  // Energy history (thesis section 6.4): A and D columns of the data, one converged state
  // per material point, restricting the assigner and committed after every load step.
  std::unique_ptr<MicropolarEnergyHistory> history;
  if (r.history.mode == HistoryMode::Energy) {
    std::vector<double> A, D;
    gather_energy_columns(ds, r.history, data_where, A, D);
    history = std::make_unique<MicropolarEnergyHistory>(r.history, data.layout(), std::move(A), std::move(D),
                                                        mp.count());
  }
  // Internal-variable history (thesis Eq. 4.17): the [[history.group]] columns of the data
  // appended to the search, the converged ones of every material point committed per step.
  std::unique_ptr<MicropolarInternalVariables> internal;
  if (r.history.mode == HistoryMode::InternalVariables) {
    int nq = 0;
    std::vector<double> q, weights, initial;
    gather_internal_variables(ds, r.history, data_where, nq, q, weights, initial);
    internal = std::make_unique<MicropolarInternalVariables>(r.history, nq, std::move(q), std::move(weights),
                                                             initial, mp.count());
  }
  std::unique_ptr<MicropolarIndexedAssigner> assigner =
      make_assigner(r, data, metric, history.get(), internal.get());
  apply_recipe_tracker(r, *assigner);
  MicropolarSolverOptions so;
  so.initial = r.solver.initial;
  so.max_iterations = r.solver.max_iterations;
  so.distance_tolerance = r.solver.distance_tolerance;
  so.seed = r.solver.seed;
  so.initial_metric = metric.reference;
  std::unique_ptr<MicropolarSolver> solver_ptr;
  try {
    solver_ptr = std::make_unique<MicropolarSolver>(mp, fixed, *assigner, so);
  } catch (const Error& e) {  // e.g. a singular system (rigid-body motion not removed)
    throw Error(cat(where, ": ", e.what()));
  }
  MicropolarSolver& solver = *solver_ptr;
  solver.set_history(history.get());
  solver.set_internal_variables(internal.get());
  // The classical reference of the error norms: assembled and factorized once, solved per step.
  std::unique_ptr<MicropolarElasticReference> reference;
  if (r.has_reference)
    reference = std::make_unique<MicropolarElasticReference>(mp, r.micropolar.reference,
                                                             r.micropolar.reference_plane, fixed);
  sum.material_points = mp.count();
  sum.data_points = data.n;
  sum.search_dims = assigner->index().dims();
  sum.index = assigner->index().name();
  sum.setup_ms = solver.factorization_ms();
  sum.index_ms = assigner->build_ms();
  if (log)
    *log << "dd solve (micropolar, " << (d == MicropolarDimension::Plane ? "2D" : "3D")
         << "): " << mesh.element_count() << " elements, " << mp.count() << " material points, " << data.n
         << " data points, " << sum.search_dims << "-dimensional search, " << assigner->description() << "\n";

  RecipeStepTable table(r);
  StepFileSeries pvd(sum.output_dir + "/solution.pvd");
  std::vector<MicropolarErrors> split;
  std::vector<int> factorizations;
  std::vector<std::pair<double, double>> dissipation;  // energy history: weighted means of D_acc, D column
  auto on_step = [&](const StepResult& s, const MicropolarSolver& sol) {
    sum.steps.push_back(s);
    factorizations.push_back(s.factorizations);
    if (history) {
      double acc = 0, col = 0, wsum = 0;
      for (int64_t e = 0; e < mp.count(); ++e) {
        const double w = mp.weight[static_cast<size_t>(e)];
        acc += w * history->state(e).D_accumulated;
        col += w * history->state(e).D;
        wsum += w;
      }
      dissipation.emplace_back(acc / wsum, col / wsum);
    }
    const Eigen::VectorXd fint = sol.internal_forces();
    std::vector<double> reactions;
    for (const auto& c : bcs) reactions.push_back(dirichlet_reaction(mesh, c, fint, nd));
    if (r.has_reference) {
      const MicropolarElasticSolution ref =
          reference->solve(fem::micropolar_loads(mesh, r.neumann, r.micropolar.couples, s.step),
                           fem::prescribed_displacements(mesh, bcs, s.step, nd));
      MicropolarErrors e{NAN, NAN, NAN, NAN, NAN, NAN};
      try {
        e = micropolar_errors(mp.weight, r.micropolar.reference, d, r.micropolar.reference_plane,
                              sol.states(), ref.states);
      } catch (const Error&) {
        // zero reference energy (unloaded step): errors undefined, written as nan
      }
      split.push_back(e);
      sum.errors.push_back({e.strain, e.stress});
    }
    table.add(s, reactions, r.has_reference ? &sum.errors.back() : nullptr);
    if (r.write_vtk) pvd.add(s.step, write_micropolar_step_fields(sum.output_dir, s.step, mesh, mp, sol));
    log_step(log, s);
  };
  const RunResult run =
      run_load_steps(solver, mesh, bcs, r.neumann, r.micropolar.couples, r.steps, on_step, true);
  sum.converged = run.converged;

  const std::vector<IterationRecord> records(solver.iterations().begin(), solver.iterations().end());
  io::write_text_file_atomic(sum.output_dir + "/convergence.csv", convergence_csv(records));
  io::write_text_file_atomic(sum.output_dir + "/steps.csv", table.csv());
  if (r.write_plots) {
    write_convergence_plot(sum.output_dir + "/convergence.png", records);
    write_reactions_plot(sum.output_dir + "/reactions.png", r, table.reactions());
  }
  SummaryExtras extras;
  extras.text = {{"metric", assigner->description()}};
  extras.numbers = {{"factorizations", solver.factorization_count()},
                    {"factorization_ms", solver.factorization_ms()}};
  for (size_t k = 0; k < sum.steps.size(); ++k) {
    extras.steps.push_back({{"factorizations", factorizations[k]}});
    if (k < dissipation.size())
      extras.steps.back().insert(
          extras.steps.back().end(),
          {{"dissipation_accumulated", dissipation[k].first}, {"dissipation_data", dissipation[k].second}});
    if (k < split.size())
      extras.steps.back().insert(extras.steps.back().end(), {{"rms_strain_kappa", split[k].strain_kappa},
                                                             {"rms_stress_mu", split[k].stress_mu}});
  }
  io::write_text_file_atomic(sum.output_dir + "/summary.json", summary_json(r, sum, extras));
  return sum;
}

}  // namespace dd
}  // namespace grainlab
