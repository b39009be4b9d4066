#include "host/dem/DemSnapshot.hpp"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "host/common/Error.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/io/Hdf5.hpp"
#include "host/morphology/VecMath.hpp"

namespace grainlab {
namespace dem {

namespace {

/// Rotation matrix (row-major) of a unit quaternion (w, x, y, z), body -> world.
std::array<double, 9> rotation_of(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {w * w + x * x - y * y - z * z, 2 * (x * y - w * z),           2 * (x * z + w * y),
          2 * (x * y + w * z),           w * w - x * x + y * y - z * z, 2 * (y * z - w * x),
          2 * (x * z - w * y),           2 * (y * z + w * x),           w * w - x * x - y * y + z * z};
}

std::vector<double> flat(const std::vector<Vec3d>& v) {
  std::vector<double> out(3 * v.size());
  for (size_t i = 0; i < v.size(); ++i)
    for (int d = 0; d < 3; ++d) out[3 * i + d] = v[i][d];
  return out;
}

void write_vec3(const io::h5::Location& g, const std::string& name, const std::vector<Vec3d>& v) {
  g.write(name, flat(v), {v.size(), 3});
}

std::vector<int32_t> to_i32(const std::vector<int>& v) { return std::vector<int32_t>(v.begin(), v.end()); }

/// 0, 1, ..., n-1: the Polyvertex connectivity of a point set.
void write_vertex(const io::h5::Location& g, size_t n) {
  std::vector<int32_t> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = static_cast<int32_t>(i);
  g.write("vertex", v);
}

void check_grains(const DemHostGrains& g, const std::vector<morphology::LevelSetGrain>& morph, const std::string& file) {
  const size_t n = g.position.size();
  const bool sizes = g.velocity.size() == n && g.angular_velocity.size() == n && g.force.size() == n &&
                     g.torque.size() == n && g.orientation.size() == n && g.morphology.size() == n &&
                     g.material.size() == n && g.specimen.size() == n && g.flags.size() == n;
  require(sizes, "DEM snapshot '", file, "': the grain arrays have different lengths (", n, " positions)");
  for (size_t i = 0; i < n; ++i)
    require(g.morphology[i] >= 0 && g.morphology[i] < static_cast<int>(morph.size()), "DEM snapshot '", file,
            "': grain ", i, " has morphology ", g.morphology[i], " but the library has ", morph.size());
}

void check_contacts(const DemHostContacts& c, const std::string& file) {
  const size_t n = c.first.size();
  const bool sizes = c.second.size() == n && c.node_count.size() == n && c.force.size() == n &&
                     c.point.size() == n && c.normal.size() == n && c.elastic_energy.size() == n;
  require(sizes, "DEM snapshot '", file, "': the contact arrays have different lengths (", n,
          " first grains)");
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '&')
      o += "&amp;";
    else if (ch == '<')
      o += "&lt;";
    else if (ch == '>')
      o += "&gt;";
    else if (ch == '"')
      o += "&quot;";
    else
      o += ch;
  }
  return o;
}

/// Writes the XDMF elements of one snapshot; `h5` is the HDF5 file name as seen from
/// the XDMF file.
class XdmfWriter {
 public:
  XdmfWriter(std::ostringstream& os, std::string h5) : os_(os), h5_(xml_escape(h5)) {}

  void begin_grid(const std::string& name, double time) {
    os_ << "      <Grid Name=\"" << name << "\" GridType=\"Uniform\">\n"
        << "        <Time Value=\"" << time << "\"/>\n";
  }
  void end_grid() { os_ << "      </Grid>\n"; }
  /// Explicit connectivity (the Xdmf3 reader makes no cells from an implicit Polyvertex).
  void polyvertex(size_t n, const std::string& group, const std::string& position) {
    os_ << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
        << "\" NodesPerElement=\"1\">\n";
    item("          ", group + "/vertex", "Int", 4, {n});
    os_ << "        </Topology>\n        <Geometry GeometryType=\"XYZ\">\n";
    item("          ", group + "/" + position, "Float", 8, {n, 3});
    os_ << "        </Geometry>\n";
  }
  void attribute(const std::string& name, const std::string& center, const std::string& path,
                 const std::string& type, int precision, size_t n, size_t components) {
    const char* kind = components == 1 ? "Scalar" : components == 3 ? "Vector" : "Matrix";
    os_ << "        <Attribute Name=\"" << name << "\" AttributeType=\"" << kind << "\" Center=\"" << center
        << "\">\n";
    std::vector<size_t> dims{n};
    if (components > 1) dims.push_back(components);
    item("          ", path, type, precision, dims);
    os_ << "        </Attribute>\n";
  }
  void item(const std::string& indent, const std::string& path, const std::string& type, int precision,
            const std::vector<size_t>& dims) {
    os_ << indent << "<DataItem Format=\"HDF\" NumberType=\"" << type << "\" Precision=\"" << precision
        << "\" Dimensions=\"";
    for (size_t i = 0; i < dims.size(); ++i) os_ << (i ? " " : "") << dims[i];
    os_ << "\">" << h5_ << ":" << path << "</DataItem>\n";
  }

