#include "host/homog/CheckpointSampling.hpp"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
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
namespace homog {

SampleRegionSpec parse_sample_regions(const std::string& spec) {
  SampleRegionSpec s;
  const std::string forms = "valid: whole, boxes:NXxNYxNZ, gauss:NXxNYxNZ (e.g. boxes:2x2x2, gauss:1x1x1)";
  if (spec == "whole") return s;
  const auto colon = spec.find(':');
  require(colon != std::string::npos, "--regions '", spec, "' is not a region spec; ", forms);
  s.kind = spec.substr(0, colon);
  require(s.kind == "boxes" || s.kind == "gauss", "--regions '", spec, "': unknown kind '", s.kind, "'; ",
          forms);
  std::string rest = spec.substr(colon + 1);
  for (int d = 0; d < 3; ++d) {
    const auto x = rest.find('x');
    const std::string part = d < 2 ? rest.substr(0, x) : rest;
    require((d == 2 || x != std::string::npos) && !part.empty() &&
                part.find_first_not_of("0123456789") == std::string::npos,
            "--regions '", spec, "': expected three positive integers NXxNYxNZ; ", forms);
    s.cells[d] = static_cast<int>(parse_int_in(part, 1, 64, cat("--regions '", spec, "': count ", "xyz"[d])));
    if (d < 2) rest = rest.substr(x + 1);
  }
  return s;
}

std::vector<std::string> sample_inputs(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (const std::string& p : paths) {
    struct stat st;
    require(::stat(p.c_str(), &st) == 0, "grainlab sample: '", p, "' does not exist");
    if (!S_ISDIR(st.st_mode)) {
      out.push_back(p);
      continue;
    }
    const std::string dir = p + "/checkpoints";
    DIR* d = ::opendir(dir.c_str());
    require(d != nullptr, "grainlab sample: '", p,
            "' is a folder without checkpoints/ (not a lab run folder)");
    std::vector<std::pair<long, std::string>> found;
    while (const dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() < 4 || n.substr(n.size() - 3) != ".h5") continue;
      found.emplace_back(std::atol(n.c_str()), dir + "/" + n);  // "<k>_<stage>[...].h5": stage index first
    }
    ::closedir(d);
    std::sort(found.begin(), found.end());
    require(!found.empty(), "grainlab sample: '", dir, "' holds no checkpoint");
    for (const auto& f : found) out.push_back(f.second);
  }
  return out;
}

RegionSet sample_regions(const SampleRegionSpec& spec, const RegionBox& box,
                         const std::vector<Vec3d>& positions) {
  const Vec3d size{box.hi[0] - box.lo[0], box.hi[1] - box.lo[1], box.hi[2] - box.lo[2]};
  if (spec.kind == "gauss") {
    const fem::Mesh mesh =
        fem::box_mesh(size[0], size[1], size[2], spec.cells[0], spec.cells[1], spec.cells[2]);
    const fem::MaterialPoints mp = fem::build_material_points(mesh);
    std::vector<Vec3d> pts(static_cast<size_t>(mp.count()));
    for (size_t e = 0; e < pts.size(); ++e)
      for (int d = 0; d < 3; ++d) pts[e][d] = box.lo[d] + mp.position[3 * e + d];
    RegionSet r = regions_from_gauss_points(positions, pts, mp.weight);
    r.cells = tensor_grid_cells(pts, box);  // element octants: the kinematic boundary of each point
    return r;
  }
  std::vector<RegionBox> boxes;
  const std::array<int, 3> n = spec.kind == "boxes" ? spec.cells : std::array<int, 3>{1, 1, 1};
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        RegionBox b;
        const int idx[3] = {i, j, k};
        for (int d = 0; d < 3; ++d) {
          b.lo[d] = box.lo[d] + size[d] * idx[d] / n[d];
          // The last box of a row is closed at the wall, so a grain touching it still counts.
          b.hi[d] =
              idx[d] + 1 == n[d] ? box.hi[d] + 1e-9 * size[d] : box.lo[d] + size[d] * (idx[d] + 1) / n[d];
        }
        boxes.push_back(b);
      }
  RegionSet r = regions_from_boxes(positions, boxes);
  // Region volumes and cells are the boxes' (without the closing margin).
  for (size_t b = 0; b < boxes.size(); ++b) {
    r.volume[b] = (size[0] / n[0]) * (size[1] / n[1]) * (size[2] / n[2]);
    for (int d = 0; d < 3; ++d) r.cells[b].hi[d] = std::min(r.cells[b].hi[d], box.hi[d]);
  }
  return r;
}

template <class ExecSpace>
SampleReport sample_checkpoints(const std::vector<std::string>& checkpoints, const SampleRegionSpec& spec,
                                const std::string& output, const std::string& reference,
                                const std::string& contacts_prefix, int contacts_region) {
  require(!checkpoints.empty(), "grainlab sample: no checkpoint to sample");
  const std::string ref_path = reference.empty() ? checkpoints.front() : reference;
  const dem::DemCheckpoint rc = dem::read_dem_checkpoint(ref_path);
  const dem::DemEngine<ExecSpace> ref_engine(rc.morphologies, rc.state);
  const bool periodic = ref_engine.cell(0).periodic != 0;
  require(!periodic || (spec.kind != "gauss" && ref_engine.n_specimens() == 1), "grainlab sample: '",
          ref_path,
          "' holds a periodic specimen: --regions whole (the cell) or boxes:NXxNYxNZ (sub-cells) of a single "
          "specimen are available, got '",
          spec.kind, "' with ", ref_engine.n_specimens(), " specimen(s)");
  const RegionBox ref = periodic ? RegionBox{} : specimen_wall_box(ref_engine, 0);
  const dem::Mat3d ref_cell = dem::cell_matrix(ref_engine.cell(0));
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
  io::MaterialDataSet data;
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
    const dem::DemCheckpoint c = dem::read_dem_checkpoint(path);
    const dem::DemEngine<ExecSpace> engine(c.morphologies, c.state);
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
      eps = dem::periodic_mandel_strain(engine.cell(0), ref_cell);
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
  io::write_material_dataset(output, data);
  return rep;
}

#define GRAINLAB_SAMPLE_CHECKPOINTS_INSTANTIATE(Space)                                            \
  template SampleReport sample_checkpoints<Space>(const std::vector<std::string>&, const SampleRegionSpec&, \
                                                  const std::string&, const std::string&, const std::string&, int);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_SAMPLE_CHECKPOINTS_INSTANTIATE)
#undef GRAINLAB_SAMPLE_CHECKPOINTS_INSTANTIATE

}  // namespace homog
}  // namespace grainlab
