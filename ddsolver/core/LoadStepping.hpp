/// \file LoadStepping.hpp
/// \brief Load stepping of the fixed-point solver: per step the Neumann forces and
///        prescribed displacements of the histories, the solve, then the history
///        commit (the converged states restrict the next step's data sets, Eqs. 4.16-4.17).
#pragma once

#include <functional>
#include <vector>

#include "ddsolver/cauchy/FixedPointSolver.hpp"
#include "host/common/Error.hpp"
#include "host/fem/BoundaryConditions.hpp"
#include "host/fem/Mesh.hpp"

namespace grainlab {
namespace dd {

/// \brief Outcome of a load-stepping run.
struct RunResult {
  std::vector<StepResult> steps;
  bool converged = true;  ///< every step converged
};

/// \brief Called after every step (solved and committed).
using StepCallback = std::function<void(const StepResult&, const FixedPointSolver&)>;

/// \brief The load-stepping loop shared by the Cauchy and micropolar solvers: for
///        k = 0 .. steps-1, r = solve_and_commit(k) (a StepResult or a derived type) is
///        appended to `results` and passed to after(r); with stop_on_failure the loop ends
///        after the first step that did not converge. Returns whether every step converged.
template <class Result, class SolveAndCommit, class After>
bool run_steps(int steps, bool stop_on_failure, std::vector<Result>& results,
               const SolveAndCommit& solve_and_commit, const After& after) {
  require(steps >= 1, "load stepping: need at least one load step, got ", steps);
  bool all = true;
  for (int k = 0; k < steps; ++k) {
    Result r = solve_and_commit(k);
    results.push_back(r);
    after(r);
    if (!r.converged) {
      all = false;
      if (stop_on_failure) break;
    }
  }
  return all;
}

/// \brief Dofs constrained by the Dirichlet conditions (for the solver's constructor).
std::vector<int64_t> dirichlet_dofs(const fem::Mesh& mesh, const std::vector<fem::DirichletCondition>& bcs);

/// \brief Run `steps` load steps. With stop_on_failure, the run ends after the first step
///        that does not converge (its result is the last one, marked not converged).
RunResult run_load_steps(FixedPointSolver& solver, const fem::Mesh& mesh,
                         const std::vector<fem::DirichletCondition>& dirichlet,
                         const std::vector<fem::NeumannCondition>& neumann, int steps,
                         const StepCallback& callback = {}, bool stop_on_failure = true);

}  // namespace dd
}  // namespace grainlab
