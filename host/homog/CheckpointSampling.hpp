/// \file CheckpointSampling.hpp
/// \brief `grainlab sample`: homogenize stored DEM states (checkpoints, e.g. the ones a
///        lab run writes) region by region into a material data set — the thesis'
///        self-consistent sampling (4.5.3): a DEM boundary value problem becomes one data
///        set trajectory per region (box or Gauss point).
#pragma once

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "host/common/Error.hpp"
#include "host/dem/DemCheckpoint.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/dem/PeriodicStrain.hpp"
#include "host/fem/MaterialPoints.hpp"
#include "host/fem/StructuredMesh.hpp"
#include "host/homog/Homogenizer.hpp"
#include "host/homog/MaterialRows.hpp"
#include "host/homog/NodeContacts.hpp"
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
///        one row per checkpoint in order. The reference state is the first checkpoint (or
///        `reference` when given): its grain -> region map is kept for every checkpoint (a
///        region is a material point that follows its grains; volumes and centroids follow
///        the current box), and its grain positions and orientations are the reference of
///        the kinematic strain and curvature columns (gam_*, kap_*, Eqs. 6.35-6.36). The
///        strain columns eps_* are the specimen's boundary strain (L - L_ref) / L_ref
///        against the reference box, on the box axes (Mandel, off-diagonals 0).
///        A periodic specimen (single; --regions whole or boxes:NXxNYxNZ): the regions are
///        the cell or its sub-cells (regions_periodic_sub_cells; their faces at the
///        reference are the kinematic boundary, grains keep the sub-cell of the reference)
///        and eps_* the cell strain against the reference cell (periodic_mandel_strain).
///        With `contacts_prefix`, the per-node contact records of checkpoint k (in input
///        order) go to `<contacts_prefix>_<k>.h5` (write_node_contacts), restricted to the
///        pairs touching region `contacts_region` (of the reference map) when it is >= 0.
template <class ExecSpace = Kokkos::DefaultExecutionSpace>
SampleReport sample_checkpoints(const std::vector<std::string>& checkpoints, const SampleRegionSpec& spec,
                                const std::string& output, const std::string& reference = "",
                                const std::string& contacts_prefix = "", int contacts_region = -1) {
  require(!checkpoints.empty(), "grainlab sample: no checkpoint to sample");
  const std::string ref_path = reference.empty() ? checkpoints.front() : reference;
  const DemCheckpoint rc = read_dem_checkpoint(ref_path);
  const DemEngine<ExecSpace> ref_engine(rc.morphologies, rc.state);
  const bool periodic = ref_engine.cell(0).periodic != 0;
  require(!periodic || (spec.kind != "gauss" && ref_engine.n_specimens() == 1), "grainlab sample: '",
          ref_path,
          "' holds a periodic specimen: --regions whole (the cell) or boxes:NXxNYxNZ (sub-cells) of a single "
          "specimen are available, got '",
          spec.kind, "' with ", ref_engine.n_specimens(), " specimen(s)");
  const RegionBox ref = periodic ? RegionBox{} : specimen_wall_box(ref_engine, 0);
  const Mat3d ref_cell = cell_matrix(ref_engine.cell(0));
  const std::array<int, 3> sub = spec.kind == "boxes" ? spec.cells : std::array<int, 3>{1, 1, 1};
  RegionSet regions = periodic ? regions_periodic_sub_cells(ref_engine, sub)
                               : sample_regions(spec, ref, ref_engine.grains_to_host().position);
  Homogenizer<ExecSpace> homog(ref_engine, regions);
  // Kinematic columns only when every region has a boundary (at least 4 non-coplanar
  // grains at the reference); otherwise the rows keep the columns without them.
  bool kinematics = true;
  try {
    homog.set_reference(ref_engine);
  } catch (const Error& e) {
    kinematics = false;
    std::fprintf(stderr, "grainlab sample: no kinematic strain columns: reference checkpoint '%s': %s\n",
                 ref_path.c_str(), e.what());
  }
  dd::MaterialDataSet data;
  data.columns = dem_material_columns(kinematics);
  data.provenance = {{"producer", "grainlab sample"}, {"regions", spec.kind}, {"reference", ref_path}};
  SampleReport rep;
  rep.output = output;
  rep.regions = regions.size();
  require(contacts_region < regions.size(), "grainlab sample: --contacts-region ", contacts_region,
          " out of range (", regions.size(), " regions)");
  for (int r = 0; r < regions.size(); ++r)
    data.add_trajectory("region_" + std::to_string(r), {}, {{"region", std::to_string(r)}});
  for (const std::string& path : checkpoints) {
    const DemCheckpoint c = read_dem_checkpoint(path);
    const DemEngine<ExecSpace> engine(c.morphologies, c.state);
    require(engine.n_grains() == ref_engine.n_grains(), "grainlab sample: '", path, "' has ",
            engine.n_grains(), " grains, the reference '", ref_path, "' ", ref_engine.n_grains());
    require(engine.cell(0).periodic == ref_engine.cell(0).periodic, "grainlab sample: '", path, "' is ",
            periodic ? "wall-bounded" : "periodic", ", the reference '", ref_path, "' is not");
    std::array<double, 6> eps{0, 0, 0, 0, 0, 0};
    if (periodic) {
      const std::vector<RegionFrame> frames = periodic_sub_cell_frames(engine, sub);
      for (int r = 0; r < rep.regions; ++r) {
        const auto geo = frame_geometry(frames[size_t(r)]);
        homog.set_region_geometry(r, geo.first, geo.second);
      }
      eps = periodic_mandel_strain(engine.cell(0), ref_cell);
    } else {
      const RegionBox box = specimen_wall_box(engine, 0);
      const RegionSet now = sample_regions(spec, box, engine.grains_to_host().position);
      for (int r = 0; r < rep.regions; ++r) homog.set_region_geometry(r, now.volume[r], now.centroid[r]);
      for (int d = 0; d < 3; ++d)
        eps[d] = ((box.hi[d] - box.lo[d]) - (ref.hi[d] - ref.lo[d])) / (ref.hi[d] - ref.lo[d]);
    }
    const std::vector<MicroState> states = homog.compute(engine);
    if (!contacts_prefix.empty())
      write_node_contacts(contacts_prefix + "_" + std::to_string(rep.states) + ".h5",
                          node_contacts(engine, &regions.grain_region, contacts_region), engine.steps(),
                          engine.time());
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
