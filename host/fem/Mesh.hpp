/// \file Mesh.hpp
/// \brief Unstructured finite-element mesh of linear elements (2D plane strain:
///        3-node triangles, 4-node quadrilaterals; 3D: 4-node tetrahedra, 8-node
///        hexahedra) with named boundary groups made of facets.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace grainlab {
namespace fem {

/// \brief Linear element types (node orderings are Gmsh's).
enum class ElementType : int { Tri3 = 0, Quad4 = 1, Tet4 = 2, Hex8 = 3 };

/// \brief Number of nodes of an element type.
int nodes_per_element(ElementType t);
/// \brief Spatial dimension of an element type (2 or 3).
int element_dim(ElementType t);
/// \brief Short name ("tri3", "quad4", "tet4", "hex8").
const char* element_name(ElementType t);

/// \brief A boundary group: facets given by their nodes (1 node = point, 2 = edge,
///        3 = triangle face, 4 = quadrilateral face).
struct BoundaryGroup {
  std::vector<std::vector<int64_t>> facets;
};

/// \brief A mesh: node coordinates, elements (CRS connectivity) and boundary groups.
struct Mesh {
  int dim = 2;                                      ///< 2 (plane strain, unit thickness) or 3
  std::vector<double> coords;                       ///< dim values per node [m]
  std::vector<ElementType> types;                   ///< element types
  std::vector<int64_t> offsets{0};                  ///< element e's nodes: conn[offsets[e] .. offsets[e+1])
  std::vector<int64_t> conn;                        ///< node ids
  std::map<std::string, BoundaryGroup> boundaries;  ///< named boundary groups

  /// \brief Number of nodes.
  int64_t node_count() const { return static_cast<int64_t>(coords.size()) / dim; }
  /// \brief Number of elements.
  int64_t element_count() const { return static_cast<int64_t>(types.size()); }
  /// \brief Append an element; nodes.size() must match the type.
  void add_element(ElementType t, const std::vector<int64_t>& nodes);
  /// \brief Coordinate c (0..dim-1) of node n.
  double x(int64_t n, int c) const { return coords[static_cast<size_t>(n * dim + c)]; }
  /// \brief Sorted unique nodes of a boundary group; throws naming the known groups if absent.
  std::vector<int64_t> boundary_nodes(const std::string& name) const;
  /// \brief Names of the boundary groups, comma-separated (for messages).
  std::string boundary_names() const;
  /// \brief Check indices, element dimensions and that every element has a positive
  ///        Jacobian at its Gauss points (elements with reversed orientation are refused).
  void validate(const std::string& where) const;
};

}  // namespace fem
}  // namespace grainlab
