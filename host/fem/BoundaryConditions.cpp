#include "host/fem/BoundaryConditions.hpp"

#include <algorithm>
#include <cmath>

#include "host/common/Error.hpp"
#include "host/fem/Element.hpp"

namespace grainlab {
namespace fem {

double DirichletCondition::value(int step) const {
  require(!values.empty(), "Dirichlet condition on '", boundary, "' has no values");
  if (values.size() == 1) return values[0];
  require(step >= 0 && step < static_cast<int>(values.size()), "Dirichlet condition on '", boundary,
          "' component ", component, ": history has ", values.size(), " values, load step ", step,
          " requested");
  return values[static_cast<size_t>(step)];
}

double NeumannCondition::factor(int step) const {
  require(!factors.empty(), "Neumann condition on '", boundary, "' has no load factors");
  if (factors.size() == 1) return factors[0];
  require(step >= 0 && step < static_cast<int>(factors.size()), "Neumann condition on '", boundary,
          "': history has ", factors.size(), " factors, load step ", step, " requested");
  return factors[static_cast<size_t>(step)];
}

Eigen::VectorXd neumann_forces(const Mesh& mesh, const std::vector<NeumannCondition>& loads, int step) {
  const int d = mesh.dim;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(mesh.node_count() * d);
  for (const NeumannCondition& c : loads) {
    auto it = mesh.boundaries.find(c.boundary);
    require(it != mesh.boundaries.end(), "Neumann condition: mesh has no boundary group '", c.boundary,
            "' (groups: ", mesh.boundary_names(), ")");
    const double s = c.factor(step);
    for (const auto& facet : it->second.facets) {
      const int nn = static_cast<int>(facet.size());
      require(nn <= d + (d == 3 ? 1 : 0), "Neumann condition on '", c.boundary, "': facet with ", nn,
              " nodes in a ", d, "D mesh");
      double N[4], dN[8];
      for (const GaussPoint& g : facet_gauss_rule(nn)) {
        facet_shape_functions(nn, g.xi, N, dN);
        double measure = 1.0;  // point facet: concentrated force
        if (nn == 2) {
          double t[3] = {0, 0, 0};
          for (int a = 0; a < 2; ++a)
            for (int k = 0; k < d; ++k) t[k] += dN[a] * mesh.x(facet[static_cast<size_t>(a)], k);
          measure = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
        } else if (nn >= 3) {
          double t1[3] = {0, 0, 0}, t2[3] = {0, 0, 0};
          for (int a = 0; a < nn; ++a)
            for (int k = 0; k < 3; ++k) {
              t1[k] += dN[2 * a] * mesh.x(facet[static_cast<size_t>(a)], k);
              t2[k] += dN[2 * a + 1] * mesh.x(facet[static_cast<size_t>(a)], k);
            }
          const double cx = t1[1] * t2[2] - t1[2] * t2[1], cy = t1[2] * t2[0] - t1[0] * t2[2],
                       cz = t1[0] * t2[1] - t1[1] * t2[0];
          measure = std::sqrt(cx * cx + cy * cy + cz * cz);
        }
        for (int a = 0; a < nn; ++a)
          for (int k = 0; k < d; ++k)
            f[facet[static_cast<size_t>(a)] * d + k] +=
                g.weight * measure * N[a] * s * c.traction[static_cast<size_t>(k)];
      }
    }
  }
  return f;
}

std::vector<int64_t> constrained_dofs(const Mesh& mesh, const std::vector<DirichletCondition>& bcs,
                                      int dofs_per_node) {
  const int nd = dofs_per_node > 0 ? dofs_per_node : mesh.dim;
  std::vector<int64_t> dofs;
  for (const DirichletCondition& c : bcs) {
    if (nd == mesh.dim)
      require(c.component >= 0 && c.component < mesh.dim, "Dirichlet condition on '", c.boundary,
              "': component ", c.component, " outside the ", mesh.dim, "D mesh (0 = x, 1 = y, 2 = z)");
    else
      require(c.component >= 0 && c.component < nd, "Dirichlet condition on '", c.boundary, "': component ",
              c.component, " outside [0, ", nd, ") (", nd, " dofs per node: displacements, then rotations)");
    for (int64_t n : mesh.boundary_nodes(c.boundary)) dofs.push_back(n * nd + c.component);
  }
  std::sort(dofs.begin(), dofs.end());
  dofs.erase(std::unique(dofs.begin(), dofs.end()), dofs.end());
  return dofs;
}

Eigen::VectorXd prescribed_displacements(const Mesh& mesh, const std::vector<DirichletCondition>& bcs,
                                         int step, int dofs_per_node) {
  const int nd = dofs_per_node > 0 ? dofs_per_node : mesh.dim;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(mesh.node_count() * nd);
  for (const DirichletCondition& c : bcs) {
    const double v = c.value(step);
    require(std::isfinite(v), "Dirichlet condition on '", c.boundary, "': non-finite value at step ", step);
    require(c.component >= 0 && c.component < nd, "Dirichlet condition on '", c.boundary, "': component ",
            c.component, " outside [0, ", nd, ")");
    for (int64_t n : mesh.boundary_nodes(c.boundary)) u[n * nd + c.component] = v;
  }
  return u;
}

}  // namespace fem
}  // namespace grainlab