 private:
  std::ostringstream& os_;
  std::string h5_;
};

void write_hdf5(const std::string& path, const DemSnapshotData& d, const std::vector<morphology::LevelSetGrain>& morph,
                const DemSnapshotOptions& opt, size_t surface_nodes) {
  const DemHostGrains& g = d.grains;
  const size_t n = g.position.size();
  io::AtomicFile file(path);
  {
    io::h5::Location root = io::h5::create_file(file.temp_path());
    io::h5::write_schema(root, kDemSnapshotFormat, kDemSnapshotSchemaVersion);
    root.write_attr("time", d.time);
    root.write_attr("step", d.step);
    root.write_attr("dt", d.dt);
    root.write_attr("grain_count", static_cast<int64_t>(n));
    root.write_attr("contact_count", static_cast<int64_t>(opt.contacts ? d.contacts.first.size() : 0));
    root.write_attr("surface_node_count", static_cast<int64_t>(surface_nodes));
    root.write_attr("wall_count", static_cast<int64_t>(d.wall_point.size()));
    root.write_attr("has_surface", static_cast<int64_t>(opt.surface_nodes));
    root.write_attr("has_contacts", static_cast<int64_t>(opt.contacts));

    const io::h5::Location gr = root.create_group("grains");
    write_vec3(gr, "position", g.position);
    std::vector<double> q(4 * n);
    for (size_t i = 0; i < n; ++i)
      for (int k = 0; k < 4; ++k) q[4 * i + k] = g.orientation[i][k];
    gr.write("orientation", q, {n, 4});
    write_vec3(gr, "velocity", g.velocity);
    write_vec3(gr, "angular_velocity", g.angular_velocity);
    write_vec3(gr, "force", g.force);
    write_vec3(gr, "torque", g.torque);
    gr.write("morphology", to_i32(g.morphology));
    gr.write("material", to_i32(g.material));
    gr.write("specimen", to_i32(g.specimen));
    gr.write("flags", g.flags);
    std::vector<int32_t> id(n);
    std::vector<double> speed(n), radius(n);
    for (size_t i = 0; i < n; ++i) {
      id[i] = static_cast<int32_t>(i);
      speed[i] = morphology::vec::norm(g.velocity[i]);
      radius[i] = morph[g.morphology[i]].bounding_radius;
    }
    gr.write("id", id);
    write_vertex(gr, n);
    gr.write("speed", speed);
    gr.write("radius", radius);

    if (opt.surface_nodes) {
      std::vector<int> grain_of, spec_of;
      const auto x = dem_surface_nodes_world(g, morph, &grain_of, &spec_of);
      const io::h5::Location s = root.create_group("surface");
      write_vec3(s, "position", x);
      s.write("grain", to_i32(grain_of));
      s.write("specimen", to_i32(spec_of));
      write_vertex(s, x.size());
    }

    if (opt.contacts) {
      const DemHostContacts& c = d.contacts;
      const size_t nc = c.first.size();
      const DemContactNetwork net = dem_contact_network(g, c);
      const io::h5::Location cg = root.create_group("contacts");
      cg.write("first", to_i32(c.first));
      cg.write("second", to_i32(c.second));
      std::vector<int32_t> pair(2 * nc);
      for (size_t k = 0; k < nc; ++k) {
        pair[2 * k] = c.first[k];
        pair[2 * k + 1] = c.second[k];
      }
      cg.write("pair", pair, {nc, 2});
      write_vec3(cg, "point", c.point);
      write_vec3(cg, "normal", c.normal);
      write_vec3(cg, "force", c.force);
      cg.write("normal_force", net.normal_force);
      write_vec3(cg, "tangential_force", net.tangential_force);
      write_vec3(cg, "branch", net.branch);
      write_vec3(cg, "branch_first", net.branch_first);
      write_vec3(cg, "branch_second", net.branch_second);
      cg.write("node_count", to_i32(c.node_count));
      cg.write("elastic_energy", c.elastic_energy);
      write_vertex(cg, nc);
    }

    const io::h5::Location w = root.create_group("walls");
    write_vec3(w, "point", d.wall_point);
    write_vec3(w, "normal", d.wall_normal);
    w.write("specimen", to_i32(d.wall_specimen));
    if (!d.wall_force.empty()) write_vec3(w, "force", d.wall_force);
    write_vertex(w, d.wall_point.size());
    root.close();  // checked: a failed write throws before the rename
  }
  file.commit();
}

std::string snapshot_xdmf(const std::string& h5_name, const DemSnapshotData& d, const DemSnapshotOptions& opt,
                          size_t surface_nodes) {
  std::ostringstream os;
  os << std::setprecision(17);
  const size_t n = d.grains.position.size(), nc = opt.contacts ? d.contacts.first.size() : 0;
  const size_t nw = d.wall_point.size();
  os << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
     << "<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"3.0\">\n"
     << "  <Domain>\n"
     << "    <Grid Name=\"dem_snapshot\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
     << "      <Time Value=\"" << d.time << "\"/>\n"
     << "      <Information Name=\"step\" Value=\"" << d.step << "\"/>\n";
  XdmfWriter x(os, h5_name);
  if (n > 0) {
    x.begin_grid("grains", d.time);
    x.polyvertex(n, "/grains", "position");
    x.attribute("id", "Node", "/grains/id", "Int", 4, n, 1);
    x.attribute("velocity", "Node", "/grains/velocity", "Float", 8, n, 3);
    x.attribute("speed", "Node", "/grains/speed", "Float", 8, n, 1);
    x.attribute("angular_velocity", "Node", "/grains/angular_velocity", "Float", 8, n, 3);
    x.attribute("orientation", "Node", "/grains/orientation", "Float", 8, n, 4);
    x.attribute("force", "Node", "/grains/force", "Float", 8, n, 3);
    x.attribute("torque", "Node", "/grains/torque", "Float", 8, n, 3);
    x.attribute("radius", "Node", "/grains/radius", "Float", 8, n, 1);
    x.attribute("morphology", "Node", "/grains/morphology", "Int", 4, n, 1);
    x.attribute("material", "Node", "/grains/material", "Int", 4, n, 1);
    x.attribute("specimen", "Node", "/grains/specimen", "Int", 4, n, 1);
    x.attribute("flags", "Node", "/grains/flags", "UInt", 4, n, 1);
    x.end_grid();
  }
  if (opt.surface_nodes && surface_nodes > 0) {
    x.begin_grid("surface_nodes", d.time);
    x.polyvertex(surface_nodes, "/surface", "position");
    x.attribute("grain", "Node", "/surface/grain", "Int", 4, surface_nodes, 1);
    x.attribute("specimen", "Node", "/surface/specimen", "Int", 4, surface_nodes, 1);
    x.end_grid();
  }
  if (nc > 0) {
    // Segments between the centroids: the nodes are the grain positions.
    x.begin_grid("contacts", d.time);
    os << "        <Topology TopologyType=\"Polyline\" NumberOfElements=\"" << nc
       << "\" NodesPerElement=\"2\">\n";
    x.item("          ", "/contacts/pair", "Int", 4, {nc, 2});
    os << "        </Topology>\n        <Geometry GeometryType=\"XYZ\">\n";
    x.item("          ", "/grains/position", "Float", 8, {n, 3});
    os << "        </Geometry>\n";
    x.attribute("normal_force", "Cell", "/contacts/normal_force", "Float", 8, nc, 1);
    x.attribute("force", "Cell", "/contacts/force", "Float", 8, nc, 3);
    x.attribute("tangential_force", "Cell", "/contacts/tangential_force", "Float", 8, nc, 3);
    x.attribute("normal", "Cell", "/contacts/normal", "Float", 8, nc, 3);
    x.attribute("branch", "Cell", "/contacts/branch", "Float", 8, nc, 3);
    x.attribute("node_count", "Cell", "/contacts/node_count", "Int", 4, nc, 1);
    x.attribute("elastic_energy", "Cell", "/contacts/elastic_energy", "Float", 8, nc, 1);
    x.end_grid();
    x.begin_grid("contact_points", d.time);
    x.polyvertex(nc, "/contacts", "point");
    x.attribute("normal_force", "Node", "/contacts/normal_force", "Float", 8, nc, 1);
    x.attribute("force", "Node", "/contacts/force", "Float", 8, nc, 3);
    x.attribute("normal", "Node", "/contacts/normal", "Float", 8, nc, 3);
    x.end_grid();
  }
  if (nw > 0) {
    x.begin_grid("walls", d.time);
    x.polyvertex(nw, "/walls", "point");
    x.attribute("normal", "Node", "/walls/normal", "Float", 8, nw, 3);
    x.attribute("specimen", "Node", "/walls/specimen", "Int", 4, nw, 1);
    if (!d.wall_force.empty()) x.attribute("force", "Node", "/walls/force", "Float", 8, nw, 3);
    x.end_grid();
  }
  os << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return os.str();
}

}  // namespace

