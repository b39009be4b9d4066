#include "host/fem/MaterialPoints.hpp"

#include <cmath>

#include "host/common/Error.hpp"
#include "host/fem/Element.hpp"

namespace grainlab {
namespace fem {

double MaterialPoints::volume() const {
  double v = 0;
  for (double w : weight) v += w;
  return v;
}

Mandel6 MaterialPoints::strain(int64_t e, const Eigen::VectorXd& u) const {
  const int64_t o = dof_offset[static_cast<size_t>(e)];
  const int64_t n = dof_offset[static_cast<size_t>(e) + 1] - o;
  const double* b = &B[static_cast<size_t>(6 * o)];
  Mandel6 s = Mandel6::Zero();
  for (int64_t k = 0; k < n; ++k) {
    const double uk = u[dofs[static_cast<size_t>(o + k)]];
    for (int r = 0; r < 6; ++r) s[r] += b[r * n + k] * uk;
  }
  return s;
}

void MaterialPoints::add_transpose(int64_t e, const Mandel6& s, double scale, Eigen::VectorXd& f) const {
  const int64_t o = dof_offset[static_cast<size_t>(e)];
  const int64_t n = dof_offset[static_cast<size_t>(e) + 1] - o;
  const double* b = &B[static_cast<size_t>(6 * o)];
  for (int64_t k = 0; k < n; ++k) {
    double v = 0;
    for (int r = 0; r < 6; ++r) v += b[r * n + k] * s[r];
    f[dofs[static_cast<size_t>(o + k)]] += scale * v;
  }
}

void MaterialPoints::kinematics(int64_t e, const Eigen::VectorXd& q, double* out) const {
  const int64_t o = dof_offset[static_cast<size_t>(e)];
  const int64_t n = dof_offset[static_cast<size_t>(e) + 1] - o;
  const int R = rows();
  const double* b = &B[static_cast<size_t>(R * o)];
  for (int r = 0; r < R; ++r) out[r] = 0;
  for (int64_t k = 0; k < n; ++k) {
    const double qk = q[dofs[static_cast<size_t>(o + k)]];
    if (qk == 0.0) continue;
    for (int r = 0; r < R; ++r) out[r] += b[r * n + k] * qk;
  }
}

void MaterialPoints::add_transpose(int64_t e, const double* s, double scale, Eigen::VectorXd& f) const {
  const int64_t o = dof_offset[static_cast<size_t>(e)];
  const int64_t n = dof_offset[static_cast<size_t>(e) + 1] - o;
  const int R = rows();
  const double* b = &B[static_cast<size_t>(R * o)];
  for (int64_t k = 0; k < n; ++k) {
    double v = 0;
    for (int r = 0; r < R; ++r) v += b[r * n + k] * s[r];
    f[dofs[static_cast<size_t>(o + k)]] += scale * v;
  }
}

MaterialPoints build_material_points(const Mesh& mesh) {
  const int d = mesh.dim;
  const double r2 = 1.0 / std::sqrt(2.0);
  MaterialPoints mp;
  mp.dim = d;
  mp.dofs_per_node = d;
  mp.n_dofs = mesh.node_count() * d;
  for (int64_t el = 0; el < mesh.element_count(); ++el) {
    const int npe = nodes_per_element(mesh.types[static_cast<size_t>(el)]);
    const int64_t* nodes = &mesh.conn[static_cast<size_t>(mesh.offsets[static_cast<size_t>(el)])];
    for (const PhysicalGaussPoint& p : physical_gauss_points(mesh, el)) {
      const auto& G = p.dN;
      const int64_t n = static_cast<int64_t>(npe) * d;
      std::vector<double> b(static_cast<size_t>(6 * n), 0.0);
      auto at = [&](int row, int64_t col) -> double& { return b[static_cast<size_t>(row * n + col)]; };
      for (int a = 0; a < npe; ++a) {
        const int64_t cx = a * d, cy = a * d + 1, cz = a * d + 2;
        at(0, cx) = G[a][0];
        at(1, cy) = G[a][1];
        at(5, cx) = r2 * G[a][1];
        at(5, cy) = r2 * G[a][0];
        if (d == 3) {
          at(2, cz) = G[a][2];
          at(3, cy) = r2 * G[a][2];
          at(3, cz) = r2 * G[a][1];
          at(4, cx) = r2 * G[a][2];
          at(4, cz) = r2 * G[a][0];
        }
      }
      mp.weight.push_back(p.weight);
      mp.position.insert(mp.position.end(), p.x, p.x + 3);
      mp.element.push_back(el);
      for (int a = 0; a < npe; ++a)
        for (int c = 0; c < d; ++c) mp.dofs.push_back(nodes[a] * d + c);
      mp.B.insert(mp.B.end(), b.begin(), b.end());
      mp.dof_offset.push_back(static_cast<int64_t>(mp.dofs.size()));
    }
  }
  return mp;
}

}  // namespace fem
}  // namespace grainlab
