#include "host/fem/GmshReader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"

namespace grainlab {
namespace fem {
namespace {

/// The most nodes or elements one block of a Gmsh file may declare.
constexpr int64_t kMaxGmshCount = 2000000000LL;

struct RawElement {
  int dim;
  int gmsh_type;
  std::vector<int> physicals;
  std::vector<int64_t> node_tags;
  int64_t tag = 0;
};

/// Linear Gmsh element types: number of nodes and dimension.
bool linear_type(int t, int& nodes, int& dim) {
  switch (t) {
    case 15:
      nodes = 1;
      dim = 0;
      return true;  // point
    case 1:
      nodes = 2;
      dim = 1;
      return true;  // line
    case 2:
      nodes = 3;
      dim = 2;
      return true;  // triangle
    case 3:
      nodes = 4;
      dim = 2;
      return true;  // quadrangle
    case 4:
      nodes = 4;
      dim = 3;
      return true;  // tetrahedron
    case 5:
      nodes = 8;
      dim = 3;
      return true;  // hexahedron
    default:
      return false;
  }
}

class Parser {
 public:
  explicit Parser(const std::string& path) : path_(path), is_(path) {
    require(is_.good(), "cannot open Gmsh mesh '", path, "'");
  }

  template <class T>
  T next(const char* what) {
    T v;
    if (!(is_ >> v))
      throw Error(cat("Gmsh mesh '", path_, "': truncated or malformed ", what, " in section ", section_));
    return v;
  }
  bool next_section(std::string& name) {
    std::string tok;
    while (is_ >> tok) {
      if (!tok.empty() && tok[0] == '$') {
        name = tok.substr(1);
        section_ = tok;
        return true;
      }
    }
    return false;
  }
  void expect_end(const std::string& name) {
    const std::string tok = next<std::string>("end marker");
    require(tok == "$End" + name, "Gmsh mesh '", path_, "': expected $End", name, ", found '", tok, "'");
  }
  void skip_section(const std::string& name) {
    std::string tok;
    while (is_ >> tok)
      if (tok == "$End" + name) return;
    throw Error(cat("Gmsh mesh '", path_, "': section $", name, " has no $End", name));
  }
  std::string rest_of_line() {
    std::string line;
    std::getline(is_, line);
    return line;
  }

