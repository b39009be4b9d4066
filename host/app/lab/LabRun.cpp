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

/// \brief Doubles in resume.json as C99 hex floats ("%a"): exact round trip.
std::string hexd(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%a", x);
  return b;
}
double unhex(const nlohmann::json& j) { return std::strtod(j.get<std::string>().c_str(), nullptr); }

nlohmann::json balance_json(const StageEnergyBalance& b) {
  nlohmann::json j;
  j["work_lw"] = hexd(b.work_lw), j["elastic0"] = hexd(b.elastic0), j["friction0"] = hexd(b.friction0);
  j["damping0"] = hexd(b.damping0), j["kinetic0"] = hexd(b.kinetic0), j["body0"] = hexd(b.body0);
  for (int a = 0; a < 3; ++a) j["box0"].push_back(hexd(b.box0[a]));
  for (int a = 0; a < 6; ++a) j["stress0"].push_back(hexd(b.stress0[a]));
  j["have_previous"] = b.have_previous;
  return j;
}
StageEnergyBalance balance_from(const nlohmann::json& j) {
  StageEnergyBalance b;
  b.work_lw = unhex(j["work_lw"]), b.elastic0 = unhex(j["elastic0"]), b.friction0 = unhex(j["friction0"]);
  b.damping0 = unhex(j["damping0"]), b.kinetic0 = unhex(j["kinetic0"]), b.body0 = unhex(j["body0"]);
  for (int a = 0; a < 3; ++a) b.box0[a] = unhex(j["box0"][a]);
  for (int a = 0; a < 6; ++a) b.stress0[a] = unhex(j["stress0"][a]);
  b.have_previous = j["have_previous"];
  return b;
}

}  // namespace

