/// \file MicropolarSolver.hpp
/// \brief The micropolar data-driven fixed-point solver of thesis Algorithm 5: per
///        iteration the (u, theta) solve (Eqs. 6.14-6.15) and the (eta, zeta) solve
///        (Eqs. 6.20, 6.22) with the matrix sum_e w_e B_e^T diag(C^e*, D^e*) B_e of the
///        per-material-point metric tensors returned by the assigner, the local states
///        (Eqs. 6.5-6.6, 6.16-6.17), the assignment (step iv) and the global distance;
///        converged when no assignment changes (or the relative distance falls below a
///        tolerance), with an iteration cap. The matrix is factorized again only when
///        some material point's metric changed since the last factorization, and that
///        factorization serves both solves.
///
/// The metric of coefficients m is always micropolar_block(m, d) with the plain Eq. 6.10
/// restricted to the state's components (no plane-stress reduction: lambda is a free
/// metric coefficient, so both plane conditions span the same family). An assigner must
/// measure its distances with these matrices.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ddsolver/cauchy/FixedPointSolver.hpp"
#include "ddsolver/micropolar/MicropolarHistory.hpp"
#include "ddsolver/micropolar/MicropolarState.hpp"
#include "host/fem/BoundaryConditions.hpp"
#include "host/fem/ConstrainedSystem.hpp"
#include "host/fem/MicropolarPoints.hpp"

namespace grainlab {
namespace dd {

/// \brief Iteration control of the micropolar solver.
struct MicropolarSolverOptions {
  /// Random (Algorithm 5, step i) or Given (set_initial_assignment() before the first
  /// step); ElasticPredictor: closest data points to the linear solution with
  /// `initial_metric` as stiffness.
  InitialAssignment initial = InitialAssignment::Random;
  int max_iterations = 1000;  ///< cap per load step
  /// Relative global distance d / |z| below which a step counts as converged even if
  /// some assignments still change (0: only "no assignment changes" converges).
  double distance_tolerance = 0;
  uint64_t seed = 1;  ///< random initial assignment
  /// Metric of every material point before its first assignment (step i); validated.
  MicropolarModuli initial_metric{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
};

/// \brief One fixed-point iteration: the Cauchy solver's record (step, iteration, changed
///        assignments, global distance (sum_e w_e |z^e - z^e*|^2)^1/2 with the assigner's
///        distances [sqrt(J)], relative distance against (sum_e w_e |z^e|^2)^1/2 under the
///        factorized metrics, solve_ms = the two back-substitutions and the local states,
///        search_ms = MicropolarAssigner::assign) plus the factorization counters.
struct MicropolarIterationRecord : IterationRecord {
  int64_t metric_changed = 0;   ///< material points whose metric differs from the factorized one
  int factorizations = 0;       ///< 0 or 1: matrix re-assembled and factorized before this iteration's solves
  double factorization_ms = 0;  ///< its wall time (assembly + factorization)
};

/// \brief Outcome of one load step: the Cauchy solver's (converged, reason "assignment
///        unchanged", "distance below tolerance" or "not converged: iteration cap N ...",
///        iterations, distances, summed solve_ms and search_ms) plus the factorizations.
struct MicropolarStepResult : StepResult {
  int factorizations = 0;  ///< summed over the iterations
  double factorization_ms = 0;
};

/// \brief Fixed-point solver of Algorithm 5 over one mesh and one data set.
class MicropolarSolver {
 public:
  /// \brief Validate the options and the assigner's layout against the mesh (a data set
  ///        whose states lack the couple-stress columns is refused) and factorize the
  ///        matrix of options.initial_metric. mp and assigner must outlive the solver.
  MicropolarSolver(const fem::MaterialPoints& mp, std::vector<int64_t> fixed_dofs,
                   MicropolarAssigner& assigner, const MicropolarSolverOptions& options);
  ~MicropolarSolver();
  MicropolarSolver(const MicropolarSolver&) = delete;
  MicropolarSolver& operator=(const MicropolarSolver&) = delete;

  /// \brief Start from the given data point of every material point (ids in [0, |D|)),
  ///        with metric `metric` (one per point, or empty: options.initial_metric).
  void set_initial_assignment(const std::vector<int64_t>& ids,
                              const std::vector<MicropolarModuli>& metric = {});
  /// \brief Start from data points drawn uniformly at random (seeded), metric options.initial_metric.
  void set_random_assignment(uint64_t seed);

