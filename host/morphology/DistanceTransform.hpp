/// \file DistanceTransform.hpp
/// \brief Exact Euclidean distance transform of a voxel mask (Felzenszwalb and
///        Huttenlocher's separable lower-envelope algorithm, anisotropic voxels) and
///        the signed distance of a voxelized solid whose zero set lies on the voxel
///        faces ("level set imaging", thesis 3.2.1).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace morphology {

/// \brief Result of an exact Euclidean distance transform on a voxel grid.
///        Arrays are x-fastest, index = i + nx*(j + ny*k).
struct DistanceTransformResult {
  /// \brief Squared distance [m^2] from each voxel centre to the nearest feature voxel
  ///        centre; +infinity everywhere when the mask has no feature voxel.
  std::vector<double> squared_distance;
  /// \brief Linear index of that nearest feature voxel (-1 when there is none); ties
  ///        between equidistant features are broken deterministically.
  std::vector<int64_t> nearest_feature;
};

/// \brief Exact squared Euclidean distance transform (feature transform included).
///
/// Three separable 1D passes (x, then y, then z), each the O(n) lower envelope of
/// parabolas of Felzenszwalb & Huttenlocher (2012), with the physical voxel size of
/// that axis, so anisotropic voxels are exact too. Lines are processed in parallel
/// (OpenMP); every line is independent, so the result does not depend on the thread
/// count. \p is_feature holds one byte per voxel (non-zero = feature).
DistanceTransformResult euclidean_distance_transform(const std::vector<uint8_t>& is_feature,
                                                     const std::array<int, 3>& dims, const Vec3d& voxel_size);

/// \brief Signed distance [m] at voxel centres of the solid made of the voxels with
///        inside[v] != 0 (negative inside).
///
/// For a voxel outside, the value is the exact distance from its centre to the box of
/// the nearest inside voxel (nearest by centre, from the exact EDT of the mask): an
/// upper bound on the distance to the voxelized surface, exact across faces and along
/// the axes. For a voxel inside, minus the distance to the box of the nearest outside
/// voxel. Across a
/// face the two neighbours therefore hold +h/2 and -h/2, so the zero set of the
/// trilinear interpolant passes through the voxel faces: the interpolated solid has
/// the voxel count's volume. Voxels beyond the array are not considered: callers pad
/// the mask with at least one layer of outside voxels. Throws grainlab::Error when the
/// mask is all inside or all outside (no surface).
std::vector<double> signed_distance_of_mask(const std::vector<uint8_t>& inside,
                                            const std::array<int, 3>& dims, const Vec3d& voxel_size);

}  // namespace morphology
}  // namespace grainlab