DemSnapshotData dem_snapshot_of_specimen(const DemSnapshotData& all, int specimen) {
  DemSnapshotData d;
  d.time = all.time;
  d.step = all.step;
  d.dt = all.dt;
  // Appends from[k] to `to` (arrays a copy may leave empty stay empty).
  const auto take = [](auto& to, const auto& from, size_t k) {
    if (k < from.size()) to.push_back(from[k]);
  };
  const DemHostGrains& g = all.grains;
  std::vector<int> index(g.specimen.size(), -1);
  for (size_t k = 0; k < g.specimen.size(); ++k) {
    if (g.specimen[k] != specimen) continue;
    index[k] = static_cast<int>(d.grains.specimen.size());
    take(d.grains.position, g.position, k);
    take(d.grains.velocity, g.velocity, k);
    take(d.grains.angular_velocity, g.angular_velocity, k);
    take(d.grains.force, g.force, k);
    take(d.grains.torque, g.torque, k);
    take(d.grains.orientation, g.orientation, k);
    take(d.grains.morphology, g.morphology, k);
    take(d.grains.material, g.material, k);
    take(d.grains.specimen, g.specimen, k);
    take(d.grains.flags, g.flags, k);
  }
  require(!d.grains.specimen.empty(), "dem_snapshot_of_specimen: specimen ", specimen, " has no grain");
  const DemHostContacts& c = all.contacts;
  for (size_t k = 0; k < c.first.size(); ++k) {
    const int a = index[size_t(c.first[k])], b = index[size_t(c.second[k])];
    if (a < 0 || b < 0) continue;
    d.contacts.first.push_back(a);
    d.contacts.second.push_back(b);
    take(d.contacts.node_count, c.node_count, k);
    take(d.contacts.force, c.force, k);
    take(d.contacts.point, c.point, k);
    take(d.contacts.normal, c.normal, k);
    take(d.contacts.elastic_energy, c.elastic_energy, k);
    take(d.contacts.shift, c.shift, k);
  }
  for (size_t w = 0; w < all.wall_specimen.size(); ++w) {
    if (all.wall_specimen[w] != specimen) continue;
    d.wall_point.push_back(all.wall_point[w]);
    d.wall_normal.push_back(all.wall_normal[w]);
    d.wall_specimen.push_back(specimen);
    if (w < all.wall_force.size()) d.wall_force.push_back(all.wall_force[w]);
  }
  return d;
}

