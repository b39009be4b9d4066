/// \file LabCursor.hpp
/// \brief Stage cursors of LabSession (stage_cursor(), resume_stage()): samples and
///        equilibrium states as named doubles, so that a stage's loop variables round-trip
///        through a resume point exactly.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "host/lab/Equilibrium.hpp"
#include "host/lab/LabStages.hpp"

namespace grainlab {
namespace lab {

namespace detail {
/// \brief The numbers of a LabSample as cursor entries "<prefix>.<field>" and back.
inline void put_sample(std::map<std::string, double>& c, const std::string& p, const LabSample& s) {
  c[p + ".step"] = static_cast<double>(s.step);
  c[p + ".time"] = s.time;
  for (int a = 0; a < 3; ++a) {
    c[p + ".box" + std::to_string(a)] = s.box[a];
    c[p + ".strain" + std::to_string(a)] = s.strain[a];
    c[p + ".wall" + std::to_string(a)] = s.wall_stress[a];
  }
  c[p + ".p"] = s.p;
  c[p + ".q"] = s.q;
  c[p + ".e"] = s.void_ratio;
  c[p + ".I"] = s.inertial_number;
  c[p + ".ufr"] = s.unbalanced_force_ratio;
  c[p + ".ker"] = s.kinetic_energy_ratio;
}
inline LabSample get_sample(const std::map<std::string, double>& c, const std::string& p,
                            const std::string& stage) {
  LabSample s;
  s.stage = stage;
  s.step = static_cast<int64_t>(c.at(p + ".step"));
  s.time = c.at(p + ".time");
  for (int a = 0; a < 3; ++a) {
    s.box[a] = c.at(p + ".box" + std::to_string(a));
    s.strain[a] = c.at(p + ".strain" + std::to_string(a));
    s.wall_stress[a] = c.at(p + ".wall" + std::to_string(a));
  }
  s.p = c.at(p + ".p");
  s.q = c.at(p + ".q");
  s.void_ratio = c.at(p + ".e");
  s.inertial_number = c.at(p + ".I");
  s.unbalanced_force_ratio = c.at(p + ".ufr");
  s.kinetic_energy_ratio = c.at(p + ".ker");
  return s;
}

/// \brief An EquilibriumState as cursor entries "<prefix>.<field>" and back.
inline void put_equilibrium(std::map<std::string, double>& c, const std::string& p, const EquilibriumState& e) {
  c[p + ".ufr"] = e.unbalanced_force_ratio;
  c[p + ".ker"] = e.kinetic_energy_ratio;
  c[p + ".ker_all"] = e.kinetic_energy_ratio_all;
  c[p + ".rattlers"] = e.rattler_fraction;
  c[p + ".stress_error"] = e.stress_error;
  c[p + ".met"] = e.met ? 1.0 : 0.0;
}
inline EquilibriumState get_equilibrium(const std::map<std::string, double>& c, const std::string& p) {
  EquilibriumState e;
  e.unbalanced_force_ratio = c.at(p + ".ufr");
  e.kinetic_energy_ratio = c.at(p + ".ker");
  e.kinetic_energy_ratio_all = c.at(p + ".ker_all");
  e.rattler_fraction = c.at(p + ".rattlers");
  e.stress_error = c.at(p + ".stress_error");
  e.met = c.at(p + ".met") != 0.0;
  return e;
}
}  // namespace detail

}  // namespace lab
}  // namespace grainlab
