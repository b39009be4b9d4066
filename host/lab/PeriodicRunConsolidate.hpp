/// \file PeriodicRunConsolidate.hpp
/// \brief The `consolidate` stage of periodic recipe runs (PeriodicRun.hpp,
///        docs/lab-periodic.md "Recipes"): isotropic consolidation of the periodic cell to
///        the stage's pressure, held to its equilibrium criteria; and, with
///        `target_void_ratio`, the friction search of VoidRatioSearch.hpp over trial
///        consolidations, each from the stage's start state (cell and grains).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "host/common/Error.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/lab/Equilibrium.hpp"
#include "host/lab/LabStages.hpp"
#include "host/lab/PeriodicLab.hpp"
#include "host/lab/VoidRatioSearch.hpp"

namespace grainlab {
namespace lab {

/// \brief Outcome of a periodic consolidation stage.
struct PeriodicConsolidation {
  bool met = false;              ///< equilibrium criteria met at the end (and the void ratio, with a target)
  EquilibriumState equilibrium;  ///< measures of the last equilibrium check
  double max_inertial_number = 0;  ///< largest I of the stage's paths at the servo's own pressure floor
  PeriodicSample last;             ///< state at the end
  int64_t steps = 0;               ///< engine steps of the (final) consolidation
  std::string search;              ///< void_ratio_search_summary() with a target, else ""
};

/// \brief Equilibrium measures of the cell against `con.equilibrium`: unbalanced-force and
///        kinetic-energy ratios, and the largest deviation of the Love-Weber stress from
///        the isotropic target (normal components from -pressure, shear ones from 0),
///        relative to the pressure.
template <class ExecSpace>
EquilibriumState periodic_consolidation_equilibrium(const PeriodicLab<ExecSpace>& lab,
                                                    const DemEngine<ExecSpace>& engine,
                                                    const std::vector<double>& mass,
                                                    const ConsolidateStage& con) {
  EquilibriumState eq = equilibrium_ratios(engine, mass);
  const Sym6 s = symmetric_part(lab.micro_state().stress);
  for (int d = 0; d < 6; ++d)
    eq.stress_error =
        std::max(eq.stress_error, std::fabs(s[d] + (d < 3 ? con.pressure : 0.0)) / con.pressure);
  eq.met = equilibrium_met(eq, con.equilibrium);
  return eq;
}

/// \brief Isotropic consolidation of the periodic specimen 0 of `engine` to
///        `con.pressure` (first with the rate cap's pressure floor at the target when the
///        cell carries less than half of it: a loose start has no pressure to scale the cap
///        with), then held until `con.equilibrium` is met or its max_time has run.
///        `friction` >= 0: the consolidation runs at this inter-particle friction and the
///        material's `material_mu` is restored after it; with `rehold` and a restored
///        friction below the consolidation's, the cell is then held to equilibrium again
///        (a search trial: a structure built at a higher friction may collapse when it is
///        lowered; a raised friction leaves every contact force inside its Coulomb cone, so
///        the state stays as it is and the measures of the last check stand). `label`: progress lines;
///        `observer`: every sample (every check_every steps).
template <class ExecSpace>
PeriodicConsolidation consolidate_periodic(DemEngine<ExecSpace>& engine, const PeriodicLabSettings& base,
                                           const ConsolidateStage& con, const std::vector<double>& mass,
                                           double friction, double material_mu, bool rehold,
                                           const std::string& label, const PeriodicObserver& observer) {
  const int64_t steps0 = engine.steps();
  if (friction >= 0) engine.set_material_friction(0, friction);
  PeriodicLabSettings ls = base;
  ls.servo.inertial_number = con.inertial_number;
  ls.stress_tolerance = con.equilibrium.stress_tolerance;
  ls.settle_steps = con.equilibrium.check_every;
  ls.observe_every = con.equilibrium.check_every;
  const int64_t max_steps =
      std::max<int64_t>(1, static_cast<int64_t>(con.equilibrium.max_time / engine.dt()));
  PeriodicLab<ExecSpace> lab(engine, ls);
  PeriodicConsolidation c;
  int64_t used = 0;
  if (lab.sample().pressure < 0.5 * con.pressure) {
    lab.settings().servo.pressure_floor = std::max(ls.servo.pressure_floor, con.pressure);
    used += lab.isotropic(con.pressure, max_steps, observer).steps;
    lab.settings().servo.pressure_floor = ls.servo.pressure_floor;
  }
  const PeriodicPathResult res =
      lab.isotropic(con.pressure, std::max<int64_t>(1, max_steps - used), observer);
  used += res.steps;
  c.max_inertial_number = res.max_inertial_number;
  const CellControl iso = cell_control_isotropic(con.pressure);
  // Hold until the force and energy ratios are met too (or `budget` steps); with
  // `step_first`, check_every steps before the first check (the measures of a state whose
  // contact law just changed are stale).
  const auto hold = [&](int64_t& spent, int64_t budget, bool step_first) {
    EquilibriumState eq;
    for (bool run = step_first;; run = true) {
      if (run) {
        const PeriodicPathResult h = lab.run(iso, con.equilibrium.check_every, {}, "hold " + label, observer);
        spent += h.steps;
        c.max_inertial_number = std::max(c.max_inertial_number, h.max_inertial_number);
      }
      eq = periodic_consolidation_equilibrium(lab, engine, mass, con);
      if (eq.met || spent >= budget) return eq;
    }
  };
  c.equilibrium = hold(used, max_steps, false);
  c.met = c.equilibrium.met;
  if (friction >= 0) {
    engine.set_material_friction(0, material_mu);
    if (rehold && friction > material_mu) {
      lab.reload_contact_laws();
      int64_t again = 0;
      c.equilibrium = hold(again, max_steps, true);
      c.met = c.met && c.equilibrium.met;
    }
  }
  c.last = lab.sample();
  c.steps = engine.steps() - steps0;
  return c;
}

/// \brief `con.target_void_ratio` > 0 on a periodic cell: the friction search
///        (search_consolidation_friction) over trial consolidations (consolidate_periodic
///        with the trial friction, the material's restored and held again), each trial
///        after the first from the stage's start state (the engine rebuilt from its saved
///        state: cell and grains exactly; the engine object is kept). The trials are not
///        observed; the closest trial is run again from the start state as the stage's
///        result, observed. `met` also needs the target reached; `search` reports the trials.
template <class ExecSpace>
PeriodicConsolidation consolidate_periodic_to_void_ratio(
    DemEngine<ExecSpace>& engine, const std::vector<LevelSetGrain>& morphologies,
    const PeriodicLabSettings& base, const ConsolidateStage& con, const std::vector<double>& mass,
    double material_mu, const std::string& name, const PeriodicObserver& observer) {
  using Engine = DemEngine<ExecSpace>;
  require(con.target_void_ratio > 0, "consolidate_periodic_to_void_ratio: stage '", name,
          "' has no target_void_ratio");
  const DemEngineState start = engine.save_state();
  const VoidRatioSearch search =
      search_consolidation_friction(con, material_mu, name, [&](double mu, int index) {
        if (index > 0) engine = Engine(morphologies, start);
        const PeriodicConsolidation t = consolidate_periodic(engine, base, con, mass, mu, material_mu, true,
                                                             cat(name, " trial ", index + 1, " mu=", mu), {});
        VoidRatioTrial trial;
        trial.friction = mu;
        trial.void_ratio = t.last.void_ratio;
        trial.equilibrium = t.met;
        trial.steps = t.steps;
        return trial;
      });
  engine = Engine(morphologies, start);
  PeriodicConsolidation c = consolidate_periodic(engine, base, con, mass, search.best().friction, material_mu,
                                                 true, name, observer);
  c.met = c.met && void_ratio_reached(con, c.last.void_ratio);
  c.search = void_ratio_search_summary(con, search, c.last.void_ratio, material_mu);
  return c;
}

}  // namespace lab
}  // namespace grainlab
