/// \file LabTestSupport.hpp
/// \brief Small lab specimens for the lab tests: spheres of three sizes (d 0.9, 1.0,
///        1.1 mm; 150 nodes at 20 cells per diameter), thesis Table 3.1 contact law,
///        inserted at solid fraction 0.22 and consolidated isotropically.
#pragma once

#include <cstdint>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include "host/dem/DemEngineState.hpp"
#include "host/lab/LabSession.hpp"
#include "host/morphology/GrainBuilder.hpp"

namespace grainlab {
namespace test {

/// \brief The three sphere morphologies and the material of the lab tests.
inline lab::LabInputs lab_sphere_inputs(double mu, uint64_t seed) {
  lab::LabInputs in;
  morphology::BuildOptions bo;
  bo.cells_per_diameter = 20;
  bo.nodes = 150;
  for (double r : {0.45e-3, 0.5e-3, 0.55e-3}) {
    ++bo.seed;
    in.morphologies.push_back(morphology::make_sphere(r, bo));
  }
  in.material.name = "glass";
  in.material.density = 2500;
  in.material.kn = 3e4;
  in.material.kt = 2.7e4;
  in.material.mu = mu;
  in.material.restitution = 0.6;
  in.seed = seed;
  return in;
}

/// \brief State of `grains` spheres (material mu 0.5) inserted and consolidated to
///        `pressure` with inter-particle friction `consolidation_mu` (0: dense, 1: loose),
///        cached per argument set so that one preparation serves all tests of a binary;
///        `seed` is the insertion seed (positions, orientations, sizes).
///        Consolidation runs at I = 2e-2 (twenty times the default bound: only the
///        preparation is sped up; the gas-like start carries no load, and the tests
///        measure stages that run at their own bounds) to equilibrium with an
///        unbalanced-force ratio of 1e-2 and a kinetic-energy ratio of 3e-2 (frictionless
///        spheres keep the spin they got from the discretised level-set normals: ~95% of
///        their kinetic energy), at most 0.012 s.
template <class ExecSpace>
const std::pair<std::vector<morphology::LevelSetGrain>, dem::DemEngineState>& lab_prepared_spheres(int grains, double pressure,
                                                                                  double consolidation_mu,
                                                                                  uint64_t seed = 3) {
  static std::map<std::tuple<int, double, double, uint64_t>,
                  std::pair<std::vector<morphology::LevelSetGrain>, dem::DemEngineState>>
      cache;
  const auto key = std::make_tuple(grains, pressure, consolidation_mu, seed);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const lab::LabInputs in = lab_sphere_inputs(0.5, seed);
  lab::InsertStage ins;
  ins.grains = grains;
  ins.solid_fraction = 0.22;
  lab::LabSession<ExecSpace> s(in, ins, "insert");
  s.run(ins, "insert", {}, false);
  lab::ConsolidateStage c;
  c.pressure = pressure;
  c.friction = consolidation_mu;
  c.inertial_number = 2e-2;
  c.equilibrium.kinetic_energy_ratio = 3e-2;
  c.equilibrium.max_time = 0.012;
  s.run(c, "consolidate", {}, false);
  return cache.emplace(key, std::make_pair(in.morphologies, s.save_state())).first->second;
}

}  // namespace test
}  // namespace grainlab