template <class ExecSpace>
LabRunRecord run_lab_recipe(const LabRecipe& recipe, const LabRunOptions& options) {
  if (recipe.periodic) {
    require(!options.resume,
            "--resume: periodic runs have no resume points (no mid-stage checkpoints); start over with --force");
    return run_periodic_recipe<ExecSpace>(recipe, options.directory, options.progress);
  }
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const std::string dir = options.directory;
  const std::string resume_json = dir + "/checkpoints/resume.json";
  LabRunRecord rec = begin_lab_run(recipe, dir);
  double wall_before = 0.0;  // wall time of the runs this one continues
  nlohmann::json rp;         // the resume point continued from (null: a new run)
  if (options.resume) {
    try {
      rp = nlohmann::json::parse(read_text(resume_json));
    } catch (const nlohmann::json::exception& e) {
      throw Error(cat("--resume: '", resume_json, "' is not readable: ", e.what()));
    }
    require(rp.value("format", "") == "grainlab.lab_resume" && rp.value("schema_version", 0) == 1,
            "--resume: '", resume_json, "' is not a resume point of schema version 1");
    read_run_record(rec, dir);
    wall_before = rec.wall_seconds;
    rec.stages.resize(rp.at("stages_done").get<size_t>());
  }
  const auto elapsed = [&] { return wall_before + std::chrono::duration<double>(Clock::now() - t0).count(); };
  write_run_record(rec, dir);  // the manifest from the start: status "running"

  std::string current = "(setup)";
  try {
    dem::DemCheckpoint start;
    std::vector<morphology::LevelSetGrain> morph;
    std::unique_ptr<LabSession<ExecSpace>> session;
    size_t first = 0;
    bool mid = false;
    if (!rp.is_null()) {
      first = rp.at("stage").get<size_t>();
      mid = rp.at("mid_stage").get<bool>();
      if (!rp.at("checkpoint").get<std::string>().empty()) {
        const dem::DemCheckpoint c =
            dem::read_dem_checkpoint(dir + "/checkpoints/" + rp.at("checkpoint").get<std::string>());
        morph = c.morphologies;
        session = std::make_unique<LabSession<ExecSpace>>(morph, c.state);
        if (mid) {
          std::map<std::string, double> cur;
          for (auto it = rp.at("cursor").begin(); it != rp.at("cursor").end(); ++it)
            cur[it.key()] = unhex(it.value());
          session->resume_stage(std::move(cur));
        }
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
    if (!rp.is_null()) {
      const size_t rows = rp.at("rows").get<size_t>();
      if (rows > 0) {
        series = TimeSeries::read_hdf5(dir + "/timeseries.h5");
        series.truncate(rows);
      }
      const auto& tr = rp.at("material");
      if (!tr.empty()) {
        io::MaterialDataSet d = io::read_material_dataset(dir + "/material_data.h5");
        require(d.trajectories.size() >= tr.size(),
                "--resume: material_data.h5 has fewer trajectories than the resume point");
        d.trajectories.resize(tr.size());
        for (size_t t = 0; t < tr.size(); ++t) d.trajectories[t].values.resize(tr[t].get<size_t>());
        data.trajectories = std::move(d.trajectories);
      }
      have_reference = rp.at("have_reference");
      for (int a = 0; a < 3; ++a) reference[a] = unhex(rp.at("reference")[a]);
    }
    LabRunOutputs<dem::DemEngine<ExecSpace>> out(recipe, dir, engine, morph, rec, series, data);
    if (!rp.is_null()) {
      std::vector<std::pair<double, std::string>> snaps;
      for (const auto& x : rp.at("snapshots")) snaps.emplace_back(unhex(x[0]), x[1].get<std::string>());
      out.restore(std::move(snaps), rp.at("next_snapshot").get<int64_t>());
    }

    // The resume point (checkpoints/resume.json): where `--resume` continues. Written
    // after the files it names, so that it always describes complete files.
    std::string last_resume_ckpt = rp.is_null() ? std::string() : rp.value("checkpoint", std::string());
    const auto write_resume = [&](size_t stage, bool mid_stage, const std::string& ckpt_name,
                                  const StageEnergyBalance* balance, int64_t last_step) {
      nlohmann::json j;
      j["format"] = "grainlab.lab_resume";
      j["schema_version"] = 1;
      j["stage"] = stage;
      j["stage_name"] = stage < recipe.stages.size() ? recipe.stages[stage].name : std::string();
      j["mid_stage"] = mid_stage;
      j["checkpoint"] = ckpt_name;
      j["step"] = engine.steps();
      j["stages_done"] = rec.stages.size();
      j["rows"] = series.rows();
      j["material"] = nlohmann::json::array();
      for (const io::Trajectory& t : data.trajectories) j["material"].push_back(t.values.size());
      j["have_reference"] = have_reference;
      for (int a = 0; a < 3; ++a) j["reference"].push_back(hexd(reference[a]));
      j["snapshots"] = nlohmann::json::array();
      for (const auto& sn : out.snapshots()) j["snapshots"].push_back({hexd(sn.first), sn.second});
      j["next_snapshot"] = out.next_snapshot();
      j["cursor"] = nlohmann::json::object();
      if (mid_stage) {
        for (const auto& kv : session->stage_cursor()) j["cursor"][kv.first] = hexd(kv.second);
        j["balance"] = balance_json(*balance);
        j["last_step"] = last_step;
      }
      io::write_text_file_atomic(resume_json, j.dump(1) + "\n");
      // The previous mid-stage checkpoint is no longer referenced.
      if (last_resume_ckpt.rfind("resume_step", 0) == 0 && last_resume_ckpt != ckpt_name) {
        std::error_code ec;
        std::filesystem::remove(dir + "/checkpoints/" + last_resume_ckpt, ec);
      }
      last_resume_ckpt = ckpt_name;
      rec.resume_point = "checkpoints/" + ckpt_name;
    };
    const auto interrupted = [&](const std::string& stage, int64_t step, int sig) {
      rec.stopped_stage = stage;
      rec.stopped_step = step;
      rec.stopped_signal = signal_name(sig);
      finish_run_record(rec, dir, "interrupted", elapsed());
      throw Interrupted(sig,
                        cat("run '", recipe.name, "' stopped by ", signal_name(sig), " in stage '", stage,
                            "' at step ", step, "; ",
                            rec.resume_point.empty() ? std::string("no checkpoint yet (a resume starts over)")
                                                     : cat("checkpoint ", dir, "/", rec.resume_point),
                            "; continue with: grainlab run --resume ", dir));
    };
    if (rp.is_null()) {
      write_resume(0, false, "", nullptr, -1);  // nothing to continue from yet: a resume starts over
      rec.resume_point.clear();
    } else if (!last_resume_ckpt.empty()) {
      rec.resume_point = "checkpoints/" + last_resume_ckpt;
    }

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
        balance = balance_from(rp.at("balance"));
        last_step = rp.at("last_step").get<int64_t>();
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
      write_resume(k + 1, false, std::to_string(k + 1) + "_" + st.name + ".h5", nullptr, -1);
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
