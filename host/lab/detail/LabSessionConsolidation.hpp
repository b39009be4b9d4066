/// \file LabSessionConsolidation.hpp
/// \brief LabSession members (host/lab/LabSession.hpp): isotropic consolidation, also to a
///        target void ratio by the friction search of host/lab/VoidRatioSearch.hpp.
///        Included only by host/lab/LabSession.cpp, which instantiates LabSession once per
///        enabled backend.
#pragma once

#include <array>
#include <map>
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
  EquilibriumState e;
  r.equilibrium_met = consolidate_with_friction(s, s.friction, e, true);
  const LabSample smp = sample();
  const bool temporary = s.friction >= 0 && s.friction != mu_material_;
  r.summary = cat("consolidated to p = ", smp.p, " Pa (target ", s.pressure, " Pa), void ratio ",
                  smp.void_ratio,
                  temporary ? cat(" (at friction ", s.friction, ", then held again at the material's ",
                                  mu_material_, ")")
                            : std::string(),
                  "; ", equilibrium_summary(e, s.equilibrium));
  return r;
}

template <class ExecSpace>
bool LabSession<ExecSpace>::consolidate_with_friction(const ConsolidateStage& s, double friction,
                                                      EquilibriumState& e, bool resumable) {
  gravity_off();
  // Hold 0 at `friction`; hold 1 at the material's friction restored, when they differ. A
  // resumed state carries the friction of the hold it stopped in.
  int hold = 0;
  bool met0 = false;
  if (resumable && resuming()) {
    hold = static_cast<int>(resume_.at("hold"));
    if (hold == 1) met0 = resume_.at("met0") != 0.0;
  } else {
    stage_friction(friction);
  }
  const std::array<AxisControl, 3> c{AxisControl{AxisMode::Stress, s.pressure},
                                     AxisControl{AxisMode::Stress, s.pressure},
                                     AxisControl{AxisMode::Stress, s.pressure}};
  const ServoSettings st = settings(s.inertial_number, s.pressure);
  if (hold == 0) {
    const std::map<std::string, double> at0{{"hold", 0.0}};
    met0 = hold_to_equilibrium(c, st, s.equilibrium, e, resumable ? &at0 : nullptr);
    restore_friction();
  }
  if (!(friction >= 0 && friction != mu_material_)) return met0;
  const std::map<std::string, double> at1{{"hold", 1.0}, {"met0", met0 ? 1.0 : 0.0}};
  return hold_to_equilibrium(c, st, s.equilibrium, e, resumable ? &at1 : nullptr) && met0;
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
