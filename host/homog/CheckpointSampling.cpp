#include "host/homog/CheckpointSampling.hpp"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>

namespace grainlab {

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
    s.cells[d] = std::atoi(part.c_str());
    require(s.cells[d] >= 1 && s.cells[d] <= 64, "--regions '", spec, "': counts must be in [1, 64]");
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

}  // namespace grainlab