DemContactNetwork dem_contact_network(const DemHostGrains& grains, const DemHostContacts& c) {
  const size_t nc = c.first.size();
  const int n = static_cast<int>(grains.position.size());
  DemContactNetwork net;
  net.normal_force.resize(nc);
  net.tangential_force.resize(nc);
  net.branch.resize(nc);
  net.branch_first.resize(nc);
  net.branch_second.resize(nc);
  for (size_t k = 0; k < nc; ++k) {
    const int a = c.first[k], b = c.second[k];
    require(a >= 0 && a < n && b >= 0 && b < n, "contact network: contact ", k, " joins grains ", a, " and ",
            b, " but there are ", n, " grains");
    const double fn = morphology::vec::dot(c.force[k], c.normal[k]);
    net.normal_force[k] = fn;
    net.tangential_force[k] = morphology::vec::axpy(c.force[k], -fn, c.normal[k]);
    net.branch[k] = morphology::vec::sub(grains.position[b], grains.position[a]);
    net.branch_first[k] = morphology::vec::sub(c.point[k], grains.position[a]);
    net.branch_second[k] = morphology::vec::sub(c.point[k], grains.position[b]);
  }
  return net;
}

std::vector<Vec3d> dem_surface_nodes_world(const DemHostGrains& grains,
                                           const std::vector<morphology::LevelSetGrain>& morph,
                                           std::vector<int>* grain_of_node,
                                           std::vector<int>* specimen_of_node) {
  const size_t n = grains.position.size();
  size_t total = 0;
  for (size_t i = 0; i < n; ++i) {
    require(grains.morphology[i] >= 0 && grains.morphology[i] < static_cast<int>(morph.size()),
            "surface nodes: grain ", i, " has morphology ", grains.morphology[i], " but the library has ",
            morph.size());
    total += morph[grains.morphology[i]].nodes.size();
  }
  std::vector<Vec3d> x;
  x.reserve(total);
  if (grain_of_node) grain_of_node->clear(), grain_of_node->reserve(total);
  if (specimen_of_node) specimen_of_node->clear(), specimen_of_node->reserve(total);
  for (size_t i = 0; i < n; ++i) {
    const auto R = rotation_of(grains.orientation[i]);
    for (const Vec3d& p : morph[grains.morphology[i]].nodes) {
      x.push_back(morphology::vec::add(grains.position[i], morphology::vec::mul(R, p)));
      if (grain_of_node) grain_of_node->push_back(static_cast<int>(i));
      if (specimen_of_node) specimen_of_node->push_back(grains.specimen[i]);
    }
  }
  return x;
}

