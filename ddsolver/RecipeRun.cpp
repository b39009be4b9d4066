#include "ddsolver/RecipeRun.hpp"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ddsolver/LoadStepping.hpp"
#include "ddsolver/SolutionOutput.hpp"
#include "host/common/Error.hpp"
#include "host/fem/VtkWriter.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/io/MaterialDataSet.hpp"
#include "host/viz/Plot2D.hpp"
#include "search/SearchError.hpp"

namespace grainlab {
namespace dd {
namespace {

std::string base_name(const std::string& p) {
  const auto s = p.find_last_of('/');
  return s == std::string::npos ? p : p.substr(s + 1);
}

/// Sum of internal forces over the nodes of a Dirichlet condition (the reaction).
double reaction(const fem::Mesh& mesh, const fem::DirichletCondition& c, const Eigen::VectorXd& fint) {
  double s = 0;
  for (int64_t n : mesh.boundary_nodes(c.boundary)) s += fint[n * mesh.dim + c.component];
  return s;
}

}  // namespace

std::string index_provenance(const PhaseSpace& space, const DataPoints& data, const std::string& data_file) {
  return cat(space.describe(), "; data ", base_name(data_file), " (", data.n, " points)");
}

std::unique_ptr<DataAssigner> make_recipe_assigner(const DdRecipe& r, const DataPoints& data,
                                                   const Metric& metric) {
  if (r.index_file.empty())
    return std::make_unique<DataAssigner>(data, metric, r.history, StateCoordinates::StrainStress, r.index,
                                          r.warm_start);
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
  return std::make_unique<DataAssigner>(data, metric, r.history, StateCoordinates::StrainStress,
                                        std::move(idx), r.warm_start);
}

RecipeRunSummary run_dd_recipe(const DdRecipe& r, const std::string& output_dir, std::ostream* log) {
  RecipeRunSummary sum;
  sum.output_dir = output_dir.empty() ? r.output_dir : output_dir;
  std::error_code ec;
  std::filesystem::create_directories(sum.output_dir, ec);
  require(!ec && std::filesystem::is_directory(sum.output_dir), "cannot create output folder '",
          sum.output_dir, "': ", ec.message());

  const fem::Mesh mesh = build_recipe_mesh(r);
  const fem::MaterialPoints mp = fem::build_material_points(mesh);
  const Metric metric = build_recipe_metric(r);
  // Streamed: only the columns the history needs are kept (a 10^8-row file fits in memory).
  const DataPoints data = read_data_points(r.data_file, r.history, metric);
  std::unique_ptr<DataAssigner> assigner = make_recipe_assigner(r, data, metric);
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
         << history_mode_name(r.history.mode) << "\n";

  std::unique_ptr<fem::ConstrainedSystem> ref_sys;
  Mat6 Cref = Mat6::Zero();
  if (r.has_reference) {
    Cref = isotropic_stiffness_young(r.reference_young, r.reference_poisson);
    ref_sys = std::make_unique<fem::ConstrainedSystem>(mp, Cref, mesh.node_count() * mesh.dim,
                                                       dirichlet_dofs(mesh, r.dirichlet));
  }

  std::vector<std::pair<double, std::string>> pvd;
  std::vector<int> parts;
  std::vector<std::vector<double>> reactions(r.dirichlet.size());
  std::ostringstream steps_csv;
  steps_csv.precision(10);
  steps_csv << "step,converged,iterations,global_distance,relative_distance,solve_ms,search_ms";
  for (const auto& c : r.dirichlet)
    steps_csv << ",reaction_" << c.boundary << "_"
              << "xyz"[c.component];
  if (r.has_reference) steps_csv << ",rms_strain,rms_stress";
  steps_csv << ",reason\n";

  auto on_step = [&](const StepResult& s, const FixedPointSolver& fp) {
    sum.steps.push_back(s);
    const Eigen::VectorXd fint = fp.internal_forces();
    steps_csv << s.step << "," << (s.converged ? 1 : 0) << "," << s.iterations << "," << s.global_distance
              << "," << s.relative_distance << "," << s.solve_ms << "," << s.search_ms;
    for (size_t i = 0; i < r.dirichlet.size(); ++i) {
      reactions[i].push_back(reaction(mesh, r.dirichlet[i], fint));
      steps_csv << "," << reactions[i].back();
    }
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
      steps_csv << "," << err.strain << "," << err.stress;
    }
    steps_csv << "," << s.reason << "\n";
    if (r.write_vtk) {
      const std::vector<std::string> files = write_step_fields(sum.output_dir, s.step, mesh, mp, fp);
      pvd.emplace_back(s.step, files[0]);
      parts.push_back(0);
      pvd.emplace_back(s.step, files[1]);
      parts.push_back(1);
      fem::write_pvd(sum.output_dir + "/solution.pvd", pvd, parts);
    }
    if (log)
      *log << "  step " << s.step << ": " << s.reason << " after " << s.iterations
           << " iterations, d/|z| = " << s.relative_distance << " (solve " << s.solve_ms << " ms, search "
           << s.search_ms << " ms)\n";
  };
  const RunResult run = run_load_steps(solver, mesh, r.dirichlet, r.neumann, r.steps, on_step, true);
  sum.converged = run.converged;

