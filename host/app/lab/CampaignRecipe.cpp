/// \file CampaignRecipe.cpp
/// \brief Campaign recipes (see CampaignRecipe.hpp).
#include "host/app/lab/CampaignRecipe.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <toml.hpp>

#include "host/app/lab/LabRecipe.hpp"
#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
#include "host/common/Names.hpp"
#include "host/io/TomlTable.hpp"

namespace grainlab {
namespace lab {
namespace {

std::string resolve(const std::string& dir, const std::string& p) {
  if (p.empty() || p[0] == '/') return p;
  return dir.empty() ? p : dir + "/" + p;
}

std::string number_text(double x) {
  std::ostringstream o;
  o.precision(17);
  o << x;
  return o.str();
}

void parse_path(const io::TomlTable& t, const std::string& dir, std::vector<CampaignPath>& out) {
  t.allow({"name", "csv", "h5", "select"});
  require(t.has("csv") != t.has("h5"), t.where(), ": give either 'csv' (one path) or 'h5' (a set of paths)");
  if (t.has("h5")) {
    require(!t.has("name"), t.where(), ": 'name' applies to a 'csv' path; the paths of an 'h5' set keep their names");
    const std::string file = resolve(dir, t.string("h5"));
    std::vector<StrainPathTable> set;
    try {
      set = read_strain_paths_hdf5(file);
    } catch (const IoError& e) {
      throw IoError(cat(t.key("h5"), ": ", e.what()));
    } catch (const Error& e) {
      throw Error(cat(t.key("h5"), ": ", e.what()));
    }
    std::vector<std::string> select = t.has("select") ? t.strings("select") : std::vector<std::string>{};
    for (const std::string& want : select) {
      bool found = false;
      for (const StrainPathTable& p : set) found = found || p.name == want;
      require(found, t.key("select"), ": '", file, "' has no path '", want, "'");
    }
    for (StrainPathTable& p : set) {
      if (!select.empty() && std::find(select.begin(), select.end(), p.name) == select.end()) continue;
      CampaignPath c;
      c.table = std::move(p);
      c.attributes = {{"source", "h5"}, {"file", file}};
      out.push_back(std::move(c));
    }
    return;
  }
  require(!t.has("select"), t.where(), ": 'select' applies to an 'h5' set");
  const std::string file = resolve(dir, t.string("csv"));
  CampaignPath p;
  try {
    p.table = read_strain_path_csv(file);
  } catch (const IoError& e) {
    throw IoError(cat(t.key("csv"), ": ", e.what()));
  } catch (const Error& e) {
    throw Error(cat(t.key("csv"), ": ", e.what()));
  }
  p.table.name = t.string_or("name", p.table.name);
  p.attributes = {{"source", "csv"}, {"file", file}};
  out.push_back(std::move(p));
}

void parse_probes(const io::TomlTable& t, std::vector<CampaignPath>& out) {
  t.allow({"name", "control", "plane", "count", "angles", "first_angle", "magnitude", "magnitudes", "duration",
           "unload", "settle"});
  const std::string set = t.string_or("name", "probe");
  const ProbeControl control = probe_control(t.string_or("control", "strain"), t.key("control"));
  const ProbePlane plane = probe_plane(t.string_or("plane", "rendulic"), t.key("plane"));
  const double lo = control == ProbeControl::strain ? 1e-9 : 1e-3;
  const double hi = control == ProbeControl::strain ? 0.5 : kMaxPathStress;
  const std::string unit = control == ProbeControl::strain ? "" : "Pa";
  // One magnitude, or a grid of levels (each probe of the set at every level, at the
  // loading rate of the largest: its duration is `duration`, the others in proportion).
  std::vector<double> magnitudes;
  if (t.has("magnitudes")) {
    require(!t.has("magnitude"), t.where(), ": give either 'magnitude' or 'magnitudes', not both");
    magnitudes = t.numbers("magnitudes");
    require(!magnitudes.empty() && magnitudes.size() <= 1000, t.key("magnitudes"),
            " must have 1 to 1000 entries, got ", magnitudes.size());
    for (double m : magnitudes)
      require(m >= lo && m <= hi, t.key("magnitudes"), ": ", m, " is out of range [", lo, ", ", hi, "]",
              unit.empty() ? "" : " ", unit);
  } else {
    magnitudes = {t.number_in("magnitude", lo, hi, unit)};
  }
  const double largest = *std::max_element(magnitudes.begin(), magnitudes.end());
  const double duration = t.number_in("duration", 1e-9, 1e3, "s");
  const bool unload = t.boolean_or("unload", true);
  const double settle = t.number_in_or("settle", 0.0, 0.0, 1e3, "s");
  std::vector<double> angles;
  if (t.has("angles")) {
    require(!t.has("count") && !t.has("first_angle"), t.where(),
            ": give either 'angles' or 'count' (with 'first_angle'), not both");
    angles = t.numbers("angles");
    require(!angles.empty() && angles.size() <= 100000, t.key("angles"), " must have 1 to 100000 entries, got ",
            angles.size());
  } else {
    const int n = t.int_in("count", 1, 100000);
    const double first = t.number_in_or("first_angle", 0.0, -360.0, 360.0, "deg");
    for (int i = 0; i < n; ++i) angles.push_back(first + 360.0 * i / n);
  }
  require(angles.size() * magnitudes.size() <= 1000000, t.where(), ": ", angles.size(), " angles x ",
          magnitudes.size(), " magnitudes is more than 10^6 probes");
  const auto digits = [](size_t n) { return n > 100 ? (n > 1000 ? 4 : 3) : 2; };
  for (size_t i = 0; i < angles.size(); ++i)
    for (size_t k = 0; k < magnitudes.size(); ++k) {
      char index[48];
      if (magnitudes.size() == 1)
        std::snprintf(index, sizeof index, "%0*zu", digits(angles.size()), i);
      else
        std::snprintf(index, sizeof index, "%0*zu_m%0*zu", digits(angles.size()), i, digits(magnitudes.size()), k);
      CampaignPath p;
      p.table = probe_path(set + "_" + index, control, plane, angles[i], magnitudes[k],
                           duration * magnitudes[k] / largest, unload, settle);
      p.attributes = {{"source", "probes"},
                      {"set", set},
                      {"control", control == ProbeControl::strain ? "strain" : "stress"},
                      {"plane", plane == ProbePlane::rendulic ? "rendulic" : "deviatoric"},
                      {"angle_deg", number_text(angles[i])},
                      {"magnitude", number_text(magnitudes[k])},
                      {"unload", unload ? "true" : "false"},
                      {"settle_s", number_text(settle)}};
      out.push_back(std::move(p));
    }
}

}  // namespace

CampaignRecipe parse_campaign_recipe(const std::string& path, const std::string& directory) {
  CampaignRecipe r;
  r.path = path;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(cat("campaign recipe '", path, "': cannot open"));
    std::ostringstream ss;
    ss << in.rdbuf();
    r.text = ss.str();
  }
  const auto slash = path.find_last_of('/');
  r.directory = !directory.empty() ? directory : slash == std::string::npos ? std::string(".") : path.substr(0, slash);
  const toml::value root = io::parse_toml_text(r.text, path, "campaign recipe");
  const auto where = [&](const Error& e) { return cat("campaign recipe '", path, "': ", e.what()); };
  try {
    const io::TomlTable top(root, "recipe");
    top.allow({"version", "campaign", "base", "batch", "output", "path", "probes", "equilibrium"});
    r.equilibrium = parse_equilibrium_criteria(top, false);
    io::require_version(top, kCampaignRecipeVersion);
    if (top.has("campaign")) {
      const io::TomlTable c = top.table("campaign");
      c.allow({"name"});
      r.name = c.string_or("name", r.name);
      require(is_plain_name(r.name), c.key("name"),
              " must be 1-64 letters, digits, '_', '-', '.' (not only dots), got '", r.name, "'");
    }
    const io::TomlTable base = top.table("base");
    base.allow({"checkpoint", "checkpoints", "recipe"});
    const int given = int(base.has("checkpoint")) + int(base.has("checkpoints")) + int(base.has("recipe"));
    require(given == 1, base.where(), ": give exactly one of 'checkpoint', 'checkpoints' or 'recipe'");
    if (base.has("checkpoint")) r.base_checkpoints.push_back(resolve(r.directory, base.string("checkpoint")));
    if (base.has("checkpoints")) {
      for (const std::string& c : base.strings("checkpoints")) r.base_checkpoints.push_back(resolve(r.directory, c));
      require(!r.base_checkpoints.empty() && r.base_checkpoints.size() <= 10000, base.key("checkpoints"),
              " must name 1 to 10000 checkpoints, got ", r.base_checkpoints.size());
    }
    for (const std::string& c : r.base_checkpoints)
      if (!std::filesystem::is_regular_file(c))
        throw IoError(cat(base.where(), ": checkpoint '", c, "' does not exist"));
    if (base.has("recipe")) {
      r.base_recipe = resolve(r.directory, base.string("recipe"));
      if (!std::filesystem::is_regular_file(r.base_recipe))
        throw IoError(cat(base.key("recipe"), ": '", r.base_recipe, "' does not exist"));
    }
    if (top.has("batch")) {
      const io::TomlTable b = top.table("batch");
      b.allow({"size", "memory_fraction"});
      r.batch_size = b.int_in_or("size", 0, 0, 1000000);
      r.memory_fraction = b.number_in_or("memory_fraction", r.memory_fraction, 0.01, 0.95);
    }
    if (top.has("output")) {
      const io::TomlTable o = top.table("output");
      o.allow({"sample_every", "checkpoint_every_steps", "checkpoint_every_seconds", "plots", "material_data"});
      r.sample_every = o.int_in_or<int64_t>("sample_every", r.sample_every, 1, kMaxSteps);
      r.checkpoint_every_steps = o.int_in_or<int64_t>("checkpoint_every_steps", 0, 0, kMaxSteps);
      r.checkpoint_every_seconds = o.number_in_or("checkpoint_every_seconds", r.checkpoint_every_seconds, 0, 1e7, "s");
      r.plots = o.boolean_or("plots", r.plots);
      r.material_data = o.boolean_or("material_data", r.material_data);
    }
    for (const io::TomlTable& t : top.tables("path", "path")) parse_path(t, r.directory, r.paths);
    for (const io::TomlTable& t : top.tables("probes", "probes")) parse_probes(t, r.paths);
    require(!r.paths.empty(), "no loading paths: add [[path]] tables (strain-path CSV) or [[probes]] sets");
    std::set<std::string> names;
    for (const CampaignPath& p : r.paths) {
      require(is_plain_name(p.table.name), "path name '", p.table.name,
              "' must be 1-64 letters, digits, '_', '-', '.' (not only dots); set 'name'");
      require(names.insert(p.table.name).second, "two paths are named '", p.table.name,
              "': path names must be unique (set 'name')");
    }
    const int64_t n = static_cast<int64_t>(r.paths.size()) * campaign_base_count(r);
    require(n <= kMaxCampaignSpecimens, n, " specimens (paths x base states) are more than a campaign may hold (",
            kMaxCampaignSpecimens, ")");
  } catch (const IoError& e) {
    throw IoError(where(e));
  } catch (const Error& e) {
    throw Error(where(e));
  }
  if (!r.base_recipe.empty()) {
    const LabRecipe base = parse_lab_recipe(r.base_recipe);
    check_lab_recipe_files(base);
    if (!base.periodic)  // a wall box: every path without shear
      for (const CampaignPath& p : r.paths)
        validate_box_path(p.table, cat("campaign recipe '", path, "': path '", p.table.name, "' (the [base] recipe '",
                                       r.base_recipe, "' makes a wall box)"));
  }
  return r;
}

int campaign_base_count(const CampaignRecipe& r) {
  return r.base_checkpoints.empty() ? 1 : static_cast<int>(r.base_checkpoints.size());
}

std::vector<CampaignSpecimen> campaign_specimens(const CampaignRecipe& r) {
  std::vector<CampaignSpecimen> out;
  const int nb = campaign_base_count(r);
  for (int b = 0; b < nb; ++b)
    for (size_t p = 0; p < r.paths.size(); ++p)
      out.push_back({nb > 1 ? cat(r.paths[p].table.name, "@b", b) : r.paths[p].table.name, static_cast<int>(p), b});
  return out;
}

}  // namespace lab
}  // namespace grainlab
