/// \file LabelVolume.hpp
/// \brief Labelled 3D images (segmented XRCT): one integer label per voxel, 0 is
///        background. Two on-disk forms, both documented in docs/formats/label-volume.md:
///        raw little-endian data after a short text header ("GRAINLAB-LABELS"), and HDF5.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace morphology {

/// \brief A labelled voxel volume. Voxel (i,j,k) occupies the box
///        [origin + v*(i,j,k), origin + v*(i+1,j+1,k+1)] (v = voxel_size per axis), so
///        its centre is origin + v*(i+1/2, j+1/2, k+1/2). Labels are x-fastest:
///        labels[i + nx*(j + ny*k)]. Label 0 is background (pore space).
struct LabelVolume {
  std::array<int, 3> dims{0, 0, 0};  ///< voxels along x, y, z
  Vec3d voxel_size{0, 0, 0};         ///< voxel edge lengths along x, y, z [m]
  Vec3d origin{0, 0, 0};             ///< low corner of voxel (0,0,0) [m]
  std::vector<uint32_t> labels;      ///< dims[0]*dims[1]*dims[2] labels
  /// \brief Number of voxels.
  int64_t size() const { return int64_t(dims[0]) * dims[1] * dims[2]; }
  /// \brief Linear index of voxel (i,j,k).
  int64_t index(int i, int j, int k) const { return i + int64_t(dims[0]) * (j + int64_t(dims[1]) * k); }
};

/// \brief Magic word that opens a raw label file.
constexpr const char* kLabelRawMagic = "GRAINLAB-LABELS";
/// \brief Raw label-file header version written and read by this grainlab.
constexpr int kLabelRawVersion = 1;
/// \brief HDF5 label-file "format" attribute and schema version.
constexpr const char* kLabelH5Format = "grainlab.labels";
constexpr int kLabelH5Version = 1;

/// \brief Throw grainlab::Error unless dims, voxel size, origin and label count agree.
///        \p what names the volume in the message (a file name, say).
void validate_label_volume(const LabelVolume& volume, const std::string& what);

/// \brief Read a label volume, raw-with-header or HDF5, recognised by the file's first
///        bytes (not its name). Every inconsistency (bad magic, unknown version, missing
///        key, wrong dtype, short data) is a grainlab::Error naming the file and key.
LabelVolume read_label_volume(const std::string& path);

/// \brief Write the raw form (text header + little-endian labels) through AtomicFile.
///        \p bytes_per_label is 1, 2 or 4; a label that does not fit is an error.
void write_label_volume_raw(const std::string& path, const LabelVolume& volume, int bytes_per_label);

/// \brief Write the HDF5 form through AtomicFile, with the narrowest unsigned type that
///        holds the largest label.
void write_label_volume_h5(const std::string& path, const LabelVolume& volume);

}  // namespace morphology
}  // namespace grainlab
