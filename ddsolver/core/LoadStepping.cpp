#include "ddsolver/core/LoadStepping.hpp"

#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {

std::vector<int64_t> dirichlet_dofs(const fem::Mesh& mesh, const std::vector<fem::DirichletCondition>& bcs) {
  return fem::constrained_dofs(mesh, bcs);
}

RunResult run_load_steps(FixedPointSolver& solver, const fem::Mesh& mesh,
                         const std::vector<fem::DirichletCondition>& dirichlet,
                         const std::vector<fem::NeumannCondition>& neumann, int steps,
                         const StepCallback& callback, bool stop_on_failure) {
  RunResult run;
  run.converged = run_steps(
      steps, stop_on_failure, run.steps,
      [&](int k) {
        StepResult r = solver.solve_step(k, fem::neumann_forces(mesh, neumann, k),
                                         fem::prescribed_displacements(mesh, dirichlet, k));
        solver.commit_step();
        return r;
      },
      [&](const StepResult& r) {
        if (callback) callback(r, solver);
      });
  return run;
}

}  // namespace dd
}  // namespace grainlab
