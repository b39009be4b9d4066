/// \file CampaignRun.cpp
/// \brief Campaign runs (host/app/lab/CampaignRun.hpp), compiled once per enabled backend.
#include "host/app/lab/CampaignRun.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "host/app/lab/CampaignOutputs.hpp"
#include "host/app/lab/CampaignSeries.hpp"
#include "host/app/lab/LabRecipe.hpp"
#include "host/app/lab/LabRun.hpp"
#include "host/app/lab/LabRunRecord.hpp"
#include "host/app/lab/ResumePoint.hpp"
#include "host/app/lab/RunFolder.hpp"
#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
#include "host/common/Progress.hpp"
#include "host/common/StopSignal.hpp"
#include "host/common/Version.hpp"
#include "host/dem/DemCheckpoint.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/dem/DemEngineState.hpp"
#include "host/dem/DemFailure.hpp"
#include "host/dem/DemSnapshot.hpp"
#include "host/dem/PeriodicStrain.hpp"
#include "host/dem/WallBox.hpp"
#include "host/homog/MaterialRows.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/lab/PathBatch.hpp"

namespace grainlab {
namespace lab {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

json read_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(cat("'", path, "': cannot open"));
  try {
    return json::parse(in);
  } catch (const std::exception& e) {
    throw Error(cat("'", path, "' is not valid JSON: ", e.what()));
  }
}

void write_json(const std::string& path, const json& j) { io::write_text_file_atomic(path, j.dump(2) + "\n"); }

/// A base checkpoint: one periodic cell or one wall box, or a refusal naming the file.
dem::DemCheckpoint read_base(const std::string& path) {
  dem::DemCheckpoint c = dem::read_dem_checkpoint(path);
  require(c.state.setup.specimens.size() == 1, "campaign base state '", path,
          "' must hold one specimen (a periodic cell or a wall box); it holds ", c.state.setup.specimens.size());
  if (!c.state.setup.specimens[0].periodic) {
    try {
      dem::find_wall_box(c.state.setup, 0);
    } catch (const Error& e) {
      throw Error(cat("campaign base state '", path, "' is neither a periodic cell nor a wall box: ", e.what()));
    }
  }
  return c;
}

void remove_file(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
}

/// The base state of a [base] recipe: the last stage checkpoint of its run in <dir>/base,
/// run (or continued) first when that run has not completed.
template <class ExecSpace>
std::string run_base_recipe(const CampaignRecipe& r, const std::string& dir, bool progress) {
  const LabRecipe lr = parse_lab_recipe(r.base_recipe);
  const std::string bdir = dir + "/base";
  const std::string ck = bdir + "/checkpoints/" + stage_checkpoint_name(lr.stages.size() - 1, lr.stages.back());
  std::string status;
  if (fs::is_regular_file(bdir + "/manifest.json")) status = read_json(bdir + "/manifest.json").value("status", "");
  if (status == "completed" && fs::is_regular_file(ck)) return ck;
  LabRunOptions lo;
  lo.directory = bdir;
  lo.progress = progress;
  lo.resume = !status.empty() && fs::is_regular_file(bdir + "/checkpoints/resume.json");
  if (!lo.resume && !run_folder_empty(bdir)) clear_run_folder(bdir);
  io::ensure_directory(bdir);
  if (progress) std::cerr << "campaign '" << r.name << "': base state from " << r.base_recipe << " into " << bdir << "\n";
  run_lab_recipe<ExecSpace>(lr, lo);
  return ck;
}

}  // namespace

void check_campaign_bases(const CampaignRecipe& r) {
  for (const std::string& c : r.base_checkpoints) read_base(c);
}

