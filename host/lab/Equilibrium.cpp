/// \file Equilibrium.cpp
/// \brief Equilibrium measures (host/lab/Equilibrium.hpp), compiled once per enabled backend.
#include "host/lab/Equilibrium.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/Quaternion.hpp"

namespace grainlab {
namespace lab {

template <class ExecSpace>
std::vector<uint8_t> skeleton_grains(const dem::DemEngine<ExecSpace>& engine, const dem::DemHostGrains& g,
                                     const dem::DemHostContacts& ct, const int min_contacts) {
  const int n = engine.n_grains();
  std::vector<int> walls(n, 0);
  const auto& wp = engine.wall_pairs();
  if (wp.count > 0) {
    auto grain = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wp.grain);
    auto cnt =
        Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), engine.wall_pair_results().node_count);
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
      if (on[k] && !(g.flags[k] & kGrainFixed) && count[k] < min_contacts) {
        on[k] = 0;
        changed = true;
      }
  }
  return on;
}

template <class ExecSpace>
double kinetic_energy_of(const dem::DemEngine<ExecSpace>& engine, const dem::DemHostGrains& g,
                         const std::vector<double>& mass, const std::vector<uint8_t>& include) {
  auto inertia = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), engine.grains().inertia);
  double kinetic = 0.0;
  for (size_t k = 0; k < g.position.size(); ++k) {
    if (g.specimen[k] != 0 || !include[k] || (g.flags[k] & kGrainFixed)) continue;
    const Vec3d& v = g.velocity[k];
    const Quat q{g.orientation[k][0], g.orientation[k][1], g.orientation[k][2], g.orientation[k][3]};
    const Vec3 wb =
        rotate_inverse(q, Vec3{g.angular_velocity[k][0], g.angular_velocity[k][1], g.angular_velocity[k][2]});
    kinetic +=
        0.5 * mass[k] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) +
        0.5 * (inertia(k, 0) * wb.x * wb.x + inertia(k, 1) * wb.y * wb.y + inertia(k, 2) * wb.z * wb.z);
  }
  return kinetic;
}

template <class ExecSpace>
EquilibriumState equilibrium_ratios(const dem::DemEngine<ExecSpace>& engine, const std::vector<double>& mass) {
  EquilibriumState e;
  const dem::DemHostGrains g = engine.grains_to_host();
  const Vec3d grav = engine.setup().specimens[0].gravity;
  double net = 0.0;
  int free = 0;
  for (size_t k = 0; k < g.position.size(); ++k) {
    if (g.flags[k] & kGrainFixed) continue;
    double f2 = 0.0;
    for (int d = 0; d < 3; ++d) {
      const double f = g.force[k][d] + mass[k] * grav[d];
      f2 += f * f;
    }
    net += std::sqrt(f2);
    ++free;
  }
  const dem::DemHostContacts ct = engine.contacts_to_host();
  double fc = 0.0;
  for (const Vec3d& f : ct.force) fc += std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  const double inf = std::numeric_limits<double>::infinity();
  e.unbalanced_force_ratio =
      (ct.force.empty() || fc == 0.0) ? inf : (net / std::max(free, 1)) / (fc / ct.force.size());
  const dem::DemEnergyReport en = engine.energies()[0];
  e.kinetic_energy_ratio_all = en.elastic > 0 ? en.kinetic() / en.elastic : inf;
  const std::vector<uint8_t> on = skeleton_grains(engine, g, ct);
  const double kinetic = kinetic_energy_of(engine, g, mass, on);
  int rattlers = 0, grains = 0;
  for (size_t k = 0; k < g.position.size(); ++k)
    if (g.specimen[k] == 0) {
      ++grains;
      if (!on[k]) ++rattlers;
    }
  e.kinetic_energy_ratio = en.elastic > 0 ? kinetic / en.elastic : inf;
  e.rattler_fraction = grains == 0 ? 0.0 : double(rattlers) / double(grains);
  return e;
}

#define GRAINLAB_LAB_EQUILIBRIUM_INSTANTIATE(Space)                                                   \
  template std::vector<uint8_t> skeleton_grains<Space>(const dem::DemEngine<Space>&, const dem::DemHostGrains&, \
                                                       const dem::DemHostContacts&, int);                  \
  template double kinetic_energy_of<Space>(const dem::DemEngine<Space>&, const dem::DemHostGrains&,             \
                                           const std::vector<double>&, const std::vector<uint8_t>&);  \
  template EquilibriumState equilibrium_ratios<Space>(const dem::DemEngine<Space>&, const std::vector<double>&);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_LAB_EQUILIBRIUM_INSTANTIATE)
#undef GRAINLAB_LAB_EQUILIBRIUM_INSTANTIATE

}  // namespace lab
}  // namespace grainlab
