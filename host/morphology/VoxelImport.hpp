/// \file VoxelImport.hpp
/// \brief Level set imaging of a segmented (labelled) 3D image, thesis 3.2.1: every
///        label becomes one morphology (signed distance of its voxel set, resampled to
///        the requested spacing in its principal frame) and one grain of an initial
///        specimen at the label's position and orientation in the image.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "host/morphology/GrainBuilder.hpp"
#include "host/morphology/LabelVolume.hpp"
#include "host/morphology/MorphologyLibrary.hpp"

namespace grainlab {
namespace morphology {

/// \brief Options of import_label_volume().
struct VoxelImportOptions {
  /// \brief Level-set grid, surface nodes and seed for every grain (see build_grain).
  BuildOptions build;
  /// \brief Level-set grid spacing [m] of every imported grain; 0 keeps
  ///        build.cells_per_diameter (each grain then gets its own spacing).
  double spacing = 0;
  /// \brief A label with fewer voxels than this is an error (too coarse for a grain).
  int min_voxels = 27;
  /// \brief Labels to import, in this order; empty = every non-zero label, ascending.
  std::vector<uint32_t> only_labels;
  /// \brief Free text recorded in each grain's parameters JSON (the image file, say).
  std::string source;
};

/// \brief Import a labelled volume: one morphology per label (kind "voxel", parameters
///        JSON with label, voxel count, voxel size, image origin, source), and a
///        specimen with grain g = morphology g at the label's centroid with the label's
///        principal orientation, labels[g] = its label.
///
/// Each label's mask, cropped to its bounding box plus two voxels of background, is
/// turned into a signed distance at voxel centres by an exact Euclidean distance
/// transform of the mask and of its complement (signed_distance_of_mask: the zero set
/// lies on the voxel faces). build_grain_with_diameter (d_eq from the voxel count)
/// samples its trilinear interpolant in image coordinates [m] and returns the grain in
/// its principal frame, with that frame's centroid and rotation in the image. Labels are processed in
/// parallel (OpenMP); each label's work is independent, so the result does not depend on the thread count.
/// Label 0 (background) requested, a requested label without voxels, or a label with
/// fewer than min_voxels voxels throws grainlab::Error naming the label; so does a label
/// made of several disconnected parts (26-connected components: two blobs are not one
/// grain). A label whose bounding box touches the image border is imported (closed
/// along the border) with a warning naming it and the faces, appended to *warnings.
MorphologyLibrary import_label_volume(const LabelVolume& volume, const VoxelImportOptions& options,
                                      std::vector<std::string>* warnings = nullptr);

/// \brief Unit quaternion (w, x, y, z), w >= 0, of a proper rotation matrix (row-major).
///        Throws grainlab::Error when \p rotation is not orthonormal with det +1 (1e-6).
std::array<double, 4> quaternion_from_rotation(const std::array<double, 9>& rotation);

}  // namespace morphology
}  // namespace grainlab
