/// \file Regions.cpp
/// \brief Region builders for homogenization.
#include "host/homog/Regions.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace homog {

double RegionFrame::volume() const {
  return h[0] * (h[4] * h[8] - h[5] * h[7]) - h[1] * (h[3] * h[8] - h[5] * h[6]) +
         h[2] * (h[3] * h[7] - h[4] * h[6]);
}

std::array<double, 9> RegionFrame::inverse() const {
  const double iv = 1.0 / volume();
  // h^-1 = adj(h) / det h.
  return {
      iv * (h[4] * h[8] - h[5] * h[7]), iv * (h[2] * h[7] - h[1] * h[8]), iv * (h[1] * h[5] - h[2] * h[4]),
      iv * (h[5] * h[6] - h[3] * h[8]), iv * (h[0] * h[8] - h[2] * h[6]), iv * (h[2] * h[3] - h[0] * h[5]),
      iv * (h[3] * h[7] - h[4] * h[6]), iv * (h[1] * h[6] - h[0] * h[7]), iv * (h[0] * h[4] - h[1] * h[3])};
}

Vec3d RegionFrame::fractional(const Vec3d& x) const {
  const double d[3] = {x[0] - origin[0], x[1] - origin[1], x[2] - origin[2]};
  const std::array<double, 9> a = inverse();
  Vec3d s;
  for (int i = 0; i < 3; ++i) s[i] = a[3 * i] * d[0] + a[3 * i + 1] * d[1] + a[3 * i + 2] * d[2];
  return s;
}

void RegionSet::validate(int n_grains, const std::string& where) const {
  require(static_cast<int>(grain_region.size()) == n_grains, where, ": the region set maps ",
          grain_region.size(), " grains, the engine has ", n_grains);
  require(centroid.size() == volume.size(), where, ": ", volume.size(), " region volumes but ",
          centroid.size(), " centroids");
  for (int r = 0; r < size(); ++r)
    require(std::isfinite(volume[r]) && volume[r] > 0.0, where, ": region ", r, " has volume ", volume[r],
            " (must be positive and finite)");
  require(cells.empty() || cells.size() == volume.size(), where, ": ", cells.size(), " region cells for ",
          volume.size(), " regions");
  for (size_t r = 0; r < cells.size(); ++r)
    require(cells[r].volume() > 0.0, where, ": region ", r,
            " has an empty cell (hi must exceed lo on every axis)");
  require(frames.empty() || frames.size() == volume.size(), where, ": ", frames.size(), " region frames for ",
          volume.size(), " regions");
  for (size_t r = 0; r < frames.size(); ++r)
    require(frames[r].volume() > 0.0, where, ": region ", r,
            " has a degenerate or inverted frame (det h = ", frames[r].volume(), ")");
  for (int g = 0; g < n_grains; ++g)
    require(grain_region[g] >= -1 && grain_region[g] < size(), where, ": grain ", g,
            " is assigned to region ", grain_region[g], ", but there are ", size(), " regions (-1: none)");
}

RegionSet regions_whole_specimens(const std::vector<int>& grain_specimen, const std::vector<Vec3d>& positions,
                                  const std::vector<double>& grain_volume,
                                  const std::vector<double>& volumes) {
  RegionSet rs;
  rs.grain_region = grain_specimen;
  rs.volume = volumes;
  const int nr = static_cast<int>(volumes.size());
  std::vector<double> vs(nr, 0.0);
  rs.centroid.assign(nr, Vec3d{0, 0, 0});
  for (size_t g = 0; g < positions.size(); ++g) {
    const int s = grain_specimen[g];
    require(s >= 0 && s < nr, "regions_whole_specimens: grain ", g, " belongs to specimen ", s, ", but ", nr,
            " specimen volumes were given");
    vs[s] += grain_volume[g];
    for (int d = 0; d < 3; ++d) rs.centroid[s][d] += grain_volume[g] * positions[g][d];
  }
  for (int s = 0; s < nr; ++s)
    if (vs[s] > 0)
      for (int d = 0; d < 3; ++d) rs.centroid[s][d] /= vs[s];
  rs.validate(static_cast<int>(positions.size()), "regions_whole_specimens");
  return rs;
}

