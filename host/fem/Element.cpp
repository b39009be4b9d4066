#include "host/fem/Element.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace fem {
namespace {

const double kGauss2 = 1.0 / std::sqrt(3.0);

std::vector<GaussPoint> tensor_rule(int dim) {
  std::vector<GaussPoint> r;
  const double g[2] = {-kGauss2, kGauss2};
  if (dim == 1) {
    for (double a : g) r.push_back({{a, 0, 0}, 1.0});
  } else if (dim == 2) {
    for (double b : g)
      for (double a : g) r.push_back({{a, b, 0}, 1.0});
  } else {
    for (double c : g)
      for (double b : g)
        for (double a : g) r.push_back({{a, b, c}, 1.0});
  }
  return r;
}

// Bilinear / trilinear corner signs in Gmsh order.
const double kQuadCorner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
const double kHexCorner[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                 {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};

}  // namespace

const std::vector<GaussPoint>& gauss_rule(ElementType t) {
  static const std::vector<GaussPoint> tri{{{1.0 / 3.0, 1.0 / 3.0, 0}, 0.5}};
  static const std::vector<GaussPoint> quad = tensor_rule(2);
  static const std::vector<GaussPoint> tet{{{0.25, 0.25, 0.25}, 1.0 / 6.0}};
  static const std::vector<GaussPoint> hex = tensor_rule(3);
  switch (t) {
    case ElementType::Tri3:
      return tri;
    case ElementType::Quad4:
      return quad;
    case ElementType::Tet4:
      return tet;
    case ElementType::Hex8:
      return hex;
  }
  throw Error("internal: unknown element type");
}

void shape_functions(ElementType t, const double* xi, double* N, double* dN) {
  switch (t) {
    case ElementType::Tri3:
      N[0] = 1 - xi[0] - xi[1];
      N[1] = xi[0];
      N[2] = xi[1];
      dN[0] = -1;
      dN[1] = -1;
      dN[2] = 1;
      dN[3] = 0;
      dN[4] = 0;
      dN[5] = 1;
      return;
    case ElementType::Quad4:
      for (int a = 0; a < 4; ++a) {
        const double sx = kQuadCorner[a][0], sy = kQuadCorner[a][1];
        N[a] = 0.25 * (1 + sx * xi[0]) * (1 + sy * xi[1]);
        dN[2 * a] = 0.25 * sx * (1 + sy * xi[1]);
        dN[2 * a + 1] = 0.25 * sy * (1 + sx * xi[0]);
      }
      return;
    case ElementType::Tet4:
      N[0] = 1 - xi[0] - xi[1] - xi[2];
      N[1] = xi[0];
      N[2] = xi[1];
      N[3] = xi[2];
      for (int i = 0; i < 12; ++i) dN[i] = 0;
      dN[0] = dN[1] = dN[2] = -1;
      dN[3] = 1;
      dN[7] = 1;
      dN[11] = 1;
      return;
    case ElementType::Hex8:
      for (int a = 0; a < 8; ++a) {
        const double sx = kHexCorner[a][0], sy = kHexCorner[a][1], sz = kHexCorner[a][2];
        const double fx = 1 + sx * xi[0], fy = 1 + sy * xi[1], fz = 1 + sz * xi[2];
        N[a] = 0.125 * fx * fy * fz;
        dN[3 * a] = 0.125 * sx * fy * fz;
        dN[3 * a + 1] = 0.125 * sy * fx * fz;
        dN[3 * a + 2] = 0.125 * sz * fx * fy;
      }
      return;
  }
}

const std::vector<GaussPoint>& facet_gauss_rule(int nodes) {
  static const std::vector<GaussPoint> point{{{0, 0, 0}, 1.0}};
  static const std::vector<GaussPoint> line = tensor_rule(1);
  static const std::vector<GaussPoint> tri{{{1.0 / 6.0, 1.0 / 6.0, 0}, 1.0 / 6.0},
                                           {{2.0 / 3.0, 1.0 / 6.0, 0}, 1.0 / 6.0},
                                           {{1.0 / 6.0, 2.0 / 3.0, 0}, 1.0 / 6.0}};
  static const std::vector<GaussPoint> quad = tensor_rule(2);
  switch (nodes) {
    case 1:
      return point;
    case 2:
      return line;
    case 3:
      return tri;
    case 4:
      return quad;
    default:
      throw Error(cat("boundary facet with ", nodes, " nodes is not a linear facet (1 to 4 nodes)"));
  }
}

void facet_shape_functions(int nodes, const double* xi, double* N, double* dN) {
  switch (nodes) {
    case 1:
      N[0] = 1;
      return;
    case 2:
      N[0] = 0.5 * (1 - xi[0]);
      N[1] = 0.5 * (1 + xi[0]);
      dN[0] = -0.5;
      dN[1] = 0.5;
      return;
    case 3:
      shape_functions(ElementType::Tri3, xi, N, dN);
      return;
    case 4:
      shape_functions(ElementType::Quad4, xi, N, dN);
      return;
    default:
      throw Error(cat("boundary facet with ", nodes, " nodes is not a linear facet (1 to 4 nodes)"));
  }
}

std::vector<PhysicalGaussPoint> physical_gauss_points(const Mesh& mesh, int64_t el) {
  const int d = mesh.dim;
  const ElementType t = mesh.types[static_cast<size_t>(el)];
  const int npe = nodes_per_element(t);
  const int64_t* nodes = &mesh.conn[static_cast<size_t>(mesh.offsets[static_cast<size_t>(el)])];
  std::vector<PhysicalGaussPoint> out;
  double dNref[24];
  for (const GaussPoint& g : gauss_rule(t)) {
    PhysicalGaussPoint p;
    shape_functions(t, g.xi, p.N, dNref);
    Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
    for (int i = 0; i < d; ++i)
      for (int j = 0; j < d; ++j) {
        double s = 0;
        for (int a = 0; a < npe; ++a) s += mesh.x(nodes[a], i) * dNref[a * d + j];
        J(i, j) = s;
      }
    const double detJ = J.determinant();
    require(detJ > 0, "mesh element ", el, " (", element_name(t), ") has a non-positive Jacobian ", detJ);
    const Eigen::Matrix3d Jinv = J.inverse();
    // Physical gradients dN_a/dx_j = sum_k dN_a/dxi_k (J^-1)_kj.
    for (int a = 0; a < npe; ++a)
      for (int j = 0; j < d; ++j) {
        double s = 0;
        for (int k = 0; k < d; ++k) s += dNref[a * d + k] * Jinv(k, j);
        p.dN[a][j] = s;
      }
    for (int a = 0; a < npe; ++a)
      for (int c = 0; c < d; ++c) p.x[c] += p.N[a] * mesh.x(nodes[a], c);
    p.weight = g.weight * detJ;
    out.push_back(p);
  }
  return out;
}

}  // namespace fem
}  // namespace grainlab
