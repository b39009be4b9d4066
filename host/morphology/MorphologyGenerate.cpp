#include "host/morphology/MorphologyGenerate.hpp"

#include <cmath>
#include <random>

#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "host/morphology/SandGrain.hpp"

namespace grainlab {
namespace morphology {

namespace {
BuildOptions build_options(const MorphologySpec& a) {
  BuildOptions o;
  o.cells_per_diameter = a.cells_per_diameter;
  o.nodes = a.nodes;
  o.seed = a.seed;
  return o;
}

}  // namespace

void validate_morphology_spec(const MorphologySpec& a, const SpecKeyName& key) {
  require(a.kind == "sand" || a.kind == "sphere" || a.kind == "ellipsoid" || a.kind == "superellipsoid" ||
              a.kind == "polyhedron",
          key("kind"), " '", a.kind, "' is unknown (sphere, ellipsoid, superellipsoid, polyhedron, sand)");
  require(a.count >= 1, key("count"), " must be at least 1, got ", a.count);
  require(a.count <= kMaxMorphologies, key("count"), " = ", a.count, " is out of range [1, ",
          kMaxMorphologies, "]");
  require(a.cells_per_diameter >= 4 && a.cells_per_diameter <= 400, key("cells_per_diameter"),
          " must be in [4, 400], got ", a.cells_per_diameter);
  require(a.nodes >= 4 && a.nodes <= 100000, key("nodes"), " must be in [4, 100000], got ", a.nodes);
  require(a.diameter > 0 && std::isfinite(a.diameter), key("diameter"), " must be positive [m], got ",
          a.diameter);
  require(a.diameter_std >= 0, key("diameter_std"), " must be >= 0, got ", a.diameter_std);
  require(a.elongation > 0 && a.elongation <= 1, key("elongation"), " must be in (0, 1], got ", a.elongation);
  require(a.flatness > 0 && a.flatness <= 1, key("flatness"), " must be in (0, 1], got ", a.flatness);
  require(a.elongation_std >= 0 && a.flatness_std >= 0, key("elongation_std"), "/", key("flatness_std"),
          " must be >= 0");
  require(a.irregularity >= 0 && a.irregularity < 0.5, key("irregularity"), " must be in [0, 0.5), got ",
          a.irregularity);
  require(a.roughness >= 0 && a.roughness < 0.2, key("roughness"), " must be in [0, 0.2), got ", a.roughness);
  require(a.radii.empty() || a.radii.size() == 3, key("radii"), " takes three semi-axes a,b,c [m]");
  for (double r : a.radii) require(r > 0 && std::isfinite(r), key("radii"), " must be positive, got ", r);
  require(a.exponents.empty() || a.exponents.size() == 2, key("exponents"), " takes two values e1,e2");
  for (double e : a.exponents) require(e > 0.1 && e <= 4, key("exponents"), " must be in (0.1, 4], got ", e);
  require(a.vertices >= 4, key("vertices"), " must be at least 4, got ", a.vertices);
  require(a.vertices <= 100000, key("vertices"), " = ", a.vertices, " is out of range [4, 100000]");
  require_in_range(a.diameter, 1e-7, 10.0, key("diameter"), "m");
  require_in_range(a.diameter_std, 0.0, 10.0, key("diameter_std"), "m");
  // Memory before anything is built: a float grid of about (1.25 cells_per_diameter + 4)^3
  // points and the surface nodes per morphology (a log-normal spread of diameters does not
  // change the cell count: the spacing follows each grain's diameter).
  const double side = 1.25 * a.cells_per_diameter + 4.0;
  const double per = side * side * side * sizeof(float) + a.nodes * 3.0 * sizeof(double);
  require_memory(a.count * per, cat(key("count"), " = ", a.count, " morphologies of ", a.cells_per_diameter,
                                    " cells per diameter"));
}

namespace {
/// Grain i's diameter: deterministic in (seed, i), log-normal spread around --diameter.
double diameter_of(const MorphologySpec& a, int i) {
  if (a.diameter_std <= 0) return a.diameter;
  std::mt19937_64 rng(a.seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(i) + 17);
  const double s2 = std::log(1.0 + a.diameter_std * a.diameter_std / (a.diameter * a.diameter));
  std::lognormal_distribution<double> ln(std::log(a.diameter) - 0.5 * s2, std::sqrt(s2));
  return ln(rng);
}

}  // namespace

std::vector<LevelSetGrain> generate_morphologies(const MorphologySpec& a, const SpecKeyName& key) {
  validate_morphology_spec(a, key);
  BuildOptions opt = build_options(a);
  std::vector<LevelSetGrain> grains;
  if (a.kind == "sand") {
    SandPopulation pop;
    pop.d_eq_mean = a.diameter;
    pop.d_eq_std = a.diameter_std;
    pop.elongation_mean = a.elongation;
    pop.elongation_std = a.elongation_std;
    pop.flatness_mean = a.flatness;
    pop.flatness_std = a.flatness_std;
    pop.irregularity = a.irregularity;
    pop.roughness = a.roughness;
    return make_sand_population(pop, a.count, a.seed, opt);
  }
  for (int i = 0; i < a.count; ++i) {
    opt.seed = a.seed + static_cast<uint64_t>(i);
    const double d = diameter_of(a, i);
    const double scale = a.radii.empty() ? 1.0 : d / (2.0 * std::cbrt(a.radii[0] * a.radii[1] * a.radii[2]));
    const std::vector<double> r =
        a.radii.empty() ? std::vector<double>{0.5 * d, 0.4 * d, 0.3 * d}
                        : std::vector<double>{scale * a.radii[0], scale * a.radii[1], scale * a.radii[2]};
    if (a.kind == "sphere") {
      grains.push_back(make_sphere(0.5 * d, opt));
    } else if (a.kind == "ellipsoid") {
      grains.push_back(make_ellipsoid(r[0], r[1], r[2], opt));
    } else if (a.kind == "superellipsoid") {
      const double e1 = a.exponents.empty() ? 0.5 : a.exponents[0];
      const double e2 = a.exponents.empty() ? 0.5 : a.exponents[1];
      grains.push_back(make_superellipsoid(r[0], r[1], r[2], e1, e2, opt));
    } else if (a.kind == "polyhedron") {
      std::mt19937_64 rng(a.seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(i));
      std::normal_distribution<double> g(0.0, 1.0);
      std::vector<Vec3d> pts(static_cast<size_t>(a.vertices));
      for (auto& p : pts) {
        Vec3d v{g(rng), g(rng), g(rng)};
        const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        p = {r[0] * v[0] / n, r[1] * v[1] / n, r[2] * v[2] / n};
      }
      grains.push_back(make_convex_polyhedron(pts, opt));
    } else {
      throw Error(key("kind") + " '" + a.kind +
                  "' is unknown (sphere, ellipsoid, superellipsoid, polyhedron, sand)");
    }
  }
  return grains;
}

}  // namespace morphology
}  // namespace grainlab
