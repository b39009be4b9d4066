/// \file LatticePacking.cpp
/// \brief Cubic-lattice initial states (see LatticePacking.hpp).
#include "host/dem/LatticePacking.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dem {

LatticeGeometry lattice_geometry(const std::vector<morphology::LevelSetGrain>& morphologies,
                                 const LatticePackingOptions& o) {
  require(!morphologies.empty(), "lattice packing: the morphology library is empty");
  require(o.grains >= 1, "lattice packing: --grains must be >= 1 (got ", o.grains, ")");
  require(std::isfinite(o.fraction) && o.fraction >= 0 && o.fraction < 1,
          "lattice packing: --fraction must lie in [0, 1) (0: densest without overlaps; got ", o.fraction,
          ")");
  require(o.density > 0 && o.kn > 0 && o.kt > 0, "lattice packing: density, kn and kt must be positive (got ",
          o.density, ", ", o.kn, ", ", o.kt, ")");
  require(o.mu >= 0, "lattice packing: --mu must not be negative (got ", o.mu, ")");
  require(o.restitution > 0 && o.restitution <= 1, "lattice packing: restitution must lie in (0, 1] (got ",
          o.restitution, ")");
  require(o.global_damping >= 0, "lattice packing: --damping must not be negative (got ", o.global_damping,
          ")");
  LatticeGeometry g;
  double v_mean = 0.0;
  for (const auto& m : morphologies) v_mean += m.volume / morphologies.size();
  for (const auto& m : morphologies) g.r_max = std::max(g.r_max, m.bounding_radius);
  // Densest non-overlapping lattice: bounding spheres 0.1 % apart.
  const double a_free = 2.0 * g.r_max * 1.001;
  g.spacing = o.fraction > 0 ? std::cbrt(v_mean / o.fraction) : a_free;
  if (!o.allow_overlap)
    require(g.spacing >= 2.0 * g.r_max, "lattice packing: --fraction ", o.fraction,
            " is too dense for a lattice without overlapping bounding spheres (at most ",
            v_mean / (a_free * a_free * a_free), " for this library; 0 picks it)");
  g.fraction = v_mean / (g.spacing * g.spacing * g.spacing);
  require(o.side >= 0, "lattice packing: side must not be negative (got ", o.side, ")");
  if (o.side > 0) {
    g.side = o.side;
  } else {  // integer search: std::cbrt(27.0) may round above 3
    g.side = std::max(1, static_cast<int>(std::floor(std::cbrt(double(o.grains)))) - 1);
    while (int64_t(g.side) * g.side * g.side < o.grains) ++g.side;
  }
  g.layers = (o.grains + g.side * g.side - 1) / (g.side * g.side);
  return g;
}

std::array<double, 4> random_unit_quaternion(std::mt19937_64& rng) {
  std::normal_distribution<double> nd(0.0, 1.0);
  std::array<double, 4> q{nd(rng), nd(rng), nd(rng), nd(rng)};
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& x : q) x /= qn;
  return q;
}

namespace {

// No two bounding spheres overlap, and none crosses a wall. Lattice neighbours (the 26
// index offsets) are the closest pairs; farther nodes are at least twice the spacing away.
void require_no_overlaps(const DemSetup& s, const std::vector<morphology::LevelSetGrain>& morph,
                         const LatticeGeometry& g) {
  const int n = static_cast<int>(s.grains.size()), side = g.side;
  for (int k = 0; k < n; ++k) {
    const int i = k % side, j = (k / side) % side, l = k / (side * side);
    const DemGrain& a = s.grains[k];
    const double ra = morph[a.morphology].bounding_radius;
    for (int dl = -1; dl <= 1; ++dl)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ii = i + di, jj = j + dj, ll = l + dl;
          if (ii < 0 || jj < 0 || ll < 0 || ii >= side || jj >= side) continue;
          const int m = ii + side * (jj + side * ll);
          if (m <= k || m >= n) continue;
          const DemGrain& b = s.grains[m];
          const double rb = morph[b.morphology].bounding_radius;
          double d2 = 0;
          for (int c = 0; c < 3; ++c) d2 += (a.position[c] - b.position[c]) * (a.position[c] - b.position[c]);
          require(d2 >= (ra + rb) * (ra + rb), "lattice packing: grains ", k, " and ", m,
                  " start with overlapping bounding spheres (distance ", std::sqrt(d2), " < ", ra + rb, ")");
        }
    for (size_t w = 0; w < s.walls.size(); ++w) {
      double d = 0;
      for (int c = 0; c < 3; ++c) d += (a.position[c] - s.walls[w].point[c]) * s.walls[w].normal[c];
      require(d >= ra, "lattice packing: grain ", k, " starts overlapping wall ", w, " (distance ", d, " < ",
              ra, ")");
    }
  }
}

}  // namespace

DemSetup lattice_packing_setup(const std::vector<morphology::LevelSetGrain>& morphologies,
                               const LatticePackingOptions& o) {
  const LatticeGeometry geo = lattice_geometry(morphologies, o);
  DemSetup s;
  DemMaterial mat;
  mat.name = "sand";
  mat.density = o.density;
  mat.kn = o.kn;
  mat.kt = o.kt;
  mat.mu = o.mu;
  mat.restitution = o.restitution;
  s.materials = {mat};
  const double a = geo.spacing;
  const int side = geo.side, n_morph = static_cast<int>(morphologies.size());
  std::mt19937_64 rng(o.seed), rng_morph(o.seed + 1);
  std::uniform_int_distribution<int> pick(0, n_morph - 1);
  for (int k = 0; k < o.grains; ++k) {
    DemGrain g;
    g.morphology = o.morphology_choice == LatticeMorphologyChoice::Cyclic ? k % n_morph : pick(rng_morph);
    g.position = {a * (k % side), a * ((k / side) % side), a * (k / (side * side))};
    g.orientation = random_unit_quaternion(rng);
    s.grains.push_back(g);
  }
  if (o.walls) {
    const double m = 0.5 * a;  // walls half a spacing outside the outer lattice planes
    const Vec3d lo{-m, -m, -m}, hi{a * (side - 1) + m, a * (side - 1) + m, a * (geo.layers - 1) + m};
    for (int d = 0; d < 3; ++d)
      for (int sgn = 0; sgn < 2; ++sgn) {
        DemWall w;
        w.point = sgn ? hi : lo;
        w.normal = {0, 0, 0};
        w.normal[d] = sgn ? -1.0 : 1.0;
        s.walls.push_back(w);
      }
  }
  s.specimens[0].gravity = o.gravity;
  s.specimens[0].global_damping = o.global_damping;
  if (!o.allow_overlap) require_no_overlaps(s, morphologies, geo);
  return s;
}

}  // namespace dem
}  // namespace grainlab
