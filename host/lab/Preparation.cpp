/// \file Preparation.cpp
/// \brief Insertion and pluviation setups (see Preparation.hpp).
#include "host/lab/Preparation.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include "host/common/Error.hpp"
#include "host/dem/LatticePacking.hpp"
#include "host/morphology/GrainOverlap.hpp"
#include "kernels/Quaternion.hpp"

namespace grainlab {
namespace lab {

namespace {

constexpr double kPi = 3.14159265358979323846;

dem::DemSetup box_base(const LabInputs& in, const std::string& name) {
  require(!in.morphologies.empty(), "lab stage '", name, "': the morphology library is empty");
  dem::DemSetup s;
  s.materials.push_back(in.material);
  dem::DemMaterial wall = in.material;
  wall.name = in.material.name + "_wall";
  wall.friction = false;
  wall.mu = 0.0;
  s.materials.push_back(wall);
  s.config = in.config;
  s.specimens = {dem::DemSpecimen{}};
  return s;
}

void add_box_walls(dem::DemSetup& s, const Vec3d& lo, const Vec3d& hi) {
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      dem::DemWall w;
      w.material = kLabWallMaterial;
      w.normal = {0, 0, 0};
      w.normal[a] = side == 0 ? 1.0 : -1.0;
      w.point = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
      w.point[a] = side == 0 ? lo[a] : hi[a];
      s.walls.push_back(w);
    }
}

double mean_volume(const std::vector<morphology::LevelSetGrain>& m) {
  double v = 0.0;
  for (const auto& g : m) v += g.volume / m.size();
  return v;
}

double max_radius(const std::vector<morphology::LevelSetGrain>& m) {
  double r = 0.0;
  for (const auto& g : m) r = std::max(r, g.bounding_radius);
  return r;
}

/// Whether every surface node of `g` at `x`, orientation `q`, lies in [0, box].
bool nodes_inside_box(const morphology::LevelSetGrain& g, const std::array<double, 4>& q, const Vec3d& x,
                      const Vec3d& box) {
  const Quat u{q[0], q[1], q[2], q[3]};
  for (const Vec3d& n : g.nodes) {
    const Vec3 w = rotate(u, Vec3{n[0], n[1], n[2]});
    const double p[3] = {x[0] + w.x, x[1] + w.y, x[2] + w.z};
    for (int a = 0; a < 3; ++a)
      if (p[a] < 0.0 || p[a] > box[a]) return false;
  }
  return true;
}

}  // namespace

double mean_grain_diameter(const dem::DemSetup& s, const std::vector<morphology::LevelSetGrain>& m, int specimen) {
  double d = 0.0;
  size_t n = 0;
  for (const dem::DemGrain& g : s.grains)
    if (specimen < 0 || g.specimen == specimen) {
      d += std::cbrt(6.0 * m[g.morphology].volume / kPi);
      ++n;
    }
  return n == 0 ? 0.0 : d / n;
}

double total_grain_volume(const dem::DemSetup& s, const std::vector<morphology::LevelSetGrain>& m, int specimen) {
  double v = 0.0;
  for (const dem::DemGrain& g : s.grains)
    if (specimen < 0 || g.specimen == specimen) v += m[g.morphology].volume;
  return v;
}

bool insertion_place_free(const std::vector<morphology::LevelSetGrain>& morphologies,
                          const std::vector<dem::DemGrain>& placed, int m, const Vec3d& x,
                          const std::function<Vec3d(const Vec3d&)>& image,
                          const std::function<std::array<double, 4>()>& draw, std::array<double, 4>& orientation,
                          bool& oriented) {
  const morphology::LevelSetGrain& a = morphologies[m];
  const bool sphere = morphology::fills_bounding_sphere(a);
  std::vector<std::pair<size_t, Vec3d>> near;  // placed grains within reach, their centre differences
  for (size_t k = 0; k < placed.size(); ++k) {
    const Vec3d d = image({placed[k].position[0] - x[0], placed[k].position[1] - x[1], placed[k].position[2] - x[2]});
    const double reach = a.bounding_radius + morphologies[placed[k].morphology].bounding_radius;
    if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] >= reach * reach) continue;
    if (sphere && morphology::fills_bounding_sphere(morphologies[placed[k].morphology])) return false;
    near.emplace_back(k, d);
  }
  if (near.empty()) return true;
  if (!oriented) orientation = draw();
  oriented = true;
  for (const auto& [k, d] : near)
    if (morphology::level_sets_overlap(a, orientation, morphologies[placed[k].morphology], placed[k].orientation, d))
      return false;
  return true;
}

