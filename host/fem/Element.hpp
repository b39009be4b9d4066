/// \file Element.hpp
/// \brief Linear shape functions and Gauss rules of the reference elements.
///        Reference domains: triangle/tetrahedron with vertices at the origin and
///        the unit axis points; quadrilateral/hexahedron [-1, 1]^d.
#pragma once

#include <vector>

#include "host/fem/Mesh.hpp"

namespace grainlab {
namespace fem {

/// \brief A Gauss point on the reference element: local coordinates and weight.
struct GaussPoint {
  double xi[3] = {0, 0, 0};
  double weight = 0;
};

/// \brief Gauss rule integrating the element's stiffness exactly on affine elements:
///        1 point (tri3, tet4), 2x2 (quad4), 2x2x2 (hex8).
const std::vector<GaussPoint>& gauss_rule(ElementType t);

/// \brief Shape function values N (npe) and reference derivatives dN (npe x dim,
///        row-major) at local point xi.
void shape_functions(ElementType t, const double* xi, double* N, double* dN);

/// \brief A Gauss point of a mesh element in physical coordinates: weight w = w_g det J,
///        shape function values N[a], physical gradients dN[a][j] = dN_a/dx_j (zero for
///        j >= dim) and position x (3 coordinates, zero beyond dim).
struct PhysicalGaussPoint {
  double weight = 0;
  double N[8] = {};
  double dN[8][3] = {};
  double x[3] = {0, 0, 0};
};

/// \brief The Gauss points (gauss_rule) of element `el` of `mesh`; throws naming the
///        element if a Jacobian is not positive.
std::vector<PhysicalGaussPoint> physical_gauss_points(const Mesh& mesh, int64_t el);

/// \brief Facet Gauss rule for a boundary facet of `nodes` nodes (2: line on [-1,1],
///        3: triangle, 4: quadrilateral [-1,1]^2); exact for bilinear integrands.
const std::vector<GaussPoint>& facet_gauss_rule(int nodes);

/// \brief Facet shape functions and their reference derivatives (nodes x (nodes==2 ? 1 : 2)).
void facet_shape_functions(int nodes, const double* xi, double* N, double* dN);

}  // namespace fem
}  // namespace grainlab
