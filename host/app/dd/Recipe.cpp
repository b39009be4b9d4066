#include "host/app/dd/Recipe.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <toml.hpp>

#include "ddsolver/micropolar/MicropolarElasticity.hpp"
#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
#include "host/fem/GmshReader.hpp"
#include "host/fem/StructuredMesh.hpp"
#include "host/io/MaterialDataSet.hpp"
#include "host/io/TomlTable.hpp"

namespace grainlab {
namespace dd {
namespace {

using Node = io::TomlTable;

/// The most cells of a structured mesh along one axis (and of plate_with_hole's n_arc,
/// n_radial); the mesh's memory is checked against the machine's as well.
constexpr int64_t kMaxCellsPerAxis = 100000;

std::string resolve(const std::string& dir, const std::string& p) {
  if (p.empty() || p[0] == '/') return p;
  return dir.empty() ? p : dir + "/" + p;
}

/// 0, 1, 2 or "x", "y", "z"; micropolar recipes also "theta_x", "theta_y", "theta_z"
/// (encoded kRotationComponent + axis).
int parse_component(const Node& n, bool micropolar) {
  const toml::value& c = n.at("component");
  const char* known = micropolar ? "\"x\", \"y\", \"z\", \"theta_x\", \"theta_y\", \"theta_z\" or 0, 1, 2"
                                 : "\"x\", \"y\", \"z\" or 0, 1, 2";
  if (c.is_integer()) {
    require(c.as_integer() >= 0 && c.as_integer() <= 2, n.key("component"), " must be ", known);
    return static_cast<int>(c.as_integer());
  }
  require(c.is_string(), n.key("component"), " must be ", known);
  const std::string s = c.as_string().str;
  for (int k = 0; k < 2 * kRotationComponent; ++k)
    if (s == dirichlet_component_name(k)) {
      require(micropolar || k < kRotationComponent, n.key("component"), " '", s,
              "' (a microrotation) needs [solver] continuum = \"micropolar\"");
      return k;
    }
  throw Error(n.key("component") + " must be " + known + ", got '" + s + "'");
}

/// The three components of a [[neumann]] traction or a [[couple]] (2 or 3 numbers; a
/// couple may be one number, the plane m3).
std::array<double, 3> vector3(const Node& n, const char* key, bool scalar_is_z, const char* unit) {
  std::array<double, 3> v{0, 0, 0};
  if (scalar_is_z && !n.at(key).is_array()) {
    v[2] = n.number_in(key, -ranges::kLoadMax, ranges::kLoadMax, unit);
    return v;
  }
  const std::vector<double> t = n.numbers(key);
  require(t.size() == 2 || t.size() == 3, n.key(key), " needs 2 or 3 components [", unit, "]");
  for (size_t i = 0; i < t.size(); ++i) {
    require_in_range(t[i], -ranges::kLoadMax, ranges::kLoadMax, cat(n.key(key), " entry ", i + 1), unit);
    v[i] = t[i];
  }
  return v;
}

/// `value` (constant) or `values` (one per load step), each in [-max, max] `unit`.
std::vector<double> history_values(const Node& n, const char* one, const char* many, double fallback,
                                   int steps, double max, const char* unit) {
  require(!(n.has(one) && n.has(many)), n.where(), ": give either '", one, "' or '", many, "', not both");
  if (n.has(many)) {
    std::vector<double> v = n.numbers(many);
    require(static_cast<int>(v.size()) == steps, n.key(many), " has ", v.size(),
            " entries, [load] steps = ", steps);
    for (size_t i = 0; i < v.size(); ++i)
      require_in_range(v[i], -max, max, cat(n.key(many), " entry ", i + 1), unit);
    return v;
  }
  return {n.number_in_or(one, fallback, -max, max, unit)};
}

/// A [[neumann]] traction or a [[couple]]: boundary, the vector `key`, factor(s).
fem::NeumannCondition parse_load(const Node& n, const char* key, bool scalar_is_z, const char* unit,
                                 int steps) {
  n.allow({"boundary", key, "factor", "factors"});
  fem::NeumannCondition c;
  c.boundary = n.string("boundary");
  c.traction = vector3(n, key, scalar_is_z, unit);
  c.factors = history_values(n, "factor", "factors", 1.0, steps, ranges::kFactorMax, "");
  // The applied load of every step, not only its two factors, within the range.
  for (size_t k = 0; k < c.factors.size(); ++k)
    for (double t : c.traction)
      require(std::fabs(t * c.factors[k]) <= ranges::kLoadMax, n.where(), ": ", key,
              " x factor = ", t * c.factors[k], " ", unit,
              c.factors.size() > 1 ? cat(" at load step ", k) : std::string(), " is out of range [",
              -ranges::kLoadMax, ", ", ranges::kLoadMax, "] ", unit);
  return c;
}

/// `young` of [metric] or [reference] in [1e-6, 1e13] Pa.
double young_modulus(const Node& n) {
  return n.number_in("young", ranges::kYoungMin, ranges::kYoungMax, "Pa");
}

/// `poisson` of [metric] or [reference]: in (-1, 0.5), where the isotropic stiffness is
/// positive definite.
double poisson_ratio(const Node& n) {
  const double nu = n.number("poisson");
  require(nu > -1.0 && nu < 0.5, n.key("poisson"), " = ", nu, " is out of range (-1, 0.5)");
  return nu;
}

/// [metric] of a Cauchy recipe: "isotropic" (young, poisson), "matrix" (6x6 Mandel) or
/// "parameter_free" (reference young, poisson; bound_ratio).
void parse_cauchy_metric(const Node& metric, MetricRecipe& m) {
  metric.allow({"type", "young", "poisson", "matrix", "bound_ratio"});
  m.type = metric.string_or("type", "isotropic");
  require(m.type == "parameter_free" || !metric.has("bound_ratio"), metric.key("bound_ratio"),
          " applies to type = \"parameter_free\" only");
  if (m.type == "isotropic" || m.type == "parameter_free") {
    m.young = young_modulus(metric);
    m.poisson = poisson_ratio(metric);
    if (m.type == "parameter_free") {
      m.bound_ratio = metric.number_or("bound_ratio", 2.0);
      require(std::isfinite(m.bound_ratio) && m.bound_ratio >= 1.0, metric.key("bound_ratio"),
              " must be >= 1 (3K and 2G each within [a / r, a r]), got ", m.bound_ratio);
      require_in_range(m.bound_ratio, 1.0, ranges::kBoundRatioMax, metric.key("bound_ratio"));
    }
  } else if (m.type == "matrix") {
    const toml::value& rows = metric.at("matrix");
    require(rows.is_array() && rows.as_array().size() == 6, metric.key("matrix"),
            " must be 6 rows of 6 numbers (Mandel)");
    for (int i = 0; i < 6; ++i) {
      const toml::value& row = rows.as_array()[static_cast<size_t>(i)];
      require(row.is_array() && row.as_array().size() == 6, metric.key("matrix"), " row ", i + 1,
              " must have 6 numbers");
      for (int j = 0; j < 6; ++j) {
        m.matrix(i, j) = Node::as_number(row.as_array()[static_cast<size_t>(j)], metric.key("matrix"));
        require_in_range(m.matrix(i, j), -ranges::kModulusMax, ranges::kModulusMax,
                         cat(metric.key("matrix"), " row ", i + 1, " entry ", j + 1), "Pa");
      }
    }
  } else {
    throw Error("[metric] key 'type': unknown metric '" + m.type +
                "' (known: isotropic, matrix, parameter_free)");
  }
}

}  // namespace

DdRecipe parse_dd_recipe(const std::string& path) {
  toml::value root;
  try {
    root = toml::parse(path);
  } catch (const std::exception& e) {
    throw Error(cat("cannot read recipe '", path, "': ", e.what()));
  }
  DdRecipe r;
  r.path = path;
  const auto slash = path.find_last_of('/');
  r.directory = slash == std::string::npos ? std::string(".") : path.substr(0, slash);
  try {
    const Node top(root, "recipe");
    top.allow({"version", "mesh", "load", "dirichlet", "neumann", "couple", "data", "metric", "search",
               "history", "solver", "output", "reference"});
    require(top.has("version"), "missing key 'version' (this grainlab reads versions 1 to ", kDdRecipeVersion,
            ")");
    const int64_t version = top.integer("version");
    require(version >= 1 && version <= kDdRecipeVersion, "version ", version,
            " is not supported; this grainlab reads versions 1 to ", kDdRecipeVersion);
    if (top.has("solver") && top.table("solver").has("continuum")) {
      const Node s = top.table("solver");
      r.continuum = s.string("continuum");
      require(r.continuum == "cauchy" || r.continuum == "micropolar", s.key("continuum"),
              ": unknown continuum '", r.continuum, "' (known: cauchy, micropolar)");
      require(version >= 2, s.key("continuum"), " needs version = 2 (this recipe says version ", version,
              ")");
    }
    const bool micropolar = r.is_micropolar();

    const Node mesh = top.table("mesh");
    mesh.allow({"type", "elements", "size", "cells", "half_width", "radius", "n_arc", "n_radial", "grading",
                "file"});
    MeshRecipe& m = r.mesh;
    m.type = mesh.string("type");
    if (m.type == "rectangle" || m.type == "box") {
      m.size = mesh.numbers("size");
      m.cells = mesh.integers_in("cells", 1, kMaxCellsPerAxis);
      const size_t d = m.type == "rectangle" ? 2 : 3;
      require(m.size.size() == d && m.cells.size() == d, "[mesh] ", m.type, " needs size and cells with ", d,
              " entries");
      for (double x : m.size)
        require_in_range(x, ranges::kLengthMin, ranges::kLengthMax, mesh.key("size") + " entry", "m");
      // Memory before the mesh is built: nodes, elements (a tet mesh has 6 per cell) and the
      // sparse stiffness of about 81 (2D) / 375 (3D, micropolar more) entries per node.
      double cells = 1, nodes = 1;
      for (int c : m.cells) {
        cells *= c;
        nodes *= c + 1.0;
      }
      require_memory(nodes * (d == 2 ? 81.0 : 375.0) * 3.0 * 12.0 + cells * 6.0 * 8.0 * 8.0,
                     cat(mesh.key("cells"), " = ", cells, " cells (", nodes, " nodes)"));
      m.elements = mesh.string_or("elements", m.type == "rectangle" ? "quad" : "hex");
    } else if (m.type == "plate_with_hole") {
      m.half_width = mesh.number_in("half_width", ranges::kLengthMin, ranges::kLengthMax, "m");
      m.radius = mesh.number_in("radius", ranges::kLengthMin, ranges::kLengthMax, "m");
      m.n_arc = mesh.int_in_or("n_arc", 8, 1, kMaxCellsPerAxis);
      m.n_radial = mesh.int_in_or("n_radial", 8, 1, kMaxCellsPerAxis);
      require_memory((2.0 * m.n_arc + 1) * (m.n_radial + 1.0) * 81.0 * 3.0 * 12.0,
                     cat(mesh.key("n_arc"), " x ", mesh.key("n_radial"), " = ", m.n_arc, " x ", m.n_radial));
      m.grading = mesh.number_in_or("grading", 1.0, ranges::kGradingMin, ranges::kGradingMax);
      m.elements = mesh.string_or("elements", "quad");
    } else if (m.type == "gmsh") {
      m.file = resolve(r.directory, mesh.string("file"));
    } else {
      throw Error("[mesh] key 'type': unknown mesh type '" + m.type +
                  "' (known: rectangle, box, plate_with_hole, gmsh)");
    }
    if (m.type != "gmsh") {
      const bool two_d = m.type != "box";
      require(two_d ? (m.elements == "quad" || m.elements == "triangle")
                    : (m.elements == "hex" || m.elements == "tet"),
              "[mesh] key 'elements': '", m.elements, "' is not valid for ", m.type, " (",
              two_d ? "quad, triangle" : "hex, tet", ")");
    }

    if (top.has("load")) {
      const Node load = top.table("load");
      load.allow({"steps"});
      r.steps = load.int_in_or("steps", 1, 1, 1000000);
    }

    for (const Node& d : top.tables("dirichlet", "dirichlet")) {
      d.allow({"boundary", "component", "value", "values"});
      const int component = parse_component(d, micropolar);
      const bool rotation = component >= kRotationComponent;
      r.dirichlet.push_back({d.string("boundary"), component,
                             history_values(d, "value", "values", 0.0, r.steps,
                                            rotation ? ranges::kRotationMax : ranges::kDisplacementMax,
                                            rotation ? "rad" : "m")});
    }
    require(!r.dirichlet.empty(), "no [[dirichlet]] condition (rigid-body motion unconstrained)");
    for (const Node& n : top.tables("neumann", "neumann"))
      r.neumann.push_back(parse_load(n, "traction", false, "Pa", r.steps));
    require(micropolar || !top.has("couple"),
            "[[couple]] (applied moments) needs [solver] continuum = \"micropolar\"");
    for (const Node& n : top.tables("couple", "couple"))
      r.micropolar.couples.push_back(parse_load(n, "couple", true, "N/m", r.steps));

    const Node data = top.table("data");
    data.allow({"file"});
    r.data_file = resolve(r.directory, data.string("file"));

    const Node metric = top.table("metric");
    if (micropolar)
      parse_micropolar_metric(metric, r.micropolar);
    else
      parse_cauchy_metric(metric, r.metric);

    std::string tracker_key = "[search] key 'tracker'";
    if (top.has("search")) {
      const Node s = top.table("search");
      s.allow({"index", "warm_start", "index_file", "tracker", "tracker_list"});
      r.index = s.string_or("index", "flat");
      r.warm_start = s.boolean_or("warm_start", true);
      r.tracker = s.boolean_or("tracker", false);
      r.tracker_list = s.integer_or("tracker_list", 16);
      require(r.tracker_list >= 1, s.key("tracker_list"), " must be >= 1, got ", r.tracker_list);
      checked_int<int64_t>(r.tracker_list, 1, 1000000, s.key("tracker_list"));
      tracker_key = s.key("tracker");
      const bool parameter_free =
          micropolar ? r.micropolar.metric_type == "parameter_free" : r.metric.type == "parameter_free";
      require(!r.tracker || !parameter_free, tracker_key,
              ": the certified tracker serves the fixed metric; the parameter-free search certifies its ",
              "own candidate lists (use a fixed metric or tracker = false)");
      if (s.has("index_file")) r.index_file = resolve(r.directory, s.string("index_file"));
      require(!micropolar || r.index_file.empty(), s.key("index_file"),
              ": saved indices hold Cauchy coordinates; a micropolar solve builds its index");
    }

    if (top.has("history")) {
      const Node h = top.table("history");
      h.allow({"mode", "free_energy_column", "dissipation_column", "dissipation_rel_tol",
               "dissipation_abs_tol", "energy_weight", "monotone_dissipation_column", "group"});
      r.history.mode = parse_history_mode(h.string_or("mode", "none"));
      r.history.free_energy_column = h.string_or("free_energy_column", "A");
      r.history.dissipation_column = h.string_or("dissipation_column", "D");
      r.history.dissipation_rel_tol = h.number_in_or("dissipation_rel_tol", 1e-3, 0.0, 1.0);
      r.history.dissipation_abs_tol =
          h.number_in_or("dissipation_abs_tol", 0.0, 0.0, ranges::kAbsTolMax, "Pa");
      r.history.energy_weight = h.number_in_or("energy_weight", 1.0, 0.0, ranges::kEnergyWeightMax);
      r.history.monotone_dissipation_column = h.boolean_or("monotone_dissipation_column", true);
      require(r.history.dissipation_rel_tol >= 0 && r.history.dissipation_abs_tol >= 0,
              "[history]: dissipation tolerances must be >= 0");
      for (const Node& g : h.tables("group", "history.group")) {
        g.allow({"name", "columns", "weight"});
        r.history.groups.push_back(
            {g.string_or("name", "group"), g.strings("columns"),
             g.number_in_or("weight", 0.0, -ranges::kGroupWeightMax, ranges::kGroupWeightMax, "sqrt(Pa)")});
      }
      require(r.history.mode != HistoryMode::InternalVariables || !r.history.groups.empty(),
              "[history] mode 'internal_variables' needs at least one [[history.group]] with columns");
    }

    require(!r.tracker || r.history.mode != HistoryMode::Energy, tracker_key,
            ": the energy-based history restricts every search to the admissible data points, which ",
            "the tracker's lists do not follow (use tracker = false)");

    if (top.has("solver")) {
      const Node s = top.table("solver");
      s.allow({"continuum", "max_iterations", "distance_tolerance", "initial", "seed"});
      r.solver.max_iterations = s.int_in_or("max_iterations", 1000, 1, 100000000);
      r.solver.distance_tolerance = s.number_in_or("distance_tolerance", 0.0, 0.0, 1.0);
      try {
        r.solver.initial = parse_initial_assignment(s.string_or("initial", "random"), false);
      } catch (const Error& e) {
        throw Error(cat(s.key("initial"), ": ", e.what()));
      }
      r.solver.seed = s.int_in_or<uint64_t>("seed", 1, 0, std::numeric_limits<int64_t>::max());
    }

    r.output_dir = resolve(r.directory, "output");
    if (top.has("output")) {
      const Node o = top.table("output");
      o.allow({"directory", "vtk", "plots"});
      r.output_dir = resolve(r.directory, o.string_or("directory", "output"));
      r.write_vtk = o.boolean_or("vtk", true);
      r.write_plots = o.boolean_or("plots", true);
    }
    if (top.has("reference")) {
      const Node ref = top.table("reference");
      r.has_reference = true;
      if (micropolar) {
        ref.allow({"plane", "lambda", "mu", "kappa", "alpha", "beta", "gamma"});
        r.micropolar.reference = parse_micropolar_moduli(ref);
        r.micropolar.reference_plane = parse_plane_condition(ref);
      } else {
        ref.allow({"young", "poisson"});
        r.reference_young = young_modulus(ref);
        r.reference_poisson = poisson_ratio(ref);
      }
    }
    // The mesh dimension is known without reading a file: refuse bad moduli now.
    if (micropolar && r.mesh.type != "gmsh") {
      const MicropolarDimension d =
          r.mesh.type == "box" ? MicropolarDimension::Spatial : MicropolarDimension::Plane;
      micropolar_metric_options(r.micropolar, d, "[metric]");
      if (r.has_reference) validate_micropolar_moduli(r.micropolar.reference, d, "[reference]");
    }
  } catch (const Error& e) {
    throw Error(cat("recipe '", path, "': ", e.what()));
  }
  return r;
}

fem::Mesh build_recipe_mesh(const DdRecipe& r) {
  const MeshRecipe& m = r.mesh;
  fem::Mesh mesh;
  if (m.type == "rectangle") {
    mesh = fem::rectangle_mesh(m.size[0], m.size[1], m.cells[0], m.cells[1], m.elements == "triangle");
  } else if (m.type == "box") {
    mesh = fem::box_mesh(m.size[0], m.size[1], m.size[2], m.cells[0], m.cells[1], m.cells[2],
                         m.elements == "tet");
  } else if (m.type == "plate_with_hole") {
    fem::PlateWithHoleSpec s;
    s.half_width = m.half_width;
    s.radius = m.radius;
    s.n_arc = m.n_arc;
    s.n_radial = m.n_radial;
    s.grading = m.grading;
    s.triangles = m.elements == "triangle";
    mesh = fem::plate_with_hole_mesh(s);
  } else {
    try {
      mesh = fem::read_gmsh(m.file);
    } catch (const IoError& e) {
      throw IoError(cat("recipe '", r.path, "' [mesh]: key 'file': ", e.what()));
    } catch (const Error& e) {
      throw Error(cat("recipe '", r.path, "' [mesh]: key 'file': ", e.what()));
    }
  }
  mesh.validate("recipe '" + r.path + "' [mesh]");
  for (const auto& n : r.neumann)
    for (int c = mesh.dim; c < 3; ++c)
      require(n.traction[static_cast<size_t>(c)] == 0, "recipe '", r.path, "': traction on '", n.boundary,
              "' has a z component in a 2D mesh");
  for (const auto& n : r.micropolar.couples)
    require(mesh.dim == 3 || (n.traction[0] == 0 && n.traction[1] == 0), "recipe '", r.path, "': couple on '",
            n.boundary, "' has x or y components in a 2D mesh (give the plane moment m3 as one number)");
  return mesh;
}

void check_dd_recipe_files(const DdRecipe& r) {
  const fem::Mesh mesh = build_recipe_mesh(r);
  const std::string where = cat("recipe '", r.path, "' [data] key 'file': ");
  try {
    const io::MaterialDataSetHeader h = io::read_material_dataset_header(r.data_file);
    require(h.total_rows() > 0, "'", r.data_file, "' holds no data points");
  } catch (const IoError& e) {
    throw IoError(where + e.what());
  } catch (const Error& e) {
    throw Error(where + e.what());
  }
  if (!r.index_file.empty())
    require(std::ifstream(r.index_file).good(), "recipe '", r.path,
            "' [search] key 'index_file': cannot open '", r.index_file, "'");
  (void)mesh;
}

MicropolarMetricOptions build_recipe_micropolar_metric(const DdRecipe& r, int mesh_dim) {
  return micropolar_metric_options(r.micropolar, micropolar_dimension(mesh_dim),
                                   "recipe '" + r.path + "' [metric]");
}

Metric build_recipe_metric(const DdRecipe& r) {
  require(!r.is_micropolar(), "recipe '", r.path, "': [metric] is a micropolar metric (continuum = ",
          "\"micropolar\"); this command needs a Cauchy recipe");
  const std::string where = "recipe '" + r.path + "' [metric]";
  if (r.metric.type == "isotropic" || r.metric.type == "parameter_free") {
    try {
      return Metric::isotropic(r.metric.young, r.metric.poisson);
    } catch (const Error& e) {
      throw Error(where + ": " + e.what());
    }
  }
  return Metric::from_matrix(r.metric.matrix, where);
}

}  // namespace dd
}  // namespace grainlab
