/// \file PathBatch.cpp
/// \brief PathBatch (host/lab/PathBatch.hpp), compiled once per enabled backend.
#include "host/lab/PathBatch.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "host/common/Error.hpp"
#include "host/dem/CellResponse.hpp"
#include "host/dem/PeriodicStrain.hpp"
#include "host/lab/BoxControl.hpp"
#include "host/lab/Equilibrium.hpp"
#include "host/lab/Preparation.hpp"

namespace grainlab {
namespace lab {

namespace {

/// Voigt component u (xx, yy, zz, yz, xz, xy) as row-major indices (i, j), i <= j.
constexpr int kI[6] = {0, 1, 2, 1, 0, 0}, kJ[6] = {0, 1, 2, 2, 2, 1};

dem::Mat3d diag(const Vec3d& v) { return {v[0], 0, 0, 0, v[1], 0, 0, 0, v[2]}; }

}  // namespace

template <class ExecSpace>
PathBatch<ExecSpace>::PathBatch(Engine& engine, const std::vector<morphology::LevelSetGrain>& morphologies,
                                std::vector<StrainPathTable> paths, const PathCursor* resume)
    : engine_(engine), paths_(std::move(paths)) {
  const int ns = engine.n_specimens();
  const dem::DemSetup& setup = engine.setup();
  require(static_cast<int>(paths_.size()) == ns, "path batch: ", paths_.size(), " paths for ", ns,
          " specimens (one path per specimen)");
  require(ns >= 1, "path batch: the engine has no specimen");
  walls_ = !setup.specimens[0].periodic;
  for (int s = 0; s < ns; ++s) {
    require(setup.specimens[s].periodic != walls_, "path batch: specimen ", s, " is ",
            walls_ ? "periodic" : "wall-bounded", ", specimen 0 is not: a batch holds one kind");
    const std::string what = cat("path batch: path ", s, " ('", paths_[s].name, "')");
    validate_strain_path(paths_[s], what);
    if (walls_) {
      box_.push_back(dem::find_wall_box(setup, s));  // throws naming the specimen
      validate_box_path(paths_[s], what);
    }
    segment_steps_.push_back(strain_path_steps(paths_[s], engine.dt()));
    int64_t n = 0;
    for (int64_t k : segment_steps_.back()) n += k;
    path_total_.push_back(n);
    total_ = std::max(total_, n);
    solid_.push_back(total_grain_volume(setup, morphologies, s));
    mixed_.push_back(paths_[s].mixed() ? 1 : 0);
  }
  const bool any_mixed = std::any_of(mixed_.begin(), mixed_.end(), [](uint8_t m) { return m != 0; });
  std::vector<dem::BoxState> b;
  if (walls_) {
    b = boxes();
    std::vector<double> volumes;
    for (int s = 0; s < ns; ++s) {
      h0_.push_back(diag(b[s].length));
      volumes.push_back(b[s].volume);
    }
    homog_ = std::make_unique<homog::Homogenizer<ExecSpace>>(engine, homog::regions_whole_specimens(engine, volumes));
  } else {
    for (int s = 0; s < ns; ++s) h0_.push_back(dem::cell_matrix(engine.cell(s)));
    homog_ = std::make_unique<homog::Homogenizer<ExecSpace>>(engine, homog::regions_periodic_cells(engine));
  }
  time0_ = engine.time();
  failed_.assign(ns, 0);
  // Servo defaults per specimen (mixed paths).
  for (int s = 0; s < ns; ++s) {
    if (walls_) {
      wall_servo_.push_back(wall_servo_settings(setup, morphologies, box_[s]));
    } else {
      dem::PeriodicServoSettings st;
      st.diameter = mean_grain_diameter(setup, morphologies, s);
      double rho = 0.0, count = 0.0;
      for (const dem::DemGrain& g : setup.grains)
        if (g.specimen == s) {
          rho += setup.materials[g.material].density;
          count += 1.0;
        }
      if (count > 0) st.density = rho / count;
      st.cap_prescribed = false;
      servo_.push_back(st);
    }
  }
  stiffness_.assign(walls_ ? 0 : ns, dem::CellStiffness{});
  if (any_mixed && !resume) {
    if (walls_) {
      for (int s = 0; s < ns; ++s) stress0_.push_back(diag(b[s].wall_stress));
      integral_.assign(ns, Vec3d{0, 0, 0});
    } else {
      for (const dem::CellResponse& r : dem::cell_response(engine, false)) stress0_.push_back(r.stress);
    }
  }
  if (resume) {
    require(static_cast<int>(resume->h0.size()) == ns && resume->step >= 0 && resume->step <= total_,
            "path batch: the resume cursor (step ", resume->step, ", ", resume->h0.size(),
            " specimens) does not belong to this batch (", ns, " specimens, ", total_, " steps)");
    require(resume->failed.empty() || static_cast<int>(resume->failed.size()) == ns,
            "path batch: the resume cursor lists ", resume->failed.size(), " failure flags for ", ns, " specimens");
    step_ = resume->step;
    time0_ = resume->time0;
    h0_ = resume->h0;
    if (!resume->failed.empty()) failed_ = resume->failed;
    require(!any_mixed || static_cast<int>(resume->stress0.size()) == ns, "path batch: the resume cursor lists ",
            resume->stress0.size(), " start stresses for ", ns, " specimens on mixed paths");
    require(!any_mixed || !walls_ || static_cast<int>(resume->integral.size()) == ns,
            "path batch: the resume cursor lists ", resume->integral.size(), " wall servo states for ", ns,
            " boxes on mixed paths");
    if (any_mixed) stress0_ = resume->stress0;
    if (any_mixed && walls_) integral_ = resume->integral;
  }
  // Where every path stands: from the cursor's schedule, or from the step (no settle
  // segment has ended early: every segment took its steps).
  segment_.assign(ns, 0);
  next_change_.assign(ns, 0);
  if (resume && !resume->segment.empty()) {
    require(static_cast<int>(resume->segment.size()) == ns && static_cast<int>(resume->segment_end.size()) == ns,
            "path batch: the resume cursor lists ", resume->segment.size(), " segments and ",
            resume->segment_end.size(), " segment ends for ", ns, " specimens");
    for (int s = 0; s < ns; ++s) {
      const int64_t k = resume->segment[s], n = static_cast<int64_t>(segment_steps_[s].size());
      require(k >= 0 && k <= n && resume->segment_end[s] >= 0 && resume->segment_end[s] <= total_ &&
                  (k == n || resume->segment_end[s] > step_),
              "path batch: the resume cursor puts specimen ", s, " in segment ", k, " (ending at step ",
              resume->segment_end[s], ") at step ", step_, "; its path has ", n, " segments");
      segment_[s] = static_cast<size_t>(k);
      next_change_[s] = resume->segment_end[s];
    }
  } else {
    for (int s = 0; s < ns; ++s) {
      int64_t end = 0;
      size_t k = 0;
      for (; k < segment_steps_[s].size(); ++k) {
        end += segment_steps_[s][k];
        if (step_ < end) break;
      }
      segment_[s] = k;
      next_change_[s] = end;
      if (resume)
        for (size_t j = 0; j < segment_steps_[s].size(); ++j)
          require(!paths_[s].settles(j), "path batch: the resume cursor has no segment schedule, and path ", s,
                  " ('", paths_[s].name, "') has settle segments");
    }
  }
  pending_ = engine.cell_velocity_gradients();  // zero for boxes
}

template <class ExecSpace>
PathCursor PathBatch<ExecSpace>::cursor() const {
  PathCursor c{step_, time0_, h0_, failed_, stress0_, integral_, {}, {}};
  for (size_t s = 0; s < segment_.size(); ++s) {
    c.segment.push_back(static_cast<int64_t>(segment_[s]));
    c.segment_end.push_back(next_change_[s]);
  }
  return c;
}

template <class ExecSpace>
bool PathBatch<ExecSpace>::finished() const {
  for (int s = 0; s < engine_.n_specimens(); ++s)
    if (!ended(s)) return false;
  return true;
}

template <class ExecSpace>
void PathBatch<ExecSpace>::set_equilibrium(const EquilibriumCriteria& c) {
  require(c.check_every >= 1, "path batch: equilibrium check_every must be >= 1, got ", c.check_every);
  require(c.unbalanced_force_ratio > 0 && c.kinetic_energy_ratio > 0 && c.stress_tolerance > 0,
          "path batch: the equilibrium bounds must be > 0 (unbalanced force ratio ", c.unbalanced_force_ratio,
          ", kinetic energy ratio ", c.kinetic_energy_ratio, ", stress tolerance ", c.stress_tolerance, ")");
  equilibrium_ = c;
}

template <class ExecSpace>
void PathBatch<ExecSpace>::set_stiffness_interval(int steps) {
  require(steps >= 1, "path batch: stiffness_interval must be >= 1, got ", steps);
  stiffness_interval_ = steps;
}

template <class ExecSpace>
std::vector<dem::BoxState> PathBatch<ExecSpace>::boxes(WallLoads* loads_out) const {
  const WallLoads loads = engine_.wall_loads();  // one reduction over every wall
  if (loads_out) *loads_out = loads;
  return measure_boxes(engine_, box_, loads);
}

template <class ExecSpace>
dem::Mat3d PathBatch<ExecSpace>::rate(int s, size_t k) const {
  // Segment k of path s over its whole steps: the table's strain increment exactly (the
  // rate scaled by the segment's duration over steps x dt).
  dem::Mat3d L = strain_path_rate(paths_[s], k);
  const double f = (paths_[s].t[k + 1] - paths_[s].t[k]) / (segment_steps_[s][k] * engine_.dt());
  for (double& x : L) x *= f;
  return L;
}

template <class ExecSpace>
double PathBatch<ExecSpace>::stress_target(int s, size_t k, int u, int64_t segment_begin, int64_t step_end) const {
  const StrainPathTable& p = paths_[s];
  const double f = double(step_end - segment_begin) / double(segment_steps_[s][k]);
  const int i = kI[u], j = kJ[u];
  const double start = 0.5 * (stress0_[s][3 * i + j] + stress0_[s][3 * j + i]);
  return start + p.sig[k][u] + f * (p.sig[k + 1][u] - p.sig[k][u]);
}

template <class ExecSpace>
dem::CellControl PathBatch<ExecSpace>::cell_control(int s, size_t k, int64_t segment_begin, int64_t step_end) const {
  dem::CellControl c = dem::cell_control_rates(rate(s, k));
  for (int u = 0; u < 6; ++u) {
    if (!paths_[s].stress[u]) continue;
    const int i = kI[u], j = kJ[u];
    c[3 * i + j] = {dem::CellControlMode::Stress, stress_target(s, k, u, segment_begin, step_end)};
    if (i != j) c[3 * j + i] = {dem::CellControlMode::StrainRate, 0.0};  // no spin from the servo
  }
  return c;
}

template <class ExecSpace>
void PathBatch<ExecSpace>::prescribe(int s, const dem::Mat3d& D) {
  if (!walls_) {
    pending_changed_ = pending_changed_ || D != pending_[s];
    pending_[s] = D;
    return;
  }
  // Engineering strain rates of the box: each wall of axis a moves at 0.5 D_aa L0_a, so
  // that the length changes by the table's increment times L0.
  set_box_wall_rates(engine_, box_[s], {D[0], D[4], D[8]}, {h0_[s][0], h0_[s][4], h0_[s][8]});
}

template <class ExecSpace>
void PathBatch<ExecSpace>::apply_rates() {
  if (pending_changed_) engine_.set_cell_velocity_gradients(pending_);
  pending_changed_ = false;
}

template <class ExecSpace>
void PathBatch<ExecSpace>::servo_step(const std::vector<uint8_t>& active, bool refresh) {
  const int ns = engine_.n_specimens();
  if (walls_) {
    WallLoads loads;
    const std::vector<dem::BoxState> b = boxes(&loads);  // one wall-load reduction for every box
    for (int s = 0; s < ns; ++s) {
      if (!active[s] || !mixed_[s]) continue;
      const size_t k = segment_[s];
      const dem::Mat3d D = rate(s, k);
      std::array<AxisControl, 3> c;
      ServoInput in;
      in.box = b[s];
      for (int a = 0; a < 3; ++a) {
        if (paths_[s].stress[a])  // compressive target pressure of the axis
          c[a] = {AxisMode::Stress, -stress_target(s, k, a, segment_begin(s), step_ + 1)};
        else  // the table's engineering rate as the true rate of the current length
          c[a] = {AxisMode::StrainRate, D[4 * a] * h0_[s][4 * a] / b[s].length[a]};
      }
      box_wall_contacts(box_[s], loads, in.wall_nodes, in.wall_grains);
      in.integral = integral_[s];
      in.dt = engine_.dt();
      const ServoCommand cmd = servo_command(c, wall_servo_[s], in);
      integral_[s] = cmd.integral;
      set_box_wall_rates(engine_, box_[s], cmd.strain_rate, b[s].length);
    }
    return;
  }
  const std::vector<dem::CellResponse> r = dem::cell_response(engine_, refresh);  // one batched reduction
  if (refresh) {
    for (int s = 0; s < ns; ++s) stiffness_[s] = r[s].stiffness;
    last_stiffness_ = step_;
  }
  for (int s = 0; s < ns; ++s) {
    if (!active[s] || !mixed_[s]) continue;
    dem::PeriodicServoInput in;
    in.stress = r[s].stress;
    in.stiffness = stiffness_[s];
    in.dt = engine_.dt();
    prescribe(s, dem::periodic_servo_command(cell_control(s, segment_[s], segment_begin(s), step_ + 1), servo_[s], in).rate);
  }
  apply_rates();
}

template <class ExecSpace>
std::vector<PathRow> PathBatch<ExecSpace>::sample(const std::vector<uint8_t>& include,
                                                  const std::vector<uint8_t>& ends) {
  const int ns = engine_.n_specimens();
  std::vector<dem::BoxState> b;
  if (walls_) b = boxes();
  std::vector<double> volume(ns);
  for (int s = 0; s < ns; ++s) {
    if (walls_) {
      Vec3d c;
      for (int d = 0; d < 3; ++d)
        c[d] = 0.5 * (engine_.wall_position(box_[s].lo[d])[d] + engine_.wall_position(box_[s].hi[d])[d]);
      volume[s] = b[s].volume;
      homog_->set_region_geometry(s, volume[s], c);
    } else {
      const auto geo = homog::periodic_cell_geometry(engine_, s);
      volume[s] = geo.first;
      homog_->set_region_geometry(s, geo.first, geo.second);
    }
  }
  const std::vector<homog::MicroState> m = homog_->compute(engine_);  // one batched reduction
  std::vector<PathRow> rows;
  for (int s = 0; s < ns; ++s) {
    if (!include[s]) continue;
    PathRow r;
    r.specimen = s;
    r.step = step_;
    r.time = engine_.time() - time0_;
    if (walls_) {
      const Vec3d e = dem::boundary_strain(b[s].length, {h0_[s][0], h0_[s][4], h0_[s][8]});
      r.strain = diag(e);
      r.wall_stress = b[s].wall_stress;
    } else {
      r.strain = dem::cell_strain(engine_.cell(s), h0_[s]);
    }
    r.stress = m[s].stress_sym;
    r.pressure = m[s].pressure;
    r.deviatoric = m[s].deviatoric;
    r.void_ratio = volume[s] / solid_[s] - 1.0;
    r.coordination = m[s].coordination;
    r.path_end = ends[s] != 0;
    r.segment = static_cast<int>(std::min(segment_[s], segment_steps_[s].size() - 1)) + 1;
    r.micro = m[s];
    rows.push_back(r);
  }
  return rows;
}

template <class ExecSpace>
std::vector<EquilibriumState> PathBatch<ExecSpace>::settle_measures(const std::vector<uint8_t>& which) const {
  const int ns = engine_.n_specimens();
  std::vector<EquilibriumState> eq = specimen_equilibrium(engine_);  // one batched measure
  bool any_mixed = false;
  for (int s = 0; s < ns; ++s) any_mixed = any_mixed || (which[s] && mixed_[s]);
  std::vector<dem::BoxState> b;
  std::vector<dem::CellResponse> r;
  if (any_mixed) {
    if (walls_)
      b = boxes();
    else
      r = dem::cell_response(engine_, false);
  }
  for (int s = 0; s < ns; ++s) {
    if (!which[s]) {
      eq[s] = EquilibriumState{};
      continue;
    }
    EquilibriumState& e = eq[s];
    if (mixed_[s]) {
      // The stress error of the stress-controlled components, relative to the larger of
      // |p target| and the servo's pressure floor.
      const size_t k = segment_[s];
      std::array<double, 6> target{}, now{};
      double p = 0.0;
      for (int u = 0; u < 6; ++u) {
        target[u] = stress_target(s, k, u, segment_begin(s), step_);
        if (u < 3) p -= target[u] / 3.0;
        const int i = kI[u], j = kJ[u];
        now[u] = walls_ ? (u < 3 ? b[s].wall_stress[u] : 0.0) : 0.5 * (r[s].stress[3 * i + j] + r[s].stress[3 * j + i]);
      }
      const double scale = std::max(std::fabs(p), walls_ ? wall_servo_[s].pressure_floor : servo_[s].pressure_floor);
      for (int u = 0; u < 6; ++u)
        if (paths_[s].stress[u]) e.stress_error = std::max(e.stress_error, std::fabs(now[u] - target[u]) / scale);
    }
    e.met = equilibrium_met(e, equilibrium_);
  }
  return eq;
}

template <class ExecSpace>
void PathBatch<ExecSpace>::run(int64_t sample_every, const PathObserver& observer) {
  require(sample_every >= 1, "path batch: sample_every must be >= 1, got ", sample_every);
  const int ns = engine_.n_specimens();
  // Every path where it stands (segment_, next_change_): in a segment, or ended (at rest,
  // frozen unless set_freeze_ended(false)). Mixed specimens get their rates from the
  // servo before every step.
  std::vector<uint8_t> active(ns, 1), none(ns, 0);
  for (int s = 0; s < ns; ++s) {
    active[s] = ended(s) ? 0 : 1;
    if (active[s] && !mixed_[s])
      prescribe(s, rate(s, segment_[s]));
    else if (!active[s] && !failed_[s])
      prescribe(s, dem::Mat3d{});
  }
  apply_rates();
  for (int s = 0; s < ns; ++s)
    if (!failed_[s] && !active[s] && freeze_) engine_.set_specimen_frozen(s, true);
  if (observer && step_ == 0) observer(sample(active, none));
  const int64_t check = equilibrium_.check_every;
  // The next settle check of specimen s (in a settle segment): on the grid of check_every
  // steps from the segment's start.
  const auto next_check = [&](int s) {
    const int64_t b = segment_begin(s);
    return b + ((step_ - b) / check + 1) * check;
  };
  while (std::any_of(active.begin(), active.end(), [](uint8_t a) { return a != 0; })) {
    // The next event: a segment change (or a path end) of any specimen, a settle check or
    // a sample; the next step while a mixed specimen is active.
    int64_t next = (step_ / sample_every + 1) * sample_every;
    bool servo_now = false;
    for (int s = 0; s < ns; ++s)
      if (active[s]) {
        next = std::min(next, next_change_[s]);
        if (paths_[s].settles(segment_[s])) next = std::min(next, next_check(s));
        servo_now = servo_now || mixed_[s];
      }
    if (servo_now) {
      next = step_ + 1;
      // The cell stiffness is measured on a grid of steps that does not depend on the
      // other specimens of the batch, and that holds the regular samples (where a batch
      // is stopped and continued); and at the first servo step of a batch that has none.
      servo_step(active, last_stiffness_ < 0 || step_ % stiffness_interval_ == 0 || step_ % sample_every == 0);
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
        prescribe(s, dem::Mat3d{});
        apply_rates();
        engine_.quarantine_specimen(s);
        failed_[s] = 1;
        active[s] = 0;
      }
    }
    step_ += engine_.steps() - before;
    if (step_ < next) continue;  // stopped at a failure: the others go on from here
    // Settle segments: the checks on their grid, and the ends of those that ran their
    // longest, measured in one batched measure.
    std::vector<uint8_t> due(ns, 0), measure(ns, 0);
    bool any_measure = false;
    for (int s = 0; s < ns; ++s) {
      if (!active[s] || !paths_[s].settles(segment_[s])) continue;
      due[s] = step_ < next_change_[s] && (step_ - segment_begin(s)) % check == 0;
      measure[s] = due[s] || step_ == next_change_[s];
      any_measure = any_measure || measure[s];
    }
    if (any_measure) {
      const std::vector<EquilibriumState> eq = settle_measures(measure);
      for (int s = 0; s < ns; ++s) {
        if (!measure[s] || (!eq[s].met && step_ != next_change_[s])) continue;  // not settled yet
        settle_records_.push_back({s, static_cast<int>(segment_[s]) + 1, step_, step_ - segment_begin(s), eq[s].met, eq[s]});
        next_change_[s] = step_;  // the segment ends now
      }
    }
    std::vector<uint8_t> ends(ns, 0);
    for (int s = 0; s < ns; ++s) {
      if (!active[s] || next_change_[s] != step_) continue;
      if (++segment_[s] < segment_steps_[s].size()) {
        if (!mixed_[s]) prescribe(s, rate(s, segment_[s]));
        next_change_[s] = step_ + segment_steps_[s][segment_[s]];
      } else {
        prescribe(s, dem::Mat3d{});  // path ended: at rest, frozen
        ends[s] = 1;
      }
    }
    apply_rates();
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
      observer(sample(include, ends));
    }
  }
  engine_.check_failure();
}

#define GRAINLAB_PATH_BATCH_INSTANTIATE(Space) template class PathBatch<Space>;
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_PATH_BATCH_INSTANTIATE)
#undef GRAINLAB_PATH_BATCH_INSTANTIATE

}  // namespace lab
}  // namespace grainlab
