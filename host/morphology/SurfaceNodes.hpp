/// \file SurfaceNodes.hpp
/// \brief Near-uniform surface nodes: area-weighted stratified candidates on the
///        zero-set mesh, farthest-point sampling, Newton projection onto phi = 0.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "host/morphology/LevelSetGrain.hpp"
#include "host/morphology/SurfaceMesh.hpp"

namespace grainlab {
namespace morphology {

/// \brief Largest node count a surface of area `area` supports on a grid of spacing h:
///        nodes spread uniformly are about sqrt(area / n) apart, which must stay at or
///        above h/2, so n <= 4 area / h^2.
int max_surface_nodes(double area, double spacing);

/// \brief Place `count` near-uniform nodes on the surface.
///
/// Candidates: 10 per node (at least 2000), stratified in cumulative triangle area
/// (seeded by `seed`); farthest-point sampling selects `count` of them, starting from
/// the candidate farthest from the mesh centroid; each is then projected onto the zero
/// set by Newton steps x <- x - f(x) grad f / |grad f|^2 using `surface_fn` when given
/// (an analytic signed distance in the grid frame) or else the grid's interpolant.
/// Throws grainlab::Error naming `name` when count is out of range for the grid
/// (see max_surface_nodes) or the mesh is empty.
std::vector<Vec3d> place_surface_nodes(const TriangleMesh& mesh, const GridGeometry& grid,
                                       const std::vector<float>& phi, double surface_area, int count,
                                       uint64_t seed, const std::function<double(const Vec3d&)>* surface_fn,
                                       const std::string& name);

/// \brief Project x onto the zero set of the grid's trilinear interpolant (Newton, at
///        most 20 steps). Returns the final |phi| (in metres).
double project_onto_grid_surface(const GridGeometry& grid, const std::vector<float>& phi, Vec3d& x);

}  // namespace morphology
}  // namespace grainlab
