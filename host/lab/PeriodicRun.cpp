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

Mat3d cell_matrix(const PeriodicCell& cell) {
  Mat3d h{};
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) h[3 * r + k] = cell.h[r][k];
  return h;
}

std::array<double, 6> periodic_mandel_strain(const PeriodicCell& cell, const Mat3d& h0) {
  const Mat3d e = cell_strain(cell, h0);
  const double r2 = std::sqrt(2.0);
  return {e[0], e[4], e[8], r2 * e[5], r2 * e[2], r2 * e[1]};
}

}  // namespace lab
}  // namespace grainlab
