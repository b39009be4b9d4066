/// \file LoadStepping.hpp
/// \brief Load stepping of the fixed-point iteration, for both continua: per step the
///        loads and prescribed nodal unknowns of the step, the solve, then the commit (the
///        converged states restrict the next step's data sets, Eqs. 4.16-4.17).
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <vector>

#include "ddsolver/core/FixedPointIteration.hpp"
#include "host/fem/BoundaryConditions.hpp"
#include "host/fem/Mesh.hpp"

namespace grainlab {
namespace dd {

/// \brief Outcome of a load-stepping run.
struct RunResult {
  std::vector<StepResult> steps;
  bool converged = true;  ///< every step converged
};

/// \brief A full dof vector of load step k (nodal loads or prescribed nodal unknowns).
using StepVector = std::function<Eigen::VectorXd(int k)>;

/// \brief For k = 0 .. steps-1: solve step k with loads(k) and prescribed(k), commit it,
///        append the result and pass it to after (when given). With stop_on_failure the run
///        ends after the first step that did not converge (its result is the last one).
///        Throws for steps < 1.
RunResult run_load_steps(FixedPointIteration& solver, int steps, const StepVector& loads,
                         const StepVector& prescribed, const std::function<void(const StepResult&)>& after,
                         bool stop_on_failure = true);

/// \brief Dofs constrained by the Dirichlet conditions (for the solver's constructor).
std::vector<int64_t> dirichlet_dofs(const fem::Mesh& mesh, const std::vector<fem::DirichletCondition>& bcs);

}  // namespace dd
}  // namespace grainlab