RegionSet regions_from_boxes(const std::vector<Vec3d>& positions, const std::vector<RegionBox>& boxes) {
  RegionSet rs;
  for (size_t b = 0; b < boxes.size(); ++b) {
    const RegionBox& x = boxes[b];
    require(x.hi[0] > x.lo[0] && x.hi[1] > x.lo[1] && x.hi[2] > x.lo[2], "regions_from_boxes: box ", b,
            " is empty (hi must exceed lo on every axis)");
    rs.volume.push_back(x.volume());
    rs.centroid.push_back({0.5 * (x.lo[0] + x.hi[0]), 0.5 * (x.lo[1] + x.hi[1]), 0.5 * (x.lo[2] + x.hi[2])});
  }
  rs.cells = boxes;
  rs.grain_region.assign(positions.size(), -1);
  for (size_t g = 0; g < positions.size(); ++g)
    for (size_t b = 0; b < boxes.size(); ++b)
      if (boxes[b].contains(positions[g])) {
        rs.grain_region[g] = static_cast<int>(b);
        break;
      }
  rs.validate(static_cast<int>(positions.size()), "regions_from_boxes");
  return rs;
}

RegionSet regions_from_gauss_points(const std::vector<Vec3d>& positions, const std::vector<Vec3d>& points,
                                    const std::vector<double>& weights) {
  require(points.size() == weights.size(), "regions_from_gauss_points: ", points.size(), " points but ",
          weights.size(), " weights");
  require(!points.empty() || positions.empty(), "regions_from_gauss_points: no Gauss points");
  RegionSet rs;
  rs.volume = weights;
  rs.centroid = points;
  rs.grain_region.assign(positions.size(), -1);
  for (size_t g = 0; g < positions.size(); ++g) {
    double best = INFINITY;
    for (size_t q = 0; q < points.size(); ++q) {
      double d2 = 0;
      for (int d = 0; d < 3; ++d) d2 += (positions[g][d] - points[q][d]) * (positions[g][d] - points[q][d]);
      if (d2 < best) {
        best = d2;
        rs.grain_region[g] = static_cast<int>(q);
      }
    }
  }
  rs.validate(static_cast<int>(positions.size()), "regions_from_gauss_points");
  return rs;
}

std::vector<RegionBox> tensor_grid_cells(const std::vector<Vec3d>& points, const RegionBox& domain) {
  require(domain.volume() > 0.0, "tensor_grid_cells: the domain box is empty");
  std::array<std::vector<double>, 3> axis;
  for (int d = 0; d < 3; ++d) {
    const double tol = 1e-9 * (domain.hi[d] - domain.lo[d]);
    for (const Vec3d& p : points) axis[d].push_back(p[d]);
    std::sort(axis[d].begin(), axis[d].end());
    axis[d].erase(std::unique(axis[d].begin(), axis[d].end(),
                              [tol](double a, double b) { return std::fabs(a - b) <= tol; }),
                  axis[d].end());
  }
  require(points.size() == axis[0].size() * axis[1].size() * axis[2].size(),
          "tensor_grid_cells: ", points.size(), " points are not a tensor grid (", axis[0].size(), " x ",
          axis[1].size(), " x ", axis[2].size(), " distinct coordinates)");
  std::vector<RegionBox> cells(points.size());
  for (size_t q = 0; q < points.size(); ++q)
    for (int d = 0; d < 3; ++d) {
      const std::vector<double>& a = axis[d];
      require(points[q][d] > domain.lo[d] && points[q][d] < domain.hi[d], "tensor_grid_cells: point ", q,
              " lies outside the domain box on axis ", d);
      size_t k = 0;
      while (k + 1 < a.size() && std::fabs(a[k] - points[q][d]) > std::fabs(a[k + 1] - points[q][d])) ++k;
      cells[q].lo[d] = k == 0 ? domain.lo[d] : 0.5 * (a[k - 1] + a[k]);
      cells[q].hi[d] = k + 1 == a.size() ? domain.hi[d] : 0.5 * (a[k] + a[k + 1]);
    }
  return cells;
}

}  // namespace homog
}  // namespace grainlab
