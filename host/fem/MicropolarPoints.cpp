#include "host/fem/MicropolarPoints.hpp"

#include "host/common/Error.hpp"
#include "host/fem/ConstrainedSystem.hpp"
#include "host/fem/Element.hpp"

namespace grainlab {
namespace fem {
namespace {

/// Levi-Civita symbol e_ijk (indices 0..2).
int levi_civita(int i, int j, int k) {
  if (i == j || j == k || i == k) return 0;
  return ((i + 1) % 3 == j) ? 1 : -1;
}

}  // namespace

int micropolar_dofs_per_node(int dim) {
  require(dim == 2 || dim == 3, "micropolar mesh: dimension ", dim, " (2 or 3 expected)");
  return dim == 2 ? 3 : 6;
}

MaterialPoints build_micropolar_points(const Mesh& mesh) {
  const int d = mesh.dim;
  MaterialPoints mp;
  mp.dim = d;
  mp.dofs_per_node = micropolar_dofs_per_node(d);
  mp.strain_rows = d == 2 ? 4 : 9;
  mp.curvature_rows = d == 2 ? 2 : 9;
  mp.n_dofs = mesh.node_count() * mp.dofs_per_node;
  const int R = mp.rows();
  const int nd = mp.dofs_per_node;
  for (int64_t el = 0; el < mesh.element_count(); ++el) {
    const int npe = nodes_per_element(mesh.types[static_cast<size_t>(el)]);
    const int64_t* nodes = &mesh.conn[static_cast<size_t>(mesh.offsets[static_cast<size_t>(el)])];
    for (const PhysicalGaussPoint& p : physical_gauss_points(mesh, el)) {
      const int64_t n = static_cast<int64_t>(npe) * nd;
      std::vector<double> b(static_cast<size_t>(R * n), 0.0);
      auto at = [&](int row, int64_t col) -> double& { return b[static_cast<size_t>(row * n + col)]; };
      for (int a = 0; a < npe; ++a) {
        const int64_t c0 = static_cast<int64_t>(a) * nd;
        if (d == 2) {
          // Eq. 6.5: e_ij = N,j u_i + e_ij3 N theta3 (e_123 = 1, e_213 = -1); Eq. 6.6: k_3j = N,j theta3.
          at(0, c0) = p.dN[a][0];
          at(1, c0) = p.dN[a][1];
          at(1, c0 + 2) = p.N[a];
          at(2, c0 + 1) = p.dN[a][0];
          at(2, c0 + 2) = -p.N[a];
          at(3, c0 + 1) = p.dN[a][1];
          at(4, c0 + 2) = p.dN[a][0];
          at(5, c0 + 2) = p.dN[a][1];
        } else {
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
              at(3 * i + j, c0 + i) = p.dN[a][j];  // u_i,j
              for (int k = 0; k < 3; ++k) {
                const int s = levi_civita(i, j, k);
                if (s != 0) at(3 * i + j, c0 + 3 + k) = s * p.N[a];  // e_ijk theta_k
              }
              at(9 + 3 * i + j, c0 + 3 + i) = p.dN[a][j];  // kappa_ij = theta_i,j
            }
        }
      }
      mp.weight.push_back(p.weight);
      mp.position.insert(mp.position.end(), p.x, p.x + 3);
      mp.element.push_back(el);
      for (int a = 0; a < npe; ++a)
        for (int c = 0; c < nd; ++c) mp.dofs.push_back(nodes[a] * nd + c);
      mp.B.insert(mp.B.end(), b.begin(), b.end());
      mp.dof_offset.push_back(static_cast<int64_t>(mp.dofs.size()));
    }
  }
  return mp;
}

Eigen::SparseMatrix<double> assemble_micropolar_matrix(const MaterialPoints& mp,
                                                       const std::vector<Eigen::MatrixXd>& metric) {
  const int R = mp.rows();
  require(metric.size() == 1 || static_cast<int64_t>(metric.size()) == mp.count(),
          "micropolar assembly: ", metric.size(), " metric matrices for ", mp.count(),
          " material points (1 or one per point expected)");
  std::vector<double> rowmajor(metric.size() * static_cast<size_t>(R * R));
  for (size_t e = 0; e < metric.size(); ++e) {
    require(metric[e].rows() == R && metric[e].cols() == R, "micropolar assembly: metric of material point ",
            e, " is ", metric[e].rows(), " x ", metric[e].cols(), ", expected ", R, " x ", R);
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < R; ++c)
        rowmajor[e * static_cast<size_t>(R * R) + static_cast<size_t>(r * R + c)] = metric[e](r, c);
  }
  const bool uniform = metric.size() == 1;
  return assemble_normal_matrix(
      R, mp.weight, mp.element, mp.dof_offset, mp.dofs, mp.B,
      [&](int64_t e) {
        return &rowmajor[(uniform ? 0 : static_cast<size_t>(e)) * static_cast<size_t>(R * R)];
      },
      mp.n_dofs);
}

}  // namespace fem
}  // namespace grainlab
