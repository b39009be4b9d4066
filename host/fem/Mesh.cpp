#include "host/fem/Mesh.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "host/common/Error.hpp"
#include "host/fem/Element.hpp"

namespace grainlab {
namespace fem {

int nodes_per_element(ElementType t) {
  switch (t) {
    case ElementType::Tri3:
      return 3;
    case ElementType::Quad4:
      return 4;
    case ElementType::Tet4:
      return 4;
    case ElementType::Hex8:
      return 8;
  }
  return 0;
}

int element_dim(ElementType t) { return (t == ElementType::Tri3 || t == ElementType::Quad4) ? 2 : 3; }

const char* element_name(ElementType t) {
  switch (t) {
    case ElementType::Tri3:
      return "tri3";
    case ElementType::Quad4:
      return "quad4";
    case ElementType::Tet4:
      return "tet4";
    case ElementType::Hex8:
      return "hex8";
  }
  return "?";
}

void Mesh::add_element(ElementType t, const std::vector<int64_t>& nodes) {
  require(static_cast<int>(nodes.size()) == nodes_per_element(t), "internal: element ", element_name(t),
          " given ", nodes.size(), " nodes");
  types.push_back(t);
  conn.insert(conn.end(), nodes.begin(), nodes.end());
  offsets.push_back(static_cast<int64_t>(conn.size()));
}

std::vector<int64_t> Mesh::boundary_nodes(const std::string& name) const {
  auto it = boundaries.find(name);
  require(it != boundaries.end(), "mesh has no boundary group '", name, "' (groups: ", boundary_names(), ")");
  std::vector<int64_t> n;
  for (const auto& f : it->second.facets) n.insert(n.end(), f.begin(), f.end());
  std::sort(n.begin(), n.end());
  n.erase(std::unique(n.begin(), n.end()), n.end());
  return n;
}

std::string Mesh::boundary_names() const {
  std::string s;
  for (const auto& kv : boundaries) s += (s.empty() ? "" : ", ") + kv.first;
  return s.empty() ? "none" : s;
}

void Mesh::validate(const std::string& where) const {
  require(dim == 2 || dim == 3, where, ": mesh dimension must be 2 or 3, got ", dim);
  require(coords.size() % static_cast<size_t>(dim) == 0, where, ": coordinate array is not a multiple of ",
          dim);
  require(!types.empty(), where, ": mesh has no elements");
  require(offsets.size() == types.size() + 1 && offsets.back() == static_cast<int64_t>(conn.size()), where,
          ": inconsistent element connectivity");
  for (double c : coords) require(std::isfinite(c), where, ": non-finite node coordinate");
  const int64_t nn = node_count();
  for (int64_t e = 0; e < element_count(); ++e) {
    const ElementType t = types[static_cast<size_t>(e)];
    require(element_dim(t) == dim, where, ": element ", e, " (", element_name(t), ") in a ", dim, "D mesh");
    const int64_t o = offsets[static_cast<size_t>(e)];
    const int npe = nodes_per_element(t);
    require(offsets[static_cast<size_t>(e) + 1] - o == npe, where, ": element ", e,
            " has a wrong node count");
    for (int a = 0; a < npe; ++a) {
      const int64_t n = conn[static_cast<size_t>(o + a)];
      require(n >= 0 && n < nn, where, ": element ", e, " references node ", n, " of ", nn);
      for (int b = 0; b < a; ++b)
        require(conn[static_cast<size_t>(o + b)] != n, where, ": element ", e, " (", element_name(t),
                ") repeats node ", n, " (a degenerate element)");
    }
    double N[8], dN[24];
    for (const GaussPoint& g : gauss_rule(t)) {
      shape_functions(t, g.xi, N, dN);
      Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
      for (int i = 0; i < dim; ++i)
        for (int j = 0; j < dim; ++j) {
          double s = 0;
          for (int a = 0; a < npe; ++a) s += x(conn[static_cast<size_t>(o + a)], i) * dN[a * dim + j];
          J(i, j) = s;
        }
      require(J.determinant() > 0, where, ": element ", e, " (", element_name(t),
              ") is inverted or degenerate (Jacobian determinant ", J.determinant(),
              " <= 0); node order must be counter-clockwise / right-handed");
    }
  }
  for (const auto& kv : boundaries)
    for (const auto& f : kv.second.facets) {
      require(!f.empty() && f.size() <= 4, where, ": boundary '", kv.first, "' has a facet with ", f.size(),
              " nodes");
      for (int64_t n : f)
        require(n >= 0 && n < nn, where, ": boundary '", kv.first, "' references node ", n, " of ", nn);
    }
}

}  // namespace fem
}  // namespace grainlab
