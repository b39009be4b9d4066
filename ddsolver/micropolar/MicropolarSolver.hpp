/// \file MicropolarSolver.hpp
/// \brief The micropolar continuum of the data-driven fixed-point iteration (thesis
///        Algorithm 5, core/FixedPointIteration.hpp): local states (eps, kappa, sigma, mu)
///        in the layout of MicropolarState.hpp, per-material-point metric tensors
///        diag(C^e*, D^e*) returned by the MicropolarAssigner (the matrix
///        sum_e w_e B_e^T diag(C^e*, D^e*) B_e is factorized again only when some material
///        point's metric changed since the last factorization, and that factorization
///        serves both solves) and the energy history committed after every load step.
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

#include "ddsolver/core/FixedPointIteration.hpp"
#include "ddsolver/core/LoadStepping.hpp"
#include "ddsolver/micropolar/MicropolarHistory.hpp"
#include "ddsolver/micropolar/MicropolarState.hpp"
#include "host/fem/BoundaryConditions.hpp"
#include "host/fem/ConstrainedSystem.hpp"
#include "host/fem/MicropolarPoints.hpp"

namespace grainlab {
namespace dd {

/// \brief Iteration control of the micropolar solver: SolverOptions (initial Random,
///        ElasticPredictor with `initial_metric` as stiffness, or Given) and the metric of
///        every material point before its first assignment.
struct MicropolarSolverOptions : SolverOptions {
  /// Metric of every material point before its first assignment (step i); validated.
  MicropolarModuli initial_metric{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
};

/// \brief Fixed-point solver of Algorithm 5 over one mesh and one data set.
///        iterations() records the factorizations (IterationRecord::metric_changed,
///        factorizations, factorization_ms); the global distance uses the assigner's local
///        distances and the relative distance |z| under the factorized metrics.
class MicropolarSolver final : public FixedPointIteration {
 public:
  /// \brief Validate the options and the assigner's layout against the mesh (a data set
  ///        whose states lack the couple-stress columns is refused) and factorize the
  ///        matrix of options.initial_metric. mp and assigner must outlive the solver.
  MicropolarSolver(const fem::MaterialPoints& mp, std::vector<int64_t> fixed_dofs,
                   MicropolarAssigner& assigner, const MicropolarSolverOptions& options);

  /// \brief Start from the given data point of every material point (ids in [0, |D|)),
  ///        with metric `metric` (one per point, or empty: options.initial_metric).
  void set_initial_assignment(const std::vector<int64_t>& ids,
                              const std::vector<MicropolarModuli>& metric = {});

  /// \brief With a history installed, commit the assigned data points to it (energy:
  ///        Eq. 6.31 increments; internal variables: their q); without one the step leaves
  ///        nothing to commit.
  void commit_step() override;
  /// \brief Install an energy history (section 6.4) committed by commit_step(); the
  ///        assigner must restrict its candidates with history->admissible(), as
  ///        FixedMetricAssigner and ParameterFreeAssigner constructed with the same history
  ///        do (nullptr: none).
  ///        The history must outlive the solver and have material_point_count() points.
  void set_history(MicropolarEnergyHistory* history);
  /// \brief The installed energy history (nullptr: none).
  const MicropolarEnergyHistory* history() const { return history_; }
  /// \brief Install an internal-variable history committed by commit_step() (the
  ///        converged q of every material point: those of its assigned data point); the
  ///        assigner must append them to its search, as FixedMetricAssigner and
  ///        ParameterFreeAssigner constructed with the same object do (nullptr: none). It
  ///        must outlive the solver and have material_point_count() points.
  void set_internal_variables(MicropolarInternalVariables* internal);

  /// \brief Layout of the local states.
  MicropolarLayout layout() const { return layout_; }
  /// \brief Nodal displacements, dim values per node.
  std::vector<double> displacement_field() const;
  /// \brief Nodal microrotations: theta3 per node (2D) or theta (3 per node, 3D).
  std::vector<double> rotation_field() const;
  /// \brief Local states (eps, kappa, sigma, mu), layout().state() values per material point.
  const std::vector<double>& states() const { return states_; }
  /// \brief Metric coefficients of each material point returned by the last assignment.
  const std::vector<MicropolarModuli>& metric() const { return metric_; }
  /// \brief Squared local distance |z^e - z^e*| of each point from the last assignment [Pa].
  const std::vector<double>& local_distance() const { return distance_; }
  /// \brief Internal nodal forces and moments sum_e w_e B_e^T (sigma, mu)_e.
  Eigen::VectorXd internal_forces() const;
  /// \brief Factorizations so far (the constructor's included) and their summed time [ms].
  int factorization_count() const { return factorizations_; }
  double factorization_ms() const { return factorization_ms_; }
  /// \brief The closest-point projection.
  const MicropolarAssigner& assigner() const { return assigner_; }

 private:
  int64_t data_point_count() const override { return assigner_.size(); }
  void assignment_set() override;
  void update_metric(IterationRecord& rec) override;
  void add_data_terms(Eigen::VectorXd& rhs_u, Eigen::VectorXd& rhs_eta) const override;
  void update_local_states(const Eigen::VectorXd& u, const Eigen::VectorXd& eta) override;
  int64_t assign_data_points(IterationRecord& rec) override;
  void global_distances(double& d2, double& z2) const override;
  void assign_elastic_predictor(const Eigen::VectorXd& u) override;
  void load_data_points(const std::vector<int64_t>& previous);

  const fem::MaterialPoints& mp_;
  MicropolarAssigner& assigner_;
  MicropolarModuli initial_metric_;
  MicropolarLayout layout_;
  MicropolarDimension dim_;
  std::vector<Eigen::MatrixXd> block_;      ///< diag(C, D) of the factorized metric, per point
  std::vector<Eigen::MatrixXd> block_inv_;  ///< its inverse (for |z|)
  std::vector<MicropolarModuli> factored_;  ///< metric of the current factorization, per point
  std::vector<MicropolarModuli> metric_;    ///< metric of the last assignment, per point
  std::vector<double> states_, distance_;
  std::vector<double> star_;       ///< assigned data points z^e*, layout().state() values per point
  std::vector<int64_t> previous_;  ///< assignment before the last search
  int factorizations_ = 0;
  double factorization_ms_ = 0;
  MicropolarEnergyHistory* history_ = nullptr;
  MicropolarInternalVariables* internal_ = nullptr;
};

/// \brief Called after every step (solved and committed).
using MicropolarStepCallback = std::function<void(const StepResult&, const MicropolarSolver&)>;

/// \brief Run `steps` load steps (run_load_steps of core/LoadStepping.hpp): per step the
///        forces of `forces`, the moments of `couples` (micropolar_loads), the prescribed
///        (u, theta) of `dirichlet` (components 0..dofs_per_node-1), solve, commit.
RunResult run_load_steps(MicropolarSolver& solver, const fem::Mesh& mesh,
                         const std::vector<fem::DirichletCondition>& dirichlet,
                         const std::vector<fem::NeumannCondition>& forces,
                         const std::vector<fem::NeumannCondition>& couples, int steps,
                         const MicropolarStepCallback& callback = {}, bool stop_on_failure = true);

}  // namespace dd
}  // namespace grainlab
