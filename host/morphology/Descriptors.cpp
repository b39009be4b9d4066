/// \file Descriptors.cpp
/// \brief Shape descriptors and library statistics.
#include "host/morphology/Descriptors.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>

#include "host/common/Error.hpp"
#include "host/morphology/ConvexHull.hpp"
#include "host/morphology/MassProperties.hpp"

namespace grainlab {
namespace morphology {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

ShapeDescriptors compute_descriptors(double volume, double surface_area, const TriangleMesh& body_mesh) {
  require(volume > 0 && surface_area > 0, "shape descriptors: volume and surface area must be positive (got ",
          volume, ", ", surface_area, ")");
  require(body_mesh.vertices.size() >= 4, "shape descriptors: the surface mesh has fewer than 4 vertices");
  ShapeDescriptors d;
  d.equivalent_diameter = std::cbrt(6.0 * volume / kPi);
  d.surface_area = surface_area;
  d.sphericity = std::cbrt(kPi) * std::pow(6.0 * volume, 2.0 / 3.0) / surface_area;
  Vec3d lo = body_mesh.vertices[0], hi = lo;
  for (const auto& v : body_mesh.vertices)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], v[a]);
      hi[a] = std::max(hi[a], v[a]);
    }
  Vec3d ext{hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  std::sort(ext.begin(), ext.end(), std::greater<double>());
  d.extents = ext;
  d.elongation = ext[1] / ext[0];
  d.flatness = ext[2] / ext[1];
  const double hull =
      convex_hull(body_mesh.vertices, "shape descriptors (convex hull of the surface)").volume;
  d.convexity = std::min(1.0, mesh_volume(body_mesh) / hull);
  return d;
}

ShapeDescriptors compute_descriptors(const LevelSetGrain& grain) {
  const MassProperties mp = compute_mass_properties(grain.grid, grain.phi, "grain descriptors");
  return compute_descriptors(mp.volume, mp.surface_area, extract_surface(grain));
}

namespace {

DescriptorStatistics stats_of(const std::vector<double>& v) {
  DescriptorStatistics s;
  const double n = double(v.size());
  double sum = 0;
  s.min = std::numeric_limits<double>::infinity();
  s.max = -std::numeric_limits<double>::infinity();
  for (double x : v) {
    sum += x;
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
  }
  s.mean = sum / n;
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(ss / (n - 1)) : 0.0;
  return s;
}

}  // namespace

LibraryStatistics library_statistics(const std::vector<LevelSetGrain>& grains) {
  require(!grains.empty(), "library statistics: the library has no grains");
  LibraryStatistics st;
  st.count = int(grains.size());
  auto column = [&](const std::function<double(const LevelSetGrain&)>& f) {
    std::vector<double> v;
    v.reserve(grains.size());
    for (const auto& g : grains) v.push_back(f(g));
    return stats_of(v);
  };
  st.equivalent_diameter = column([](const LevelSetGrain& g) { return g.descriptors.equivalent_diameter; });
  st.volume = column([](const LevelSetGrain& g) { return g.volume; });
  st.surface_area = column([](const LevelSetGrain& g) { return g.descriptors.surface_area; });
  st.sphericity = column([](const LevelSetGrain& g) { return g.descriptors.sphericity; });
  st.elongation = column([](const LevelSetGrain& g) { return g.descriptors.elongation; });
  st.flatness = column([](const LevelSetGrain& g) { return g.descriptors.flatness; });
  st.convexity = column([](const LevelSetGrain& g) { return g.descriptors.convexity; });
  st.bounding_radius = column([](const LevelSetGrain& g) { return g.bounding_radius; });
  st.nodes = column([](const LevelSetGrain& g) { return double(g.nodes.size()); });
  st.grid_points = column([](const LevelSetGrain& g) { return double(g.grid.size()); });
  return st;
}

std::string to_json(const LibraryStatistics& s) {
  auto j = [](const DescriptorStatistics& d) {
    return nlohmann::json{{"mean", d.mean}, {"std", d.std}, {"min", d.min}, {"max", d.max}};
  };
  nlohmann::json out{{"count", s.count},
                     {"equivalent_diameter", j(s.equivalent_diameter)},
                     {"volume", j(s.volume)},
                     {"surface_area", j(s.surface_area)},
                     {"sphericity", j(s.sphericity)},
                     {"elongation", j(s.elongation)},
                     {"flatness", j(s.flatness)},
                     {"convexity", j(s.convexity)},
                     {"bounding_radius", j(s.bounding_radius)},
                     {"nodes", j(s.nodes)},
                     {"grid_points", j(s.grid_points)}};
  return out.dump();
}

}  // namespace morphology
}  // namespace grainlab