  /// \brief Solve one load step: nodal forces and moments `loads`, prescribed (u, theta)
  ///        `prescribed` (full dof vectors; values at free dofs ignored). The initial
  ///        assignment is the previous step's converged one.
  MicropolarStepResult solve_step(int step, const Eigen::VectorXd& loads, const Eigen::VectorXd& prescribed);
  /// \brief Make the current local states the converged ones of the step; with a history
  ///        installed, commit the assigned data points to it (Eq. 6.31 increments).
  void commit_step();
  /// \brief Install an energy history (section 6.4) committed by commit_step(); the
  ///        assigner must restrict its candidates with history->admissible(), as
  ///        FixedMetricAssigner and ParameterFreeAssigner constructed with the same history
  ///        do (nullptr: none).
  ///        The history must outlive the solver and have material_point_count() points.
  void set_history(MicropolarEnergyHistory* history);
  const MicropolarEnergyHistory* history() const { return history_; }

  /// \brief Layout of the local states.
  MicropolarLayout layout() const { return layout_; }
  int64_t material_point_count() const { return mp_.count(); }
  /// \brief Nodal (u, theta), MicropolarPoints dof ordering.
  const Eigen::VectorXd& dofs() const { return q_; }
  /// \brief Nodal Lagrange multipliers (eta, zeta).
  const Eigen::VectorXd& multipliers() const { return lambda_; }
  /// \brief Nodal displacements, dim values per node.
  std::vector<double> displacement_field() const;
  /// \brief Nodal microrotations: theta3 per node (2D) or theta (3 per node, 3D).
  std::vector<double> rotation_field() const;
  /// \brief Local states (eps, kappa, sigma, mu), layout().state() values per material point.
  const std::vector<double>& states() const { return states_; }
  /// \brief Local states at the last commit_step() (zeros before the first).
  const std::vector<double>& committed_states() const { return committed_; }
  /// \brief Assigned data row of each material point.
  const std::vector<int64_t>& assignment() const { return assignment_; }
  /// \brief Metric coefficients of each material point returned by the last assignment.
  const std::vector<MicropolarModuli>& metric() const { return metric_; }
  /// \brief Squared local distance |z^e - z^e*| of each point from the last assignment [Pa].
  const std::vector<double>& local_distance() const { return distance_; }
  /// \brief Internal nodal forces and moments sum_e w_e B_e^T (sigma, mu)_e.
  Eigen::VectorXd internal_forces() const;
  const std::vector<MicropolarIterationRecord>& iterations() const { return records_; }
  /// \brief Factorizations so far (the constructor's included) and their summed time [ms].
  int factorization_count() const { return factorizations_; }
  double factorization_ms() const { return factorization_ms_; }
  const MicropolarAssigner& assigner() const { return assigner_; }

 private:
  void set_elastic_predictor_assignment(const Eigen::VectorXd& loads, const Eigen::VectorXd& prescribed);
  int64_t refactorize_if_metric_changed(MicropolarIterationRecord& rec);
  void load_data_points(const std::vector<int64_t>& previous);
  const fem::MaterialPoints& mp_;
  MicropolarAssigner& assigner_;
  MicropolarSolverOptions opt_;
  MicropolarLayout layout_;
  MicropolarDimension dim_;
  std::vector<int64_t> fixed_;
  std::unique_ptr<fem::ConstrainedSystem> system_;
  std::vector<Eigen::MatrixXd> block_;      ///< diag(C, D) of the factorized metric, per point
  std::vector<Eigen::MatrixXd> block_inv_;  ///< its inverse (for |z|)
  std::vector<MicropolarModuli> factored_;  ///< metric of the current factorization, per point
  std::vector<MicropolarModuli> metric_;    ///< metric of the last assignment, per point
  Eigen::VectorXd q_, lambda_;
  std::vector<double> states_, distance_;
  std::vector<double> star_;  ///< assigned data points z^e*, layout().state() values per point
  std::vector<int64_t> assignment_;
  std::vector<double> committed_;
  std::vector<MicropolarIterationRecord> records_;
  int factorizations_ = 0;
  double factorization_ms_ = 0;
  MicropolarEnergyHistory* history_ = nullptr;
};

/// \brief Outcome of a micropolar load-stepping run.
struct MicropolarRunResult {
  std::vector<MicropolarStepResult> steps;
  bool converged = true;  ///< every step converged
};

/// \brief Called after every step (solved and committed).
using MicropolarStepCallback = std::function<void(const MicropolarStepResult&, const MicropolarSolver&)>;

/// \brief Run `steps` load steps as in the Cauchy solver (run_load_steps): per step the
///        forces of `forces`, the moments of `couples` (micropolar_loads), the prescribed
///        (u, theta) of `dirichlet` (components 0..dofs_per_node-1), solve, commit.
MicropolarRunResult run_micropolar_load_steps(MicropolarSolver& solver, const fem::Mesh& mesh,
                                              const std::vector<fem::DirichletCondition>& dirichlet,
                                              const std::vector<fem::NeumannCondition>& forces,
                                              const std::vector<fem::NeumannCondition>& couples, int steps,
                                              const MicropolarStepCallback& callback = {},
                                              bool stop_on_failure = true);

}  // namespace dd
}  // namespace grainlab
