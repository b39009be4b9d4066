/// \file EquilibriumReference.hpp
/// \brief Host reference of the equilibrium measures of one specimen (lab::specimen_equilibrium
///        computes them on the device): the load-bearing skeleton by sequential rattler
///        removal over host copies of the contacts, the kinetic energy of a set of grains,
///        and the unbalanced-force ratio, written independently of the device passes.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "kernels/Quaternion.hpp"

namespace grainlab {
namespace test {

/// \brief 1 for the grains of `engine` with at least `min_contacts` contacts with other
///        load-bearing grains or walls, rattlers removed one sweep after the other until
///        none is left.
template <class Engine>
std::vector<uint8_t> host_skeleton(const Engine& engine, const dem::DemHostContacts& ct, int min_contacts = 2) {
  const int n = engine.n_grains();
  std::vector<int> walls(n, 0);
  const auto& wp = engine.wall_pairs();
  if (wp.count > 0) {
    auto grain = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wp.grain);
    auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), engine.wall_pair_results().node_count);
    for (int p = 0; p < wp.count; ++p)
      if (cnt(p) > 0) ++walls[grain(p)];
  }
  std::vector<uint8_t> on(n, 1);
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> count = walls;
    for (size_t c = 0; c < ct.first.size(); ++c) {
      if (on[ct.second[c]]) ++count[ct.first[c]];
      if (on[ct.first[c]]) ++count[ct.second[c]];
    }
    for (int k = 0; k < n; ++k)
      if (on[k] && count[k] < min_contacts) {
        on[k] = 0;
        changed = true;
      }
  }
  return on;
}

/// \brief Kinetic energy 1/2 m v.v + 1/2 w_b . I w_b (body frame) of the free grains of
///        specimen `s` with include[g] = 1 [J].
template <class Engine>
double host_kinetic_energy(const Engine& engine, const dem::DemHostGrains& g, const std::vector<uint8_t>& include,
                           int s = 0) {
  auto inertia = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), engine.grains().inertia);
  auto mass = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), engine.grains().mass);
  double kinetic = 0.0;
  for (size_t k = 0; k < g.position.size(); ++k) {
    if (g.specimen[k] != s || !include[k] || (g.flags[k] & kGrainFixed)) continue;
    const Vec3d& v = g.velocity[k];
    const Quat q{g.orientation[k][0], g.orientation[k][1], g.orientation[k][2], g.orientation[k][3]};
    const Vec3 wb =
        rotate_inverse(q, Vec3{g.angular_velocity[k][0], g.angular_velocity[k][1], g.angular_velocity[k][2]});
    kinetic += 0.5 * mass(k) * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) +
               0.5 * (inertia(k, 0) * wb.x * wb.x + inertia(k, 1) * wb.y * wb.y + inertia(k, 2) * wb.z * wb.z);
  }
  return kinetic;
}

/// \brief Unbalanced-force ratio of specimen `s`: mean |f + m g| over its free grains over
///        the mean |f| of its grain-pair contacts (summed on the first grain's specimen).
template <class Engine>
double host_unbalanced_force_ratio(const Engine& engine, const dem::DemHostGrains& g, const dem::DemHostContacts& ct,
                                   int s = 0) {
  auto mass = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), engine.grains().mass);
  const Vec3d grav = engine.setup().specimens[s].gravity;
  double net = 0.0, fc = 0.0;
  int free = 0, contacts = 0;
  for (size_t k = 0; k < g.position.size(); ++k) {
    if (g.specimen[k] != s || (g.flags[k] & kGrainFixed)) continue;
    double f2 = 0.0;
    for (int d = 0; d < 3; ++d) {
      const double f = g.force[k][d] + mass(k) * grav[d];
      f2 += f * f;
    }
    net += std::sqrt(f2);
    ++free;
  }
  for (size_t c = 0; c < ct.force.size(); ++c) {
    if (g.specimen[ct.first[c]] != s) continue;
    const Vec3d& f = ct.force[c];
    fc += std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    ++contacts;
  }
  return (net / free) / (fc / contacts);
}

}  // namespace test
}  // namespace grainlab
