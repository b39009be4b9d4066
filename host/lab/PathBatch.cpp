/// \file CellPathBatch.cpp
/// \brief CellPathBatch (host/lab/CellPathBatch.hpp), compiled once per enabled backend.
#include "host/lab/CellPathBatch.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "host/common/Error.hpp"
#include "host/dem/CellResponse.hpp"
#include "host/dem/PeriodicStrain.hpp"

namespace grainlab {
namespace lab {

template <class ExecSpace>
CellPathBatch<ExecSpace>::CellPathBatch(Engine& engine, const std::vector<morphology::LevelSetGrain>& morphologies,
                                        std::vector<StrainPathTable> paths, const CellPathCursor* resume)
    : engine_(engine), paths_(std::move(paths)) {
  const int ns = engine.n_specimens();
  require(static_cast<int>(paths_.size()) == ns, "cell path batch: ", paths_.size(), " paths for ", ns,
          " specimens (one path per specimen)");
  for (int s = 0; s < ns; ++s) {
    require(engine.setup().specimens[s].periodic, "cell path batch: specimen ", s, " is not periodic");
    validate_strain_path(paths_[s], cat("cell path batch: path ", s, " ('", paths_[s].name, "')"));
    segment_steps_.push_back(strain_path_steps(paths_[s], engine.dt()));
    int64_t n = 0;
    for (int64_t k : segment_steps_.back()) n += k;
    path_total_.push_back(n);
    total_ = std::max(total_, n);
    h0_.push_back(dem::cell_matrix(engine.cell(s)));
  }
  solid_.assign(ns, 0.0);
  const dem::DemSetup& setup = engine.setup();
  for (size_t g = 0; g < setup.grains.size(); ++g)
    solid_[setup.grains[g].specimen] += morphologies[setup.grains[g].morphology].volume;
  homog_ = std::make_unique<homog::Homogenizer<ExecSpace>>(engine, homog::regions_periodic_cells(engine));
  time0_ = engine.time();
  failed_.assign(ns, 0);
  // Servo defaults per specimen: mean volume-equivalent diameter and mean density.
  servo_.assign(ns, dem::PeriodicServoSettings{});
  std::vector<double> dsum(ns, 0.0), rsum(ns, 0.0), count(ns, 0.0);
  for (const dem::DemGrain& g : setup.grains) {
    dsum[g.specimen] += std::cbrt(6.0 * morphologies[g.morphology].volume / std::acos(-1.0));
    rsum[g.specimen] += setup.materials[g.material].density;
    count[g.specimen] += 1.0;
  }
  for (int s = 0; s < ns; ++s) {
    if (count[s] > 0) {
      servo_[s].diameter = dsum[s] / count[s];
      servo_[s].density = rsum[s] / count[s];
    }
    servo_[s].cap_prescribed = false;
    mixed_.push_back(paths_[s].mixed() ? 1 : 0);
  }
  stiffness_.assign(ns, dem::CellStiffness{});
  const bool any_mixed = std::any_of(mixed_.begin(), mixed_.end(), [](uint8_t m) { return m != 0; });
  if (any_mixed && !resume)
    for (const dem::CellResponse& r : dem::cell_response(engine, false)) stress0_.push_back(r.stress);
  if (resume) {
    require(static_cast<int>(resume->h0.size()) == ns && resume->step >= 0 && resume->step <= total_,
            "cell path batch: the resume cursor (step ", resume->step, ", ", resume->h0.size(),
            " cells) does not belong to this batch (", ns, " specimens, ", total_, " steps)");
    require(resume->failed.empty() || static_cast<int>(resume->failed.size()) == ns,
            "cell path batch: the resume cursor lists ", resume->failed.size(), " failure flags for ", ns,
            " specimens");
    step_ = resume->step;
    time0_ = resume->time0;
    h0_ = resume->h0;
    if (!resume->failed.empty()) failed_ = resume->failed;
    require(!any_mixed || static_cast<int>(resume->stress0.size()) == ns, "cell path batch: the resume cursor lists ",
            resume->stress0.size(), " start stresses for ", ns, " specimens on mixed paths");
    if (any_mixed) stress0_ = resume->stress0;
  }
}

template <class ExecSpace>
void CellPathBatch<ExecSpace>::set_stiffness_interval(int steps) {
  require(steps >= 1, "cell path batch: stiffness_interval must be >= 1, got ", steps);
  stiffness_interval_ = steps;
}

template <class ExecSpace>
dem::CellControl CellPathBatch<ExecSpace>::control(int s, size_t k, int64_t segment_begin, int64_t step_end) const {
  const StrainPathTable& p = paths_[s];
  dem::CellControl c = dem::cell_control_rates(rate(s, k));
  const double f = double(step_end - segment_begin) / double(segment_steps_[s][k]);
  constexpr int I[6] = {0, 1, 2, 1, 0, 0}, J[6] = {0, 1, 2, 2, 2, 1};
  for (int u = 0; u < 6; ++u) {
    if (!p.stress[u]) continue;
    const int i = I[u], j = J[u];
    const double start = 0.5 * (stress0_[s][3 * i + j] + stress0_[s][3 * j + i]);
    c[3 * i + j] = {dem::CellControlMode::Stress, start + p.sig[k][u] + f * (p.sig[k + 1][u] - p.sig[k][u])};
    if (i != j) c[3 * j + i] = {dem::CellControlMode::StrainRate, 0.0};  // no spin from the servo
  }
  return c;
}

template <class ExecSpace>
void CellPathBatch<ExecSpace>::servo_step(const std::vector<uint8_t>& active, const std::vector<size_t>& segment,
                                          const std::vector<int64_t>& next_change, bool refresh) {
  const int ns = engine_.n_specimens();
  const std::vector<dem::CellResponse> r = dem::cell_response(engine_, refresh);  // one batched reduction
  if (refresh) {
    for (int s = 0; s < ns; ++s) stiffness_[s] = r[s].stiffness;
    last_stiffness_ = step_;
  }
  std::vector<dem::Mat3d> L(ns);
  for (int s = 0; s < ns; ++s) {
    const PeriodicCell& c = engine_.cell(s);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) L[s][3 * i + j] = c.L[i][j];
    if (!active[s] || !mixed_[s]) continue;
    const size_t k = segment[s];
    dem::PeriodicServoInput in;
    in.stress = r[s].stress;
    in.stiffness = stiffness_[s];
    in.dt = engine_.dt();
    L[s] = dem::periodic_servo_command(control(s, k, next_change[s] - segment_steps_[s][k], step_ + 1), servo_[s],
                                       in)
               .rate;
  }
  engine_.set_cell_velocity_gradients(L);
}

template <class ExecSpace>
dem::Mat3d CellPathBatch<ExecSpace>::rate(int s, size_t k) const {
  // Segment k of path s over its whole steps: the table's strain increment exactly (the
  // rate scaled by the segment's duration over steps x dt).
  dem::Mat3d L = strain_path_rate(paths_[s], k);
  const double f = (paths_[s].t[k + 1] - paths_[s].t[k]) / (segment_steps_[s][k] * engine_.dt());
  for (double& x : L) x *= f;
  return L;
}

template <class ExecSpace>
std::vector<CellPathRow> CellPathBatch<ExecSpace>::sample(const std::vector<uint8_t>& include,
                                                          const std::vector<uint8_t>& ends,
                                                          const std::vector<size_t>& segment) {
  const int ns = engine_.n_specimens();
  for (int s = 0; s < ns; ++s) {
    const auto geo = homog::periodic_cell_geometry(engine_, s);
    homog_->set_region_geometry(s, geo.first, geo.second);
  }
  const std::vector<homog::MicroState> m = homog_->compute(engine_);  // one batched reduction
  std::vector<CellPathRow> rows;
  for (int s = 0; s < ns; ++s) {
    if (!include[s]) continue;
    CellPathRow r;
    r.specimen = s;
    r.step = step_;
    r.time = engine_.time() - time0_;
    r.strain = dem::cell_strain(engine_.cell(s), h0_[s]);
    r.stress = m[s].stress_sym;
    r.pressure = m[s].pressure;
    r.deviatoric = m[s].deviatoric;
    r.void_ratio = engine_.cell_volume(s) / solid_[s] - 1.0;
    r.coordination = m[s].coordination;
    r.path_end = ends[s] != 0;
    r.segment = static_cast<int>(std::min(segment[s], segment_steps_[s].size() - 1)) + 1;
    r.micro = m[s];
    rows.push_back(r);
  }
  return rows;
}

template <class ExecSpace>
void CellPathBatch<ExecSpace>::run(int64_t sample_every, const CellPathObserver& observer) {
  require(sample_every >= 1, "cell path batch: sample_every must be >= 1, got ", sample_every);
  const int ns = engine_.n_specimens();
  // Velocity gradients of all cells, set in one call where any changes.
  std::vector<dem::Mat3d> L(ns);
  for (int s = 0; s < ns; ++s)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) L[s][3 * i + j] = engine_.cell(s).L[i][j];
  bool changed = false;
  const auto set_rate = [&](int s, const dem::Mat3d& rate) {
    changed = changed || rate != L[s];
    L[s] = rate;
  };
  const auto apply = [&]() {
    if (changed) engine_.set_cell_velocity_gradients(L);
    changed = false;
  };
  // Where every path stands at step_ (0, or the step of a resumed checkpoint): its
  // segment, the step it leaves it, or its end (L = 0, frozen unless set_freeze_ended(false)).
  // Mixed cells get their velocity gradient from the servo before every step.
  std::vector<size_t> segment(ns, 0);
  std::vector<int64_t> next_change(ns, 0);
  std::vector<uint8_t> active(ns, 1), none(ns, 0);
  for (int s = 0; s < ns; ++s) {
    int64_t end = 0;
    size_t k = 0;
    for (; k < segment_steps_[s].size(); ++k) {
      end += segment_steps_[s][k];
      if (step_ < end) break;
    }
    segment[s] = k;
    if (failed_[s]) {
      active[s] = 0;  // stopped after a failure (its engine state frozen)
    } else if (k < segment_steps_[s].size()) {
      if (!mixed_[s]) set_rate(s, rate(s, k));
      next_change[s] = end;
    } else {
      set_rate(s, dem::Mat3d{});
      active[s] = 0;
    }
  }
  apply();
  for (int s = 0; s < ns; ++s)
    if (!failed_[s] && !active[s] && freeze_) engine_.set_specimen_frozen(s, true);
  if (observer && step_ == 0) observer(sample(active, none, segment));
  while (step_ < total_) {
    // The next event: a segment change (or a path end) of any specimen, or a sample; the
    // next step while a mixed cell is active.
    int64_t next = (step_ / sample_every + 1) * sample_every;
    bool servo_now = false;
    for (int s = 0; s < ns; ++s)
      if (active[s]) {
        next = std::min(next, next_change[s]);
        servo_now = servo_now || mixed_[s];
      }
    next = std::min(next, total_);
    if (servo_now) {
      next = step_ + 1;
      // The stiffness is measured on a grid of steps that does not depend on the other
      // specimens of the batch, and that holds the regular samples (where a batch is
      // stopped and continued); and at the first servo step of a batch that has none.
      servo_step(active, segment, next_change,
                 last_stiffness_ < 0 || step_ % stiffness_interval_ == 0 || step_ % sample_every == 0);
      for (int s = 0; s < ns; ++s)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) L[s][3 * i + j] = engine_.cell(s).L[i][j];
    }
    const int64_t before = engine_.steps();
    try {
      engine_.run(next - step_);
    } catch (const dem::DemFailure& f) {
      if (!on_failure_) throw;
      std::vector<int> stop;
      for (const dem::DemFailureGrain& g : f.grains())
        if (g.specimen >= 0 && g.specimen < ns && !failed_[g.specimen] &&
            std::find(stop.begin(), stop.end(), g.specimen) == stop.end())
          stop.push_back(g.specimen);
      if (stop.empty()) throw;
      for (int s : stop) {
        on_failure_(s, f);
        set_rate(s, dem::Mat3d{});
        apply();
        engine_.quarantine_specimen(s);
        failed_[s] = 1;
        active[s] = 0;
      }
    }
    step_ += engine_.steps() - before;
    if (step_ < next) continue;  // stopped at a failure: the others go on from here
    std::vector<uint8_t> ends(ns, 0);
    for (int s = 0; s < ns; ++s) {
      if (!active[s] || next_change[s] != step_) continue;
      if (++segment[s] < segment_steps_[s].size()) {
        if (!mixed_[s]) set_rate(s, rate(s, segment[s]));
        next_change[s] += segment_steps_[s][segment[s]];
      } else {
        set_rate(s, dem::Mat3d{});  // path ended: frozen
        ends[s] = 1;
      }
    }
    apply();
    for (int s = 0; s < ns; ++s)
      if (ends[s]) {
        if (freeze_) engine_.set_specimen_frozen(s, true);
        active[s] = 0;
      }
    const bool sample_due = step_ % sample_every == 0;
    const bool any_end = std::any_of(ends.begin(), ends.end(), [](uint8_t e) { return e != 0; });
    if (observer && (sample_due || any_end)) {
      std::vector<uint8_t> include(ns, 0);
      for (int s = 0; s < ns; ++s) include[s] = ends[s] || (active[s] && sample_due);
      observer(sample(include, ends, segment));
    }
  }
  engine_.check_failure();
}

#define GRAINLAB_CELL_PATH_BATCH_INSTANTIATE(Space) template class CellPathBatch<Space>;
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_CELL_PATH_BATCH_INSTANTIATE)
#undef GRAINLAB_CELL_PATH_BATCH_INSTANTIATE

}  // namespace lab
}  // namespace grainlab
