/// \file Regions.hpp
/// \brief Regions (RVEs) of a DEM specimen for homogenization: each grain belongs to at
///        most one region (by its centroid); every region has a volume and a centroid.
///        Builders for whole specimens, boxes and the Gauss points of a finite-element
///        mesh (nearest Gauss point, thesis 4.5.3).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace homog {

/// \brief Axis-aligned box [lo, hi) [m].
struct RegionBox {
  Vec3d lo{0, 0, 0}, hi{0, 0, 0};

  /// \brief Volume [m^3].
  double volume() const { return (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]); }
  /// \brief Whether x lies in [lo, hi) componentwise.
  bool contains(const Vec3d& x) const {
    for (int d = 0; d < 3; ++d)
      if (!(x[d] >= lo[d] && x[d] < hi[d])) return false;
    return true;
  }
};

/// \brief Parallelepiped {origin + h s : s in [0,1)^3} [m] (h row-major, column k the k-th
///        edge vector), e.g. a periodic cell.
struct RegionFrame {
  Vec3d origin{0, 0, 0};
  std::array<double, 9> h{};
  /// \brief Volume det h [m^3].
  double volume() const;
  /// \brief h^-1, row-major.
  std::array<double, 9> inverse() const;
  /// \brief Fractional coordinates h^-1 (x - origin).
  Vec3d fractional(const Vec3d& x) const;
};

/// \brief Grain -> region map with per-region volume and centroid.
struct RegionSet {
  std::vector<int> grain_region;  ///< per grain: region id, or -1 (belongs to none)
  std::vector<double> volume;     ///< per region [m^3] (> 0)
  std::vector<Vec3d> centroid;    ///< per region [m] (origin of the couple-stress moment arm)
  /// \brief Per region the box whose faces are its closed surface for the boundary-particle
  ///        kinematics (Eqs. 6.35-6.36, host/homog/BoundaryParticles.hpp); empty: not set
  ///        (regions_from_boxes sets the boxes, tensor_grid_cells the Gauss-point cells).
  std::vector<RegionBox> cells;
  /// \brief Per region the parallelepiped whose faces are its closed surface, in place of
  ///        `cells` (regions_periodic_cells sets the periodic cell); empty: not set.
  std::vector<RegionFrame> frames;
  /// \brief Number of regions.
  int size() const { return static_cast<int>(volume.size()); }
  /// \brief Throw grainlab::Error (prefixed by `where`) naming the first inconsistency:
  ///        sizes, region ids out of range, non-positive or non-finite volumes, empty cells.
  void validate(int n_grains, const std::string& where) const;
};

/// \brief One region per specimen (region id = specimen id), volumes given by the caller
///        (e.g. the wall box); centroids: volume-weighted mean of the grain centroids.
RegionSet regions_whole_specimens(const std::vector<int>& grain_specimen, const std::vector<Vec3d>& positions,
                                  const std::vector<double>& grain_volume,
                                  const std::vector<double>& volumes);

/// \brief One region per box (volume and centroid of the box); a grain goes to the first
///        box that contains its centroid, -1 when none does.
RegionSet regions_from_boxes(const std::vector<Vec3d>& positions, const std::vector<RegionBox>& boxes);

/// \brief One region per Gauss point (volume = its weight, centroid = the point); every
///        grain goes to its nearest Gauss point (ties: the lower index). Brute force,
///        O(grains x points): built once per mesh.
RegionSet regions_from_gauss_points(const std::vector<Vec3d>& positions, const std::vector<Vec3d>& points,
                                    const std::vector<double>& weights);

/// \brief Voronoi cells of points on a tensor grid (every combination of the distinct
///        x, y and z coordinates present once) inside `domain`: boxes bounded by the
///        midplanes between consecutive coordinates and by the domain. For the 2x2x2
///        Gauss points of a structured hexahedral mesh these are the element octants
///        (volume = Gauss weight). Throws naming the point count and the grid when the
///        points are not a tensor grid, or a point outside the domain.
std::vector<RegionBox> tensor_grid_cells(const std::vector<Vec3d>& points, const RegionBox& domain);

}  // namespace homog
}  // namespace grainlab
