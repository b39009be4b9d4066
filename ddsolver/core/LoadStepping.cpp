#include "ddsolver/core/LoadStepping.hpp"

#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {

std::vector<int64_t> dirichlet_dofs(const fem::Mesh& mesh, const std::vector<fem::DirichletCondition>& bcs) {
  return fem::constrained_dofs(mesh, bcs);
}

RunResult run_load_steps(FixedPointIteration& solver, int steps, const StepVector& loads,
                         const StepVector& prescribed, const std::function<void(const StepResult&)>& after,
                         bool stop_on_failure) {
  require(steps >= 1, "load stepping: need at least one load step, got ", steps);
  RunResult run;
  for (int k = 0; k < steps; ++k) {
    StepResult r = solver.solve_step(k, loads(k), prescribed(k));
    solver.commit_step();
    run.steps.push_back(r);
    if (after) after(r);
    if (!r.converged) {
      run.converged = false;
      if (stop_on_failure) break;
    }
  }
  return run;
}

}  // namespace dd
}  // namespace grainlab
