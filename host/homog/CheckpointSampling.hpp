/// \file CheckpointSampling.hpp
/// \brief `grainlab sample`: homogenize stored DEM states (checkpoints, e.g. the ones a
///        lab run writes) region by region into a material data set — the thesis'
///        self-consistent sampling (4.5.3): a DEM boundary value problem becomes one data
///        set trajectory per region (box or Gauss point).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "host/common/Error.hpp"
#include "host/dem/DemCheckpoint.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/fem/MaterialPoints.hpp"
#include "host/fem/StructuredMesh.hpp"
#include "host/homog/Homogenizer.hpp"
#include "host/homog/MaterialRows.hpp"
#include "host/io/MaterialDataSet.hpp"

namespace grainlab {

/// \brief Regions of a specimen's wall box: "whole" (one region), "boxes:NXxNYxNZ" (a grid
///        of boxes, grains by centroid) or "gauss:NXxNYxNZ" (the 2x2x2 Gauss points of each
///        hexahedron of an NX x NY x NZ mesh of the box, grains to the nearest point; the
///        region volumes are the Gauss weights).
struct SampleRegionSpec {
  std::string kind = "whole";
  std::array<int, 3> cells{1, 1, 1};
};

/// \brief Parse a region spec; throws grainlab::Error naming the spec and the valid forms.
SampleRegionSpec parse_sample_regions(const std::string& spec);

/// \brief The checkpoints of a lab run folder (<dir>/checkpoints/*.h5) in stage order, or
///        the given files when they are files. Throws naming a path that is neither.
std::vector<std::string> sample_inputs(const std::vector<std::string>& paths);

/// \brief Regions of `spec` for the box [lo, hi) and the given grain centroids.
RegionSet sample_regions(const SampleRegionSpec& spec, const RegionBox& box,
                         const std::vector<Vec3d>& positions);

/// \brief What sample_checkpoints() wrote.
struct SampleReport {
  int regions = 0;
  int states = 0;
  std::string output;
};

/// \brief Homogenize every checkpoint (specimen 0, a wall box) over the regions of `spec`
///        and write a material data set to `output`: one trajectory "region_<r>" per region,
///        one row per checkpoint in order. The strain of every row is the specimen's boundary
///        strain (L - L_ref) / L_ref against the box of the first checkpoint (or of
///        `reference` when given), on the box axes (Mandel, off-diagonals 0).
template <class ExecSpace = Kokkos::DefaultExecutionSpace>
SampleReport sample_checkpoints(const std::vector<std::string>& checkpoints, const SampleRegionSpec& spec,
                                const std::string& output, const std::string& reference = "") {
  require(!checkpoints.empty(), "grainlab sample: no checkpoint to sample");
  const auto box_of = [](const std::string& path) {
    const DemCheckpoint c = read_dem_checkpoint(path);
    const DemEngine<ExecSpace> e(c.morphologies, c.state);
    return specimen_wall_box(e, 0);
  };
  const RegionBox ref = box_of(reference.empty() ? checkpoints.front() : reference);
  dd::MaterialDataSet data;
  data.columns = dem_material_columns();
  data.provenance = {{"producer", "grainlab sample"},
                     {"regions", spec.kind},
                     {"reference", reference.empty() ? checkpoints.front() : reference}};
  SampleReport rep;
  rep.output = output;
  for (const std::string& path : checkpoints) {
    const DemCheckpoint c = read_dem_checkpoint(path);
    const DemEngine<ExecSpace> engine(c.morphologies, c.state);
    const RegionBox box = specimen_wall_box(engine, 0);
    const RegionSet regions = sample_regions(spec, box, engine.grains_to_host().position);
    if (rep.states == 0) {
      rep.regions = regions.size();
      for (int r = 0; r < regions.size(); ++r)
        data.add_trajectory("region_" + std::to_string(r), {}, {{"region", std::to_string(r)}});
    }
    require(regions.size() == rep.regions, "grainlab sample: '", path, "' gives ", regions.size(),
            " regions, the first checkpoint ", rep.regions);
    const std::vector<MicroState> states = homogenize(engine, regions);
    std::array<double, 6> eps{0, 0, 0, 0, 0, 0};
    for (int d = 0; d < 3; ++d)
      eps[d] = ((box.hi[d] - box.lo[d]) - (ref.hi[d] - ref.lo[d])) / (ref.hi[d] - ref.lo[d]);
    for (int r = 0; r < rep.regions; ++r) {
      std::vector<double> row;
      try {
        row = dem_material_row(states[r], eps);
      } catch (const Error& e) {
        throw Error(cat("grainlab sample: checkpoint '", path, "': ", e.what()));
      }
      auto& v = data.trajectories[static_cast<size_t>(r)].values;
      v.insert(v.end(), row.begin(), row.end());
    }
    ++rep.states;
  }
  dd::write_material_dataset(output, data);
  return rep;
}

}  // namespace grainlab
