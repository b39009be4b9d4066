#include "host/fem/MicropolarLoads.hpp"

#include "host/common/Error.hpp"
#include "host/fem/MicropolarPoints.hpp"

namespace grainlab {
namespace fem {

Eigen::VectorXd micropolar_loads(const Mesh& mesh, const std::vector<NeumannCondition>& forces,
                                 const std::vector<NeumannCondition>& couples, int step) {
  const int d = mesh.dim;
  const int nd = micropolar_dofs_per_node(d);
  const int64_t nn = mesh.node_count();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nn * nd);
  const Eigen::VectorXd f = neumann_forces(mesh, forces, step);
  for (int64_t n = 0; n < nn; ++n)
    for (int c = 0; c < d; ++c) q[n * nd + c] = f[n * d + c];
  // Couple tractions are integrated like tractions; in 2D only m3 acts (on theta3), so
  // it is carried through the x slot of a copy and read back from there.
  std::vector<NeumannCondition> m = couples;
  if (d == 2)
    for (NeumannCondition& c : m) c.traction = {c.traction[2], 0.0, 0.0};
  const Eigen::VectorXd mf = neumann_forces(mesh, m, step);
  for (int64_t n = 0; n < nn; ++n) {
    if (d == 2)
      q[n * nd + 2] = mf[n * d];
    else
      for (int c = 0; c < 3; ++c) q[n * nd + 3 + c] = mf[n * d + c];
  }
  return q;
}

}  // namespace fem
}  // namespace grainlab
