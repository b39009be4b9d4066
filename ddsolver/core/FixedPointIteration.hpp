/// \file FixedPointIteration.hpp
/// \brief The data-driven fixed-point iteration of thesis Algorithm 1 (Cauchy continua)
///        and Algorithm 5 (micropolar continua), written once for both: per iteration the
///        solve for the nodal unknowns (Eqs. 4.9 / 6.14-6.15) and the solve for the
///        Lagrange multipliers (Eqs. 4.10 / 6.20, 6.22) with one factorized matrix
///        sum_e w_e B_e^T M_e B_e, the local states (Eqs. 4.1, 4.11 / 6.5-6.6, 6.16-6.17),
///        the batched closest-point assignment and the global distance (Eq. 4.7);
///        converged when no assignment changes (or the relative distance falls below a
///        tolerance), with an iteration cap. A continuum (cauchy/FixedPointSolver,
///        micropolar/MicropolarSolver) supplies the local algebra: its states, metric and
///        assigner.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "host/fem/ConstrainedSystem.hpp"

namespace grainlab {
namespace dd {

/// \brief How the data points of the first load step are chosen.
enum class InitialAssignment {
  Random,            ///< uniformly at random (Algorithms 1 and 5, step i)
  ElasticPredictor,  ///< "metric": closest to the linear solution with the metric as stiffness
  Given              ///< set_initial_assignment() before the first step
};

/// \brief "random", "metric" (the elastic predictor), "given".
const char* initial_assignment_name(InitialAssignment a);
/// \brief Parse an initial-assignment name ("metric" is the elastic predictor's other
///        name: the linear solution with the metric as stiffness); throws naming the known ones.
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
  double global_distance = 0;    ///< (sum_e w_e |z_e - z_e*|^2)^1/2 (Eq. 4.7) [sqrt(J)]
  double relative_distance = 0;  ///< global_distance / |z| (Eq. 4.6 norm of the local states)
  double solve_ms = 0;           ///< the two linear solves and the local states
  double search_ms = 0;          ///< the batched closest-point assignment
  /// Per-point metrics (parameter-free metric): material points whose metric differs from
  /// the factorized one before this iteration's solves (0 with a fixed metric).
  int64_t metric_changed = 0;
  int factorizations = 0;       ///< 0 or 1: matrix re-assembled and factorized before the solves
  double factorization_ms = 0;  ///< its wall time (assembly + factorization)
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
  int factorizations = 0;  ///< summed over the iterations
  double factorization_ms = 0;
};

/// \brief Add iteration `rec` to the step result (iterations, distances, summed timings)
///        and apply the convergence test: true, with res.converged and res.reason set, when
///        no assignment changed ("assignment unchanged") or, with distance_tolerance > 0, the
///        relative distance is at most the tolerance ("distance below tolerance").
bool accumulate_iteration(const IterationRecord& rec, double distance_tolerance, StepResult& res);

/// \brief Mark `res` as not converged after `max_iterations` iterations with `changed`
///        assignments still changing in the last one.
void mark_iteration_cap(int max_iterations, int64_t changed, StepResult& res);

/// \brief The fixed-point iteration over one mesh and one data set; the continuum derives
///        from it and implements the local algebra (the protected hooks).
class FixedPointIteration {
 public:
  virtual ~FixedPointIteration();
  FixedPointIteration(const FixedPointIteration&) = delete;
  FixedPointIteration& operator=(const FixedPointIteration&) = delete;

  /// \brief Solve one load step: nodal loads f, prescribed nodal unknowns u_prescribed
  ///        (full dof vectors; values at free dofs ignored). The initial assignment is the
  ///        previous step's converged one (before the first step: options().initial).
  StepResult solve_step(int step, const Eigen::VectorXd& f, const Eigen::VectorXd& u_prescribed);
  /// \brief Make the current assignment the converged state of every material point
  ///        (restricts the next step's data sets with a history).
  virtual void commit_step() = 0;

  /// \brief Start from the given data point of every material point (ids in [0, n)).
  void set_initial_assignment(const std::vector<int64_t>& ids);
  /// \brief Start from data points drawn uniformly at random (seeded, reproducible).
  void set_random_assignment(uint64_t seed);
  /// \brief Start from the data points closest to the states of the linear problem with
  ///        the metric as stiffness (K u = f with u = u_prescribed on the constrained dofs),
  ///        using the same factorization.
  void set_elastic_predictor_assignment(const Eigen::VectorXd& f, const Eigen::VectorXd& u_prescribed);

