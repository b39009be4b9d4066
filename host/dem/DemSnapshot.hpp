/// \file DemSnapshot.hpp
/// \brief DEM snapshots for ParaView: one HDF5 file (grains, surface nodes in the world
///        frame, contact network, walls) plus an XDMF 3 file that describes it, and a
///        temporal-collection XDMF index over a series of snapshots. Layout and schema:
///        docs/formats/dem-snapshot.md.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace dem {

/// \brief Schema version of the snapshot files written by write_dem_snapshot().
constexpr int64_t kDemSnapshotSchemaVersion = 1;
/// \brief Value of the root attribute "format" of a snapshot file.
constexpr const char* kDemSnapshotFormat = "grainlab.dem_snapshot";

/// \brief Everything a snapshot holds, copied to the host (see dem_snapshot_data()).
struct DemSnapshotData {
  double time = 0;   ///< simulated time [s]
  int64_t step = 0;  ///< steps taken
  double dt = 0;     ///< time step [s] (0 when unknown)
  DemHostGrains grains;
  DemHostContacts contacts;
  std::vector<Vec3d> wall_point;   ///< current point of each wall's plane [m]
  std::vector<Vec3d> wall_normal;  ///< unit normal into the specimen
  std::vector<int> wall_specimen;  ///< specimen of each wall
  std::vector<Vec3d> wall_force;   ///< force of the grains on each wall [N] (may be empty)
};

/// \brief What write_dem_snapshot() writes besides the grains and walls.
struct DemSnapshotOptions {
  bool surface_nodes = true;  ///< /surface: every surface node in the world frame (large: 36 B per node)
  bool contacts = true;       ///< /contacts: the contact network
};

/// \brief Contact-network quantities derived from the contacts and grain positions.
struct DemContactNetwork {
  std::vector<double> normal_force;     ///< f . n [N] (positive: the contact pushes first away from second)
  std::vector<Vec3d> tangential_force;  ///< f - (f . n) n [N]
  std::vector<Vec3d> branch;            ///< x_second - x_first [m]
  std::vector<Vec3d> branch_first;      ///< contact point - x_first [m]
  std::vector<Vec3d> branch_second;     ///< contact point - x_second [m]
};

/// \brief Split each contact force into normal and tangential parts and form the branch
///        vectors. Throws grainlab::Error naming the contact when a grain index is out of range.
DemContactNetwork dem_contact_network(const DemHostGrains& grains, const DemHostContacts& contacts);

/// \brief World positions x_g + R(q_g) p of every surface node p of every grain g (grain
///        by grain, nodes in morphology order); grain id and specimen per node go to
///        *grain_of_node and *specimen_of_node when given.
std::vector<Vec3d> dem_surface_nodes_world(const DemHostGrains& grains,
                                           const std::vector<morphology::LevelSetGrain>& morphologies,
                                           std::vector<int>* grain_of_node = nullptr,
                                           std::vector<int>* specimen_of_node = nullptr);

/// \brief Snapshot of an engine's current state through its public API (grains, contacts,
///        walls: normals and specimens from setup().walls, points from wall_position()).
template <class Engine>
DemSnapshotData dem_snapshot_data(const Engine& engine) {
  DemSnapshotData d;
  d.time = engine.time();
  d.step = engine.steps();
  d.dt = engine.dt();
  d.grains = engine.grains_to_host();
  d.contacts = engine.contacts_to_host();
  const auto& walls = engine.setup().walls;
  const int nw = static_cast<int>(walls.size());
  d.wall_point.resize(nw);
  d.wall_normal.resize(nw);
  d.wall_specimen.resize(nw);
  for (int w = 0; w < nw; ++w) {
    d.wall_point[w] = engine.wall_position(w);
    d.wall_normal[w] = walls[w].normal;
    d.wall_specimen[w] = walls[w].specimen;
  }
  d.wall_force = engine.wall_forces();
  return d;
}

/// \brief The part of `all` that belongs to specimen `specimen`: its grains (renumbered in
///        order, their specimen index kept), the contacts between them (first and second
///        renumbered) and its walls. E.g. the diagnostic snapshot of one failed specimen of
///        a large batch. Throws naming the specimen when it has no grain.
DemSnapshotData dem_snapshot_of_specimen(const DemSnapshotData& all, int specimen);

/// \brief Write `<base>.h5` (schema kDemSnapshotSchemaVersion) and `<base>.xdmf` (XDMF 3,
///        HDF5 paths relative to the XDMF file), each through AtomicFile (temp + rename).
///        Throws grainlab::Error naming the file, or the grain whose morphology id is not
///        in `morphologies`.
void write_dem_snapshot(const std::string& base, const DemSnapshotData& data,
                        const std::vector<morphology::LevelSetGrain>& morphologies,
                        const DemSnapshotOptions& options = {});

/// \brief Write a temporal-collection XDMF at `xdmf_path` that xi:includes the snapshot
///        XDMF files (time, path) in the given order, so ParaView opens the series as one
///        animation. The snapshots must lie in the directory of `xdmf_path` (their HDF5
///        paths are relative to it) and exist; times must not decrease. Atomic.
void write_dem_series_index(const std::string& xdmf_path,
                            const std::vector<std::pair<double, std::string>>& time_and_snapshot_xdmf);

}  // namespace dem
}  // namespace grainlab