template <class ExecSpace>
CampaignResult run_campaign(const CampaignRecipe& r, const CampaignRunOptions& o) {
  using Engine = dem::DemEngine<ExecSpace>;
  const std::string& dir = o.directory;
  const std::string mpath = dir + "/campaign.json";
  const auto t0 = Clock::now();
  const std::vector<CampaignSpecimen> specimens = campaign_specimens(r);
  const int nsp = static_cast<int>(specimens.size());
  json m;
  double wall_before = 0;
  if (o.resume) {
    m = read_json(mpath);
    require(m.value("format", "") == kCampaignManifestFormat && m.value("schema_version", 0) == kCampaignManifestVersion,
            "'", mpath, "' is not a campaign manifest of schema version ", kCampaignManifestVersion);
    require(m.value("specimens", -1) == nsp, "'", mpath, "' lists ", m.value("specimens", -1),
            " specimens, the recipe ", nsp, ": not this campaign's folder");
    wall_before = m.value("wall_seconds", 0.0);
  } else {
    io::ensure_directory(dir);
    io::ensure_directory(dir + "/paths");
    io::write_text_file_atomic(dir + "/campaign.toml", r.text);
    for (const CampaignPath& p : r.paths) write_strain_path_csv(dir + "/paths/" + p.table.name + ".csv", p.table);
    m = {{"format", kCampaignManifestFormat},
         {"schema_version", kCampaignManifestVersion},
         {"name", r.name},
         {"recipe", "campaign.toml"},
         {"recipe_directory", fs::absolute(r.directory).lexically_normal().string()},
         {"grainlab_version", version()},
         {"started_utc", utc_now()},
         {"specimens", nsp},
         {"paths", r.paths.size()},
         {"base_states", campaign_base_count(r)}};
  }
  m["status"] = "running";
  m["backend"] = backend_name<ExecSpace>();
  m["device"] = device_description<ExecSpace>();
  m.erase("stopped");
  const auto elapsed = [&] { return wall_before + std::chrono::duration<double>(Clock::now() - t0).count(); };
  const auto save = [&] {
    m["wall_seconds"] = elapsed();
    write_json(mpath, m);
  };
  save();
  io::ensure_directory(dir + "/checkpoints");
  io::ensure_directory(dir + "/batches");
  std::string current = "(base state)";
  CampaignResult res;
  res.specimens = nsp;
  try {
    std::vector<std::string> bases = r.base_checkpoints;
    if (!r.base_recipe.empty()) bases = {run_base_recipe<ExecSpace>(r, dir, o.progress)};
    m["base_checkpoints"] = bases;
    // Every base read once: its time step (the steps of its paths) and its checks. The
    // base of the batch that runs is kept (base 0 first: it also sizes the batches).
    std::vector<double> dt(bases.size());
    int kept = -1;
    dem::DemCheckpoint base;
    bool walls = false;
    for (size_t b = 0; b < bases.size(); ++b) {
      dem::DemCheckpoint c = read_base(bases[b]);
      dt[b] = c.state.dt;
      const bool box = !c.state.setup.specimens[0].periodic;
      require(b == 0 || box == walls, "campaign base state '", bases[b], "' is ", box ? "a wall box" : "a periodic cell",
              ", base state '", bases[0], "' is not: the base states of a campaign are of one kind");
      walls = box;
      if (box)  // every path must suit a wall box (no shear), before any work
        for (const CampaignPath& p : r.paths) validate_box_path(p.table, cat("path '", p.table.name, "'"));
      if (b == 0) {
        base = std::move(c);
        kept = 0;
      }
    }
    std::vector<int64_t> steps_of(nsp);
    for (int i = 0; i < nsp; ++i) {
      steps_of[i] = strain_path_total_steps(r.paths[specimens[i].path].table, dt[specimens[i].base]);
      res.specimen_steps += steps_of[i];
    }
    m["specimen_steps"] = res.specimen_steps;
    if (!m.contains("batches")) {
      // Batch size: the device memory one specimen measurably takes (an engine of the
      // base state), against the free memory of the device (or the host).
      Engine one(base.morphologies, base.state);
      const double bytes = static_cast<double>(one.device_bytes());
      double free = device_free_memory_bytes<ExecSpace>();
      const bool device = free >= 0;
      if (!device) free = available_memory_bytes();
      const int per_base = static_cast<int>(r.paths.size());
      const int fit = static_cast<int>(std::clamp(std::floor(r.memory_fraction * free / std::max(bytes, 1.0)), 1.0, 1e6));
      const int size = std::min(per_base, r.batch_size > 0 ? r.batch_size : fit);
      m["batch_sizing"] = {{"bytes_per_specimen", bytes},
                           {"grains_per_specimen", one.n_grains()},
                           {"pairs_per_specimen", one.n_pairs()},
                           {"free_memory_bytes", free},
                           {"memory", device ? "device" : "host"},
                           {"memory_fraction", r.memory_fraction},
                           {"specimens_that_fit", fit},
                           {"batch_size", size},
                           {"chosen_by", r.batch_size > 0 ? "recipe" : "memory"}};
      if (r.batch_size > fit && o.progress)
        std::cerr << "campaign '" << r.name << "': [batch] size = " << r.batch_size << " is above the "
                  << fit << " specimens that fit in " << r.memory_fraction << " of the free " << (device ? "device" : "host")
                  << " memory (" << format_memory(free) << "; " << format_memory(bytes) << " per specimen)\n";
      json batches = json::array();
      for (size_t b = 0; b < bases.size(); ++b)
        for (int first = 0; first < per_base; first += size) {
          json names = json::array();
          for (int p = first; p < std::min(per_base, first + size); ++p)
            names.push_back(specimens[static_cast<size_t>(b) * per_base + p].name);
          batches.push_back({{"index", batches.size()}, {"base", b}, {"specimens", names}, {"status", "pending"}});
        }
      m["batches"] = batches;
      save();
    }
    std::map<std::string, int> index_of;
    for (int i = 0; i < nsp; ++i) index_of[specimens[i].name] = i;
    const int nb = static_cast<int>(m["batches"].size());
    res.batches = nb;
    res.batch_size = m["batch_sizing"].value("batch_size", 0);
    // Done before this process: the specimen-steps of completed batches.
    int64_t done_before = 0;
    int finished = 0;
    for (const json& bj : m["batches"])
      if (bj.value("status", "") == "completed")
        for (const json& n : bj["specimens"]) {
          done_before += steps_of[index_of.at(n.get<std::string>())];
          ++finished;
        }
    Progress progress("campaign " + r.name, res.specimen_steps);
    progress.set_unit("specimen-steps");
    progress.set_done_before(done_before);
    int64_t done_total = done_before;
    double batch_wall = 0;
    int64_t batch_steps = 0;
    const std::vector<std::string> material_columns =
        r.material_data ? homog::dem_material_columns(false) : std::vector<std::string>{};

    for (int k = 0; k < nb; ++k) {
      json& bj = m["batches"][k];
      const std::string cursor_path = cat(dir, "/checkpoints/batch_", k, ".json");
      if (bj.value("status", "") == "completed") {
        remove_file(cursor_path);  // a stop between the batch's end and its clean-up
        continue;
      }
      current = cat("batch ", k);
      const int b = bj.at("base").get<int>();
      std::vector<int> idx;
      for (const json& j : bj.at("specimens")) {
        const std::string n = j.get<std::string>();
        require(index_of.count(n), "'", mpath, "': batch ", k, " names specimen '", n, "', which the recipe lacks");
        idx.push_back(index_of.at(n));
      }
      const int ns = static_cast<int>(idx.size());
      if (kept != b) {
        base = read_base(bases[b]);
        kept = b;
      }
      std::vector<StrainPathTable> paths;
      CampaignSeries series;
      series.material_columns = material_columns;
      for (int i : idx) {
        const CampaignSpecimen& sp = specimens[i];
        paths.push_back(r.paths[sp.path].table);
        SpecimenSeries x;
        x.name = sp.name;
        x.path = r.paths[sp.path].table.name;
        x.base = sp.base;
        x.batch = k;
        x.trajectory_id = i;
        x.status = "running";
        x.attributes = r.paths[sp.path].attributes;
        series.specimens.push_back(std::move(x));
      }
      std::unique_ptr<Engine> engine;
      std::unique_ptr<PathBatch<ExecSpace>> batch;
      std::string last_files;  // stem of the batch's newest checkpoint files
      if (fs::is_regular_file(cursor_path)) {
        const json c = read_json(cursor_path);
        last_files = c.at("files").get<std::string>();
        const dem::DemCheckpoint ck = dem::read_dem_checkpoint(dir + "/checkpoints/" + last_files + ".h5");
        CampaignSeries so_far = read_campaign_series(dir + "/checkpoints/" + last_files + ".rows.h5");
        require(so_far.specimens.size() == series.specimens.size(), "'", cursor_path, "': its rows hold ",
                so_far.specimens.size(), " specimens, batch ", k, " has ", ns);
        for (int s = 0; s < ns; ++s) {
          require(so_far.specimens[s].name == series.specimens[s].name, "'", cursor_path,
                  "': its rows are not those of batch ", k);
          series.specimens[s].values = std::move(so_far.specimens[s].values);
          series.specimens[s].material = std::move(so_far.specimens[s].material);
          series.specimens[s].status = so_far.specimens[s].status;  // "failed" stays
          series.specimens[s].attributes = so_far.specimens[s].attributes;
        }
        PathCursor cur;
        cur.step = c.at("step").get<int64_t>();
        cur.time0 = c.at("time0").get<double>();
        for (const json& h : c.at("h0")) {
          dem::Mat3d a{};
          for (int e = 0; e < 9; ++e) a[e] = h.at(e).get<double>();
          cur.h0.push_back(a);
        }
        for (const json& f : c.value("failed", json::array())) cur.failed.push_back(f.get<int>() != 0 ? 1 : 0);
        for (const json& h : c.value("stress0", json::array())) {
          dem::Mat3d a{};
          for (int e = 0; e < 9; ++e) a[e] = h.at(e).get<double>();
          cur.stress0.push_back(a);
        }
        for (const json& h : c.value("integral", json::array()))
          cur.integral.push_back({h.at(0).get<double>(), h.at(1).get<double>(), h.at(2).get<double>()});
        for (const json& h : c.value("segment", json::array())) cur.segment.push_back(h.get<int64_t>());
        for (const json& h : c.value("segment_end", json::array())) cur.segment_end.push_back(h.get<int64_t>());
        engine = std::make_unique<Engine>(ck.morphologies, ck.state);
        batch = std::make_unique<PathBatch<ExecSpace>>(*engine, ck.morphologies, paths, &cur);
      } else {
        engine = std::make_unique<Engine>(base.morphologies, dem::clone_specimen(base.state, 0, ns));
        batch = std::make_unique<PathBatch<ExecSpace>>(*engine, base.morphologies, paths);
      }
      batch->set_equilibrium(r.equilibrium);
      bj["status"] = "running";
      save();
      const int64_t step_start = batch->cursor().step;
      // Specimen-steps done at `step`: a path that has ended counts all its steps (a settle
      // segment that ended early counts at its longest: the campaign's total is the bound).
      const auto done_in_batch = [&](int64_t step) {
        int64_t d = 0;
        for (int s = 0; s < ns; ++s) d += batch->ended(s) ? batch->path_steps(s) : std::min(step, batch->path_steps(s));
        return d;
      };
      const int64_t batch_done_before = done_in_batch(step_start);
      done_total += batch_done_before;
      // A checkpoint of the batch: engine state, rows so far, then the cursor naming them
      // (the commit point); the files of the checkpoint before are removed after.
      auto last_ck_wall = Clock::now();
      int64_t last_ck_step = step_start;
      const auto remove_checkpoint = [&](const std::string& stem) {
        if (stem.empty()) return;
        remove_file(dir + "/checkpoints/" + stem + ".h5");
        remove_file(dir + "/checkpoints/" + stem + ".rows.h5");
      };
      const auto checkpoint = [&](int64_t step) {
        const std::string stem = cat("batch_", k, "_step", step);
        if (stem == last_files) return;
        dem::write_dem_checkpoint(dir + "/checkpoints/" + stem + ".h5", engine->save_state(), base.morphologies);
        write_campaign_series(dir + "/checkpoints/" + stem + ".rows.h5", series);
        const PathCursor cur = batch->cursor();
        json h0 = json::array(), stress0 = json::array(), integral = json::array();
        for (const dem::Mat3d& a : cur.h0) h0.push_back(std::vector<double>(a.begin(), a.end()));
        for (const dem::Mat3d& a : cur.stress0) stress0.push_back(std::vector<double>(a.begin(), a.end()));
        for (const Vec3d& a : cur.integral) integral.push_back(std::vector<double>(a.begin(), a.end()));
        write_json(cursor_path, {{"batch", k},
                                 {"step", cur.step},
                                 {"time0", cur.time0},
                                 {"h0", h0},
                                 {"stress0", stress0},
                                 {"integral", integral},
                                 {"failed", cur.failed},
                                 {"segment", cur.segment},
                                 {"segment_end", cur.segment_end},
                                 {"files", stem}});
        remove_checkpoint(last_files);
        last_files = stem;
        last_ck_wall = Clock::now();
        last_ck_step = step;
      };
      int ended = 0;
      // A specimen that fails is reported (manifest, its series, a diagnostic snapshot of
      // it at the failure in failures/<specimen>) and stopped; the others go on.
      batch->set_failure_handler([&](int s, const dem::DemFailure& f) {
        SpecimenSeries& x = series.specimens[s];
        io::ensure_directory(dir + "/failures");
        const std::string snap = "failures/" + x.name;
        dem::write_dem_snapshot(dir + "/" + snap, dem::dem_snapshot_of_specimen(dem::dem_snapshot_data(*engine), s),
                                base.morphologies);
        x.status = "failed";
        x.attributes.emplace_back("failure", f.what());
        x.attributes.emplace_back("failure_engine_step", std::to_string(f.step()));
        json failures = json::array();  // one entry per specimen (a resumed batch may fail again)
        for (const json& e : m.value("failures", json::array()))
          if (e.value("specimen", "") != x.name) failures.push_back(e);
        failures.push_back({{"specimen", x.name}, {"batch", k}, {"engine_step", f.step()},
                            {"message", f.what()}, {"snapshot", snap}});
        m["failures"] = failures;
        save();
        ++ended;
        if (o.progress)
          std::cerr << "campaign '" << r.name << "': specimen '" << x.name << "' failed (" << f.what()
                    << "); stopped, diagnostic snapshot " << dir << "/" << snap << "; the others go on\n";
      });
      // The settle segments that ended since the last sample, into their specimens'
      // attributes (saved with the rows of every checkpoint).
      size_t settles_seen = 0;
      const auto record_settles = [&]() {
        const std::vector<SettleRecord>& all = batch->settle_records();
        for (; settles_seen < all.size(); ++settles_seen) {
          const SettleRecord& x = all[settles_seen];
          char text[240];
          std::snprintf(text, sizeof text,
                        "%s at step %lld after %lld steps: unbalanced force ratio %.3g, kinetic energy ratio %.3g, "
                        "stress error %.3g",
                        x.met ? "met" : "not met", static_cast<long long>(x.step), static_cast<long long>(x.steps),
                        x.state.unbalanced_force_ratio, x.state.kinetic_energy_ratio, x.state.stress_error);
          series.specimens[x.specimen].attributes.emplace_back(cat("settle_segment_", x.segment), text);
        }
      };
      const auto wb = Clock::now();
      const auto observer = [&](const std::vector<PathRow>& rows) {
        record_settles();
        const PathCursor cur = batch->cursor();  // at the sample's step
        const std::vector<dem::DemEnergyReport> energies = engine->energies();
        for (const PathRow& row : rows) {
          SpecimenSeries& x = series.specimens[row.specimen];
          const std::vector<double> v = campaign_row(row, energies[row.specimen]);
          x.values.insert(x.values.end(), v.begin(), v.end());
          if (!material_columns.empty()) {
            const std::vector<double> mr = homog::dem_material_row(row.micro, dem::mandel_strain(row.strain));
            x.material.insert(x.material.end(), mr.begin(), mr.end());
          }
          if (row.path_end) ++ended;
        }
        const int64_t step = cur.step;
        if (o.progress)
          progress.update(done_total - batch_done_before + done_in_batch(step), -1.0,
                          cat("specimens ", finished + ended, "/", nsp, ", batch ", k + 1, "/", nb));
        const bool due = (r.checkpoint_every_steps > 0 && step - last_ck_step >= r.checkpoint_every_steps) ||
                         (r.checkpoint_every_seconds > 0 &&
                          std::chrono::duration<double>(Clock::now() - last_ck_wall).count() >= r.checkpoint_every_seconds);
        // Checkpoints and stops fall on the sample grid (not on the extra samples at path
        // ends), where a continued batch repeats the uninterrupted one (PathBatch).
        const int sig = step % r.sample_every == 0 ? stop_requested() : 0;
        if (sig || (due && step % r.sample_every == 0 && !batch->finished())) checkpoint(step);
        if (sig) {
          m["status"] = "interrupted";
          m["stopped"] = {{"batch", k}, {"step", step}, {"signal", signal_name(sig)}};
          save();
          throw Interrupted(sig, cat("campaign '", r.name, "' stopped by ", signal_name(sig), " in batch ", k,
                                     " at step ", step, "; checkpoint ", dir, "/checkpoints/", last_files,
                                     ".h5; continue with: grainlab campaign --resume ", dir));
        }
      };
      try {
        batch->run(r.sample_every, observer);
      } catch (const dem::DemFailure& f) {
        m["status"] = cat("failed in batch ", k, ": ", f.what());
        save();
        throw;
      }
      record_settles();
      const double w = std::chrono::duration<double>(Clock::now() - wb).count();
      batch_wall += w;
      const int64_t done_here = done_in_batch(batch->total_steps()) - batch_done_before;
      batch_steps += done_here;
      done_total += done_here;
      finished += ns;
      for (SpecimenSeries& x : series.specimens)
        if (x.status != "failed") x.status = "completed";
      write_campaign_series(cat(dir, "/batches/batch_", k, ".h5"), series);
      bj["status"] = "completed";
      bj["engine_steps"] = batch->cursor().step;
      bj["wall_seconds"] = bj.value("wall_seconds", 0.0) + w;
      save();  // the batch is done: its checkpoint files go
      remove_file(cursor_path);
      remove_checkpoint(last_files);
      // The campaign's results so far: every completed batch.
      current = "(outputs)";
      CampaignSeries all;
      all.material_columns = material_columns;
      for (int j = 0; j <= k; ++j) {
        CampaignSeries part = read_campaign_series(cat(dir, "/batches/batch_", j, ".h5"));
        for (SpecimenSeries& x : part.specimens) all.specimens.push_back(std::move(x));
      }
      CampaignOutputOptions oo;
      oo.plots = r.plots;
      oo.material_data = r.material_data;
      oo.provenance = {{"producer", "grainlab campaign"},
                       {"campaign", r.name},
                       {"grainlab_version", version()},
                       {"boundary", walls ? "walls" : "periodic"},
                       {"base_states", std::to_string(bases.size())}};
      m["outputs"] = write_campaign_outputs(dir, all, oo);
      m["specimens_done"] = all.specimens.size();
      save();
    }
    if (o.progress) progress.finish(cat(nsp, " specimens in ", nb, " batch(es)"));
    res.wall_seconds = elapsed();
    for (const json& f : m.value("failures", json::array())) res.failed.push_back(f.at("specimen").get<std::string>());
    res.specimen_steps_per_second = batch_wall > 0 ? batch_steps / batch_wall : 0.0;
    m["status"] = "completed";
    m["finished_utc"] = utc_now();
    m["specimen_steps_per_second"] = res.specimen_steps_per_second;
    save();
  } catch (const Interrupted&) {
    throw;
  } catch (const dem::DemFailure&) {
    throw;  // the manifest already says "failed in batch ..."
  } catch (const std::exception& e) {
    m["status"] = cat("failed in ", current, ": ", e.what());
    save();
    throw;
  }
  return res;
}

#define GRAINLAB_CAMPAIGN_RUN_INSTANTIATE(Space) \
  template CampaignResult run_campaign<Space>(const CampaignRecipe&, const CampaignRunOptions&);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_CAMPAIGN_RUN_INSTANTIATE)
#undef GRAINLAB_CAMPAIGN_RUN_INSTANTIATE

}  // namespace lab
}  // namespace grainlab