  /// \brief Number of material points.
  int64_t material_point_count() const { return static_cast<int64_t>(assignment_.size()); }
  /// \brief Nodal unknowns (displacements; micropolar: displacements and microrotations).
  const Eigen::VectorXd& dofs() const { return u_; }
  /// \brief Nodal Lagrange multipliers (eta; micropolar: eta and zeta).
  const Eigen::VectorXd& multipliers() const { return eta_; }
  /// \brief Assigned data point of each material point.
  const std::vector<int64_t>& assignment() const { return assignment_; }
  /// \brief Every iteration so far, all load steps.
  const std::vector<IterationRecord>& iterations() const { return records_; }
  /// \brief Time of the first step's initial assignment [ms] (random draw, or one linear
  ///        solve and one batched search; not part of the iteration records; 0 when given).
  double initial_assignment_ms() const { return initial_ms_; }
  /// \brief The factorized matrix sum_e w_e B_e^T M_e B_e with the constrained dofs.
  const fem::ConstrainedSystem& system() const { return *system_; }
  /// \brief The iteration control.
  const SolverOptions& options() const { return options_; }

 protected:
  /// \brief Validates the options and the number of material points; `name` prefixes the
  ///        error messages ("data-driven solver", "micropolar data-driven solver"). The
  ///        continuum installs the factorized matrix with set_system() in its constructor.
  FixedPointIteration(std::string name, const SolverOptions& options, int64_t material_points,
                      int64_t n_dofs);
  /// \brief Install the factorized matrix (constructor of the continuum).
  void set_system(std::unique_ptr<fem::ConstrainedSystem> system) { system_ = std::move(system); }
  /// \brief Throws unless ids has one data point in [0, data_point_count()) per material point.
  void check_assignment(const std::vector<int64_t>& ids) const;
  /// \brief Prefix of the error messages.
  const std::string& name() const { return name_; }

  /// \brief Number of data points.
  virtual int64_t data_point_count() const = 0;
  /// \brief The assignment was set by set_initial_assignment() or set_random_assignment().
  virtual void assignment_set() {}
  /// \brief Before the solves of an iteration: re-assemble and factorize the matrix when
  ///        the per-point metrics changed, filling rec's factorization fields (none by default).
  virtual void update_metric(IterationRecord& rec) { (void)rec; }
  /// \brief Add the data-point terms: rhs_u += sum_e w_e B_e^T M_e (kinematic part of z_e*),
  ///        rhs_eta -= sum_e w_e B_e^T (kinetic part of z_e*) (rhs_u is zero, rhs_eta the
  ///        loads on entry).
  virtual void add_data_terms(Eigen::VectorXd& rhs_u, Eigen::VectorXd& rhs_eta) const = 0;
  /// \brief Local states from the nodal unknowns u and multipliers eta: kinematic part
  ///        B_e u, kinetic part (kinetic part of z_e*) + M_e B_e eta.
  virtual void update_local_states(const Eigen::VectorXd& u, const Eigen::VectorXd& eta) = 0;
  /// \brief Assign the closest data points to the local states (sets rec.search_ms);
  ///        returns the number of changed assignments.
  virtual int64_t assign_data_points(IterationRecord& rec) = 0;
  /// \brief Squared global distance d2 = sum_e w_e |z_e - z_e*|^2 and squared norm
  ///        z2 = sum_e w_e |z_e|^2 of the local states.
  virtual void global_distances(double& d2, double& z2) const = 0;
  /// \brief Assign from scratch (assignment() is all -1) the data points closest to the
  ///        states of the linear solution u with the metric as stiffness.
  virtual void assign_elastic_predictor(const Eigen::VectorXd& u) = 0;

  std::unique_ptr<fem::ConstrainedSystem> system_;
  Eigen::VectorXd u_, eta_;
  std::vector<int64_t> assignment_;
  std::vector<IterationRecord> records_;

 private:
  std::string name_;
  SolverOptions options_;
  double initial_ms_ = 0;
};

}  // namespace dd
}  // namespace grainlab
