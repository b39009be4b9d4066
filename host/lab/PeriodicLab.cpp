/// \file PeriodicLab.cpp
/// \brief Random periodic specimens, and PeriodicLab with consolidate_periodic_specimen
///        compiled once per enabled backend.
#include "host/lab/PeriodicLab.hpp"

#include "host/lab/Preparation.hpp"

#include <cmath>
#include <random>

#include "host/lab/detail/PeriodicLabCore.hpp"
#include "host/lab/detail/PeriodicLabPaths.hpp"

namespace grainlab {
namespace lab {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Uniformly random unit quaternion (Shoemake, Graphics Gems III, 1992).
std::array<double, 4> random_orientation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double u1 = u(rng), u2 = 2.0 * kPi * u(rng), u3 = 2.0 * kPi * u(rng);
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  return {b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3)};
}

}  // namespace

dem::DemSetup periodic_random_setup(const std::vector<morphology::LevelSetGrain>& morphologies, const PeriodicSpecimenOptions& opt) {
  require(!morphologies.empty(), "periodic_random_setup: empty morphology library");
  require(opt.grains > 0, "periodic_random_setup: grains must be > 0, got ", opt.grains);
  require(opt.solid_fraction > 0.0 && opt.solid_fraction < 0.5,
          "periodic_random_setup: solid_fraction must be in (0, 0.5) for random insertion, got ",
          opt.solid_fraction);
  require(opt.attempts_per_grain > 0, "periodic_random_setup: attempts_per_grain must be > 0");
  std::mt19937_64 rng(opt.seed);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(morphologies.size()) - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<int> morph(opt.grains);
  double solid = 0.0;
  for (int g = 0; g < opt.grains; ++g) {
    morph[g] = pick(rng);
    solid += morphologies[morph[g]].volume;
  }
  const double side = std::cbrt(solid / opt.solid_fraction);
  dem::DemSetup s;
  s.materials = {opt.material};
  s.config.dt_safety = opt.dt_safety;
  s.specimens[0].periodic = true;
  s.specimens[0].cell = {side, 0, 0, 0, side, 0, 0, 0, side};
  s.specimens[0].cell_origin = {0, 0, 0};
  const auto image = [side](const Vec3d& d) {  // minimum image in the cubic cell
    Vec3d m = d;
    for (int a = 0; a < 3; ++a) m[a] -= side * std::round(d[a] / side);
    return m;
  };
  for (int g = 0; g < opt.grains; ++g) {
    bool ok = false, oriented = false;
    Vec3d x{0, 0, 0};
    std::array<double, 4> q;
    for (int t = 0; t < opt.attempts_per_grain && !ok; ++t) {
      x = {side * u(rng), side * u(rng), side * u(rng)};
      oriented = false;
      ok = insertion_place_free(morphologies, s.grains, morph[g], x, image, [&] { return random_orientation(rng); },
                                q, oriented);
    }
    require(ok, "periodic_random_setup: no free place for grain ", g, " of ", opt.grains, " after ",
            opt.attempts_per_grain, " random trials (solid fraction ", opt.solid_fraction,
            " is too dense for random insertion of the bounding spheres; lower it)");
    dem::DemGrain dg;
    dg.morphology = morph[g];
    dg.position = x;
    dg.orientation = oriented ? q : random_orientation(rng);
    s.grains.push_back(dg);
  }
  return s;
}

#define GRAINLAB_PERIODIC_LAB_INSTANTIATE(Space)                    \
  template class PeriodicLab<Space>;                                \
  template PeriodicPathResult consolidate_periodic_specimen<Space>( \
      dem::DemEngine<Space>&, const PeriodicLabSettings&, double, double, int64_t, const PeriodicObserver&);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_PERIODIC_LAB_INSTANTIATE)
#undef GRAINLAB_PERIODIC_LAB_INSTANTIATE

}  // namespace lab
}  // namespace grainlab
