/// \file DemCheckpoint.hpp
/// \brief DEM checkpoint file (HDF5, format "grainlab.dem_checkpoint", schema version 3;
///        docs/formats/dem-checkpoint.md): the complete DemEngineState (setup, grain
///        state, candidate lists, tangential histories, last pair results, clock) and the
///        morphology library, so that a restarted run continues bit for bit.
#pragma once

#include <string>
#include <vector>

#include "host/dem/DemEngineState.hpp"
#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace dem {

/// \brief "format" attribute of a DEM checkpoint.
constexpr const char* kDemCheckpointFormat = "grainlab.dem_checkpoint";
/// \brief The schema version this grainlab writes and reads (2: periodic cells and pair
///        images; 3: first moments of the pair forces). Version-1 files are still read, as
///        wall-bounded specimens; version-1 and -2 files get first moments from their mean
///        contact points (exact for one-node contacts) until the next force evaluation.
constexpr int kDemCheckpointSchemaVersion = 3;

/// \brief Contents of a checkpoint.
struct DemCheckpoint {
  DemEngineState state;
  std::vector<morphology::LevelSetGrain> morphologies;
};

/// \brief Write a checkpoint through AtomicFile (temporary name, then rename): a kill
///        during the write leaves the previous file at `path` intact.
void write_dem_checkpoint(const std::string& path, const DemEngineState& state,
                          const std::vector<morphology::LevelSetGrain>& morphologies);

/// \brief Largest |norm - 1| of an orientation quaternion a checkpoint may hold (the engine
///        normalises every step, so a sound file is within 1e-15).
constexpr double kCheckpointQuaternionTolerance = 1e-6;

/// \brief Refuse an impossible state read from `file`: a position, velocity, angular
///        velocity, orientation or wall point that is not finite, an orientation quaternion
///        whose norm differs from 1 by more than kCheckpointQuaternionTolerance (it is not
///        renormalised), a grain centre outside a wall of its specimen. grainlab::Error
///        naming the file, the dataset and the grain index.
void validate_dem_checkpoint_state(const DemEngineState& state, const std::string& file);

/// \brief Read a checkpoint. A different format or schema version, a missing group or
///        dataset, a wrong shape or inconsistent arrays, a dataset failing its checksum, an
///        impossible state (validate_dem_checkpoint_state): grainlab::Error naming the file
/// \brief 64-bit FNV-1a hash (16 hex digits) of every array and scalar of `state` (grains,
///        contact lists and history, last forces, walls, cells, clock, friction): equal
///        digests, equal continuations. Stored in checkpoints (attribute /state/state_digest)
///        and checked on read, so corrupted data that passes the per-chunk checksums (a
///        zeroed chunk together with its checksum) is refused; printed by `dem info`.
std::string dem_state_digest(const DemEngineState& state);

///        and the key.
DemCheckpoint read_dem_checkpoint(const std::string& path);

}  // namespace dem
}  // namespace grainlab
