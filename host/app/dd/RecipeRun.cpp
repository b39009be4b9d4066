#include "host/app/dd/RecipeRun.hpp"

#include <chrono>
#include <cmath>

#include "ddsolver/core/LoadStepping.hpp"
#include "host/app/dd/RecipeOutput.hpp"
#include "host/app/dd/SolutionOutput.hpp"
#include "host/common/Error.hpp"
#include "host/common/Timing.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/io/MaterialDataSet.hpp"
#include "search/SearchError.hpp"

namespace grainlab {
namespace dd {
namespace {

std::string base_name(const std::string& p) {
  const auto s = p.find_last_of('/');
  return s == std::string::npos ? p : p.substr(s + 1);
}

}  // namespace

std::string index_provenance(const PhaseSpace& space, const DataPoints& data, const std::string& data_file) {
  return cat(space.describe(), "; data ", base_name(data_file), " (", data.n, " points)");
}

namespace {

/// [metric] type = "parameter_free": the certified search under Eq. 6.9 (local continuum).
std::unique_ptr<DataAssigner> with_recipe_metric(const DdRecipe& r, std::unique_ptr<DataAssigner> a) {
  if (r.metric.type == "parameter_free") {
    ParameterFreeOptions o;
    o.bound_ratio = r.metric.bound_ratio;
    try {
      a->set_parameter_free(o);
    } catch (const Error& e) {
      throw Error(cat("recipe '", r.path, "' [metric]: ", e.what()));
    }
  }
  return a;
}

}  // namespace

std::unique_ptr<DataAssigner> make_recipe_assigner(const DdRecipe& r, const DataPoints& data,
                                                   const Metric& metric) {
  if (r.index_file.empty())
    return with_recipe_metric(
        r, std::make_unique<DataAssigner>(data, metric, r.history, StateCoordinates::StrainStress, r.index,
                                          r.warm_start));
  const PhaseSpace space(metric, r.history, data, StateCoordinates::StrainStress);
  const std::string expected = index_provenance(space, data, r.data_file);
  search::SavedIndexInfo info;
  std::unique_ptr<search::ClosestPointIndex> idx;
  try {
    idx = search::load_index(r.index_file, space.dims(), &info);
  } catch (const search::SearchError& e) {
    throw Error(cat("recipe '", r.path, "' [search] index_file: ", e.what()));
  }
  require(info.transform == expected, "recipe '", r.path, "' [search] index_file '", r.index_file,
          "' was built for other coordinates or data:\n  index: ", info.transform, "\n  recipe: ", expected,
          "\nrebuild it with `grainlab dd index build`");
  return with_recipe_metric(
      r, std::make_unique<DataAssigner>(data, metric, r.history, StateCoordinates::StrainStress,
                                        std::move(idx), r.warm_start));
}

void apply_recipe_tracker(const DdRecipe& r, Assigner& assigner) {
  if (!r.tracker) return;
  search::TrackerOptions options;
  options.list_size = r.tracker_list;
  assigner.set_tracker(true, options);
}

RecipeRunSummary run_dd_recipe(const DdRecipe& r, const std::string& output_dir, std::ostream* log) {
  RecipeRunSummary sum;
  sum.output_dir = prepare_output_dir(output_dir.empty() ? r.output_dir : output_dir);

  const fem::Mesh mesh = build_recipe_mesh(r);
  const fem::MaterialPoints mp = fem::build_material_points(mesh);
  const Metric metric = build_recipe_metric(r);
  // Streamed: only the columns the history needs are kept (a 10^8-row file fits in memory).
  const auto t_read = std::chrono::steady_clock::now();
  const DataPoints data = read_data_points(r.data_file, r.history, metric);
  const double read_ms = ms_since(t_read);
  std::unique_ptr<DataAssigner> assigner = make_recipe_assigner(r, data, metric);
  apply_recipe_tracker(r, *assigner);
  FixedPointSolver solver(mp, mesh.node_count() * mesh.dim, dirichlet_dofs(mesh, r.dirichlet), metric,
                          *assigner, r.solver);
  sum.material_points = mp.count();
  sum.data_points = data.n;
  sum.search_dims = assigner->phase_space().dims();
  sum.index = assigner->index().name();
  sum.setup_ms = solver.system().setup_ms();
  sum.index_ms = assigner->build_ms();
  if (log)
    *log << "dd solve: " << mesh.element_count() << " elements, " << mp.count() << " material points, "
         << data.n << " data points, index " << sum.index << " (" << sum.search_dims << " dims), history "
         << history_mode_name(r.history.mode) << "\n  data read in " << read_ms << " ms, index built in "
         << sum.index_ms << " ms, FEM setup " << sum.setup_ms << " ms\n";

  std::unique_ptr<fem::ConstrainedSystem> ref_sys;
  Mat6 Cref = Mat6::Zero();
  if (r.has_reference) {
    Cref = isotropic_stiffness_young(r.reference_young, r.reference_poisson);
    ref_sys = std::make_unique<fem::ConstrainedSystem>(mp, Cref, mesh.node_count() * mesh.dim,
                                                       dirichlet_dofs(mesh, r.dirichlet));
  }

  StepFileSeries pvd(sum.output_dir + "/solution.pvd");
  RecipeStepTable table(r);

  auto on_step = [&](const StepResult& s, const FixedPointSolver& fp) {
    if (log && sum.steps.empty())
      *log << "  initial assignment (" << initial_assignment_name(r.solver.initial) << ") "
           << fp.initial_assignment_ms() << " ms\n";
    sum.steps.push_back(s);
    const Eigen::VectorXd fint = fp.internal_forces();
    std::vector<double> reactions;
    for (const auto& c : r.dirichlet) reactions.push_back(dirichlet_reaction(mesh, c, fint, mesh.dim));
    if (ref_sys) {
      const Eigen::VectorXd u = ref_sys->solve(fem::neumann_forces(mesh, r.neumann, s.step),
                                               fem::prescribed_displacements(mesh, r.dirichlet, s.step));
      std::vector<Vec6> er, sr;
      for (int64_t e = 0; e < mp.count(); ++e) {
        er.push_back(mp.strain(e, u));
        sr.push_back(Cref * er.back());
      }
      EnergyErrors err{NAN, NAN};
      try {
        err = energy_errors(mp.weight, Cref, fp.strain(), fp.stress(), er, sr);
      } catch (const Error&) {
        // zero reference energy (unloaded step): errors undefined, written as nan
      }
      sum.errors.push_back(err);
    }
    table.add(s, reactions, ref_sys ? &sum.errors.back() : nullptr);
    if (r.write_vtk) pvd.add(s.step, write_step_fields(sum.output_dir, s.step, mesh, mp, fp));
    log_step(log, s);
  };
  const RunResult run = run_load_steps(solver, mesh, r.dirichlet, r.neumann, r.steps, on_step, true);
  sum.converged = run.converged;

  io::write_text_file_atomic(sum.output_dir + "/convergence.csv", convergence_csv(solver.iterations()));
  io::write_text_file_atomic(sum.output_dir + "/steps.csv", table.csv());
  if (r.write_plots) {
    write_convergence_plot(sum.output_dir + "/convergence.png", solver.iterations());
    write_reactions_plot(sum.output_dir + "/reactions.png", r, table.reactions());
  }
  io::write_text_file_atomic(sum.output_dir + "/summary.json", summary_json(r, sum));
  return sum;
}

}  // namespace dd
}  // namespace grainlab