dem::DemSetup insertion_setup(const LabInputs& in, const InsertStage& st, const std::string& name) {
  dem::DemSetup s = box_base(in, name);
  const int n = st.grains;
  Vec3d box = {st.box[0], st.box[1], st.box[2]};
  if (!(box[0] > 0 && box[1] > 0 && box[2] > 0)) {
    const double side = std::cbrt(n * mean_volume(in.morphologies) / st.solid_fraction);
    box = {side, side, side};
  }
  std::mt19937_64 rng(in.seed);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(in.morphologies.size()) - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int attempts = 0;
  while (static_cast<int>(s.grains.size()) < n) {
    const int morph = pick(rng);
    const morphology::LevelSetGrain& grain = in.morphologies[morph];
    const double r = grain.bounding_radius;
    // Centres inset by the bounding radius for a sphere; an elongated grain's centre only
    // by half its short extent, with an orientation drawn first and every surface node
    // inside the box.
    const bool sphere = morphology::fills_bounding_sphere(grain);
    const double inset = sphere || !(grain.descriptors.extents[2] > 0) ? r : 0.5 * grain.descriptors.extents[2];
    for (int a = 0; a < 3; ++a)
      require(box[a] > 2.0 * r, "lab stage '", name, "': box side ", "xyz"[a], " = ", box[a],
              " m is smaller than a grain's bounding diameter ", 2.0 * r, " m");
    bool placed = false;
    while (!placed) {
      require(attempts < st.max_attempts, "lab stage '", name, "': random insertion placed only ",
              s.grains.size(), " of ", n, " grains in max_attempts = ", st.max_attempts,
              " attempts; lower solid_fraction or enlarge box");
      ++attempts;
      Vec3d x;
      for (int a = 0; a < 3; ++a) x[a] = inset + u(rng) * (box[a] - 2.0 * inset);
      std::array<double, 4> q;
      bool oriented = !sphere;
      if (oriented) {
        q = dem::random_unit_quaternion(rng);
        if (!nodes_inside_box(grain, q, x, box)) continue;
      }
      if (!insertion_place_free(
              in.morphologies, s.grains, morph, x, [](const Vec3d& d) { return d; },
              [&] { return dem::random_unit_quaternion(rng); }, q, oriented))
        continue;
      dem::DemGrain g;
      g.position = x;
      g.orientation = oriented ? q : dem::random_unit_quaternion(rng);
      g.morphology = morph;
      g.material = kLabGrainMaterial;
      s.grains.push_back(g);
      placed = true;
    }
  }
  add_box_walls(s, {0, 0, 0}, box);
  return s;
}

dem::DemSetup pluviation_setup(const LabInputs& in, const PluviateStage& st, const std::string& name) {
  dem::DemSetup s = box_base(in, name);
  const int n = st.grains;
  const double r = max_radius(in.morphologies);
  const double width = st.width > 0 ? st.width : std::cbrt(n * mean_volume(in.morphologies) / 0.6);
  // Staggered (body-centred) layers: sites 2.1 r apart in a layer, every other layer
  // shifted by half a site in x and y, layers 1.6 r apart; jitter up to 0.05 r per
  // coordinate. Closest bounding spheres: in a layer 2.1 r - 2 x 0.05 r = 2 r; across
  // layers sqrt(2 (1.05 r - 0.1 r)^2 + (1.6 r - 0.1 r)^2) = 2.03 r. No overlaps.
  const double site = 2.1 * r, jitter = 0.05 * r, dz_min = 1.6 * r;
  require(width >= 2.0 * (r + jitter) + 0.5 * site, "lab stage '", name, "': width = ", width,
          " m is too small for the pluviation column (at least ", 2.0 * (r + jitter) + 0.5 * site, " m)");
  const int m = static_cast<int>(std::floor((width - 2.0 * r - 2.0 * jitter - 0.5 * site) / site)) + 1;
  const double v0 = std::sqrt(2.0 * st.gravity * st.drop_height);
  const double v_feed = std::max(v0, std::sqrt(2.0 * st.gravity * r));
  const double dz = st.rate > 0 ? std::max(dz_min, v_feed * m * m / st.rate) : dz_min;
  // Sites of a layer centred in the container (shifted layers: + site / 2).
  const double span = (m - 1) * site + 0.5 * site;
  const double x0 = 0.5 * (width - span);
  std::mt19937_64 rng(in.seed);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(in.morphologies.size()) - 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double z_top = 0.0;
  for (int k = 0; k < n; ++k) {
    const int layer = k / (m * m), i = k % m, j = (k / m) % m;
    const double shift = (layer % 2) * 0.5 * site;
    dem::DemGrain g;
    g.position = {x0 + shift + i * site + jitter * u(rng), x0 + shift + j * site + jitter * u(rng),
                  r + jitter + layer * dz + jitter * u(rng)};
    g.velocity = {0, 0, -v0};
    g.orientation = dem::random_unit_quaternion(rng);
    g.morphology = pick(rng);
    g.material = kLabGrainMaterial;
    z_top = std::max(z_top, g.position[2]);
    s.grains.push_back(g);
  }
  add_box_walls(s, {0, 0, 0}, {width, width, z_top + 2.0 * r});
  s.specimens[0].gravity = {0, 0, -st.gravity};
  return s;
}

}  // namespace lab
}  // namespace grainlab
