#include "host/app/lab/LabRecipe.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <toml.hpp>

#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
#include "host/common/Names.hpp"
#include "host/dem/DemCheckpoint.hpp"
#include "host/dem/DemLimits.hpp"
#include "host/io/TomlTable.hpp"
#include "host/lab/LabValidate.hpp"
#include "host/morphology/MorphologyLibrary.hpp"

namespace grainlab {
namespace lab {
namespace {

constexpr int64_t kMaxInt = std::numeric_limits<int>::max();

std::string resolve(const std::string& dir, const std::string& p) {
  if (p.empty() || p[0] == '/') return p;
  return dir.empty() ? p : dir + "/" + p;
}

std::array<double, 3> three(const io::TomlTable& t, const std::string& k, const std::array<double, 3>& d) {
  if (!t.has(k)) return d;
  const std::vector<double> v = t.numbers(k);
  require(v.size() == 3, t.key(k), " must have 3 entries (x, y, z), got ", v.size());
  return {v[0], v[1], v[2]};
}

Stage parse_stage(const io::TomlTable& t, const std::string& type) {
  if (type == "insert") {
    t.allow({"type", "name", "grains", "box", "solid_fraction", "max_attempts"});
    InsertStage s;
    s.grains = t.int_in("grains", 1, kMaxInt);
    s.box = three(t, "box", s.box);
    s.solid_fraction = t.number_or("solid_fraction", s.solid_fraction);
    s.max_attempts = t.int_in_or("max_attempts", s.max_attempts, 1, kMaxInt);
    return s;
  }
  if (type == "pluviate") {
    t.allow({"type", "name", "grains", "width", "drop_height", "rate", "gravity", "friction",
             "settle_damping", "equilibrium"});
    PluviateStage s;
    s.grains = t.int_in("grains", 1, kMaxInt);
    s.width = t.number_or("width", s.width);
    s.drop_height = t.number_or("drop_height", s.drop_height);
    s.rate = t.number_or("rate", s.rate);
    s.gravity = t.number_or("gravity", s.gravity);
    s.friction = t.number_or("friction", s.friction);
    s.settle_damping = t.number_or("settle_damping", s.settle_damping);
    s.equilibrium = parse_equilibrium_criteria(t);
    return s;
  }
  if (type == "consolidate") {
    t.allow({"type", "name", "pressure", "friction", "inertial_number", "equilibrium", "target_void_ratio",
             "void_ratio_tolerance", "friction_range", "max_trials"});
    ConsolidateStage s;
    s.pressure = t.number("pressure");
    s.friction = t.number_or("friction", s.friction);
    s.inertial_number = t.number_or("inertial_number", s.inertial_number);
    s.equilibrium = parse_equilibrium_criteria(t);
    s.target_void_ratio = t.number_or("target_void_ratio", s.target_void_ratio);
    s.void_ratio_tolerance = t.number_or("void_ratio_tolerance", s.void_ratio_tolerance);
    if (t.has("friction_range")) {
      const std::vector<double> v = t.numbers("friction_range");
      require(v.size() == 2, t.key("friction_range"), " must have 2 entries (lowest, highest friction), got ",
              v.size());
      s.friction_range = {v[0], v[1]};
    }
    s.max_trials = t.int_in_or("max_trials", s.max_trials, -kMaxInt, kMaxInt);
    return s;
  }
  if (type == "triaxial") {
    t.allow({"type", "name", "axial_strain", "lateral_pressure", "constant_volume", "inertial_number",
             "sample_every", "unload_to"});
    TriaxialStage s;
    s.axial_strain = t.number_or("axial_strain", s.axial_strain);
    s.lateral_pressure = t.number_or("lateral_pressure", s.lateral_pressure);
    s.constant_volume = t.boolean_or("constant_volume", s.constant_volume);
    s.inertial_number = t.number_or("inertial_number", s.inertial_number);
    s.sample_every = t.int_in_or<int64_t>("sample_every", s.sample_every, 0, kMaxSteps);
    s.unload_to = t.number_or("unload_to", s.unload_to);
    return s;
  }
  if (type == "probe") {
    t.allow({"type", "name", "direction", "magnitude", "unload", "inertial_number", "equilibrium"});
    ProbeStage s;
    s.direction = three(t, "direction", s.direction);
    s.magnitude = t.number("magnitude");
    s.unload = t.boolean_or("unload", s.unload);
    s.inertial_number = t.number_or("inertial_number", s.inertial_number);
    s.equilibrium = parse_equilibrium_criteria(t);
    return s;
  }
  if (type == "simple_shear") {
    t.allow(
        {"type", "name", "shear_strain", "normal_pressure", "reverse", "inertial_number", "sample_every"});
    SimpleShearStage s;
    s.shear_strain = t.number_or("shear_strain", s.shear_strain);
    s.normal_pressure = t.number_or("normal_pressure", s.normal_pressure);
    s.reverse = t.boolean_or("reverse", s.reverse);
    s.inertial_number = t.number_or("inertial_number", s.inertial_number);
    s.sample_every = t.int_in_or<int64_t>("sample_every", s.sample_every, 0, kMaxSteps);
    return s;
  }
  if (type == "hold") {
    t.allow({"type", "name", "time", "stress_control", "pressure"});
    HoldStage s;
    s.time = t.number("time");
    s.stress_control = t.boolean_or("stress_control", s.stress_control);
    s.pressure = t.number_or("pressure", s.pressure);
    return s;
  }
  throw Error(cat(t.key("type"), ": unknown stage type '", type,
                  "' (known: insert, pluviate, consolidate, triaxial, probe, hold, simple_shear)"));
}

/// Morphology keys shared with `grainlab grains generate` (snake_case here).
void parse_morphology(const io::TomlTable& t, const std::string& dir, MorphologyRecipe& m) {
  t.allow({"library", "kind", "count", "seed", "cells_per_diameter", "nodes", "diameter", "diameter_std",
           "radii", "exponents", "vertices", "elongation", "elongation_std", "flatness", "flatness_std",
           "irregularity", "roughness"});
  if (t.has("library")) {
    for (const char* k : {"kind", "count", "seed", "cells_per_diameter", "nodes", "diameter"})
      require(!t.has(k), t.where(), ": give either 'library' or generation keys ('", k, "'), not both");
    m.library = resolve(dir, t.string("library"));
    return;
  }
  morphology::MorphologySpec& s = m.generate;
  s.kind = t.string_or("kind", s.kind);
  s.count = t.int_in_or("count", s.count, 1, morphology::kMaxMorphologies);
  s.seed = t.int_in_or<uint64_t>("seed", s.seed, 0, std::numeric_limits<int64_t>::max());
  s.cells_per_diameter = t.number_or("cells_per_diameter", s.cells_per_diameter);
  s.nodes = t.int_in_or("nodes", s.nodes, 4, 100000);
  s.diameter = t.number_or("diameter", s.diameter);
  s.diameter_std = t.number_or("diameter_std", s.diameter_std);
  if (t.has("radii")) s.radii = t.numbers("radii");
  if (t.has("exponents")) s.exponents = t.numbers("exponents");
  s.vertices = t.int_in_or("vertices", s.vertices, 4, 100000);
  s.elongation = t.number_or("elongation", s.elongation);
  s.elongation_std = t.number_or("elongation_std", s.elongation_std);
  s.flatness = t.number_or("flatness", s.flatness);
  s.flatness_std = t.number_or("flatness_std", s.flatness_std);
  s.irregularity = t.number_or("irregularity", s.irregularity);
  s.roughness = t.number_or("roughness", s.roughness);
  const std::string where = t.where();
  morphology::validate_morphology_spec(s, [&](const std::string& k) { return where + " key '" + k + "'"; });
}

void parse_material(const io::TomlTable& t, dem::DemMaterial& m) {
  t.allow({"density", "kn", "kt", "mu", "restitution"});
  m.density = t.number_or("density", m.density);
  m.kn = t.number_or("kn", m.kn);
  m.kt = t.number_or("kt", m.kt);
  m.mu = t.number_or("mu", m.mu);
  m.restitution = t.number_or("restitution", m.restitution);
  require(m.density > 0, t.key("density"), " must be > 0 [kg/m^3], got ", m.density);
  require(m.kn > 0, t.key("kn"), " must be > 0 [N/m], got ", m.kn);
  require(m.kt >= 0, t.key("kt"), " must be >= 0 [N/m], got ", m.kt);
  require(m.mu >= 0 && m.mu <= 10, t.key("mu"), " must be in [0, 10], got ", m.mu);
  // Plausible ranges (docs/formats/lab-recipe.md "Ranges").
  require_in_range(m.density, kDensityRange[0], kDensityRange[1], t.key("density"), "kg/m^3");
  require_in_range(m.kn, kStiffnessRange[0], kStiffnessRange[1], t.key("kn"), "N/m");
  require_in_range(m.kt, 0.0, kStiffnessRange[1], t.key("kt"), "N/m");
  require(m.restitution > 0 && m.restitution <= 1, t.key("restitution"), " must be in (0, 1], got ",
          m.restitution);
  m.friction = m.mu > 0;
}

void parse_engine(const io::TomlTable& t, dem::DemConfig& c) {
  t.allow({"dt", "dt_safety", "skin", "interpolation", "history_slots", "check_interval"});
  c.dt = t.number_or("dt", c.dt);
  c.dt_safety = t.number_or("dt_safety", c.dt_safety);
  c.skin = t.number_or("skin", c.skin);
  c.history_slots = t.int_in_or("history_slots", c.history_slots, 1, 1024);
  c.check_interval = t.int_in_or("check_interval", c.check_interval, 0, kMaxInt);
  const std::string interp = t.string_or("interpolation", "cubic");
  if (interp == "cubic")
    c.interpolation = ContactInterpolation::Cubic;
  else if (interp == "trilinear")
    c.interpolation = ContactInterpolation::Trilinear;
  else
    throw Error(cat(t.key("interpolation"), " must be \"cubic\" or \"trilinear\", got '", interp, "'"));
  require(c.dt >= 0, t.key("dt"), " must be >= 0 [s] (0: automatic), got ", c.dt);
  require(c.dt == 0 || (c.dt >= kDtRange[0] && c.dt <= kDtRange[1]), t.key("dt"), " = ", c.dt,
          " is out of range: 0 (automatic) or [", kDtRange[0], ", ", kDtRange[1], "] s");
  require_in_range(c.skin, 0.0, 1.0, t.key("skin"), "m");
  require(c.dt_safety > 0 && c.dt_safety <= 0.5, t.key("dt_safety"), " must be in (0, 0.5], got ",
          c.dt_safety);
  require(c.skin >= 0, t.key("skin"), " must be >= 0 [m], got ", c.skin);
  require(c.history_slots >= 1 && c.history_slots <= 1024, t.key("history_slots"),
          " must be in [1, 1024], got ", c.history_slots);
  require(c.check_interval >= 0, t.key("check_interval"), " must be >= 0, got ", c.check_interval);
}

void parse_output(const io::TomlTable& t, OutputRecipe& o) {
  t.allow({"sample_every", "snapshot_every", "stage_snapshots", "plots", "material_data"});
  o.sample_every = t.int_in_or<int64_t>("sample_every", o.sample_every, 0, kMaxSteps);
  o.snapshot_every = t.int_in_or<int64_t>("snapshot_every", o.snapshot_every, 0, kMaxSteps);
  o.stage_snapshots = t.boolean_or("stage_snapshots", o.stage_snapshots);
  o.plots = t.boolean_or("plots", o.plots);
  o.material_data = t.boolean_or("material_data", o.material_data);
  require(o.sample_every >= 0, t.key("sample_every"), " must be >= 0 [steps], got ", o.sample_every);
  require(o.snapshot_every >= 0, t.key("snapshot_every"), " must be >= 0 [steps], got ", o.snapshot_every);
}

/// Refuses key `key` of stage table t under the run's boundary (a named function, not a
/// lambda: nvcc's front end leaves unused typedefs of a capturing lambda, -Wunused-local-typedefs).
[[noreturn]] void refuse_boundary_key(const io::TomlTable& t, bool periodic, const std::string& key,
                                      const std::string& why) {
  throw Error(
      cat(t.key(key), ": ", why, " ([run] boundary = ", periodic ? "\"periodic\"" : "\"walls\"", ")"));
}

/// Stages and keys that only one boundary supports: refused naming the key.
void check_boundary(const io::TomlTable& t, const Stage& stage, bool periodic) {
  if (!periodic) {
    if (std::holds_alternative<SimpleShearStage>(stage))
      refuse_boundary_key(
          t, periodic, "type",
          "stage type 'simple_shear' needs a periodic cell: set [run] boundary = \"periodic\"");
    return;
  }
  if (std::holds_alternative<PluviateStage>(stage) || std::holds_alternative<ProbeStage>(stage) ||
      std::holds_alternative<HoldStage>(stage))
    refuse_boundary_key(
        t, periodic, "type",
        cat("stage type '", t.string("type"),
            "' needs the wall box: periodic runs have insert, consolidate, triaxial, simple_shear"));
  if (const auto* ins = std::get_if<InsertStage>(&stage))
    if (t.has("box") && (ins->box[0] > 0 || ins->box[1] > 0 || ins->box[2] > 0))
      refuse_boundary_key(
          t, periodic, "box",
          "a periodic cell is a cube sized by solid_fraction; 'box' is for wall-bounded runs");
  if (const auto* tri = std::get_if<TriaxialStage>(&stage)) {
    if (tri->constant_volume)
      refuse_boundary_key(t, periodic, "constant_volume",
                          "constant-volume compression is for wall-bounded runs");
    if (tri->unload_to >= 0)
      refuse_boundary_key(t, periodic, "unload_to", "unloading after compression is for wall-bounded runs");
  }
}

}  // namespace

EquilibriumCriteria parse_equilibrium_criteria(const io::TomlTable& parent, bool with_max_time) {
  EquilibriumCriteria e;
  if (!parent.has("equilibrium")) return e;
  const io::TomlTable t = parent.table("equilibrium");
  if (with_max_time)
    t.allow({"unbalanced_force_ratio", "kinetic_energy_ratio", "stress_tolerance", "check_every", "max_time"});
  else
    t.allow({"unbalanced_force_ratio", "kinetic_energy_ratio", "stress_tolerance", "check_every"});
  e.unbalanced_force_ratio = t.number_in_or("unbalanced_force_ratio", e.unbalanced_force_ratio, 1e-12, 1e3, "");
  e.kinetic_energy_ratio = t.number_in_or("kinetic_energy_ratio", e.kinetic_energy_ratio, 1e-30, 1e6, "");
  e.stress_tolerance = t.number_in_or("stress_tolerance", e.stress_tolerance, 1e-12, 10.0, "");
  e.check_every = t.int_in_or("check_every", e.check_every, 1, kMaxInt);
  if (with_max_time) e.max_time = t.number_in_or("max_time", e.max_time, 1e-12, 1e6, "s");
  return e;
}

namespace {

/// f() with its error message prefixed by the recipe and the key that names the file
/// (the exception's kind, hence the exit code, kept).
template <class F>
auto naming_key(const LabRecipe& r, const std::string& key, F&& f) -> decltype(f()) {
  const std::string where = cat("recipe '", r.path, "': ", key, ": ");
  try {
    return f();
  } catch (const IoError& e) {
    throw IoError(where + e.what());
  } catch (const NumericalFailure&) {
    throw;
  } catch (const Error& e) {
    throw Error(where + e.what());
  }
}

/// The stability limit of a given dt, from the lightest grain of mass m_min.
void check_dt_stability(const LabRecipe& r, double m_min) {
  if (r.engine.dt <= 0) return;
  const double limit = std::sqrt(m_min / r.material.kn);
  require(r.engine.dt <= 0.5 * limit, "recipe '", r.path, "': [engine] key 'dt' = ", r.engine.dt,
          " s is above the stability limit: it must be <= 0.5 sqrt(m_min / kn) = ", 0.5 * limit,
          " s for these grains (m_min ~ ", m_min, " kg, kn = ", r.material.kn,
          " N/m); contacts with several nodes need less. Use dt = 0 (automatic) or dt_safety.");
}

/// The library's grains, read naming [morphology] key 'library', with the dt check of
/// its lightest grain.
std::vector<morphology::LevelSetGrain> library_grains(const LabRecipe& r) {
  std::vector<morphology::LevelSetGrain> g = naming_key(r, "[morphology] key 'library'", [&] {
    return morphology::read_morphology_library(r.morphology.library).grains;
  });
  require(!g.empty(), "recipe '", r.path, "': [morphology] key 'library': '", r.morphology.library,
          "' holds no morphologies");
  double v_min = g.front().volume;
  for (const auto& m : g) v_min = std::min(v_min, m.volume);
  check_dt_stability(r, r.material.density * v_min);
  return g;
}

}  // namespace

std::vector<morphology::LevelSetGrain> recipe_morphologies(const LabRecipe& r, dem::DemCheckpoint* start) {
  if (start) {
    *start = naming_key(r, "[run] key 'start'", [&] { return dem::read_dem_checkpoint(r.start); });
    if (!r.morphology_given) return start->morphologies;
  }
  if (!r.morphology.library.empty()) return library_grains(r);
  return morphology::generate_morphologies(r.morphology.generate,
                               [](const std::string& k) { return "[morphology] key '" + k + "'"; });
}

void check_lab_recipe_files(const LabRecipe& r) {
  if (!r.start.empty()) {
    const dem::DemCheckpoint c =
        naming_key(r, "[run] key 'start'", [&] { return dem::read_dem_checkpoint(r.start); });
    int64_t grains = static_cast<int64_t>(c.state.n_grains());
    require(grains >= 1, "recipe '", r.path, "': [run] key 'start': '", r.start, "' holds no grains");
  }
  if (!r.morphology.library.empty()) library_grains(r);
}

bool is_preparation(const Stage& stage) {
  return std::holds_alternative<InsertStage>(stage) || std::holds_alternative<PluviateStage>(stage);
}

LabRecipe parse_lab_recipe(const std::string& path) {
  LabRecipe r;
  r.path = path;
  {
    std::ifstream in(path, std::ios::binary);
    require(in.good(), "cannot read recipe '", path, "'");
    std::ostringstream ss;
    ss << in.rdbuf();
    r.text = ss.str();
  }
  const auto slash = path.find_last_of('/');
  r.directory = slash == std::string::npos ? std::string(".") : path.substr(0, slash);
  // Thesis Table 3.1 defaults.
  r.material.name = "grain";
  r.material.density = 2500.0;
  r.material.kn = 3.0e4;
  r.material.kt = 2.7e4;
  r.material.mu = 0.4;
  r.material.restitution = 0.6;
  const toml::value root = io::parse_toml_text(r.text, path, "recipe");
  try {
    const io::TomlTable top(root, "recipe");
    top.allow({"version", "run", "morphology", "material", "engine", "output", "stage"});
    io::require_version(top, kLabRecipeVersion);
    if (top.has("run")) {
      const io::TomlTable run = top.table("run");
      run.allow({"name", "seed", "start", "boundary", "checkpoint_every_steps", "checkpoint_every_seconds"});
      r.name = run.string_or("name", r.name);
      require(is_plain_name(r.name), run.key("name"),
              " must be 1-64 letters, digits, '_', '-', '.' (not only dots: runs/.. would be the working "
              "directory), got '",
              r.name, "'");
      r.seed = run.int_in_or<uint64_t>("seed", 1, 0, std::numeric_limits<int64_t>::max());
      if (run.has("start")) r.start = resolve(r.directory, run.string("start"));
      const std::string boundary = run.string_or("boundary", "walls");
      require(boundary == "walls" || boundary == "periodic", run.key("boundary"),
              " must be \"walls\" or \"periodic\", got '", boundary, "'");
      r.periodic = boundary == "periodic";
      r.checkpoint_every_steps = run.integer_or("checkpoint_every_steps", r.checkpoint_every_steps);
      require(r.checkpoint_every_steps >= 0, run.key("checkpoint_every_steps"),
              " must be >= 0 (0: no step-count checkpoints), got ", r.checkpoint_every_steps);
      r.checkpoint_every_seconds = run.number_or("checkpoint_every_seconds", r.checkpoint_every_seconds);
      require(std::isfinite(r.checkpoint_every_seconds) && r.checkpoint_every_seconds >= 0 &&
                  r.checkpoint_every_seconds <= 1e7,
              run.key("checkpoint_every_seconds"),
              " must lie in [0, 1e7] s (0: no wall-time checkpoints), got ", r.checkpoint_every_seconds);
    }
    r.morphology_given = top.has("morphology");
    if (r.morphology_given) parse_morphology(top.table("morphology"), r.directory, r.morphology);
    if (top.has("material")) parse_material(top.table("material"), r.material);
    if (top.has("engine")) parse_engine(top.table("engine"), r.engine);
    if (top.has("output")) parse_output(top.table("output"), r.output);
    std::set<std::string> names;
    int index = 0;
    for (const io::TomlTable& t : top.tables("stage", "stage")) {
      ++index;
      StageRecipe s;
      s.type = t.string("type");
      s.stage = parse_stage(t, s.type);
      s.name = t.string_or("name", cat(index, "_", s.type));
      require(is_plain_name(s.name), t.key("name"), " must be 1-64 letters, digits, '_', '-', '.', got '",
              s.name, "'");
      require(names.insert(s.name).second, t.key("name"), ": stage name '", s.name, "' is used twice");
      validate_stage(s.stage, s.name);
      check_boundary(t, s.stage, r.periodic);
      const bool prep = is_preparation(s.stage);
      if (index == 1)
        require(
            prep != !r.start.empty(), t.where(), ": ",
            prep ? "a preparation stage cannot follow [run] start (the checkpoint is the specimen)"
                 : "the first stage must prepare a specimen (insert or pluviate) unless [run] start names a "
                   "checkpoint");
      else
        require(!prep, t.where(), ": preparation stage '", s.type,
                "' only as the first stage (start a new recipe for a new specimen)");
      r.stages.push_back(std::move(s));
    }
    require(!r.stages.empty(), "no [[stage]] (nothing to run)");
    // [output] sample_every is the default sample interval of the strain-driven stages;
    // stages that run to equilibrium sample at every equilibrium check (check_every).
    for (StageRecipe& st : r.stages)
      if (auto* t = std::get_if<TriaxialStage>(&st.stage)) {
        if (t->sample_every == 0) t->sample_every = r.output.sample_every;
      } else if (auto* h = std::get_if<SimpleShearStage>(&st.stage)) {
        if (h->sample_every == 0) h->sample_every = r.output.sample_every;
      }
    require(r.morphology_given || !r.start.empty(),
            "[morphology] missing (only a recipe that starts from a checkpoint may omit it: it then uses the "
            "checkpoint's morphologies)");
    // Stability of a given time step, estimated from the lightest generated grain.
    // (A library's grains are checked when it is read: recipe_morphologies, --check.)
    if (r.engine.dt > 0 && r.morphology_given && r.morphology.library.empty()) {
      const morphology::MorphologySpec& g = r.morphology.generate;
      const double d_min = std::max(0.25 * g.diameter, g.diameter - 3.0 * g.diameter_std);
      const double m_min = r.material.density * M_PI * d_min * d_min * d_min / 6.0;
      const double limit = std::sqrt(m_min / r.material.kn);
      require(r.engine.dt <= 0.5 * limit, "[engine] key 'dt' = ", r.engine.dt,
              " s is above the stability limit: it must be <= 0.5 sqrt(m_min / kn) = ", 0.5 * limit,
              " s for these grains (m_min ~ ", m_min, " kg, kn = ", r.material.kn,
              " N/m); contacts with several nodes need less. Use dt = 0 (automatic) or dt_safety.");
    }
    // Work and memory before anything runs: the steps a given dt implies for the longest
    // simulated durations, and the memory of the largest specimen.
    int64_t max_grains = 0;
    for (const StageRecipe& st : r.stages) {
      if (const auto* ins = std::get_if<InsertStage>(&st.stage))
        max_grains = std::max<int64_t>(max_grains, ins->grains);
      if (const auto* plu = std::get_if<PluviateStage>(&st.stage))
        max_grains = std::max<int64_t>(max_grains, plu->grains);
      if (r.engine.dt > 0)
        if (const auto* h = std::get_if<HoldStage>(&st.stage))
          checked_count(h->time / r.engine.dt, kMaxSteps,
                        cat("[[stage]] '", st.name, "' key 'time' = ", h->time,
                            " s at [engine] dt = ", r.engine.dt, " s: steps"),
                        "the most steps a stage may take");
    }
    if (max_grains > 0)
      dem::require_dem_memory(static_cast<double>(max_grains), r.engine.history_slots,
                              "[[stage]] key 'grains'");
  } catch (const Error& e) {
    throw Error(cat("recipe '", path, "': ", e.what()));
  }
  return r;
}

}  // namespace lab
}  // namespace grainlab
