#include "host/app/lab/LabRunRecord.hpp"

#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "host/app/lab/LabPlots.hpp"
#include "host/common/Error.hpp"
#include "host/common/Version.hpp"
#include "host/dem/DemRun.hpp"
#include "host/homog/MaterialRows.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/lab/LabValidate.hpp"

namespace grainlab {
namespace lab {
std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(cat("cannot read '", path, "'"));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void record_failed_run(LabRunRecord& rec, const std::string& directory, const std::string& stage,
                       const std::exception& error, double wall_seconds) noexcept {
  try {
    rec.stopped_stage = stage;
    rec.stopped_step = -1;
    rec.stopped_signal.clear();
    finish_run_record(rec, directory, cat("failed in stage '", stage, "': ", error.what()), wall_seconds);
  } catch (...) {
  }
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

namespace {

/// \brief A manifest number: JSON has no NaN or infinity (nlohmann writes them as null).
double num(const nlohmann::json& j) { return j.is_null() ? std::nan("") : j.get<double>(); }

nlohmann::json sample_json(const LabSample& s) {
  return {{"step", s.step},
          {"time", s.time},
          {"box", {s.box[0], s.box[1], s.box[2]}},
          {"strain", {s.strain[0], s.strain[1], s.strain[2]}},
          {"wall_stress", {s.wall_stress[0], s.wall_stress[1], s.wall_stress[2]}},
          {"p", s.p},
          {"q", s.q},
          {"void_ratio", s.void_ratio},
          {"inertial_number", s.inertial_number},
          {"unbalanced_force_ratio", s.unbalanced_force_ratio},
          {"kinetic_energy_ratio", s.kinetic_energy_ratio}};
}

}  // namespace

LabRunRecord start_run_record(const LabRecipe& recipe, const std::string& directory) {
  LabRunRecord r;
  r.recipe = recipe.path;
  r.name = recipe.name;
  r.directory = directory;
  r.seed = recipe.seed;
  r.started_utc = utc_now();
  r.build = build_info();
  std::ostringstream b;
  b << Kokkos::DefaultExecutionSpace::name() << " x " << Kokkos::DefaultExecutionSpace::concurrency();
  r.backend = b.str();
  return r;
}

void write_run_start(const LabRecipe& recipe, const std::string& directory) {
  io::write_text_file_atomic(directory + "/recipe.toml", recipe.text);
}

LabRunRecord begin_lab_run(const LabRecipe& recipe, const std::string& directory) {
  io::ensure_directory(directory);
  io::ensure_directory(directory + "/checkpoints");
  io::ensure_directory(directory + "/snapshots");
  LabRunRecord r = start_run_record(recipe, directory);
  write_run_start(recipe, directory);
  return r;
}

void add_stage_record(LabRunRecord& rec, const StageRecipe& stage, const StageReport& report,
                      const std::string& checkpoint, double work_lw, double thermo_residual) {
  rec.stages.push_back({stage.name, stage.type, checkpoint, report, work_lw, thermo_residual});
}

void write_run_record(const LabRunRecord& r, const std::string& directory) {
  nlohmann::json j;
  j["format"] = kRunManifestFormat;
  j["schema_version"] = kRunManifestVersion;
  j["status"] = r.status;
  j["recipe"] = r.recipe;
  j["name"] = r.name;
  j["seed"] = r.seed;
  j["started_utc"] = r.started_utc;
  j["finished_utc"] = r.finished_utc;
  j["wall_seconds"] = r.wall_seconds;
  j["grains"] = r.grains;
  j["dt"] = r.dt;
  j["build"] = r.build;
  j["backend"] = r.backend;
  j["stages"] = nlohmann::json::array();
  for (const StageRecord& s : r.stages)
    j["stages"].push_back(
        {{"name", s.name},
         {"type", s.type},
         {"checkpoint", s.checkpoint},
         {"steps", s.report.steps},
         {"sim_time", s.report.sim_time},
         {"wall_seconds", s.report.wall_seconds},
         {"steps_per_second", s.report.wall_seconds > 0 ? s.report.steps / s.report.wall_seconds : 0.0},
         {"equilibrium_met", s.report.equilibrium_met},
         {"max_inertial_number", s.report.max_inertial_number},
         {"summary", s.report.summary},
         {"work_lw", s.work_lw},
         {"thermo_residual", s.thermo_residual},
         {"final", sample_json(s.report.final_sample)}});
  j["triaxial"] = nlohmann::json::array();
  for (const TriaxialRecord& t : r.triaxial)
    j["triaxial"].push_back({{"stage", t.stage},
                             {"confining_pressure", t.confining_pressure},
                             {"peak_stress_ratio", t.figures.peak_stress_ratio},
                             // Strains as in the time series: extension positive.
                             {"peak_axial_strain", -t.figures.peak_axial_strain},
                             {"peak_friction_angle_deg", t.figures.peak_friction_angle},
                             {"end_stress_ratio", t.figures.end_stress_ratio},
                             {"end_friction_angle_deg", t.figures.end_friction_angle},
                             {"min_volumetric_strain", -t.figures.max_contraction},
                             {"min_volumetric_strain_axial_strain", -t.figures.max_contraction_strain},
                             {"final_volumetric_strain", -t.figures.final_volumetric_strain},
                             {"max_dilatancy_angle_deg", t.figures.max_dilatancy_angle},
                             {"has_peak", t.figures.has_peak},
                             {"dilates", t.figures.dilates},
                             {"summary", t.paragraph}});
  j["outputs"] = r.outputs;
  if (!r.stopped_stage.empty()) {
    j["stopped"] = {{"stage", r.stopped_stage}, {"step", r.stopped_step}};
    if (!r.stopped_signal.empty()) j["stopped"]["signal"] = r.stopped_signal;
  }
  if (!r.resume_point.empty()) j["resume_point"] = r.resume_point;
  io::write_text_file_atomic(directory + "/manifest.json", j.dump(2) + "\n");
}

void read_run_record(LabRunRecord& rec, const std::string& directory) {
  const std::string path = directory + "/manifest.json";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_text(path));
  } catch (const nlohmann::json::exception& e) {
    throw Error(cat("'", path, "' is not a readable run manifest: ", e.what()));
  }
  require(j.value("format", "") == kRunManifestFormat && j.value("schema_version", 0) >= 1 &&
              j.value("schema_version", 0) <= kRunManifestVersion,
          "'", path, "' is not a grainlab run manifest of schema version <= ", kRunManifestVersion);
  rec.started_utc = j.value("started_utc", rec.started_utc);
  rec.wall_seconds = j.contains("wall_seconds") ? num(j["wall_seconds"]) : 0.0;
  rec.stages.clear();
  for (const auto& s : j.at("stages")) {
    StageRecord r;
    r.name = s.at("name");
    r.type = s.at("type");
    const std::string ck = s.at("checkpoint");
    r.checkpoint = directory + "/checkpoints/" + ck.substr(ck.find_last_of('/') + 1);
    r.report.stage = r.name;
    r.report.steps = s.at("steps");
    r.report.sim_time = num(s.at("sim_time"));
    r.report.wall_seconds = num(s.at("wall_seconds"));
    r.report.equilibrium_met = s.at("equilibrium_met");
    r.report.max_inertial_number = num(s.at("max_inertial_number"));
    r.report.summary = s.at("summary");
    r.work_lw = num(s.at("work_lw"));
    r.thermo_residual = num(s.at("thermo_residual"));
    const auto& f = s.at("final");
    LabSample& x = r.report.final_sample;
    x.stage = r.name;
    x.step = f.at("step");
    x.time = num(f.at("time"));
    for (int a = 0; a < 3; ++a) {
      x.box[a] = num(f.at("box")[a]);
      x.strain[a] = num(f.at("strain")[a]);
      x.wall_stress[a] = num(f.at("wall_stress")[a]);
    }
    x.p = num(f.at("p"));
    x.q = num(f.at("q"));
    x.void_ratio = num(f.at("void_ratio"));
    x.inertial_number = num(f.at("inertial_number"));
    x.unbalanced_force_ratio = num(f.at("unbalanced_force_ratio"));
    x.kinetic_energy_ratio = num(f.at("kinetic_energy_ratio"));
    rec.stages.push_back(r);
  }
}

void finish_run_record(LabRunRecord& rec, const std::string& directory, const std::string& status,
                       double wall_seconds) {
  rec.status = status;
  rec.wall_seconds = wall_seconds;
  rec.finished_utc = utc_now();
  write_run_record(rec, directory);
}

void finish_lab_outputs(LabRunRecord& rec, const LabRecipe& recipe, const TimeSeries& ts,
                        const std::string& dir) {
  std::vector<std::string> compression, skip;
  for (const StageRecipe& s : recipe.stages) {
    if (is_preparation(s.stage)) skip.push_back(s.name);
    const auto* t = std::get_if<TriaxialStage>(&s.stage);
    if (!t) continue;
    compression.push_back(s.name);
    TriaxialCurve c;
    const auto ezz = ts.values("eps_zz", s.name), ev = ts.values("eps_v", s.name);
    const auto sxx = ts.values("sig_xx", s.name), syy = ts.values("sig_yy", s.name),
               szz = ts.values("sig_zz", s.name);
    if (ezz.size() < 3) continue;
    for (size_t i = 0; i < ezz.size(); ++i) {
      c.eps_a.push_back(-ezz[i]);
      c.eps_v.push_back(-ev[i]);
      c.sigma_a.push_back(-szz[i]);
      c.sigma_r.push_back(-0.5 * (sxx[i] + syy[i]));
    }
    TriaxialRecord r;
    r.stage = s.name;
    r.confining_pressure = c.sigma_r.front();
    r.figures = summarize_triaxial(c);
    r.paragraph = (t->constant_volume ? std::string("[constant volume] ") : std::string()) +
                  describe_triaxial(r.figures, r.confining_pressure);
    rec.triaxial.push_back(r);
  }
  rec.outputs = {"manifest.json", "recipe.toml",           "timeseries.csv",
                 "timeseries.h5", "snapshots/series.xdmf", "summary.txt"};
  if (recipe.output.material_data) rec.outputs.push_back("material_data.h5");
  for (const StageRecord& s : rec.stages) rec.outputs.push_back(s.checkpoint.substr(dir.size() + 1));
  if (recipe.output.plots) {
    io::ensure_directory(dir + "/plots");
    for (const std::string& f : write_lab_plots(ts, compression, skip, dir + "/plots"))
      rec.outputs.push_back(f.substr(dir.size() + 1));
  }
  std::ostringstream os;
  os << "grainlab run " << recipe.path << " (" << rec.grains << " grains, seed " << rec.seed << ")\n\n";
  for (const StageRecord& s : rec.stages)
    os << "stage " << s.name << " (" << s.type << "): " << s.report.steps << " steps, " << s.report.sim_time
       << " s simulated, " << s.report.wall_seconds << " s wall; " << s.report.summary
       << "; energy balance (Love-Weber work vs stored + dissipated + kinetic): residual "
       << s.thermo_residual << "\n";
  for (const TriaxialRecord& t : rec.triaxial) os << "\n" << t.stage << ": " << t.paragraph << "\n";
  io::write_text_file_atomic(dir + "/summary.txt", os.str());
}

io::MaterialDataSet lab_run_material_data(const LabRecipe& recipe) {
  io::MaterialDataSet data;
  data.columns = homog::dem_material_columns(true);
  data.provenance = {{"producer", "grainlab run"},
                     {"recipe", recipe.path},
                     {"run", recipe.name},
                     {"seed", std::to_string(recipe.seed)}};
  return data;
}

std::vector<std::string> lab_timeseries_columns() {
  return {"step",
          "time",
          "box_x",
          "box_y",
          "box_z",
          "eps_xx",
          "eps_yy",
          "eps_zz",
          "eps_v",
          "sig_xx",
          "sig_yy",
          "sig_zz",
          "p",
          "q",
          "void_ratio",
          "inertial_number",
          "unbalanced_force_ratio",
          "kinetic_energy_ratio",
          "lw_xx",
          "lw_yy",
          "lw_zz",
          "lw_yz",
          "lw_xz",
          "lw_xy",
          "p_lw",
          "q_lw",
          "coordination",
          "coordination_mech",
          "rattler_fraction",
          "contacts",
          "alpha_n_xx",
          "alpha_n_yy",
          "alpha_n_zz",
          "alpha_n_yz",
          "alpha_n_xz",
          "alpha_n_xy",
          "alpha_n_norm",
          "A",
          "D",
          "sliding_fraction",
          "mobilized_friction",
          "kinetic",
          "elastic",
          "friction",
          "damping",
          "work_boundary",
          "work_body",
          "energy_residual",
          "work_lw",
          "thermo_residual"};
}

namespace {
/// \brief |t| = sqrt(t:t) of a symmetric tensor in plain xx..xy components.
double frobenius_norm(const homog::Sym6& t) {
  const auto v = homog::mandel(t);
  double s = 0;
  for (const double x : v) s += x * x;
  return std::sqrt(s);
}
}  // namespace

std::vector<double> lab_timeseries_row(const LabSample& s, const homog::MicroState& m,
                                       const dem::DemEnergyReport& e, const StageEnergyBalance& b) {
  return {double(s.step),
          s.time,
          s.box[0],
          s.box[1],
          s.box[2],
          s.strain[0],
          s.strain[1],
          s.strain[2],
          s.strain[0] + s.strain[1] + s.strain[2],
          s.wall_stress[0],
          s.wall_stress[1],
          s.wall_stress[2],
          s.p,
          s.q,
          s.void_ratio,
          s.inertial_number,
          s.unbalanced_force_ratio,
          s.kinetic_energy_ratio,
          m.stress_sym[0],
          m.stress_sym[1],
          m.stress_sym[2],
          m.stress_sym[3],
          m.stress_sym[4],
          m.stress_sym[5],
          m.pressure,
          m.deviatoric,
          m.coordination,
          m.mechanical_coordination,
          m.rattler_fraction,
          m.contacts,
          m.alpha_n[0],
          m.alpha_n[1],
          m.alpha_n[2],
          m.alpha_n[3],
          m.alpha_n[4],
          m.alpha_n[5],
          frobenius_norm(m.alpha_n),
          m.free_energy,
          m.dissipation,
          m.sliding_fraction,
          m.mobilized_friction,
          e.kinetic(),
          e.elastic,
          e.friction,
          e.contact_damping + e.global_damping,
          e.work_boundary,
          e.work_body,
          e.residual,
          b.work_lw,
          b.residual(e)};
}

void StageEnergyBalance::start(const dem::DemEnergyReport& e) {
  *this = StageEnergyBalance();
  elastic0 = e.elastic;
  friction0 = e.friction;
  damping0 = e.contact_damping + e.global_damping;
  kinetic0 = e.kinetic();
  body0 = e.work_body;
}

void StageEnergyBalance::add(const Vec3d& box, const homog::Sym6& stress) {
  if (have_previous) {
    const double v0 = box0[0] * box0[1] * box0[2], v1 = box[0] * box[1] * box[2];
    for (int a = 0; a < 3; ++a) {
      const double de = 2.0 * (box[a] - box0[a]) / (box[a] + box0[a]);
      work_lw += 0.5 * (stress0[a] + stress[a]) * de * 0.5 * (v0 + v1);
    }
  }
  box0 = box;
  stress0 = stress;
  have_previous = true;
}

double StageEnergyBalance::residual(const dem::DemEnergyReport& e) const {
  const double dd = (e.friction - friction0) + (e.contact_damping + e.global_damping - damping0);
  const double change = (e.elastic - elastic0) + dd + (e.kinetic() - kinetic0) - (e.work_body - body0);
  const double scale = std::max(std::fabs(work_lw), std::fabs(dd));
  return scale > 0 ? (work_lw - change) / scale : 0.0;
}

}  // namespace lab
}  // namespace grainlab
