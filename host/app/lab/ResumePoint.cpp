/// \file ResumePoint.cpp
/// \brief The resume point of a run folder (host/app/lab/ResumePoint.hpp).
#include "host/app/lab/ResumePoint.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <system_error>

#include "host/common/Error.hpp"
#include "host/io/AtomicFile.hpp"

namespace grainlab {
namespace lab {

namespace {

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

std::string stage_checkpoint_name(size_t k, const StageRecipe& stage) {
  return std::to_string(k + 1) + "_" + stage.name + ".h5";
}

std::string resume_hint(const LabRunRecord& rec, const std::string& dir, const std::string& note) {
  return cat(rec.resume_point.empty() ? std::string("no checkpoint yet (a resume starts over)")
                                      : cat("checkpoint ", dir, "/", rec.resume_point, note),
             "; continue with: grainlab run --resume ", dir);
}

ResumePoint::ResumePoint(const LabRecipe& recipe, const std::string& dir, bool resume, LabRunRecord& rec)
    : recipe_(recipe), dir_(dir), json_(dir + "/checkpoints/resume.json"), resumed_(resume) {
  if (!resume) return;
  nlohmann::json rp;
  try {
    rp = nlohmann::json::parse(read_text(json_));
    require(rp.value("format", "") == "grainlab.lab_resume" && rp.value("schema_version", 0) == 1,
            "--resume: '", json_, "' is not a resume point of schema version 1");
    from_.stage = rp.at("stage").get<size_t>();
    require(from_.stage <= recipe.stages.size(), "--resume: '", json_, "': stage ", from_.stage,
            " is beyond the recipe's ", recipe.stages.size(), " stages");
    from_.mid_stage = rp.at("mid_stage").get<bool>();
    from_.checkpoint = rp.at("checkpoint").get<std::string>();
    from_.step = rp.at("step").get<int64_t>();
    rows_ = rp.at("rows").get<size_t>();
    for (const auto& t : rp.at("material")) material_.push_back(t.get<size_t>());
    from_.have_reference = rp.at("have_reference");
    for (const auto& x : rp.at("reference")) from_.reference.push_back(unhex(x));
    for (const auto& x : rp.at("snapshots")) from_.snapshots.emplace_back(unhex(x[0]), x[1].get<std::string>());
    from_.next_snapshot = rp.at("next_snapshot").get<int64_t>();
    if (from_.mid_stage) {
      for (auto it = rp.at("cursor").begin(); it != rp.at("cursor").end(); ++it)
        from_.cursor[it.key()] = unhex(it.value());
      from_.balance = balance_from(rp.at("balance"));
      from_.last_step = rp.at("last_step").get<int64_t>();
    }
    read_run_record(rec, dir);
    wall_before_ = rec.wall_seconds;
    const size_t done = rp.at("stages_done").get<size_t>();
    require(done <= rec.stages.size(), "--resume: '", json_, "' names ", done,
            " completed stages; the manifest has ", rec.stages.size());
    rec.stages.resize(done);
  } catch (const nlohmann::json::exception& e) {
    throw Error(cat("--resume: '", json_, "' is not readable: ", e.what()));
  }
  last_checkpoint_ = from_.checkpoint;
  rec.resume_point = from_.checkpoint.empty() ? std::string() : "checkpoints/" + from_.checkpoint;
}

void ResumePoint::restore_outputs(TimeSeries& series, io::MaterialDataSet& data) const {
  if (!resumed_) return;
  if (rows_ > 0) {
    series = TimeSeries::read_hdf5(dir_ + "/timeseries.h5");
    require(series.rows() >= rows_, "--resume: timeseries.h5 has ", series.rows(),
            " rows, fewer than the resume point's ", rows_);
    series.truncate(rows_);
  }
  if (!material_.empty()) {
    io::MaterialDataSet d = io::read_material_dataset(dir_ + "/material_data.h5");
    require(d.trajectories.size() >= material_.size(),
            "--resume: material_data.h5 has fewer trajectories than the resume point");
    d.trajectories.resize(material_.size());
    for (size_t t = 0; t < material_.size(); ++t) {
      require(d.trajectories[t].values.size() >= material_[t], "--resume: material_data.h5 trajectory ", t,
              " has fewer values than the resume point");
      d.trajectories[t].values.resize(material_[t]);
    }
    data.trajectories = std::move(d.trajectories);
  }
}

void ResumePoint::write(const ResumeProgress& p, const TimeSeries& series, const io::MaterialDataSet& data,
                        LabRunRecord& rec) {
  nlohmann::json j;
  j["format"] = "grainlab.lab_resume";
  j["schema_version"] = 1;
  j["stage"] = p.stage;
  j["stage_name"] = p.stage < recipe_.stages.size() ? recipe_.stages[p.stage].name : std::string();
  j["mid_stage"] = p.mid_stage;
  j["checkpoint"] = p.checkpoint;
  j["step"] = p.step;
  j["stages_done"] = rec.stages.size();
  j["rows"] = series.rows();
  j["material"] = nlohmann::json::array();
  for (const io::Trajectory& t : data.trajectories) j["material"].push_back(t.values.size());
  j["have_reference"] = p.have_reference;
  j["reference"] = nlohmann::json::array();
  for (double x : p.reference) j["reference"].push_back(hexd(x));
  j["snapshots"] = nlohmann::json::array();
  for (const auto& sn : p.snapshots) j["snapshots"].push_back({hexd(sn.first), sn.second});
  j["next_snapshot"] = p.next_snapshot;
  j["cursor"] = nlohmann::json::object();
  if (p.mid_stage) {
    for (const auto& kv : p.cursor) j["cursor"][kv.first] = hexd(kv.second);
    j["balance"] = balance_json(p.balance);
    j["last_step"] = p.last_step;
  }
  io::write_text_file_atomic(json_, j.dump(1) + "\n");
  // The previous mid-stage checkpoint is no longer referenced.
  if (last_checkpoint_.rfind("resume_step", 0) == 0 && last_checkpoint_ != p.checkpoint) {
    std::error_code ec;
    std::filesystem::remove(dir_ + "/checkpoints/" + last_checkpoint_, ec);
  }
  last_checkpoint_ = p.checkpoint;
  rec.resume_point = p.checkpoint.empty() ? std::string() : "checkpoints/" + p.checkpoint;
}

}  // namespace lab
}  // namespace grainlab
