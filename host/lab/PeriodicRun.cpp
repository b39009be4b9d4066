/// \file PeriodicRun.cpp
/// \brief Non-template parts of the periodic recipe runs (see PeriodicRun.hpp).
#include "host/lab/PeriodicRun.hpp"

#include <cmath>

namespace grainlab {
namespace lab {

DemSetup periodic_recipe_setup(const LabRecipe& recipe, const StageRecipe& stage,
                               const std::vector<LevelSetGrain>& morphologies) {
  const auto* ins = std::get_if<InsertStage>(&stage.stage);
  require(ins, "lab stage '", stage.name, "' (", stage.type,
          "): a periodic specimen is made by an insert stage");
  PeriodicSpecimenOptions o;
  o.grains = ins->grains;
  o.solid_fraction = ins->solid_fraction;
  o.material = recipe.material;
  o.seed = recipe.seed;
  o.attempts_per_grain = std::max(1, ins->max_attempts / std::max(1, ins->grains));
  o.dt_safety = recipe.engine.dt_safety;
  DemSetup s;
  try {
    s = periodic_random_setup(morphologies, o);
  } catch (const Error& e) {
    throw Error(cat("lab stage '", stage.name, "' (insert, periodic): ", e.what()));
  }
  s.config = recipe.engine;
  return s;
}

LabSample periodic_lab_sample(const PeriodicSample& p, const PeriodicCell& cell, const std::string& stage,
                              const EquilibriumState& equilibrium) {
  LabSample s;
  s.stage = stage;
  s.step = p.step;
  s.time = p.time;
  for (int a = 0; a < 3; ++a) {
    s.box[a] = cell.h[a][a];
    s.strain[a] = p.strain[4 * a];
    s.wall_stress[a] = p.stress[4 * a];
  }
  s.p = p.pressure;
  s.q = p.deviatoric;
  s.void_ratio = p.void_ratio;
  s.inertial_number = p.inertial_number;
  s.unbalanced_force_ratio = equilibrium.unbalanced_force_ratio;
  s.kinetic_energy_ratio = equilibrium.kinetic_energy_ratio;
  return s;
}

}  // namespace lab
}  // namespace grainlab
