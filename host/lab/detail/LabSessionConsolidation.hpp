/// \file LabSessionConsolidation.hpp
/// \brief LabSession members (host/lab/LabSession.hpp): isotropic consolidation, also to a
///        target void ratio by the friction search of host/lab/VoidRatioSearch.hpp.
///        Included only by host/lab/LabSession.cpp, which instantiates LabSession once per
///        enabled backend.
#pragma once

#include <array>
#include <string>

#include "host/common/Error.hpp"
#include "host/lab/LabSession.hpp"
#include "host/lab/VoidRatioSearch.hpp"

namespace grainlab {
namespace lab {

template <class ExecSpace>
StageReport LabSession<ExecSpace>::run_consolidate(const ConsolidateStage& s) {
  if (s.target_void_ratio > 0) return run_consolidate_to_void_ratio(s);
  StageReport r;
  gravity_off();
  if (!resuming()) stage_friction(s.friction);  // a resumed state carries the stage friction
  const std::array<AxisControl, 3> c{AxisControl{AxisMode::Stress, s.pressure},
                                     AxisControl{AxisMode::Stress, s.pressure},
                                     AxisControl{AxisMode::Stress, s.pressure}};
  EquilibriumState e;
  r.equilibrium_met = hold_to_equilibrium(c, settings(s.inertial_number, s.pressure), s.equilibrium, e, true);
  restore_friction();
  const LabSample smp = sample();
  r.summary = cat("consolidated to p = ", smp.p, " Pa (target ", s.pressure, " Pa), void ratio ",
                  smp.void_ratio, "; ", equilibrium_summary(e, s.equilibrium));
  return r;
}

template <class ExecSpace>
bool LabSession<ExecSpace>::consolidate_with_friction(const ConsolidateStage& s, double friction,
                                                      EquilibriumState& e) {
  gravity_off();
  stage_friction(friction);
  const std::array<AxisControl, 3> c{AxisControl{AxisMode::Stress, s.pressure},
                                     AxisControl{AxisMode::Stress, s.pressure},
                                     AxisControl{AxisMode::Stress, s.pressure}};
  const ServoSettings st = settings(s.inertial_number, s.pressure);
  const bool met = hold_to_equilibrium(c, st, s.equilibrium, e);
  restore_friction();
  return hold_to_equilibrium(c, st, s.equilibrium, e) && met;
}

template <class ExecSpace>
StageReport LabSession<ExecSpace>::run_consolidate_to_void_ratio(const ConsolidateStage& s) {
  StageReport r;
  const dem::DemEngineState start = engine_->save_state();
  const Observer observer = observer_;
  const std::string name = stage_name_;
  observer_ = Observer();
  const VoidRatioSearch search =
      search_consolidation_friction(s, mu_material_, name, [&](double mu, int index) {
        if (index > 0) reset_to(start);
        stage_name_ = cat(name, " trial ", index + 1, " mu=", mu);
        EquilibriumState e;
        // Named fields, not a braced list: nvcc 13's front end mangles {mu, sample().x, met}
        // in a call inside this template member into a comma expression.
        VoidRatioTrial trial;
        trial.friction = mu;
        trial.equilibrium = consolidate_with_friction(s, mu, e);
        trial.void_ratio = sample().void_ratio;
        trial.steps = engine_->steps() - start.steps;
        return trial;
      });
  reset_to(start);
  stage_name_ = name;
  observer_ = observer;
  EquilibriumState e;
  const bool met = consolidate_with_friction(s, search.best().friction, e);
  const LabSample smp = sample();
  r.equilibrium_met = met && void_ratio_reached(s, smp.void_ratio);
  r.summary = cat("consolidated to p = ", smp.p, " Pa (target ", s.pressure, " Pa), ",
                  void_ratio_search_summary(s, search, smp.void_ratio, mu_material_), "; ",
                  equilibrium_summary(e, s.equilibrium));
  return r;
}

}  // namespace lab
}  // namespace grainlab
