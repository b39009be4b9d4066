/// \file MorphologyLibrary.hpp
/// \brief The morphology library file (HDF5, format "grainlab.morphology", schema
///        version 1; docs/formats/morphology-library.md): all grain shapes as
///        concatenated arrays with per-morphology offsets (the device layout), plus an
///        optional specimen whose grains reference a morphology id.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {

namespace io {
namespace h5 {
class Location;
}  // namespace h5
}  // namespace io

namespace morphology {

/// \brief "format" attribute of a morphology library file.
constexpr const char* kMorphologyFormat = "grainlab.morphology";
/// \brief The schema version this grainlab writes and reads.
constexpr int kMorphologySchemaVersion = 1;

/// \brief Grains of an initial specimen: grain g is morphology morphology_ids[g] placed
///        with its body origin (the centroid) at positions[g] and rotated by the unit
///        quaternion quaternions[g] = (w, x, y, z): x_world = position + R(q) x_body.
struct SpecimenGrains {
  std::vector<Vec3d> positions;                    ///< [m]
  std::vector<std::array<double, 4>> quaternions;  ///< (w, x, y, z), unit norm
  std::vector<int32_t> morphology_ids;             ///< index into MorphologyLibrary::grains
  std::vector<int64_t> labels;                     ///< image label of each grain (voxel import), or empty
  /// \brief Number of grains.
  size_t size() const { return positions.size(); }
};

/// \brief A set of grain shapes and, optionally, a specimen made of them.
struct MorphologyLibrary {
  std::vector<LevelSetGrain> grains;       ///< morphology id = index
  std::optional<SpecimenGrains> specimen;  ///< present when the library is also an initial specimen
  std::string provenance;                  ///< free text: program, command, inputs
};

/// \brief Throw grainlab::Error naming the morphology (index, kind) or specimen key
///        when the library is inconsistent: grid sizes, non-finite values, NaN in phi,
///        non-positive spacing or volume, specimen array lengths, morphology ids out of
///        range, quaternions not of unit norm (tolerance 1e-6).
void validate_morphology_library(const MorphologyLibrary& library, const std::string& what);

/// \brief Validate, then write the library to \p path through AtomicFile (temporary
///        file, then rename): a crash never leaves a half-written library behind.
void write_morphology_library(const std::string& path, const MorphologyLibrary& library);

/// \brief Validate, then write the library into an open HDF5 group (or file root) of
///        another file, with its own format/schema attributes on that group (used to
///        embed a library, e.g. in DEM checkpoints).
void write_morphology_library(const io::h5::Location& group, const MorphologyLibrary& library);

/// \brief Read and validate a library embedded in a group by the overload above.
MorphologyLibrary read_morphology_library(const io::h5::Location& group);

/// \brief Read and validate a library. Values come back bit for bit as written. A
///        missing dataset, a wrong shape, inconsistent offsets, NaN in phi, a wrong
///        format or schema version, a truncated file: each is a grainlab::Error naming
///        the file and the key (and the morphology, where one is at fault).
MorphologyLibrary read_morphology_library(const std::string& path);

}  // namespace morphology
}  // namespace grainlab
