/// \file FixedPointSolver.hpp
/// \brief The data-driven fixed-point solver of thesis Algorithm 1 for Cauchy continua:
///        per iteration the u-solve (Eq. 4.9) and the eta-solve (Eq. 4.10) with the
///        matrix sum_e w_e B_e^T C B_e factorized once, the local states (Eqs. 4.1,
///        4.11), the batched closest-point assignment, and the global distance (Eq. 4.7);
///        converged when no assignment changes (or the relative distance falls below a
///        tolerance), with an iteration cap; history committed after every load step.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ddsolver/cauchy/DataAssigner.hpp"
#include "host/fem/ConstrainedSystem.hpp"
#include "host/fem/MaterialPoints.hpp"

namespace grainlab {
namespace dd {

/// \brief How the data points of the first load step are chosen.
enum class InitialAssignment {
  Random,            ///< uniformly at random (Algorithm 1)
  ElasticPredictor,  ///< "metric": closest to the linear solution with the metric C as stiffness
  Given              ///< set_initial_assignment() before the first step
};

/// \brief "random", "metric" (the elastic predictor), "given".
const char* initial_assignment_name(InitialAssignment a);
/// \brief Parse an initial-assignment name ("metric" is the elastic predictor's other
///        name: the linear solution with the metric C as stiffness); throws naming the known ones.
///        allow_given = false (recipes, command lines): "given" is refused, as an API-only
///        option, and left out of the known names.
InitialAssignment parse_initial_assignment(const std::string& name, bool allow_given = true);

/// \brief Iteration control.
struct SolverOptions {
  InitialAssignment initial = InitialAssignment::Random;
  int max_iterations = 1000;  ///< cap per load step
  /// Relative global distance d / |z| below which a step counts as converged even if
  /// some assignments still change (0: only "no assignment changes" converges).
  double distance_tolerance = 0;
  uint64_t seed = 1;  ///< random initial assignment
};

/// \brief One fixed-point iteration.
struct IterationRecord {
  int step = 0;
  int iteration = 0;             ///< 1-based within the step
  int64_t changed = 0;           ///< assignments changed by this iteration's search
  double global_distance = 0;    ///< Eq. 4.7 between the local states and their new data points [sqrt(J)]
  double relative_distance = 0;  ///< global_distance / |z| (Eq. 4.6 norm of the local states)
  double solve_ms = 0;           ///< the two linear solves and the local states
  double search_ms = 0;          ///< the batched closest-point assignment
};

/// \brief Outcome of one load step.
struct StepResult {
  int step = 0;
  bool converged = false;
  std::string reason;  ///< "assignment unchanged", "distance below tolerance",
                       ///< or "not converged: iteration cap N reached"
  int iterations = 0;
  double global_distance = 0;
  double relative_distance = 0;
  double solve_ms = 0;  ///< summed over the iterations
  double search_ms = 0;
};

/// \brief Add iteration `rec` to the step result (iterations, distances, summed timings)
///        and apply the convergence test: true, with res.converged and res.reason set, when
///        no assignment changed ("assignment unchanged") or, with distance_tolerance > 0, the
///        relative distance is at most the tolerance ("distance below tolerance").
bool accumulate_iteration(const IterationRecord& rec, double distance_tolerance, StepResult& res);

/// \brief Mark `res` as not converged after `max_iterations` iterations with `changed`
///        assignments still changing in the last one.
void mark_iteration_cap(int max_iterations, int64_t changed, StepResult& res);

/// \brief Called after every batched assignment with the local states that were
///        queried, the history states, the new assignment and its squared search
///        distances (for diagnostics such as comparing against an exact search; not timed).
using AssignmentObserver = std::function<void(
    const std::vector<Vec6>& eps, const std::vector<Vec6>& sig, const std::vector<HistoryState>& history,
    const std::vector<int64_t>& assignment, const std::vector<double>& sq_distance)>;

/// \brief Fixed-point solver over one mesh and one data set.
class FixedPointSolver {
 public:
  /// \brief Assemble and factorize sum_e w_e B_e^T C B_e (C = metric.C()) with the
  ///        given constrained dofs, once. The assigner (data, index, history) must
  ///        outlive the solver.
  FixedPointSolver(const fem::MaterialPoints& mp, int64_t n_dofs, std::vector<int64_t> fixed_dofs,
                   const Metric& metric, DataAssigner& assigner, const SolverOptions& options);

  /// \brief Start from the given data point of every material point (ids in [0, n)).
  void set_initial_assignment(const std::vector<int64_t>& ids);
  /// \brief Start from data points drawn uniformly at random (seeded, reproducible).
  void set_random_assignment(uint64_t seed);
  /// \brief Start from the data points closest to the states of the linear problem with
  ///        the metric C as stiffness (eps = B u, sigma = C eps, K u = f with u = u_prescribed
  ///        on the constrained dofs), using the same factorization.
  void set_elastic_predictor_assignment(const Eigen::VectorXd& f, const Eigen::VectorXd& u_prescribed);

  /// \brief Install an observer of every assignment (empty function: none).
  void set_assignment_observer(AssignmentObserver observer) { observer_ = std::move(observer); }

  /// \brief Solve one load step: nodal forces f, prescribed displacements u_prescribed
  ///        (full dof vectors; values at free dofs ignored). The initial assignment is
  ///        the previous step's converged one (random before the first step unless given).
  StepResult solve_step(int step, const Eigen::VectorXd& f, const Eigen::VectorXd& u_prescribed);
  /// \brief Make the current assignment the converged history of every material point
  ///        (restricts the next step's data sets); accumulates Eq. 4.15 dissipation.
  void commit_step();

  int64_t material_point_count() const { return mp_.count(); }
  const Eigen::VectorXd& displacement() const { return u_; }
  const Eigen::VectorXd& multiplier() const { return eta_; }
  const std::vector<Vec6>& strain() const { return eps_; }
  const std::vector<Vec6>& stress() const { return sig_; }
  const std::vector<int64_t>& assignment() const { return assignment_; }
  /// \brief Local distance |z_e - y_e|_e (Eq. 4.5) of each material point [sqrt(Pa)].
  std::vector<double> local_distance() const;
  const std::vector<HistoryState>& history() const { return history_; }
  /// \brief Eq. 4.15 dissipation increment of each material point at the last commit [Pa].
  const std::vector<double>& last_dissipation_increment() const { return last_dD_; }
  /// \brief Internal nodal forces sum_e w_e B_e^T sigma_e (reactions at constrained dofs).
  Eigen::VectorXd internal_forces() const;
  const std::vector<IterationRecord>& iterations() const { return records_; }
  /// \brief Time of the first step's initial assignment [ms] (the metric start: one linear
  ///        solve and one batched search, not part of the iteration records; 0 when given).
  double initial_assignment_ms() const { return initial_ms_; }
  const fem::ConstrainedSystem& system() const { return *system_; }
  const DataAssigner& assigner() const { return assigner_; }

 private:
  const fem::MaterialPoints& mp_;
  Metric metric_;
  DataAssigner& assigner_;
  SolverOptions opt_;
  std::unique_ptr<fem::ConstrainedSystem> system_;
  Eigen::VectorXd u_, eta_;
  std::vector<Vec6> eps_, sig_;
  std::vector<int64_t> assignment_;
  std::vector<double> sqd_;
  std::vector<HistoryState> history_;
  std::vector<double> last_dD_;
  std::vector<IterationRecord> records_;
  AssignmentObserver observer_;
  double initial_ms_ = 0;
};

}  // namespace dd
}  // namespace grainlab
