/// \file Equilibrium.hpp
/// \brief Static-equilibrium measures of a lab specimen (docs/lab.md, "Equilibrium"),
///        shared by the wall-box session (LabSession) and the periodic runs (PeriodicRun):
///        the unbalanced-force ratio and the kinetic-energy ratio, and their one-line report.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/lab/LabStages.hpp"
#include "kernels/Quaternion.hpp"

namespace grainlab {
namespace lab {

/// \brief Equilibrium measures at one check.
struct EquilibriumState {
  double unbalanced_force_ratio = 0;  ///< mean |net force on a free grain| / mean |grain-pair contact force|
  double kinetic_energy_ratio = 0;    ///< kinetic energy of the non-rattlers / elastic energy
  double kinetic_energy_ratio_all = 0;  ///< kinetic energy of all grains / elastic energy (reported only)
  double rattler_fraction = 0;          ///< rattlers / grains (see skeleton_grains)
  double stress_error = 0;              ///< max relative error of the stress-controlled axes (0: none)
  bool met = false;
};

/// \brief The load-bearing grains of `engine` at its last force evaluation: 1 for a grain
///        with at least `min_contacts` contacts with other load-bearing grains or walls,
///        found by removing rattlers until none is left (the Homogenizer's convention,
///        docs/homogenization.md; min_contacts = 2). Fixed grains count as load-bearing.
template <class ExecSpace>
std::vector<uint8_t> skeleton_grains(const DemEngine<ExecSpace>& engine, const DemHostGrains& g,
                                     const DemHostContacts& ct, const int min_contacts = 2) {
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

/// \brief Kinetic energy 1/2 m v.v + 1/2 w_b . I w_b (w_b = R^T w, body frame; I the
///        principal moments) of the free grains of specimen 0 with include[g] = 1 [J].
template <class ExecSpace>
double kinetic_energy_of(const DemEngine<ExecSpace>& engine, const DemHostGrains& g,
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

/// \brief Unbalanced-force ratio (mean |contact force + gravity m g| over the free grains,
///        over the mean |contact force| of the contacts; infinite without contacts) and
///        kinetic-energy ratio of specimen 0: the kinetic energy (translational +
///        rotational) of the load-bearing grains (skeleton_grains) over the stored elastic
///        energy, infinite without elastic energy. Rattlers are left out: a grain that
///        touches nothing keeps its velocity and spin for ever in a periodic cell without
///        background damping, so an all-grain ratio can stay above any bound while the
///        skeleton is static (docs/lab.md, "Equilibrium criteria"); the all-grain ratio is
///        kept in kinetic_energy_ratio_all. `mass`: per grain [kg]. `stress_error` and
///        `met` are left for the caller.
template <class ExecSpace>
EquilibriumState equilibrium_ratios(const DemEngine<ExecSpace>& engine, const std::vector<double>& mass) {
  EquilibriumState e;
  const DemHostGrains g = engine.grains_to_host();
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
  const DemHostContacts ct = engine.contacts_to_host();
  double fc = 0.0;
  for (const Vec3d& f : ct.force) fc += std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  const double inf = std::numeric_limits<double>::infinity();
  e.unbalanced_force_ratio =
      (ct.force.empty() || fc == 0.0) ? inf : (net / std::max(free, 1)) / (fc / ct.force.size());
  const DemEnergyReport en = engine.energies()[0];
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

/// \brief Whether `e` meets the force and energy bounds of `c` and its stress error is
///        within c.stress_tolerance.
inline bool equilibrium_met(const EquilibriumState& e, const EquilibriumCriteria& c) {
  return e.unbalanced_force_ratio < c.unbalanced_force_ratio &&
         e.kinetic_energy_ratio < c.kinetic_energy_ratio && e.stress_error < c.stress_tolerance;
}

/// \brief "equilibrium met: unbalanced force ratio X (bound B), kinetic energy ratio ...,
///        stress error ... (tolerance ...)".
inline std::string equilibrium_summary(const EquilibriumState& e, const EquilibriumCriteria& c) {
  char b[400];
  std::snprintf(
      b, sizeof b,
      "equilibrium %s: unbalanced force ratio %.3g (bound %.3g), kinetic energy ratio %.3g (bound %.3g; "
      "all grains %.3g, rattlers %.1f%%), stress error %.3g (tolerance %.3g)",
      e.met ? "met" : "NOT met", e.unbalanced_force_ratio, c.unbalanced_force_ratio, e.kinetic_energy_ratio,
      c.kinetic_energy_ratio, e.kinetic_energy_ratio_all, 100.0 * e.rattler_fraction, e.stress_error,
      c.stress_tolerance);
  return b;
}

}  // namespace lab
}  // namespace grainlab
