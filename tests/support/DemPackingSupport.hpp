/// \file DemPackingSupport.hpp
/// \brief A small dense frictional packing (3 x 3 x 2 ellipsoids in a six-wall box,
///        gravity), its morphology, and bitwise comparisons of saved engine states, for
///        the checkpoint, clone and failure tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "host/dem/DemEngineState.hpp"
#include "host/dem/DemTypes.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "kernels/ForceAccumulationTraits.hpp"
#include "support/DemTestSupport.hpp"

namespace grainlab {
namespace test {

/// \brief Ellipsoid of semi-axes 1.2 x 1.0 x 0.8 mm, 20 cells per diameter, 200 nodes.
inline morphology::LevelSetGrain packing_ellipsoid() {
  morphology::BuildOptions opt;
  opt.cells_per_diameter = 20;
  opt.nodes = 200;
  return morphology::make_ellipsoid(1.2e-3, 1.0e-3, 0.8e-3, opt);
}

/// \brief 3 x 3 x 2 slightly overlapping ellipsoids with random velocities and spins in
///        a box of six walls just inside the outer grains (all in contact from the start),
///        frictional (mu 0.5) and damped (e 0.5), gravity -z.
inline dem::DemSetup dense_frictional_packing(uint64_t seed) {
  dem::DemSetup s;
  s.materials = {material(2650.0, 1.0e4, 0.8e4, 0.5, 0.5)};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double semi[3] = {1.2e-3, 1.0e-3, 0.8e-3};
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        dem::DemGrain g;
        const int idx[3] = {i, j, k};
        for (int d = 0; d < 3; ++d) g.position[d] = idx[d] * (2.0 * semi[d] - 5e-6);
        g.orientation = axis_angle({0.6, 0.0, 0.8}, 0.05 * u(rng));
        g.velocity = {0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)};
        g.angular_velocity = {100 * u(rng), 100 * u(rng), 100 * u(rng)};
        s.grains.push_back(g);
      }
  const int n[3] = {3, 3, 2};
  for (int d = 0; d < 3; ++d) {
    dem::DemWall lo, hi;
    lo.normal = {0, 0, 0};
    hi.normal = {0, 0, 0};
    lo.normal[d] = 1.0;
    hi.normal[d] = -1.0;
    lo.point[d] = -semi[d] + 2e-6;
    hi.point[d] = (n[d] - 1) * (2.0 * semi[d] - 5e-6) + semi[d] - 2e-6;
    s.walls.push_back(lo);
    s.walls.push_back(hi);
  }
  s.specimens[0].gravity = {0, 0, -9.81};
  s.config.dt_safety = 0.02;
  return s;
}

/// \brief Whether two vectors hold the same bytes (bitwise equality, NaN-safe).
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

/// \brief Largest |a_k - b_k| of two equally long arrays (infinity when the sizes differ).
inline double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double m = 0.0;
  for (size_t k = 0; k < a.size(); ++k) m = std::max(m, std::fabs(a[k] - b[k]));
  return m;
}

/// \brief Whether runs on backend Exec are bitwise reproducible: host backends gather
///        forces in a fixed order; GPU backends scatter them with atomics (the summation
///        order varies from run to run).
template <class Exec>
constexpr bool bitwise_backend() {
  return !ForceAccumulationTraits<Exec>::use_atomics;
}

/// \brief Atomic-scatter backends: two runs of the same state differ by rounding only
///        (each force sum ~1e-16 relative, amplified by the packing's contact dynamics
///        over the ~100 steps compared). Bounds: 1e-12 m on positions (1e-9 of the 1 mm
///        grain size), 1e-8 m/s on velocities (1e-7 of the 0.1 m/s initial speeds),
///        1e-9 on quaternion components; the checkpoint tests stay within them on the CUDA backend.
inline void expect_close_to_rounding(const dem::DemEngineState& a, const dem::DemEngineState& b) {
  EXPECT_LT(max_abs_difference(a.grains.position, b.grains.position), 1e-12);
  EXPECT_LT(max_abs_difference(a.grains.velocity, b.grains.velocity), 1e-8);
  EXPECT_LT(max_abs_difference(a.grains.orientation, b.grains.orientation), 1e-9);
}

/// \brief Name of the first array (group/name) whose bytes differ between two saved
///        states, or "" when every array, the clock and the bookkeeping agree bit for bit.
inline std::string first_state_difference(const dem::DemEngineState& a, const dem::DemEngineState& b) {
  std::vector<std::string> names;
  dem::for_each_dem_state_array(a, [&](const char* g, const char* n, const auto&, size_t) {
    names.push_back(std::string(g) + "/" + n);
  });
  std::vector<bool> same;
  auto collect = [&](const dem::DemEngineState& s) {
    std::vector<std::vector<uint8_t>> bytes;
    dem::for_each_dem_state_array(s, [&](const char*, const char*, const auto& v, size_t) {
      const uint8_t* p = reinterpret_cast<const uint8_t*>(v.data());
      bytes.emplace_back(p, p + v.size() * sizeof(v[0]));
    });
    return bytes;
  };
  const auto ba = collect(a), bb = collect(b);
  for (size_t k = 0; k < names.size(); ++k)
    if (ba[k] != bb[k]) return names[k];
  if (std::memcmp(&a.time, &b.time, sizeof(double)) != 0) return "time";
  if (a.steps != b.steps) return "steps";
  if (a.rebuilds != b.rebuilds) return "rebuilds";
  if (std::memcmp(&a.dt, &b.dt, sizeof(double)) != 0) return "dt";
  return "";
}

}  // namespace test
}  // namespace grainlab
