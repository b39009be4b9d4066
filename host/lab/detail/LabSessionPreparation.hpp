/// \file LabSessionPreparation.hpp
/// \brief LabSession members (host/lab/LabSession.hpp): the preparation stages (insertion,
///        pluviation with settling and the top wall lowered onto the deposit).
///        Included only by host/lab/LabSession.cpp, which instantiates LabSession once per
///        enabled backend.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
#include "host/common/Progress.hpp"
#include "host/lab/LabSession.hpp"

namespace grainlab {
namespace lab {

template <class ExecSpace>
StageReport LabSession<ExecSpace>::run_insert(const InsertStage& s) {
  StageReport r;
  const dem::BoxState b = measure();
  r.equilibrium_met = true;
  r.summary = cat("inserted ", s.grains, " grains, solid fraction ", grain_volume_ / b.volume,
                  ", void ratio ", dem::void_ratio(b.volume, grain_volume_));
  return r;
}

template <class ExecSpace>
StageReport LabSession<ExecSpace>::run_pluviate(const PluviateStage& s) {
  StageReport r;
  // Cursor: the phase (0 falling, 1 settling), the fall's start time and duration, the
  // steps of the fall so far and the end of the settling.
  bool resumed = resuming();
  const int phase = resumed ? static_cast<int>(resume_.at("phase")) : 0;
  if (!resumed) stage_friction(s.friction);  // a resumed state carries the stage friction
  const dem::DemSetup& setup = engine_->setup();
  const double g = s.gravity;
  const double v0 = std::sqrt(2.0 * g * s.drop_height);
  double t0 = engine_->time(), t_land = 0.0;
  if (resumed) {
    t0 = resume_.at("t0");
    t_land = resume_.at("t_land");
  } else {
    const dem::BoxState b0 = measure();
    const double fill = grain_volume_ / (0.6 * b0.length[0] * b0.length[1]);
    double z_top = 0.0;
    for (const dem::DemGrain& gr : setup.grains) z_top = std::max(z_top, gr.position[2]);
    const double fall = std::max(0.0, z_top - fill);
    t_land = 1.2 * (-v0 + std::sqrt(v0 * v0 + 2.0 * g * fall)) / g;
  }
  Progress prog("lab " + stage_name_, checked_count((t_land + s.equilibrium.max_time) / engine_->dt(),
                                                    kMaxSteps, cat("lab stage '", stage_name_, "': steps"),
                                                    "the most steps a stage may take"));
  const int64_t s0 = stage_s0_;
  // The fall, sampled every check_every steps like the settling.
  if (phase == 0) {
    int64_t k = resumed ? static_cast<int64_t>(resume_.at("fall_k")) : 0;
    if (resumed) resume_.clear(), resumed = false;
    while (engine_->time() - t0 < t_land) {
      engine_->step();
      if (++k % s.equilibrium.check_every == 0) {
        const LabSample smp = sample();
        mark_cursor({{"phase", 0.0}, {"t0", t0}, {"t_land", t_land}, {"fall_k", static_cast<double>(k)}});
        emit(smp);
        if (progress_on_) prog.update(engine_->steps() - s0, engine_->time(), "falling");
      }
    }
  }
  const double gamma = s.settle_damping >= 0 ? s.settle_damping : 0.01 * std::sqrt(kn_ / m_mean_);
  engine_->set_global_damping(0, gamma);
  EquilibriumState e;
  const double t_end = resumed ? resume_.at("t_end") : engine_->time() + s.equilibrium.max_time;
  resume_.clear();
  for (;;) {
    // A resumed settling repeats only the end test of its last sample.
    if (!resumed) engine_->run(s.equilibrium.check_every);
    e = equilibrium(nullptr, s.equilibrium);
    if (!resumed) {
      const LabSample smp = sample();
      mark_cursor({{"phase", 1.0}, {"t0", t0}, {"t_land", t_land}, {"t_end", t_end}});
      emit(smp);
      if (progress_on_)
        prog.update(
            engine_->steps() - s0, engine_->time(),
            cat("settling: unbalanced ", e.unbalanced_force_ratio, " kinetic ", e.kinetic_energy_ratio));
    }
    resumed = false;
    if (e.met || engine_->time() >= t_end) break;
  }
  engine_->set_global_damping(0, 0.0);
  // Top wall down onto the deposit: the highest bounding sphere.
  const dem::DemHostGrains h = engine_->grains_to_host();
  double top = 0.0;
  for (size_t k = 0; k < h.position.size(); ++k)
    top = std::max(top, h.position[k][2] + morph_[h.morphology[k]].bounding_radius);
  Vec3d p = engine_->wall_position(box_.hi[2]);
  p[2] = top;
  engine_->set_wall_position(box_.hi[2], p);
  restore_friction();
  if (progress_on_) prog.finish(cat("deposit height ", top));
  r.equilibrium_met = e.met;
  const dem::BoxState b = measure();
  r.summary = cat("pluviated ", setup.grains.size(), " grains (entry speed ", v0, " m/s, damping ", gamma,
                  " 1/s after ", t_land, " s), deposit height ", top, " m, void ratio ",
                  dem::void_ratio(b.volume, grain_volume_), "; ", equilibrium_summary(e, s.equilibrium));
  return r;
}

}  // namespace lab
}  // namespace grainlab
