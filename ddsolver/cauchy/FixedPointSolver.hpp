/// \file FixedPointSolver.hpp
/// \brief The Cauchy continuum of the data-driven fixed-point iteration (thesis
///        Algorithm 1, core/FixedPointIteration.hpp): local states (eps, sigma) in Mandel
///        notation, the metric C for every material point (the matrix
///        sum_e w_e B_e^T C B_e factorized once), the DataAssigner's closest-point
///        projection and the history committed after every load step. With the
///        parameter-free metric (DataAssigner::set_parameter_free) every material point has
///        its own isotropic C_e = 3K_e P_vol + 2G_e P_dev, returned by the assigner, and the
///        matrix is factorized again only when some point's metric changed since the last
///        factorization (as the micropolar solver does).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ddsolver/cauchy/DataAssigner.hpp"
#include "ddsolver/core/FixedPointIteration.hpp"
#include "ddsolver/core/LoadStepping.hpp"
#include "host/fem/BoundaryConditions.hpp"
#include "host/fem/MaterialPoints.hpp"
#include "host/fem/Mesh.hpp"

namespace grainlab {
namespace dd {

/// \brief Called after every batched assignment with the local states that were
///        queried, the history states, the new assignment and its squared search
///        distances (for diagnostics such as comparing against an exact search; not timed).
using AssignmentObserver = std::function<void(
    const std::vector<Vec6>& eps, const std::vector<Vec6>& sig, const std::vector<HistoryState>& history,
    const std::vector<int64_t>& assignment, const std::vector<double>& sq_distance)>;

/// \brief Fixed-point solver over one mesh and one data set (Cauchy continuum).
class FixedPointSolver final : public FixedPointIteration {
 public:
  /// \brief Assemble and factorize sum_e w_e B_e^T C B_e (C = metric.C()) with the
  ///        given constrained dofs, once. The assigner (data, index, history) must
  ///        outlive the solver. A parameter-free assigner must have `metric` as its
  ///        reference, the metric of every point before its first assignment.
  FixedPointSolver(const fem::MaterialPoints& mp, int64_t n_dofs, std::vector<int64_t> fixed_dofs,
                   const Metric& metric, DataAssigner& assigner, const SolverOptions& options);

  /// \brief Install an observer of every assignment (empty function: none).
  void set_assignment_observer(AssignmentObserver observer) { observer_ = std::move(observer); }

  /// \brief Make the current assignment the converged history of every material point
  ///        (restricts the next step's data sets); accumulates Eq. 4.15 dissipation.
  void commit_step() override;

  /// \brief Nodal displacements (= dofs()).
  const Eigen::VectorXd& displacement() const { return dofs(); }
  /// \brief Local strains eps_e = B_e u (Mandel), one per material point.
  const std::vector<Vec6>& strain() const { return eps_; }
  /// \brief Local stresses sigma_e = sigma*_e + C B_e eta (Mandel) [Pa].
  const std::vector<Vec6>& stress() const { return sig_; }
  /// \brief Local distance |z_e - y_e|_e (Eq. 4.5; parameter-free: under the point's metric
  ///        of the last assignment) of each material point [sqrt(Pa)].
  std::vector<double> local_distance() const;
  /// \brief Parameter-free metric: (K, G) of each material point from the last assignment
  ///        (empty with the fixed metric).
  const std::vector<CauchyModuli>& point_metric() const { return moduli_; }
  /// \brief Factorizations so far (the constructor's included).
  int factorization_count() const { return factorizations_; }
  /// \brief Converged history state of every material point (at the last commit_step()).
  const std::vector<HistoryState>& history() const { return history_; }
  /// \brief Internal nodal forces sum_e w_e B_e^T sigma_e (reactions at constrained dofs).
  Eigen::VectorXd internal_forces() const;
  /// \brief The closest-point projection (data, index, history).
  const DataAssigner& assigner() const { return assigner_; }

 private:
  int64_t data_point_count() const override { return assigner_.data().n; }
  void assignment_set() override;
  void update_metric(IterationRecord& rec) override;
  /// C_e v and C_e^-1 v with the factorized metric of point e.
  Vec6 apply_metric(int64_t e, const Vec6& v) const;
  void add_data_terms(Eigen::VectorXd& rhs_u, Eigen::VectorXd& rhs_eta) const override;
  void update_local_states(const Eigen::VectorXd& u, const Eigen::VectorXd& eta) override;
  int64_t assign_data_points(IterationRecord& rec) override;
  void global_distances(double& d2, double& z2) const override;
  void assign_elastic_predictor(const Eigen::VectorXd& u) override;

  const fem::MaterialPoints& mp_;
  Metric metric_;
  DataAssigner& assigner_;
  std::vector<Vec6> eps_, sig_;
  std::vector<double> sqd_;
  std::vector<HistoryState> history_;
  AssignmentObserver observer_;
  bool point_metric_ = false;           ///< parameter-free: one metric per material point
  CauchyModuli reference_;              ///< its metric before the first assignment
  std::vector<CauchyModuli> moduli_;    ///< metric of the last assignment, per point
  std::vector<CauchyModuli> factored_;  ///< metric of the current factorization, per point
  int factorizations_ = 1;
};

/// \brief Called after every step (solved and committed).
using StepCallback = std::function<void(const StepResult&, const FixedPointSolver&)>;

/// \brief Run `steps` load steps (run_load_steps of core/LoadStepping.hpp) with the nodal
///        forces of the Neumann conditions and the prescribed displacements of the
///        Dirichlet conditions of step k. With stop_on_failure, the run ends after the first
///        step that does not converge (its result is the last one, marked not converged).
RunResult run_load_steps(FixedPointSolver& solver, const fem::Mesh& mesh,
                         const std::vector<fem::DirichletCondition>& dirichlet,
                         const std::vector<fem::NeumannCondition>& neumann, int steps,
                         const StepCallback& callback = {}, bool stop_on_failure = true);

}  // namespace dd
}  // namespace grainlab
