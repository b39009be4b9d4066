/// \file DeviceMorphology.hpp
/// \brief The morphology library on the device: all level-set grids in one float
///        array, all surface nodes in one array (grouped into small spatial clusters
///        for culling), per-morphology mass properties.
#pragma once

#include <cstdint>

#include "kernels/LevelSetInterp.hpp"

namespace grainlab {

/// \brief Cheap rejection data of one morphology, tested before the grid probe.
///
/// box_lo/box_hi: body-frame box containing the grain's interpolated zero set (the
/// node box grown by one grid spacing). The coarse grid: block (bx, by, bz) covers the
/// fine-grid cells [B bx, B bx + B) x ... (B = kCoarseBlock) and stores the minimum of
/// the fine values on its corners [B bx, B bx + B] x ...; the trilinear interpolant in
/// the block is a convex combination of those values, so coarse_min > 0 proves the
/// point is outside the grain.
struct MorphologyCull {
  double box_lo[3];
  double box_hi[3];
  int coarse_dims[3];
  int64_t coarse_offset;  ///< first value in DeviceMorphology::coarse_min
};

/// \brief Fine cells per coarse block along each axis.
constexpr int kCoarseBlock = 4;

/// \brief Most nodes of one cluster (the contact kernels' compaction relies on it;
///        host/dem/MorphologyUpload.hpp clusters with it and checks it).
constexpr int kMaxClusterNodes = 16;

/// \brief Device arrays of a morphology library (filled by host/dem/MorphologyUpload.hpp).
///
/// Morphology m owns nodes [node_offset(m), node_offset(m+1)) and clusters
/// [cluster_offset(m), cluster_offset(m+1)); cluster c owns the contiguous nodes
/// [cluster_node_offset(c), cluster_node_offset(c+1)) and every one of them lies within
/// cluster_radius(c) of cluster_center(c). A node's id inside its morphology
/// (global index - node_offset(m)) is the key of its contact history.
template <class MemorySpace>
struct DeviceMorphology {
  using memory_space = MemorySpace;
  Kokkos::View<float*, MemorySpace> phi;                    ///< concatenated grids [m]
  Kokkos::View<LevelSetHeader*, MemorySpace> grid;          ///< one header per morphology
  Kokkos::View<float* [3], MemorySpace> node;               ///< body-frame node positions [m]
  Kokkos::View<int32_t*, MemorySpace> node_offset;          ///< size n_morph + 1
  Kokkos::View<float* [3], MemorySpace> cluster_center;     ///< body frame [m]
  Kokkos::View<float*, MemorySpace> cluster_radius;         ///< [m], rounded up
  Kokkos::View<int32_t*, MemorySpace> cluster_node_offset;  ///< size n_clusters + 1 (global node index)
  Kokkos::View<int32_t*, MemorySpace> cluster_offset;       ///< size n_morph + 1
  Kokkos::View<double*, MemorySpace> volume;                ///< [m^3]
  Kokkos::View<double* [3], MemorySpace> inertia;           ///< principal moments per unit density [m^5]
  Kokkos::View<double*, MemorySpace> bounding_radius;  ///< max distance of the surface from the centroid [m]
  Kokkos::View<MorphologyCull*, MemorySpace> cull;     ///< box and coarse-grid header per morphology
  Kokkos::View<float*, MemorySpace> coarse_min;        ///< concatenated coarse grids (block minima) [m]

  /// \brief True when body-frame point y is certainly outside morphology m's grain
  ///        (outside its box or in a coarse block whose minimum is positive).
  KOKKOS_INLINE_FUNCTION bool certainly_outside(const MorphologyCull& c, const LevelSetHeader& g, double x,
                                                double y, double z) const {
    if (x < c.box_lo[0] || y < c.box_lo[1] || z < c.box_lo[2] || x > c.box_hi[0] || y > c.box_hi[1] ||
        z > c.box_hi[2])
      return true;
    const double fx = (x - g.origin[0]) * g.inv_h, fy = (y - g.origin[1]) * g.inv_h,
                 fz = (z - g.origin[2]) * g.inv_h;
    if (!(fx >= 0.0 && fy >= 0.0 && fz >= 0.0)) return true;
    const int bx = static_cast<int>(fx) / kCoarseBlock, by = static_cast<int>(fy) / kCoarseBlock,
              bz = static_cast<int>(fz) / kCoarseBlock;
    if (bx >= c.coarse_dims[0] || by >= c.coarse_dims[1] || bz >= c.coarse_dims[2]) return true;
    return coarse_min(c.coarse_offset + bx +
                      int64_t(c.coarse_dims[0]) * (by + int64_t(c.coarse_dims[1]) * bz)) > 0.0f;
  }

  /// \brief Number of morphologies.
  int size() const { return static_cast<int>(volume.extent(0)); }
};

}  // namespace grainlab
