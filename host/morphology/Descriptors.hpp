/// \file Descriptors.hpp
/// \brief Shape descriptors of one grain and summary statistics of a library.
#pragma once

#include <string>
#include <vector>

#include "host/morphology/LevelSetGrain.hpp"
#include "host/morphology/SurfaceMesh.hpp"

namespace grainlab {
namespace morphology {

/// \brief Descriptors from a grain's volume and surface area (level-set integrals) and
///        its zero-set mesh in the principal frame: d_eq = (6V/pi)^(1/3); Wadell
///        sphericity pi^(1/3) (6V)^(2/3) / A; extents L >= I >= S = sorted body-axis
///        extents of the mesh; elongation I/L; flatness S/I; convexity = mesh volume /
///        volume of the convex hull of the mesh vertices (both of the same
///        piecewise-linear surface, so a convex body gives 1 up to round-off).
ShapeDescriptors compute_descriptors(double volume, double surface_area, const TriangleMesh& body_mesh);

/// \brief Recompute a grain's descriptors from its grid (mass properties and mesh).
ShapeDescriptors compute_descriptors(const LevelSetGrain& grain);

/// \brief Mean, sample standard deviation (n - 1; 0 for one grain), min and max.
struct DescriptorStatistics {
  double mean = 0, std = 0, min = 0, max = 0;
};

/// \brief Summary of a morphology library (a set of grains).
struct LibraryStatistics {
  int count = 0;
  DescriptorStatistics equivalent_diameter;  ///< [m]
  DescriptorStatistics volume;               ///< [m^3]
  DescriptorStatistics surface_area;         ///< [m^2]
  DescriptorStatistics sphericity;
  DescriptorStatistics elongation;
  DescriptorStatistics flatness;
  DescriptorStatistics convexity;
  DescriptorStatistics bounding_radius;  ///< [m]
  DescriptorStatistics nodes;            ///< surface nodes per grain
  DescriptorStatistics grid_points;      ///< level-set grid points per grain
};

/// \brief Statistics of the stored descriptors of each grain. Throws grainlab::Error
///        for an empty library.
LibraryStatistics library_statistics(const std::vector<LevelSetGrain>& grains);

/// \brief The statistics as a JSON object text ({"count": n, "elongation": {"mean": ...}, ...}).
std::string to_json(const LibraryStatistics& stats);

}  // namespace morphology
}  // namespace grainlab