 private:
  std::string path_;
  std::ifstream is_;
  std::string section_ = "(header)";
};

double signed_measure(const std::vector<double>& xyz, int mesh_dim, const std::vector<int64_t>& n) {
  auto X = [&](int a, int c) { return xyz[static_cast<size_t>(n[static_cast<size_t>(a)] * 3 + c)]; };
  if (mesh_dim == 2) {
    // Area-like orientation from the first three nodes (convex linear elements).
    return (X(1, 0) - X(0, 0)) * (X(2, 1) - X(0, 1)) - (X(2, 0) - X(0, 0)) * (X(1, 1) - X(0, 1));
  }
  // Tetrahedron (0,1,2,3) or hexahedron corner (0,1,3,4).
  const bool hex = n.size() == 8;
  const int idx[3] = {1, hex ? 3 : 2, hex ? 4 : 3};
  double e[3][3];
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j) e[k][j] = X(idx[k], j) - X(0, j);
  return e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
         e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
         e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
}

}  // namespace

Mesh read_gmsh(const std::string& path) {
  Parser p(path);
  std::map<std::pair<int, int>, std::string> names;             // (dim, tag) -> name
  std::map<std::pair<int, int>, std::vector<int>> entity_phys;  // (dim, entity) -> physical tags
  std::unordered_map<int64_t, int64_t> node_index;              // gmsh tag -> raw index
  std::vector<double> xyz;                                      // raw nodes, 3 per node
  std::vector<RawElement> elements;
  std::map<std::vector<int64_t>, int64_t> seen;  // sorted nodes of 2D/3D elements -> tag
  bool have_format = false;

  std::string sec;
  while (p.next_section(sec)) {
    if (sec == "MeshFormat") {
      const std::string version = p.next<std::string>("version");
      const int file_type = p.next<int>("file type");
      p.next<int>("data size");
      require(version.rfind("4.1", 0) == 0, "Gmsh mesh '", path, "': format version ", version,
              " is not supported (need 4.1; re-export with gmsh -format msh41)");
      require(file_type == 0, "Gmsh mesh '", path,
              "': binary .msh files are not supported (export as ASCII)");
      p.expect_end(sec);
      have_format = true;
    } else if (sec == "PhysicalNames") {
      const int n = p.next<int>("count");
      require(n >= 0, "Gmsh mesh '", path, "': $PhysicalNames count ", n, " is negative");
      for (int i = 0; i < n; ++i) {
        const int d = p.next<int>("dimension");
        const int tag = p.next<int>("tag");
        std::string line = p.rest_of_line();
        const auto q0 = line.find('"'), q1 = line.rfind('"');
        require(q0 != std::string::npos && q1 > q0, "Gmsh mesh '", path, "': physical name of tag ", tag,
                " is not quoted");
        names[{d, tag}] = line.substr(q0 + 1, q1 - q0 - 1);
      }
      p.expect_end(sec);
    } else if (sec == "Entities") {
      int counts[4];
      for (int& c : counts) {
        c = p.next<int>("entity count");
        require(c >= 0, "Gmsh mesh '", path, "': $Entities count ", c, " is negative");
      }
      for (int d = 0; d < 4; ++d)
        for (int i = 0; i < counts[d]; ++i) {
          const int tag = p.next<int>("entity tag");
          const int nbox = d == 0 ? 3 : 6;
          for (int k = 0; k < nbox; ++k) p.next<double>("bounding box");
          const int nphys = p.next<int>("physical tag count");
          std::vector<int> phys;
          for (int k = 0; k < nphys; ++k) phys.push_back(p.next<int>("physical tag"));
          entity_phys[{d, tag}] = phys;
          if (d > 0) {
            const int nb = p.next<int>("bounding entity count");
            for (int k = 0; k < nb; ++k) p.next<int>("bounding entity");
          }
        }
      p.expect_end(sec);
    } else if (sec == "PartitionedEntities") {
      throw Error(cat("Gmsh mesh '", path, "': partitioned meshes are not supported"));
    } else if (sec == "Nodes") {
      const int64_t nblocks = p.next<int64_t>("block count");
      p.next<int64_t>("node count");
      p.next<int64_t>("min tag");
      p.next<int64_t>("max tag");
      for (int64_t b = 0; b < nblocks; ++b) {
        p.next<int>("entity dim");
        p.next<int>("entity tag");
        const int parametric = p.next<int>("parametric flag");
        const int64_t n = p.next<int64_t>("nodes in block");
        // The count comes from the file: checked before anything is sized by it.
        require(n >= 0 && n <= kMaxGmshCount, "Gmsh mesh '", path, "': node block ", b + 1, " has ", n,
                " nodes (out of range [0, ", kMaxGmshCount, "])");
        require_memory(static_cast<double>(xyz.size() / 3 + static_cast<size_t>(n)) * 96.0,
                       cat("Gmsh mesh '", path, "': ", xyz.size() / 3 + static_cast<size_t>(n), " nodes"));
        std::vector<int64_t> tags(static_cast<size_t>(n));
        for (auto& t : tags) t = p.next<int64_t>("node tag");
        for (int64_t t : tags) {
          require(node_index.emplace(t, static_cast<int64_t>(xyz.size() / 3)).second, "Gmsh mesh '", path,
                  "': duplicate node tag ", t);
          for (int c = 0; c < 3; ++c) xyz.push_back(p.next<double>("node coordinate"));
          if (parametric)
            throw Error(cat("Gmsh mesh '", path, "': parametric node coordinates are not supported"));
        }
      }
      p.expect_end(sec);
    } else if (sec == "Elements") {
      const int64_t nblocks = p.next<int64_t>("block count");
      p.next<int64_t>("element count");
      p.next<int64_t>("min tag");
      p.next<int64_t>("max tag");
      for (int64_t b = 0; b < nblocks; ++b) {
        const int edim = p.next<int>("entity dim");
        const int etag = p.next<int>("entity tag");
        const int type = p.next<int>("element type");
        const int64_t n = p.next<int64_t>("elements in block");
        require(n >= 0 && n <= kMaxGmshCount, "Gmsh mesh '", path, "': element block ", b + 1, " has ", n,
                " elements (out of range [0, ", kMaxGmshCount, "])");
        int nn = 0, tdim = 0;
        require(linear_type(type, nn, tdim), "Gmsh mesh '", path, "': element type ", type,
                " is not a linear element (supported: point 15, line 1, triangle 2, quadrangle 3, "
                "tetrahedron 4, hexahedron 5)");
        require(tdim == edim, "Gmsh mesh '", path, "': element block of type ", type, " on a ", edim,
                "D entity");
        auto it = entity_phys.find({edim, etag});
        const std::vector<int> phys = it == entity_phys.end() ? std::vector<int>{} : it->second;
        for (int64_t e = 0; e < n; ++e) {
          const int64_t etag_e = p.next<int64_t>("element tag");
          RawElement r{edim, type, phys, {}, etag_e};
          for (int k = 0; k < nn; ++k) r.node_tags.push_back(p.next<int64_t>("element node"));
          // A repeated node makes a degenerate element whose Gauss points may still have a
          // positive Jacobian (a quad collapsed to a triangle): refused by its tag.
          std::vector<int64_t> sorted = r.node_tags;
          std::sort(sorted.begin(), sorted.end());
          const auto rep = std::adjacent_find(sorted.begin(), sorted.end());
          require(rep == sorted.end(), "Gmsh mesh '", path, "': element ", etag_e, " (type ", type,
                  ") repeats node ", rep == sorted.end() ? 0 : *rep);
          // The same element twice (same nodes, any order) would be assembled twice.
          if (edim >= 2) {
            const auto ins = seen.emplace(sorted, etag_e);
            require(ins.second, "Gmsh mesh '", path, "': element ", etag_e, " duplicates element ",
                    ins.first->second, " (the same nodes)");
          }
          elements.push_back(std::move(r));
        }
      }
      p.expect_end(sec);
    } else {
      p.skip_section(sec);
    }
  }
  require(have_format, "Gmsh mesh '", path, "' has no $MeshFormat section (not a .msh file?)");
  int mesh_dim = 0;
  for (const auto& e : elements) mesh_dim = std::max(mesh_dim, e.dim);
  require(mesh_dim >= 2, "Gmsh mesh '", path, "' has no 2D or 3D elements");

  auto raw_of = [&](int64_t tag) {
    auto it = node_index.find(tag);
    require(it != node_index.end(), "Gmsh mesh '", path, "': element references unknown node tag ", tag);
    return it->second;
  };
  // Compact numbering of the nodes used by domain elements.
  std::vector<int64_t> compact(xyz.size() / 3, -1);
  Mesh m;
  m.dim = mesh_dim;
  for (const auto& e : elements) {
    if (e.dim != mesh_dim) continue;
    std::vector<int64_t> raw;
    for (int64_t t : e.node_tags) raw.push_back(raw_of(t));
    if (signed_measure(xyz, mesh_dim, raw) < 0) {
      if (raw.size() == 8) {
        for (int k = 0; k < 4; ++k) std::swap(raw[static_cast<size_t>(k)], raw[static_cast<size_t>(k) + 4]);
      } else if (raw.size() == 4 && mesh_dim == 2) {
        std::swap(raw[1], raw[3]);
      } else {
        std::swap(raw[1], raw[2]);
      }
    }
    std::vector<int64_t> nodes;
    for (int64_t r : raw) {
      if (compact[static_cast<size_t>(r)] < 0) {
        compact[static_cast<size_t>(r)] = m.node_count();
        for (int c = 0; c < mesh_dim; ++c) m.coords.push_back(xyz[static_cast<size_t>(r * 3 + c)]);
      }
      nodes.push_back(compact[static_cast<size_t>(r)]);
    }
    const ElementType t = e.gmsh_type == 2   ? ElementType::Tri3
                          : e.gmsh_type == 3 ? ElementType::Quad4
                          : e.gmsh_type == 4 ? ElementType::Tet4
                                             : ElementType::Hex8;
    m.add_element(t, nodes);
  }
  if (mesh_dim == 2) {
    double zmin = 1e300, zmax = -1e300, span = 0;
    for (size_t r = 0; r < compact.size(); ++r)
      if (compact[r] >= 0) {
        zmin = std::min(zmin, xyz[3 * r + 2]);
        zmax = std::max(zmax, xyz[3 * r + 2]);
        span = std::max({span, std::abs(xyz[3 * r]), std::abs(xyz[3 * r + 1])});
      }
    require(zmax - zmin <= 1e-9 * std::max(1.0, span), "Gmsh mesh '", path,
            "': 2D mesh is not planar (z varies from ", zmin, " to ", zmax, ")");
  }
  for (const auto& e : elements) {
    if (e.dim >= mesh_dim || e.physicals.empty()) continue;
    std::vector<int64_t> facet;
    for (int64_t t : e.node_tags) {
      const int64_t c = compact[static_cast<size_t>(raw_of(t))];
      require(c >= 0, "Gmsh mesh '", path, "': a boundary element of physical group ", e.physicals[0],
              " uses node tag ", t, " that belongs to no domain element");
      facet.push_back(c);
    }
    for (int ph : e.physicals) {
      auto it = names.find({e.dim, ph});
      const std::string name = it != names.end() ? it->second : cat("physical_", ph);
      m.boundaries[name].facets.push_back(facet);
    }
  }
  m.validate("Gmsh mesh '" + path + "'");
  return m;
}

}  // namespace fem
}  // namespace grainlab