void write_dem_snapshot(const std::string& base, const DemSnapshotData& data,
                        const std::vector<morphology::LevelSetGrain>& morphologies, const DemSnapshotOptions& options) {
  const std::string h5_path = base + ".h5", xdmf_path = base + ".xdmf";
  check_grains(data.grains, morphologies, h5_path);
  if (options.contacts) check_contacts(data.contacts, h5_path);
  const size_t nw = data.wall_point.size();
  require(data.wall_normal.size() == nw && data.wall_specimen.size() == nw &&
              (data.wall_force.empty() || data.wall_force.size() == nw),
          "DEM snapshot '", h5_path, "': the wall arrays have different lengths (", nw, " points)");
  size_t surface_nodes = 0;
  if (options.surface_nodes)
    for (int m : data.grains.morphology) surface_nodes += morphologies[m].nodes.size();
  write_hdf5(h5_path, data, morphologies, options, surface_nodes);
  const std::string h5_name = std::filesystem::path(h5_path).filename().string();
  io::write_text_file_atomic(xdmf_path, snapshot_xdmf(h5_name, data, options, surface_nodes));
}

void write_dem_series_index(const std::string& xdmf_path,
                            const std::vector<std::pair<double, std::string>>& time_and_snapshot_xdmf) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::absolute(fs::path(xdmf_path)).parent_path().lexically_normal();
  std::ostringstream os;
  os << std::setprecision(17);
  os << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
     << "<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"3.0\">\n"
     << "  <Domain>\n"
     << "    <Grid Name=\"dem_series\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  double last = -INFINITY;
  for (size_t k = 0; k < time_and_snapshot_xdmf.size(); ++k) {
    const auto& [t, snap] = time_and_snapshot_xdmf[k];
    require(std::isfinite(t) && t >= last, "DEM series index '", xdmf_path, "': entry ", k, " ('", snap,
            "') has time ", t, " after time ", last, " (times must be finite and not decrease)");
    last = t;
    require(fs::exists(snap), "DEM series index '", xdmf_path, "': snapshot '", snap, "' does not exist");
    const fs::path p = fs::absolute(fs::path(snap)).lexically_normal();
    require(p.parent_path() == dir, "DEM series index '", xdmf_path, "': snapshot '", snap,
            "' is not in the index's directory ", dir.string(),
            " (its HDF5 paths are relative to the snapshot, so the index must sit next to it)");
    os << "      <xi:include href=\"" << xml_escape(p.filename().string())
       << "\" xpointer=\"xpointer(//Xdmf/Domain/Grid)\"/>\n";
  }
  os << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  io::write_text_file_atomic(xdmf_path, os.str());
}

}  // namespace dem
}  // namespace grainlab
