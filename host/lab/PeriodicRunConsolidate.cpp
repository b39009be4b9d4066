/// \file PeriodicRunConsolidate.cpp
/// \brief Periodic consolidation (host/lab/PeriodicRunConsolidate.hpp), compiled once per
///        enabled backend.
#include "host/lab/PeriodicRunConsolidate.hpp"

#include <algorithm>
#include <cmath>

#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"

namespace grainlab {
namespace lab {

template <class ExecSpace>
EquilibriumState periodic_consolidation_equilibrium(const PeriodicLab<ExecSpace>& lab,
                                                    const dem::DemEngine<ExecSpace>& engine,
                                                    const ConsolidateStage& con) {
  EquilibriumState eq = equilibrium_ratios(engine);
  const homog::Sym6 s = homog::symmetric_part(lab.micro_state().stress);
  for (int d = 0; d < 6; ++d)
    eq.stress_error =
        std::max(eq.stress_error, std::fabs(s[d] + (d < 3 ? con.pressure : 0.0)) / con.pressure);
  eq.met = equilibrium_met(eq, con.equilibrium);
  return eq;
}

template <class ExecSpace>
PeriodicConsolidation consolidate_periodic(dem::DemEngine<ExecSpace>& engine, const PeriodicLabSettings& base,
                                           const ConsolidateStage& con,
                                           double friction, double material_mu, bool rehold,
                                           const std::string& label, const PeriodicObserver& observer) {
  const int64_t steps0 = engine.steps();
  if (friction >= 0) engine.set_material_friction(0, friction);
  PeriodicLabSettings ls = base;
  ls.servo.inertial_number = con.inertial_number;
  ls.stress_tolerance = con.equilibrium.stress_tolerance;
  ls.settle_steps = con.equilibrium.check_every;
  ls.observe_every = con.equilibrium.check_every;
  const int64_t max_steps = std::max<int64_t>(
      1, checked_count(con.equilibrium.max_time / engine.dt(), kMaxSteps,
                       std::string("periodic consolidation: steps"), "the most steps a stage may take"));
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
  const dem::CellControl iso = dem::cell_control_isotropic(con.pressure);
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
      eq = periodic_consolidation_equilibrium(lab, engine, con);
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

template <class ExecSpace>
PeriodicConsolidation consolidate_periodic_to_void_ratio(
    dem::DemEngine<ExecSpace>& engine, const std::vector<morphology::LevelSetGrain>& morphologies,
    const PeriodicLabSettings& base, const ConsolidateStage& con,
    double material_mu, const std::string& name, const PeriodicObserver& observer) {
  using Engine = dem::DemEngine<ExecSpace>;
  require(con.target_void_ratio > 0, "consolidate_periodic_to_void_ratio: stage '", name,
          "' has no target_void_ratio");
  const dem::DemEngineState start = engine.save_state();
  const VoidRatioSearch search =
      search_consolidation_friction(con, material_mu, name, [&](double mu, int index) {
        if (index > 0) engine = Engine(morphologies, start);
        const PeriodicConsolidation t = consolidate_periodic(engine, base, con, mu, material_mu, true,
                                                             cat(name, " trial ", index + 1, " mu=", mu), {});
        VoidRatioTrial trial;
        trial.friction = mu;
        trial.void_ratio = t.last.void_ratio;
        trial.equilibrium = t.met;
        trial.steps = t.steps;
        return trial;
      });
  engine = Engine(morphologies, start);
  PeriodicConsolidation c = consolidate_periodic(engine, base, con, search.best().friction, material_mu,
                                                 true, name, observer);
  c.met = c.met && void_ratio_reached(con, c.last.void_ratio);
  c.search = void_ratio_search_summary(con, search, c.last.void_ratio, material_mu);
  return c;
}

#define GRAINLAB_PERIODIC_CONSOLIDATION_INSTANTIATE(Space)                                                \
  template EquilibriumState periodic_consolidation_equilibrium<Space>(                                    \
      const PeriodicLab<Space>&, const dem::DemEngine<Space>&, const ConsolidateStage&);                                                                           \
  template PeriodicConsolidation consolidate_periodic<Space>(                                             \
      dem::DemEngine<Space>&, const PeriodicLabSettings&, const ConsolidateStage&, \
      double, double, bool, const std::string&, const PeriodicObserver&);                                 \
  template PeriodicConsolidation consolidate_periodic_to_void_ratio<Space>(                               \
      dem::DemEngine<Space>&, const std::vector<morphology::LevelSetGrain>&, const PeriodicLabSettings&,                   \
      const ConsolidateStage&, double, const std::string&,                    \
      const PeriodicObserver&);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_PERIODIC_CONSOLIDATION_INSTANTIATE)
#undef GRAINLAB_PERIODIC_CONSOLIDATION_INSTANTIATE

}  // namespace lab
}  // namespace grainlab
