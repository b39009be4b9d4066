/// \file LabRun.cpp
/// \brief The wall-bounded recipe runs (host/app/lab/LabRun.hpp), compiled once per enabled
///        backend.
#include "host/app/lab/LabRun.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "host/app/lab/LabPlots.hpp"
#include "host/app/lab/LabRunOutputs.hpp"
#include "host/app/lab/PeriodicRun.hpp"
#include "host/app/lab/ResumePoint.hpp"
#include "host/app/lab/TimeSeries.hpp"
#include "host/common/Error.hpp"
#include "host/common/StopSignal.hpp"
#include "host/dem/DemCheckpoint.hpp"
#include "host/dem/DemRun.hpp"
#include "host/dem/DemSnapshot.hpp"
#include "host/homog/Homogenizer.hpp"
#include "host/homog/MaterialRows.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/io/MaterialDataSet.hpp"
#include "host/lab/LabSession.hpp"
#include "host/lab/TriaxialSummary.hpp"

namespace grainlab {
namespace lab {

namespace {

/// \brief Centre of a session's wall box [m].
template <class Session>
Vec3d box_centre(const Session& s) {
  Vec3d c{0, 0, 0};
  for (int a = 0; a < 3; ++a)
    c[a] = 0.5 * (s.engine().wall_position(s.box().lo[a])[a] + s.engine().wall_position(s.box().hi[a])[a]);
  return c;
}

}  // namespace

template <class ExecSpace>
LabRunRecord run_lab_recipe(const LabRecipe& recipe, const LabRunOptions& options) {
  if (recipe.periodic) return run_periodic_recipe<ExecSpace>(recipe, options.directory, options.progress, options.resume);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const std::string dir = options.directory;
  LabRunRecord rec = begin_lab_run(recipe, dir);
  ResumePoint resume(recipe, dir, options.resume, rec);
  const ResumeProgress& rp = resume.progress();
  const double wall_before = resume.wall_before();  // wall time of the runs this one continues
  const auto elapsed = [&] { return wall_before + std::chrono::duration<double>(Clock::now() - t0).count(); };
  write_run_record(rec, dir);  // the manifest from the start: status "running"

  std::string current = "(setup)";
  try {
    dem::DemCheckpoint start;
    std::vector<morphology::LevelSetGrain> morph;
    std::unique_ptr<LabSession<ExecSpace>> session;
    size_t first = 0;
    bool mid = false;
    if (resume.resumed()) {
      first = rp.stage;
      mid = rp.mid_stage;
      if (!rp.checkpoint.empty()) {
        const dem::DemCheckpoint c = dem::read_dem_checkpoint(dir + "/checkpoints/" + rp.checkpoint);
        morph = c.morphologies;
        session = std::make_unique<LabSession<ExecSpace>>(morph, c.state);
        if (mid) session->resume_stage(rp.cursor);
      }
    }
    // The specimen the recipe starts from: its start checkpoint, or made by its first stage.
    const auto start_session = [&](const std::vector<morphology::LevelSetGrain>& m) {
      if (!recipe.start.empty()) return std::make_unique<LabSession<ExecSpace>>(m, start.state);
      LabInputs in;
      in.morphologies = m;
      in.material = recipe.material;
      in.seed = recipe.seed;
      in.config = recipe.engine;
      return std::make_unique<LabSession<ExecSpace>>(in, recipe.stages[0].stage, recipe.stages[0].name);
    };
    if (!session) {
      morph = recipe_morphologies(recipe, recipe.start.empty() ? nullptr : &start);
      session = start_session(morph);
    }
    auto& engine = session->engine();
    rec.grains = engine.n_grains();
    rec.dt = engine.dt();

    TimeSeries series(lab_timeseries_columns());
    io::MaterialDataSet data = lab_run_material_data(recipe);
    Vec3d reference{0, 0, 0};  // box at the start of the first loading stage (material-data strain)
    bool have_reference = false;
    resume.restore_outputs(series, data);
    if (resume.resumed()) {
      have_reference = rp.have_reference;
      for (int a = 0; a < 3 && a < static_cast<int>(rp.reference.size()); ++a) reference[a] = rp.reference[a];
    }
    LabRunOutputs<dem::DemEngine<ExecSpace>> out(recipe, dir, engine, morph, rec, series, data);
    if (resume.resumed()) out.restore(rp.snapshots, rp.next_snapshot);

    // The resume point (checkpoints/resume.json): where `--resume` continues.
    const auto write_resume = [&](size_t stage, bool mid_stage, const std::string& ckpt_name,
                                  const StageEnergyBalance* balance, int64_t last_step) {
      ResumeProgress p;
      p.stage = stage;
      p.mid_stage = mid_stage;
      p.checkpoint = ckpt_name;
      p.step = engine.steps();
      p.have_reference = have_reference;
      p.reference = {reference[0], reference[1], reference[2]};
      p.snapshots = out.snapshots();
      p.next_snapshot = out.next_snapshot();
      if (mid_stage) {
        p.cursor = session->stage_cursor();
        p.balance = *balance;
        p.last_step = last_step;
      }
      resume.write(p, series, data, rec);
    };
    const auto interrupted = [&](const std::string& stage, int64_t step, int sig) {
      rec.stopped_stage = stage;
      rec.stopped_step = step;
      rec.stopped_signal = signal_name(sig);
      finish_run_record(rec, dir, "interrupted", elapsed());
      throw Interrupted(sig, cat("run '", recipe.name, "' stopped by ", signal_name(sig), " in stage '", stage,
                                 "' at step ", step, "; ", resume_hint(rec, dir)));
    };
    if (!resume.resumed()) write_resume(0, false, "", nullptr, -1);  // nothing to continue from yet

    for (size_t k = first; k < recipe.stages.size(); ++k) {
      const StageRecipe& st = recipe.stages[k];
      current = st.name;
      const bool prep = is_preparation(st.stage);
      const bool resumed = mid && k == first;
      // A resumed stage is homogenized against its start state, the previous checkpoint.
      std::unique_ptr<LabSession<ExecSpace>> at_start;
      if (resumed) {
        if (k > 0) {
          const dem::DemCheckpoint c = dem::read_dem_checkpoint(rec.stages[k - 1].checkpoint);
          at_start = std::make_unique<LabSession<ExecSpace>>(morph, c.state);
        } else {
          if (!recipe.start.empty()) start = dem::read_dem_checkpoint(recipe.start);
          at_start = start_session(morph);  // the same specimen again (a fixed seed)
        }
      }
      LabSession<ExecSpace>& s_start = at_start ? *at_start : *session;
      if (!prep && !have_reference) {
        reference = s_start.measure().length;
        have_reference = true;
      }
      const dem::BoxState b0 = s_start.measure();
      homog::RegionSet whole = homog::regions_whole_specimens(s_start.engine(), {b0.volume});
      whole.cells = {homog::specimen_wall_box(s_start.engine(), 0)};
      homog::Homogenizer<ExecSpace> homog(engine, whole);
      io::Trajectory* traj = nullptr;
      if (!prep && recipe.output.material_data) {
        if (resumed && !data.trajectories.empty() && data.trajectories.back().name == st.name)
          traj = &data.trajectories.back();
        else
          traj = &data.add_trajectory(st.name, {}, {{"stage", st.type}});
        homog.set_reference(
            s_start.engine());  // kinematic strain and curvature (gam_*, kap_*) since the stage start
      }
      at_start.reset();
      int64_t last_step = -1;
      StageEnergyBalance balance;
      balance.start(engine.energies()[0]);
      if (resumed) {
        balance = rp.balance;
        last_step = rp.last_step;
      }
      int64_t ck_step = engine.steps();
      auto ck_time = Clock::now();
      const auto observer = [&](const LabSample& s) {
        if (s.step == last_step) return;  // the final sample repeats the last periodic one
        last_step = s.step;
        const dem::BoxState b = session->measure();
        homog.set_region_geometry(0, b.volume, box_centre(*session));
        const homog::MicroState m = homog.compute(engine)[0];
        const dem::DemEnergyReport e = engine.energies()[0];
        balance.add(s.box, m.stress_sym);
        series.append(st.name, lab_timeseries_row(s, m, e, balance));
        if (traj) {
          const Vec3d eps = dem::boundary_strain(s.box, reference);
          const std::vector<double> row = homog::dem_material_row(m, {eps[0], eps[1], eps[2], 0.0, 0.0, 0.0});
          traj->values.insert(traj->values.end(), row.begin(), row.end());
        }
        out.interval_snapshot(st.name, s.step);
        // Mid-stage checkpoints: by steps, by wall time, and on SIGINT/SIGTERM.
        const int sig = stop_requested();
        const bool due =
            sig != 0 ||
            (recipe.checkpoint_every_steps > 0 && s.step - ck_step >= recipe.checkpoint_every_steps) ||
            (recipe.checkpoint_every_seconds > 0 &&
             std::chrono::duration<double>(Clock::now() - ck_time).count() >=
                 recipe.checkpoint_every_seconds);
        if (due && !session->stage_cursor().empty()) {
          engine.check_failure();
          const std::string name = "resume_step" + std::to_string(s.step) + ".h5";
          dem::write_dem_checkpoint(dir + "/checkpoints/" + name, session->save_state(), morph);
          out.write_progress();
          write_resume(k, true, name, &balance, last_step);
          rec.wall_seconds = elapsed();
          write_run_record(rec, dir);
          ck_step = s.step;
          ck_time = Clock::now();
        }
        if (sig != 0) {
          if (session->stage_cursor().empty()) out.write_progress();
          interrupted(st.name, s.step, sig);
        }
      };
      StageReport report;
      try {
        report = session->run(st.stage, st.name, observer, options.progress);
      } catch (const dem::DemFailure& f) {
        out.failure(st.name, f.what(), elapsed());
        throw;
      }
      engine.check_failure();
      out.stage_end(k, st, report, session->save_state(), balance);
      write_resume(k + 1, false, stage_checkpoint_name(k, st), nullptr, -1);
      write_run_record(rec, dir);
      mid = false;
      if (const int sig = stop_requested())
        interrupted(k + 1 < recipe.stages.size() ? recipe.stages[k + 1].name : st.name, engine.steps(), sig);
    }
    current = "(end of run)";
    finish_lab_outputs(rec, recipe, series, dir);
    rec.stopped_stage.clear();
    rec.stopped_signal.clear();
    finish_run_record(rec, dir, "completed", elapsed());
  } catch (const Interrupted&) {
    throw;
  } catch (const dem::DemFailure&) {
    throw;  // the manifest already says "failed in stage ..." (LabRunOutputs::failure)
  } catch (const std::exception& e) {
    record_failed_run(rec, dir, current, e, elapsed());
    throw;
  }
  return rec;
}

#define GRAINLAB_LAB_RUN_INSTANTIATE(Space) \
  template LabRunRecord run_lab_recipe<Space>(const LabRecipe&, const LabRunOptions&);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_LAB_RUN_INSTANTIATE)
#undef GRAINLAB_LAB_RUN_INSTANTIATE

}  // namespace lab
}  // namespace grainlab
