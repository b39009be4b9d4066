#include "host/morphology/MorphologyLibrary.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "host/common/Error.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/io/Hdf5.hpp"

namespace grainlab {
namespace morphology {
namespace {

constexpr double kQuaternionNormTolerance = 1e-6;

bool finite3(const Vec3d& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

std::string morphology_name(const std::string& what, size_t m, const LevelSetGrain& g) {
  return cat(what, ": morphology ", m, " (kind '", g.kind, "')");
}

void validate_grain(const std::string& what, size_t m, const LevelSetGrain& g) {
  const std::string name = morphology_name(what, m, g);
  require(!g.kind.empty(), name, ": kind is empty");
  if (!g.parameters.empty()) {
    require(nlohmann::json::accept(g.parameters), name, ": parameters are not valid JSON: ", g.parameters);
  }
  for (int a = 0; a < 3; ++a)
    require(g.grid.dims[a] >= 2, name, ": grid dims[", a, "] is ", g.grid.dims[a],
            "; at least 2 points needed");
  require(std::isfinite(g.grid.spacing) && g.grid.spacing > 0, name, ": grid spacing is ", g.grid.spacing,
          "; must be positive");
  require(finite3(g.grid.origin), name, ": grid origin is not finite");
  require(int64_t(g.phi.size()) == g.grid.size(), name, ": phi has ", g.phi.size(), " values, grid dims ",
          g.grid.dims[0], "x", g.grid.dims[1], "x", g.grid.dims[2], " need ", g.grid.size());
  for (size_t i = 0; i < g.phi.size(); ++i)
    require(std::isfinite(g.phi[i]), name, ": phi[", i, "] is ", g.phi[i], " (NaN or infinite)");
  for (size_t i = 0; i < g.nodes.size(); ++i)
    require(finite3(g.nodes[i]), name, ": node ", i, " is not finite");
  require(std::isfinite(g.volume) && g.volume > 0, name, ": volume is ", g.volume, "; must be positive");
  for (int a = 0; a < 3; ++a)
    require(std::isfinite(g.principal_inertia[a]) && g.principal_inertia[a] >= 0, name,
            ": principal_inertia[", a, "] is ", g.principal_inertia[a], "; must be non-negative");
  require(std::isfinite(g.bounding_radius) && g.bounding_radius > 0, name, ": bounding_radius is ",
          g.bounding_radius, "; must be positive");
  const ShapeDescriptors& d = g.descriptors;
  const double scalars[6] = {d.equivalent_diameter, d.surface_area, d.sphericity,
                             d.elongation,          d.flatness,     d.convexity};
  for (double s : scalars) require(std::isfinite(s), name, ": a shape descriptor is not finite");
  require(finite3(d.extents), name, ": descriptor extents are not finite");
}

void validate_specimen(const std::string& what, const SpecimenGrains& s, size_t morphologies) {
  const size_t n = s.positions.size();
  require(s.quaternions.size() == n, what, ": specimen has ", n, " positions but ", s.quaternions.size(),
          " quaternions");
  require(s.morphology_ids.size() == n, what, ": specimen has ", n, " positions but ",
          s.morphology_ids.size(), " morphology_ids");
  require(s.labels.empty() || s.labels.size() == n, what, ": specimen has ", n, " positions but ",
          s.labels.size(), " labels (must be 0 or equal)");
  for (size_t g = 0; g < n; ++g) {
    require(finite3(s.positions[g]), what, ": specimen grain ", g, ": position is not finite");
    const int32_t id = s.morphology_ids[g];
    require(id >= 0 && size_t(id) < morphologies, what, ": specimen grain ", g, ": morphology_ids = ", id,
            " is outside [0, ", morphologies, ")");
    const auto& q = s.quaternions[g];
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    require(std::isfinite(norm) && std::abs(norm - 1.0) <= kQuaternionNormTolerance, what,
            ": specimen grain ", g, ": quaternion (w,x,y,z) has norm ", norm, "; must be 1");
  }
}

// ------------------------------------------------------------------ writing helpers

std::vector<double> flatten3(const std::vector<Vec3d>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const Vec3d& x : v) out.insert(out.end(), x.begin(), x.end());
  return out;
}

// ------------------------------------------------------------------ reading helpers

std::vector<Vec3d> unflatten3(const std::vector<double>& v) {
  std::vector<Vec3d> out(v.size() / 3);
  for (size_t i = 0; i < out.size(); ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return out;
}

/// Offsets of n items into an array of \p total values: 0, non-decreasing, ending at total.
std::vector<int64_t> read_offsets(const io::h5::Location& loc, const std::string& name, int64_t n,
                                  int64_t total) {
  const std::vector<int64_t> off = io::h5::read_shaped<int64_t>(loc, name, {n + 1});
  require(off[0] == 0, "dataset ", loc.where(name), " must start at 0, starts at ", off[0]);
  for (int64_t m = 0; m < n; ++m)
    require(off[m + 1] >= off[m], "dataset ", loc.where(name), " decreases at morphology ", m, " (", off[m],
            " -> ", off[m + 1], ")");
  require(off[n] == total, "dataset ", loc.where(name), " ends at ", off[n],
          " but the concatenated array holds ", total, " entries");
  return off;
}

void read_morphologies(const io::h5::Location& root, MorphologyLibrary& lib) {
  const io::h5::Location g = root.open_group("morphologies");
  const std::vector<double> spacing = io::h5::read_shaped<double>(g, "grid_spacing", {-1});
  const int64_t n = int64_t(spacing.size());
  const int64_t count = root.read_attr_int("morphology_count");
  require(count == n, root.where(), "@morphology_count is ", count, " but ", g.where("grid_spacing"),
          " holds ", n, " morphologies");
  const std::vector<std::string> kinds = io::h5::read_strings(g, "kind", n);
  const std::vector<std::string> params = io::h5::read_strings(g, "parameters", n);
  const std::vector<double> origin = io::h5::read_shaped<double>(g, "grid_origin", {n, 3});
  const std::vector<int32_t> dims = io::h5::read_shaped<int32_t>(g, "grid_dims", {n, 3});
  const std::vector<float> phi = io::h5::read_shaped<float>(g, "phi", {-1});
  const std::vector<int64_t> grid_off = read_offsets(g, "grid_offsets", n, int64_t(phi.size()));
  const std::vector<double> nodes = io::h5::read_shaped<double>(g, "nodes", {-1, 3});
  const std::vector<int64_t> node_off = read_offsets(g, "node_offsets", n, int64_t(nodes.size() / 3));
  const std::vector<double> volume = io::h5::read_shaped<double>(g, "volume", {n});
  const std::vector<double> inertia = io::h5::read_shaped<double>(g, "principal_inertia", {n, 3});
  const std::vector<double> radius = io::h5::read_shaped<double>(g, "bounding_radius", {n});
  const io::h5::Location d = g.open_group("descriptors");
  const std::vector<double> d_eq = io::h5::read_shaped<double>(d, "equivalent_diameter", {n});
  const std::vector<double> area = io::h5::read_shaped<double>(d, "surface_area", {n});
  const std::vector<double> sph = io::h5::read_shaped<double>(d, "sphericity", {n});
  const std::vector<double> elong = io::h5::read_shaped<double>(d, "elongation", {n});
  const std::vector<double> flat = io::h5::read_shaped<double>(d, "flatness", {n});
  const std::vector<double> convex = io::h5::read_shaped<double>(d, "convexity", {n});
  const std::vector<double> extents = io::h5::read_shaped<double>(d, "extents", {n, 3});

  lib.grains.resize(static_cast<size_t>(n));
  for (int64_t m = 0; m < n; ++m) {
    LevelSetGrain& s = lib.grains[m];
    s.kind = kinds[m];
    s.parameters = params[m];
    s.grid.origin = {origin[3 * m], origin[3 * m + 1], origin[3 * m + 2]};
    s.grid.spacing = spacing[m];
    s.grid.dims = {dims[3 * m], dims[3 * m + 1], dims[3 * m + 2]};
    for (int a = 0; a < 3; ++a)
      require(s.grid.dims[a] >= 2, morphology_name(g.where("grid_dims"), size_t(m), s), ": dims[", a, "] is ",
              s.grid.dims[a], "; at least 2 points needed");
    require(grid_off[m + 1] - grid_off[m] == s.grid.size(),
            morphology_name(g.where("grid_offsets"), size_t(m), s), ": holds ", grid_off[m + 1] - grid_off[m],
            " phi values but grid_dims give ", s.grid.size());
    s.phi.assign(phi.begin() + grid_off[m], phi.begin() + grid_off[m + 1]);
    for (int64_t v = node_off[m]; v < node_off[m + 1]; ++v)
      s.nodes.push_back({nodes[3 * v], nodes[3 * v + 1], nodes[3 * v + 2]});
    s.volume = volume[m];
    s.principal_inertia = {inertia[3 * m], inertia[3 * m + 1], inertia[3 * m + 2]};
    s.bounding_radius = radius[m];
    s.descriptors.equivalent_diameter = d_eq[m];
    s.descriptors.surface_area = area[m];
    s.descriptors.sphericity = sph[m];
    s.descriptors.elongation = elong[m];
    s.descriptors.flatness = flat[m];
    s.descriptors.convexity = convex[m];
    s.descriptors.extents = {extents[3 * m], extents[3 * m + 1], extents[3 * m + 2]};
  }
}

SpecimenGrains read_specimen(const io::h5::Location& root) {
  const io::h5::Location s = root.open_group("specimen");
  SpecimenGrains out;
  out.positions = unflatten3(io::h5::read_shaped<double>(s, "positions", {-1, 3}));
  const int64_t n = int64_t(out.positions.size());
  const std::vector<double> q = io::h5::read_shaped<double>(s, "quaternions", {n, 4});
  out.quaternions.resize(static_cast<size_t>(n));
  for (int64_t g = 0; g < n; ++g) out.quaternions[g] = {q[4 * g], q[4 * g + 1], q[4 * g + 2], q[4 * g + 3]};
  out.morphology_ids = io::h5::read_shaped<int32_t>(s, "morphology_ids", {n});
  if (s.has("labels")) out.labels = io::h5::read_shaped<int64_t>(s, "labels", {n});
  return out;
}

}  // namespace

void validate_morphology_library(const MorphologyLibrary& library, const std::string& what) {
  for (size_t m = 0; m < library.grains.size(); ++m) validate_grain(what, m, library.grains[m]);
  if (library.specimen) validate_specimen(what, *library.specimen, library.grains.size());
}

void write_morphology_library(const std::string& path, const MorphologyLibrary& library) {
  validate_morphology_library(library, "morphology library for '" + path + "'");
  io::AtomicFile file(path);
  {
    io::h5::Location root = io::h5::create_file(file.temp_path());
    write_morphology_library(root, library);
    root.close();  // checked: a failed write throws before the rename
  }
  file.commit();
}

void write_morphology_library(const io::h5::Location& root, const MorphologyLibrary& library) {
  validate_morphology_library(library, "morphology library for '" + root.where() + "'");
  const size_t n = library.grains.size();
  std::vector<std::string> kinds, params;
  std::vector<double> origin, spacing, volume, inertia, radius, d_eq, area, sph, elong, flat, convex, extents;
  std::vector<int32_t> dims;
  std::vector<int64_t> grid_off = {0}, node_off = {0};
  std::vector<float> phi;
  std::vector<Vec3d> nodes;
  for (const LevelSetGrain& g : library.grains) {
    kinds.push_back(g.kind);
    params.push_back(g.parameters);
    origin.insert(origin.end(), g.grid.origin.begin(), g.grid.origin.end());
    spacing.push_back(g.grid.spacing);
    dims.insert(dims.end(), g.grid.dims.begin(), g.grid.dims.end());
    phi.insert(phi.end(), g.phi.begin(), g.phi.end());
    grid_off.push_back(int64_t(phi.size()));
    nodes.insert(nodes.end(), g.nodes.begin(), g.nodes.end());
    node_off.push_back(int64_t(nodes.size()));
    volume.push_back(g.volume);
    inertia.insert(inertia.end(), g.principal_inertia.begin(), g.principal_inertia.end());
    radius.push_back(g.bounding_radius);
    const ShapeDescriptors& d = g.descriptors;
    d_eq.push_back(d.equivalent_diameter);
    area.push_back(d.surface_area);
    sph.push_back(d.sphericity);
    elong.push_back(d.elongation);
    flat.push_back(d.flatness);
    convex.push_back(d.convexity);
    extents.insert(extents.end(), d.extents.begin(), d.extents.end());
  }
  const hsize_t hn = hsize_t(n);
  {
    io::h5::write_schema(root, kMorphologyFormat, kMorphologySchemaVersion);
    root.write_attr("provenance", library.provenance);
    root.write_attr("morphology_count", int64_t(n));
    const io::h5::Location g = root.create_group("morphologies");
    io::h5::write_strings(g, "kind", kinds);
    io::h5::write_strings(g, "parameters", params);
    g.write("grid_origin", origin, {hn, 3});
    g.write("grid_spacing", spacing);
    g.write("grid_dims", dims, {hn, 3});
    g.write("grid_offsets", grid_off);
    g.write("phi", phi);
    g.write("node_offsets", node_off);
    g.write("nodes", flatten3(nodes), {hsize_t(nodes.size()), 3});
    g.write("volume", volume);
    g.write("principal_inertia", inertia, {hn, 3});
    g.write("bounding_radius", radius);
    const io::h5::Location d = g.create_group("descriptors");
    d.write("equivalent_diameter", d_eq);
    d.write("surface_area", area);
    d.write("sphericity", sph);
    d.write("elongation", elong);
    d.write("flatness", flat);
    d.write("convexity", convex);
    d.write("extents", extents, {hn, 3});
    if (library.specimen) {
      const SpecimenGrains& s = *library.specimen;
      const io::h5::Location sg = root.create_group("specimen");
      sg.write("positions", flatten3(s.positions), {hsize_t(s.size()), 3});
      std::vector<double> q;
      for (const auto& x : s.quaternions) q.insert(q.end(), x.begin(), x.end());
      sg.write("quaternions", q, {hsize_t(s.size()), 4});
      sg.write("morphology_ids", s.morphology_ids);
      if (!s.labels.empty()) sg.write("labels", s.labels);
    }
  }
}

MorphologyLibrary read_morphology_library(const std::string& path) {
  const io::h5::Location root = io::h5::open_file(path);
  return read_morphology_library(root);
}

MorphologyLibrary read_morphology_library(const io::h5::Location& root) {
  io::h5::check_schema(root, kMorphologyFormat, kMorphologySchemaVersion);
  MorphologyLibrary lib;
  lib.provenance = root.read_attr_string("provenance");
  read_morphologies(root, lib);
  if (root.has("specimen")) lib.specimen = read_specimen(root);
  validate_morphology_library(lib, "morphology library '" + root.where() + "'");
  return lib;
}

}  // namespace morphology
}  // namespace grainlab