  write_text_file_atomic(sum.output_dir + "/convergence.csv", convergence_csv(solver.iterations()));
  write_text_file_atomic(sum.output_dir + "/steps.csv", steps_csv.str());
  if (r.write_plots) {
    write_convergence_plot(sum.output_dir + "/convergence.png", solver.iterations());
    if (sum.steps.size() > 1 && !r.dirichlet.empty()) {
      std::vector<PlotSeries> series;
      for (size_t i = 0; i < r.dirichlet.size(); ++i) {
        bool nonzero = false;
        for (double v : reactions[i]) nonzero = nonzero || std::abs(v) > 0;
        if (!nonzero) continue;
        PlotSeries s;
        s.label = cat(r.dirichlet[i].boundary, " ", "xyz"[r.dirichlet[i].component]);
        s.color = plot_color(static_cast<int>(series.size()));
        s.markers = true;
        for (size_t k = 0; k < reactions[i].size(); ++k) {
          s.x.push_back(static_cast<double>(k));
          s.y.push_back(reactions[i][k]);
        }
        series.push_back(s);
      }
      PlotOptions o;
      o.title = "reactions";
      o.x_label = "load step";
      o.y_label = "reaction force [N (per m in 2D)]";
      if (!series.empty()) write_line_plot(sum.output_dir + "/reactions.png", series, o);
    }
  }
  nlohmann::json j;
  j["recipe"] = r.path;
  j["converged"] = sum.converged;
  j["material_points"] = sum.material_points;
  j["data_points"] = sum.data_points;
  j["dims"] = sum.search_dims;
  j["index"] = sum.index;
  j["history"] = history_mode_name(r.history.mode);
  j["setup_ms"] = sum.setup_ms;
  j["index_build_ms"] = sum.index_ms;
  j["steps"] = nlohmann::json::array();
  for (size_t k = 0; k < sum.steps.size(); ++k) {
    const StepResult& s = sum.steps[k];
    nlohmann::json js{{"step", s.step},
                      {"converged", s.converged},
                      {"reason", s.reason},
                      {"iterations", s.iterations},
                      {"global_distance", s.global_distance},
                      {"relative_distance", s.relative_distance},
                      {"solve_ms", s.solve_ms},
                      {"search_ms", s.search_ms}};
    if (k < sum.errors.size() && std::isfinite(sum.errors[k].strain)) {
      js["rms_strain"] = sum.errors[k].strain;
      js["rms_stress"] = sum.errors[k].stress;
    }
    j["steps"].push_back(js);
  }
  write_text_file_atomic(sum.output_dir + "/summary.json", j.dump(2) + "\n");
  return sum;
}

}  // namespace dd
}  // namespace grainlab
