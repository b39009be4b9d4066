#include "host/app/dd/RecipeOutput.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "host/common/Error.hpp"
#include "host/fem/VtkWriter.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/viz/Plot2D.hpp"

namespace grainlab {
namespace dd {

std::string prepare_output_dir(const std::string& dir) {
  io::ensure_directory(dir);
  return dir;
}

double dirichlet_reaction(const fem::Mesh& mesh, const fem::DirichletCondition& c,
                          const Eigen::VectorXd& fint, int dofs_per_node) {
  double s = 0;
  for (int64_t n : mesh.boundary_nodes(c.boundary)) s += fint[n * dofs_per_node + c.component];
  return s;
}

RecipeStepTable::RecipeStepTable(const DdRecipe& r) : reactions_(r.dirichlet.size()) {
  csv_.precision(10);
  csv_ << "step,converged,iterations,global_distance,relative_distance,solve_ms,search_ms";
  for (const auto& c : r.dirichlet)
    csv_ << ",reaction_" << c.boundary << "_" << dirichlet_component_name(c.component);
  if (r.has_reference) csv_ << ",rms_strain,rms_stress";
  csv_ << ",reason\n";
}

void RecipeStepTable::add(const StepResult& s, const std::vector<double>& reactions,
                          const EnergyErrors* err) {
  require(reactions.size() == reactions_.size(), "internal: ", reactions.size(), " reactions for ",
          reactions_.size(), " Dirichlet conditions");
  csv_ << s.step << "," << (s.converged ? 1 : 0) << "," << s.iterations << "," << s.global_distance << ","
       << s.relative_distance << "," << s.solve_ms << "," << s.search_ms;
  for (size_t i = 0; i < reactions.size(); ++i) {
    reactions_[i].push_back(reactions[i]);
    csv_ << "," << reactions[i];
  }
  if (err) csv_ << "," << err->strain << "," << err->stress;
  csv_ << "," << s.reason << "\n";
}

void StepFileSeries::add(int step, const std::vector<std::string>& files) {
  for (size_t i = 0; i < files.size(); ++i) {
    entries_.emplace_back(step, files[i]);
    parts_.push_back(static_cast<int>(i));
  }
  fem::write_pvd(path_, entries_, parts_);
}

void log_step(std::ostream* log, const StepResult& s) {
  if (!log) return;
  *log << "  step " << s.step << ": " << s.reason << " after " << s.iterations
       << " iterations, d/|z| = " << s.relative_distance << " (solve " << s.solve_ms << " ms, search "
       << s.search_ms << " ms)\n";
}

void write_reactions_plot(const std::string& path, const DdRecipe& r,
                          const std::vector<std::vector<double>>& reactions) {
  if (reactions.empty() || reactions.front().size() < 2) return;
  std::vector<viz::PlotSeries> series;
  for (size_t i = 0; i < r.dirichlet.size(); ++i) {
    bool nonzero = false;
    for (double v : reactions[i]) nonzero = nonzero || std::abs(v) > 0;
    if (!nonzero) continue;
    viz::PlotSeries s;
    s.label = cat(r.dirichlet[i].boundary, " ", dirichlet_component_name(r.dirichlet[i].component));
    s.color = viz::plot_color(static_cast<int>(series.size()));
    s.markers = true;
    for (size_t k = 0; k < reactions[i].size(); ++k) {
      s.x.push_back(static_cast<double>(k));
      s.y.push_back(reactions[i][k]);
    }
    series.push_back(s);
  }
  viz::PlotOptions o;
  o.title = "reactions";
  o.x_label = "load step";
  o.y_label = r.is_micropolar() ? "reaction force [N] or moment [N m] (2D: per m)"
                                : "reaction force [N (per m in 2D)]";
  if (!series.empty()) viz::write_line_plot(path, series, o);
}

std::string summary_json(const DdRecipe& r, const RecipeRunSummary& sum, const SummaryExtras& extras) {
  nlohmann::json j;
  j["recipe"] = r.path;
  j["continuum"] = r.continuum;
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
    if (k < extras.steps.size())
      for (const auto& kv : extras.steps[k])
        if (std::isfinite(kv.second)) js[kv.first] = kv.second;
    j["steps"].push_back(js);
  }
  for (const auto& kv : extras.text) j[kv.first] = kv.second;
  for (const auto& kv : extras.numbers) j[kv.first] = kv.second;
  return j.dump(2) + "\n";
}

}  // namespace dd
}  // namespace grainlab
