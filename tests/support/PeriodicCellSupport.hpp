/// \file PeriodicCellSupport.hpp
/// \brief A consolidated periodic cell of 27 frictional spheres at 100 kPa, shared by the
///        periodic control and mixed-path tests.
#pragma once

#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "host/dem/DemEngine.hpp"
#include "host/lab/PeriodicLab.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "support/DemTestSupport.hpp"

namespace grainlab {
namespace test {

inline constexpr double kRadius = 0.5e-3;  // sphere radius [m]
inline constexpr double kDensity = 2500.0;
inline constexpr double kPressure = 1.0e5;  // consolidation pressure [Pa]

/// One sphere of radius kRadius (20 cells per diameter, 150 nodes), built once.
inline const std::vector<morphology::LevelSetGrain>& periodic_spheres() {
  static const std::vector<morphology::LevelSetGrain> m = [] {
    morphology::BuildOptions opt;
    opt.cells_per_diameter = 20;
    opt.nodes = 150;
    return std::vector<morphology::LevelSetGrain>{morphology::make_sphere(kRadius, opt)};
  }();
  return m;
}

/// Lab settings for these spheres (d, rho), no progress line.
inline lab::PeriodicLabSettings periodic_lab_settings() {
  lab::PeriodicLabSettings s;
  s.servo.diameter = 2.0 * kRadius;
  s.servo.density = kDensity;
  s.progress = false;
  return s;
}

/// 27 frictional spheres (thesis Table 3.1 law: k_n 3e4, k_t 2.7e4 N/m, mu 0.4, e 0.6),
/// inserted at random at solid fraction 0.3, consolidated to 100 kPa (a fast servo,
/// I <= 0.02, then I <= 1e-3 until within 1% for 200 steps). Built once per test binary
/// and backend.
template <class Exec>
const dem::DemEngineState& consolidated_periodic_cell() {
  static const dem::DemEngineState st = [] {
    lab::PeriodicSpecimenOptions o;
    o.grains = 27;
    o.solid_fraction = 0.3;
    o.material = test::material(kDensity, 3.0e4, 2.7e4, 0.4, 0.6);
    o.seed = 3;
    dem::DemEngine<Exec> e(periodic_spheres(), lab::periodic_random_setup(periodic_spheres(), o));
    const auto r = lab::consolidate_periodic_specimen(e, periodic_lab_settings(), kPressure, 0.02, 20000);
    EXPECT_TRUE(r.reached);
    std::printf("consolidation: %lld steps, p = %.4g Pa, e = %.4f, Z = %.3g\n", (long long)r.steps,
                r.last.pressure, r.last.void_ratio, r.last.coordination);
    return e.save_state();
  }();
  return st;
}

}  // namespace test
}  // namespace grainlab
