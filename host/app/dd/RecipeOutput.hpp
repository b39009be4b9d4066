/// \file RecipeOutput.hpp
/// \brief Outputs shared by the Cauchy and the micropolar `dd solve` runs: the output
///        folder, the per-step table steps.csv (distances, timings, the reaction of every
///        Dirichlet condition, errors against the reference), the progress line, the
///        reactions plot and the summary JSON.
#pragma once

#include <Eigen/Dense>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "host/app/dd/RecipeRun.hpp"

namespace grainlab {
namespace dd {

/// \brief Create the output folder (throws naming it when that fails); returns it.
std::string prepare_output_dir(const std::string& dir);

/// \brief Sum of the internal forces (or moments) over the nodes of a Dirichlet condition
///        (its reaction); `c.component` is the dof component, dofs_per_node per node.
double dirichlet_reaction(const fem::Mesh& mesh, const fem::DirichletCondition& c,
                          const Eigen::VectorXd& fint, int dofs_per_node);

/// \brief steps.csv of a recipe run: one row per load step with the reactions of the
///        recipe's Dirichlet conditions (columns reaction_<boundary>_<component>) and, with a
///        [reference], the two RMS errors.
class RecipeStepTable {
 public:
  explicit RecipeStepTable(const DdRecipe& r);
  /// \brief Append step s: one reaction per Dirichlet condition; err only with a reference.
  void add(const StepResult& s, const std::vector<double>& reactions, const EnergyErrors* err);
  std::string csv() const { return csv_.str(); }
  /// \brief Reactions of condition i over the steps so far.
  const std::vector<std::vector<double>>& reactions() const { return reactions_; }

 private:
  std::ostringstream csv_;
  std::vector<std::vector<double>> reactions_;
};

/// \brief The ParaView collection solution.pvd over the load steps: per step the mesh file
///        (part 0) and the material-point file (part 1), rewritten after every step.
class StepFileSeries {
 public:
  explicit StepFileSeries(std::string pvd_path) : path_(std::move(pvd_path)) {}
  /// \brief Add the step's files (relative to the .pvd) and rewrite the collection.
  void add(int step, const std::vector<std::string>& files);

 private:
  std::string path_;
  std::vector<std::pair<double, std::string>> entries_;
  std::vector<int> parts_;
};

/// \brief "  step k: <reason> after N iterations, d/|z| = ... (solve ms, search ms)" to log.
void log_step(std::ostream* log, const StepResult& s);

/// \brief reactions.png: the non-zero reactions against the load step (runs of several steps).
void write_reactions_plot(const std::string& path, const DdRecipe& r,
                          const std::vector<std::vector<double>>& reactions);

/// \brief Keys a run adds to summary.json: top-level strings and numbers, and numbers per
///        step (steps[k] goes to the k-th step; missing or NaN values are left out).
struct SummaryExtras {
  std::vector<std::pair<std::string, std::string>> text;
  std::vector<std::pair<std::string, double>> numbers;
  std::vector<std::vector<std::pair<std::string, double>>> steps;
};

/// \brief summary.json text: recipe, continuum, converged, sizes, index, history, setup and
///        index-build times, per step the results and the reference errors, and `extras`.
std::string summary_json(const DdRecipe& r, const RecipeRunSummary& sum, const SummaryExtras& extras = {});

}  // namespace dd
}  // namespace grainlab
