#include "ddsolver/LoadStepping.hpp"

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
  require(steps >= 1, "load stepping: need at least one load step, got ", steps);
  RunResult run;
  for (int k = 0; k < steps; ++k) {
    const Eigen::VectorXd f = fem::neumann_forces(mesh, neumann, k);
    const Eigen::VectorXd u = fem::prescribed_displacements(mesh, dirichlet, k);
    StepResult r = solver.solve_step(k, f, u);
    solver.commit_step();
    run.steps.push_back(r);
    if (callback) callback(r, solver);
    if (!r.converged) {
      run.converged = false;
      if (stop_on_failure) break;
    }
  }
  return run;
}

}  // namespace dd
}  // namespace grainlab
