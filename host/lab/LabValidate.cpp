/// \file LabValidate.cpp
/// \brief Stage parameter checks (see LabValidate.hpp).
#include "host/lab/LabValidate.hpp"

#include <cmath>
#include <type_traits>

#include "host/common/Error.hpp"

namespace grainlab {
namespace lab {

namespace {

struct Checker {
  std::string where;
  template <class T>
  void operator()(bool ok, const char* key, const T& value, const char* allowed) const {
    if (!ok || (std::is_floating_point<T>::value && !std::isfinite(double(value))))
      throw Error(cat(where, ": ", key, " = ", value, " is out of range; allowed: ", allowed));
  }
};

void check_equilibrium(const Checker& c, const EquilibriumCriteria& e) {
  c(e.unbalanced_force_ratio > 0 && e.unbalanced_force_ratio <= 1, "equilibrium.unbalanced_force_ratio",
    e.unbalanced_force_ratio, "(0, 1]");
  c(e.kinetic_energy_ratio > 0 && e.kinetic_energy_ratio <= 1, "equilibrium.kinetic_energy_ratio",
    e.kinetic_energy_ratio, "(0, 1]");
  c(e.stress_tolerance > 0 && e.stress_tolerance < 1, "equilibrium.stress_tolerance", e.stress_tolerance,
    "(0, 1)");
  c(e.check_every >= 1, "equilibrium.check_every", e.check_every, ">= 1 step");
  c(e.max_time > 0 && e.max_time <= kMaxTime, "equilibrium.max_time", e.max_time, "(0, 1000] s");
}

void check_inertial(const Checker& c, double i) {
  c(i > 0 && i <= 0.1, "inertial_number", i, "(0, 0.1] (quasi-static: 1e-3 or below)");
}

void check_friction(const Checker& c, double f) {
  c(f <= kMaxFriction, "friction", f, "[0, 10], or < 0 for the material's");
}

}  // namespace

void validate_lab_inputs(const LabInputs& in) {
  const Checker c{"lab material"};
  require(!in.morphologies.empty(), "lab inputs: the morphology library is empty");
  c(in.material.density >= kDensityRange[0] && in.material.density <= kDensityRange[1], "density",
    in.material.density, "[1, 1e5] kg/m^3");
  c(in.material.kn >= kStiffnessRange[0] && in.material.kn <= kStiffnessRange[1], "kn", in.material.kn,
    "[1e-6, 1e12] N/m");
  c(in.material.kt >= 0 && in.material.kt <= kStiffnessRange[1], "kt", in.material.kt, "[0, 1e12] N/m");
  c(in.material.mu >= 0 && in.material.mu <= kMaxFriction, "friction (mu)", in.material.mu, "[0, 10]");
  c(in.material.restitution > 0 && in.material.restitution <= 1, "restitution", in.material.restitution,
    "(0, 1]");
}

std::string stage_type_name(const Stage& s) {
  static const char* names[] = {"insert", "pluviate", "consolidate", "triaxial",
                                "probe",  "hold",     "simple_shear"};
  return names[s.index()];
}

void validate_stage(const Stage& stage, const std::string& name) {
  const Checker c{cat("lab stage '", name, "' (", stage_type_name(stage), ")")};
  if (const auto* ins = std::get_if<InsertStage>(&stage)) {
    c(ins->grains >= 1, "grains", ins->grains, ">= 1");
    const bool given = ins->box[0] > 0 || ins->box[1] > 0 || ins->box[2] > 0;
    if (given)
      for (int a = 0; a < 3; ++a)
        c(ins->box[a] > 0 && ins->box[a] <= kMaxLength, "box", ins->box[a],
          "all three sides in (0, 1000] m (or all 0)");
    else
      c(ins->solid_fraction > 0 && ins->solid_fraction <= 0.35, "solid_fraction", ins->solid_fraction,
        "(0, 0.35] (random sequential insertion jams near 0.38)");
    c(ins->max_attempts >= ins->grains, "max_attempts", ins->max_attempts, ">= grains");
  } else if (const auto* plu = std::get_if<PluviateStage>(&stage)) {
    c(plu->grains >= 1, "grains", plu->grains, ">= 1");
    c(plu->width >= 0 && plu->width <= kMaxLength, "width", plu->width,
      "[0, 1000] m (0: sized for the grains)");
    c(plu->drop_height >= 0 && plu->drop_height <= kMaxLength, "drop_height", plu->drop_height,
      "[0, 1000] m");
    c(plu->rate >= 0 && plu->rate <= kMaxRate, "rate", plu->rate, "[0, 1e9] grains/s (0: all at once)");
    c(plu->gravity > 0 && plu->gravity <= kMaxGravity, "gravity", plu->gravity, "(0, 1e4] m/s^2");
    check_friction(c, plu->friction);
    c(plu->settle_damping <= kMaxDamping, "settle_damping", plu->settle_damping,
      "[0, 1e9] 1/s (< 0: automatic)");
    check_equilibrium(c, plu->equilibrium);
  } else if (const auto* con = std::get_if<ConsolidateStage>(&stage)) {
    c(con->pressure > 0 && con->pressure <= kMaxPressure, "pressure", con->pressure,
      "> 0 Pa and <= 1e10 Pa (compressive magnitude)");
    check_friction(c, con->friction);
    check_inertial(c, con->inertial_number);
    check_equilibrium(c, con->equilibrium);
    c(con->target_void_ratio >= 0 && con->target_void_ratio <= 100, "target_void_ratio",
      con->target_void_ratio, "(0, 100] (a void ratio), or 0 for no target");
    if (con->target_void_ratio > 0) {
      c(con->friction < 0, "friction", con->friction,
        "unset (< 0) with target_void_ratio: the consolidation friction is what the search sets");
      c(con->void_ratio_tolerance > 0 && con->void_ratio_tolerance < con->target_void_ratio,
        "void_ratio_tolerance", con->void_ratio_tolerance, "(0, target_void_ratio)");
      c(con->friction_range[0] >= 0, "friction_range[0]", con->friction_range[0], ">= 0");
      c(con->friction_range[1] < 0 ||
            (con->friction_range[1] > con->friction_range[0] && con->friction_range[1] <= 10),
        "friction_range[1]", con->friction_range[1], "(friction_range[0], 10], or < 0 for the material's mu");
      c(con->max_trials >= 2 && con->max_trials <= 50, "max_trials", con->max_trials, "[2, 50]");
    }
  } else if (const auto* tri = std::get_if<TriaxialStage>(&stage)) {
    c(tri->axial_strain > 0 && tri->axial_strain < 1, "axial_strain", tri->axial_strain,
      "(0, 1) (compressive magnitude)");
    c(tri->lateral_pressure >= 0 && tri->lateral_pressure <= kMaxPressure, "lateral_pressure",
      tri->lateral_pressure, "[0, 1e10] Pa (0: the mean lateral stress at the start)");
    check_inertial(c, tri->inertial_number);
    c(tri->sample_every >= 0, "sample_every", tri->sample_every,
      ">= 0 steps (0: every 1e-4 of axial strain)");
    c(tri->unload_to < 0 || tri->unload_to < 1.5, "unload_to", tri->unload_to,
      "< 0 (no unloading) or a stress ratio q/p in [0, 1.5)");
  } else if (const auto* pro = std::get_if<ProbeStage>(&stage)) {
    const double n = std::sqrt(pro->direction[0] * pro->direction[0] + pro->direction[1] * pro->direction[1] +
                               pro->direction[2] * pro->direction[2]);
    c(n > 0, "direction", n, "a non-zero vector (its norm is shown)");
    c(pro->magnitude > 0 && pro->magnitude <= kMaxPressure, "magnitude", pro->magnitude, "(0, 1e10] Pa");
    check_inertial(c, pro->inertial_number);
    check_equilibrium(c, pro->equilibrium);
  } else if (const auto* sh = std::get_if<SimpleShearStage>(&stage)) {
    c(sh->shear_strain > 0 && sh->shear_strain < 1, "shear_strain", sh->shear_strain, "(0, 1)");
    c(sh->normal_pressure >= 0 && sh->normal_pressure <= kMaxPressure, "normal_pressure", sh->normal_pressure,
      "[0, 1e10] Pa (0: the current normal stress)");
    check_inertial(c, sh->inertial_number);
    c(sh->sample_every >= 0, "sample_every", sh->sample_every, ">= 0 steps (0: every 1e-4 of shear strain)");
  } else if (const auto* hol = std::get_if<HoldStage>(&stage)) {
    c(hol->time > 0 && hol->time <= kMaxTime, "time", hol->time, "(0, 1000] s");
    c(hol->pressure >= 0 && hol->pressure <= kMaxPressure, "pressure", hol->pressure,
      "[0, 1e10] Pa (0: hold the current wall stresses)");
  }
}

}  // namespace lab
}  // namespace grainlab
