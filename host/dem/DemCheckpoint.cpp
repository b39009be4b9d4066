/// \file DemCheckpoint.cpp
/// \brief DEM checkpoint writer and reader (layout: docs/formats/dem-checkpoint.md).
#include "host/dem/DemCheckpoint.hpp"

#include <cmath>
#include <cstdio>
#include <map>

#include "host/common/Error.hpp"
#include "host/dem/DemSetup.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/io/Hdf5.hpp"
#include "host/morphology/MorphologyLibrary.hpp"

namespace grainlab {
namespace dem {
namespace {

// ------------------------------------------------------------------ shapes

/// Write `data` as rows x cols (a 1-D dataset when cols == 1).
template <class T>
void write_rows(const io::h5::Location& loc, const std::string& name, const std::vector<T>& data, size_t cols) {
  if (cols == 1)
    loc.write(name, data);
  else
    loc.write(name, data, {hsize_t(data.size() / cols), hsize_t(cols)});
}

/// Read a dataset written by write_rows and require its shape: rows (-1: any) x cols.
template <class T>
std::vector<T> read_rows(const io::h5::Location& loc, const std::string& name, int64_t rows, size_t cols) {
  if (!loc.has(name)) throw Error("missing dataset " + loc.where(name));
  return io::h5::read_shaped<T>(
      loc, name, cols == 1 ? std::vector<int64_t>{rows} : std::vector<int64_t>{rows, int64_t(cols)});
}

/// A group path "a/b" opened (read) or created (write) below root, cached.
class Groups {
 public:
  Groups(const io::h5::Location& root, bool create) : root_(root), create_(create) {}
  const io::h5::Location& get(const std::string& path) {
    auto it = cache_.find(path);
    if (it != cache_.end()) return it->second;
    const size_t slash = path.rfind('/');
    const io::h5::Location& parent = slash == std::string::npos ? root_ : get(path.substr(0, slash));
    const std::string leaf = slash == std::string::npos ? path : path.substr(slash + 1);
    io::h5::Location g = create_ && !parent.has(leaf) ? parent.create_group(leaf) : parent.open_group(leaf);
    return cache_.emplace(path, std::move(g)).first->second;
  }

 private:
  const io::h5::Location& root_;
  bool create_;
  std::map<std::string, io::h5::Location> cache_;
};

std::vector<double> flat3(const std::vector<Vec3d>& v) {
  std::vector<double> o;
  for (const Vec3d& x : v) o.insert(o.end(), x.begin(), x.end());
  return o;
}

// ------------------------------------------------------------------ setup

void write_setup(const io::h5::Location& root, const DemSetup& s) {
  const io::h5::Location g = root.create_group("setup");
  {
    const io::h5::Location m = g.create_group("materials");
    std::vector<std::string> names;
    std::vector<double> rho, kn, kt, mu, e;
    std::vector<uint8_t> fr;
    for (const DemMaterial& x : s.materials) {
      names.push_back(x.name);
      rho.push_back(x.density);
      kn.push_back(x.kn);
      kt.push_back(x.kt);
      mu.push_back(x.mu);
      e.push_back(x.restitution);
      fr.push_back(x.friction ? 1 : 0);
    }
    io::h5::write_strings(m, "name", names);
    m.write("density", rho);
    m.write("kn", kn);
    m.write("kt", kt);
    m.write("mu", mu);
    m.write("restitution", e);
    m.write("friction", fr);
  }
  {
    const io::h5::Location p = g.create_group("pair_laws");
    std::vector<int32_t> a, b;
    std::vector<double> kn, kt, mu, e;
    for (const DemPairLaw& x : s.pair_laws) {
      a.push_back(x.material_a);
      b.push_back(x.material_b);
      kn.push_back(x.kn);
      kt.push_back(x.kt);
      mu.push_back(x.mu);
      e.push_back(x.restitution);
    }
    p.write("material_a", a);
    p.write("material_b", b);
    p.write("kn", kn);
    p.write("kt", kt);
    p.write("mu", mu);
    p.write("restitution", e);
  }
  {
    const io::h5::Location gr = g.create_group("grains");
    std::vector<Vec3d> x, v, w;
    std::vector<double> q;
    std::vector<int32_t> mo, ma, sp;
    std::vector<uint32_t> fl;
    for (const DemGrain& d : s.grains) {
      x.push_back(d.position);
      v.push_back(d.velocity);
      w.push_back(d.angular_velocity);
      q.insert(q.end(), d.orientation.begin(), d.orientation.end());
      mo.push_back(d.morphology);
      ma.push_back(d.material);
      sp.push_back(d.specimen);
      fl.push_back(d.flags);
    }
    write_rows(gr, "position", flat3(x), 3);
    write_rows(gr, "orientation", q, 4);
    write_rows(gr, "velocity", flat3(v), 3);
    write_rows(gr, "angular_velocity", flat3(w), 3);
    gr.write("morphology", mo);
    gr.write("material", ma);
    gr.write("specimen", sp);
    gr.write("flags", fl);
  }
  {
    const io::h5::Location wl = g.create_group("walls");
    std::vector<Vec3d> p, n, v;
    std::vector<int32_t> sp, ma;
    for (const DemWall& d : s.walls) {
      p.push_back(d.point);
      n.push_back(d.normal);
      v.push_back(d.velocity);
      sp.push_back(d.specimen);
      ma.push_back(d.material);
    }
    write_rows(wl, "point", flat3(p), 3);
    write_rows(wl, "normal", flat3(n), 3);
    write_rows(wl, "velocity", flat3(v), 3);
    wl.write("specimen", sp);
    wl.write("material", ma);
  }
  {
    const io::h5::Location sp = g.create_group("specimens");
    std::vector<Vec3d> gr, org;
    std::vector<double> damp, cell, grad;
    std::vector<uint8_t> per;
    for (const DemSpecimen& d : s.specimens) {
      gr.push_back(d.gravity);
      damp.push_back(d.global_damping);
      per.push_back(d.periodic ? 1 : 0);
      cell.insert(cell.end(), d.cell.begin(), d.cell.end());
      org.push_back(d.cell_origin);
      grad.insert(grad.end(), d.velocity_gradient.begin(), d.velocity_gradient.end());
    }
    write_rows(sp, "gravity", flat3(gr), 3);
    sp.write("global_damping", damp);
    sp.write("periodic", per);
    write_rows(sp, "cell", cell, 9);
    write_rows(sp, "cell_origin", flat3(org), 3);
    write_rows(sp, "velocity_gradient", grad, 9);
  }
  const io::h5::Location c = g.create_group("config");
  const DemConfig& k = s.config;
  c.write_attr("dt", k.dt);
  c.write_attr("dt_safety", k.dt_safety);
  c.write_attr("skin", k.skin);
  c.write_attr("symmetric_contacts", int64_t(k.symmetric_contacts ? 1 : 0));
  c.write_attr("interpolation", int64_t(k.interpolation));
  c.write_attr("history_slots", int64_t(k.history_slots));
  c.write_attr("profile", int64_t(k.profile ? 1 : 0));
  c.write_attr("check_interval", int64_t(k.check_interval));
  c.write_attr("wrap_interval", int64_t(k.wrap_interval));
  c.write_attr("max_step_fraction", k.max_step_fraction);
  c.write_attr("max_penetration_fraction", k.max_penetration_fraction);
}

/// Arrays added in schema version 2 (periodic cells): absent from version-1 files.
bool is_schema2_array(const std::string& group, const std::string& name) {
  return (group == "lists/pairs" && name == "image") ||
         (group == "state/specimens" && name.compare(0, 4, "cell") == 0);
}

/// Arrays added in schema version 3 (first moments of the pair forces): absent from
/// files of versions 1 and 2.
bool is_schema3_array(const std::string& name) { return name == "moment_first"; }

/// The first moments of the pair forces of a file without them (schema 1 and 2), from its
/// mean contact points: sym(f (x) (x_c - x_first)), exact for a one-node contact; the
/// next force evaluation writes exact ones.
void fill_moments(const DemEngineState& s, const std::vector<int32_t>& first, DemPairResultArrays& r) {
  const size_t n = r.node_count.size();
  r.moment_first.assign(6 * n, 0.0);
  for (size_t p = 0; p < n; ++p) {
    if (r.node_count[p] <= 0) continue;
    double f[3], a[3];
    for (int d = 0; d < 3; ++d) {
      f[d] = r.force[3 * p + d];
      a[d] = r.point[3 * p + d] - s.grains.position[3 * size_t(first[p]) + d];
    }
    double* m = r.moment_first.data() + 6 * p;
    m[0] = f[0] * a[0];
    m[1] = f[1] * a[1];
    m[2] = f[2] * a[2];
    m[3] = 0.5 * (f[1] * a[2] + f[2] * a[1]);
    m[4] = 0.5 * (f[0] * a[2] + f[2] * a[0]);
    m[5] = 0.5 * (f[0] * a[1] + f[1] * a[0]);
  }
}

Vec3d row3(const std::vector<double>& v, size_t k) { return {v[3 * k], v[3 * k + 1], v[3 * k + 2]}; }

int64_t attr_int(const io::h5::Location& loc, const char* name) {
  if (!loc.has_attr(name)) throw Error("missing attribute " + loc.where() + "@" + name);
  return loc.read_attr_int(name);
}
double attr_double(const io::h5::Location& loc, const char* name) {
  if (!loc.has_attr(name)) throw Error("missing attribute " + loc.where() + "@" + name);
  return loc.read_attr_double(name);
}

DemSetup read_setup(const io::h5::Location& root, int64_t version) {
  DemSetup s;
  const io::h5::Location g = root.open_group("setup");
  {
    const io::h5::Location m = g.open_group("materials");
    const auto rho = read_rows<double>(m, "density", -1, 1);
    const int64_t n = int64_t(rho.size());
    const auto names = io::h5::read_strings(m, "name", n);
    const auto kn = read_rows<double>(m, "kn", n, 1), kt = read_rows<double>(m, "kt", n, 1);
    const auto mu = read_rows<double>(m, "mu", n, 1), e = read_rows<double>(m, "restitution", n, 1);
    const auto fr = read_rows<uint8_t>(m, "friction", n, 1);
    s.materials.resize(size_t(n));
    for (size_t k = 0; k < size_t(n); ++k)
      s.materials[k] = DemMaterial{names[k], rho[k], kn[k], kt[k], mu[k], e[k], fr[k] != 0};
  }
  {
    const io::h5::Location p = g.open_group("pair_laws");
    const auto a = read_rows<int32_t>(p, "material_a", -1, 1);
    const int64_t n = int64_t(a.size());
    const auto b = read_rows<int32_t>(p, "material_b", n, 1);
    const auto kn = read_rows<double>(p, "kn", n, 1), kt = read_rows<double>(p, "kt", n, 1);
    const auto mu = read_rows<double>(p, "mu", n, 1), e = read_rows<double>(p, "restitution", n, 1);
    for (size_t k = 0; k < size_t(n); ++k)
      s.pair_laws.push_back(DemPairLaw{a[k], b[k], kn[k], kt[k], mu[k], e[k]});
  }
  {
    const io::h5::Location gr = g.open_group("grains");
    const auto mo = read_rows<int32_t>(gr, "morphology", -1, 1);
    const int64_t n = int64_t(mo.size());
    const auto x = read_rows<double>(gr, "position", n, 3), q = read_rows<double>(gr, "orientation", n, 4);
    const auto v = read_rows<double>(gr, "velocity", n, 3),
               w = read_rows<double>(gr, "angular_velocity", n, 3);
    const auto ma = read_rows<int32_t>(gr, "material", n, 1), sp = read_rows<int32_t>(gr, "specimen", n, 1);
    const auto fl = read_rows<uint32_t>(gr, "flags", n, 1);
    s.grains.resize(size_t(n));
    for (size_t k = 0; k < size_t(n); ++k) {
      DemGrain& d = s.grains[k];
      d.position = row3(x, k);
      d.orientation = {q[4 * k], q[4 * k + 1], q[4 * k + 2], q[4 * k + 3]};
      d.velocity = row3(v, k);
      d.angular_velocity = row3(w, k);
      d.morphology = mo[k];
      d.material = ma[k];
      d.specimen = sp[k];
      d.flags = fl[k];
    }
  }
  {
    const io::h5::Location wl = g.open_group("walls");
    const auto sp = read_rows<int32_t>(wl, "specimen", -1, 1);
    const int64_t n = int64_t(sp.size());
    const auto p = read_rows<double>(wl, "point", n, 3), nr = read_rows<double>(wl, "normal", n, 3);
    const auto v = read_rows<double>(wl, "velocity", n, 3);
    const auto ma = read_rows<int32_t>(wl, "material", n, 1);
    s.walls.resize(size_t(n));
    for (size_t k = 0; k < size_t(n); ++k)
      s.walls[k] = DemWall{sp[k], row3(p, k), row3(nr, k), row3(v, k), ma[k]};
  }
  {
    const io::h5::Location sp = g.open_group("specimens");
    const auto damp = read_rows<double>(sp, "global_damping", -1, 1);
    const auto gr = read_rows<double>(sp, "gravity", int64_t(damp.size()), 3);
    s.specimens.resize(damp.size());
    for (size_t k = 0; k < damp.size(); ++k) s.specimens[k] = DemSpecimen{row3(gr, k), damp[k]};
    if (version >= 2) {  // periodic cells (schema 2); a version-1 file has none
      const int64_t n = int64_t(damp.size());
      const auto per = read_rows<uint8_t>(sp, "periodic", n, 1);
      const auto cell = read_rows<double>(sp, "cell", n, 9),
                 grad = read_rows<double>(sp, "velocity_gradient", n, 9);
      const auto org = read_rows<double>(sp, "cell_origin", n, 3);
      for (size_t k = 0; k < damp.size(); ++k) {
        DemSpecimen& d = s.specimens[k];
        d.periodic = per[k] != 0;
        for (int m = 0; m < 9; ++m) {
          d.cell[m] = cell[9 * k + m];
          d.velocity_gradient[m] = grad[9 * k + m];
        }
        d.cell_origin = row3(org, k);
      }
    }
  }
  const io::h5::Location c = g.open_group("config");
  DemConfig& k = s.config;
  k.dt = attr_double(c, "dt");
  k.dt_safety = attr_double(c, "dt_safety");
  k.skin = attr_double(c, "skin");
  k.symmetric_contacts = attr_int(c, "symmetric_contacts") != 0;
  const int64_t interp = attr_int(c, "interpolation");
  require(interp >= 0 && interp <= int64_t(ContactInterpolation::TrilinearSmoothGradient), "attribute ",
          c.where(), "@interpolation: unknown value ", interp);
  k.interpolation = static_cast<ContactInterpolation>(interp);
  k.history_slots = static_cast<int>(attr_int(c, "history_slots"));
  k.profile = attr_int(c, "profile") != 0;
  k.check_interval = static_cast<int>(attr_int(c, "check_interval"));
  if (c.has_attr("wrap_interval"))  // absent in checkpoints of earlier versions: the default
    k.wrap_interval = static_cast<int>(attr_int(c, "wrap_interval"));
  k.max_step_fraction = attr_double(c, "max_step_fraction");
  k.max_penetration_fraction = attr_double(c, "max_penetration_fraction");
  return s;
}

/// `what` at `file:/dataset`, grain (row) k: the message of a refused state.
[[noreturn]] void refuse_state(const std::string& file, const std::string& dataset, size_t k,
                               const std::string& what) {
  throw Error(cat("DEM checkpoint '", file, "': dataset /", dataset, ", grain ", k, ": ", what,
                  "; the checkpoint holds an impossible state and is refused"));
}

/// Every value of rows x cols `v` (dataset `dataset`) finite.
void require_finite_rows(const std::string& file, const std::string& dataset, const std::vector<double>& v,
                         size_t cols) {
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      refuse_state(file, dataset, i / cols, cat("component ", i % cols, " is ", v[i], " (not finite)"));
}

}  // namespace

void validate_dem_checkpoint_state(const DemEngineState& s, const std::string& file) {
  const size_t n = s.grains.morphology.size();
  for (size_t k = 0; k < s.setup.grains.size(); ++k) {
    const DemGrain& g = s.setup.grains[k];
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(g.position[a]))
        refuse_state(file, "setup/grains/position", k, cat("component ", a, " is ", g.position[a], " (not finite)"));
      if (!std::isfinite(g.velocity[a]))
        refuse_state(file, "setup/grains/velocity", k, cat("component ", a, " is ", g.velocity[a], " (not finite)"));
      if (!std::isfinite(g.angular_velocity[a]))
        refuse_state(file, "setup/grains/angular_velocity", k,
                     cat("component ", a, " is ", g.angular_velocity[a], " (not finite)"));
    }
  }
  require_finite_rows(file, "state/grains/position", s.grains.position, 3);
  require_finite_rows(file, "state/grains/velocity", s.grains.velocity, 3);
  require_finite_rows(file, "state/grains/angular_velocity", s.grains.angular_velocity, 3);
  require_finite_rows(file, "state/grains/orientation", s.grains.orientation, 4);
  require_finite_rows(file, "state/walls/point", s.wall_point, 3);
  for (size_t k = 0; k < n; ++k) {
    const double* q = &s.grains.orientation[4 * k];
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(std::abs(norm - 1.0) <= kCheckpointQuaternionTolerance))
      refuse_state(file, "state/grains/orientation", k,
                   cat("the orientation quaternion has norm ", norm, " (|norm - 1| must be <= ",
                       kCheckpointQuaternionTolerance, "; it is not renormalised)"));
  }
  // Walls (wall-bounded specimens): every grain centre on the inner side of every wall of
  // its specimen (normals point into the specimen).
  const std::vector<DemWall>& walls = s.setup.walls;
  if (walls.empty() || s.wall_point.size() != 3 * walls.size()) return;
  for (size_t k = 0; k < n; ++k) {
    const int sp = s.grains.specimen[k];
    for (size_t w = 0; w < walls.size(); ++w) {
      if (walls[w].specimen != sp) continue;
      const Vec3d& nr = walls[w].normal;
      double d = 0;
      for (int a = 0; a < 3; ++a) d += (s.grains.position[3 * k + a] - s.wall_point[3 * w + a]) * nr[a];
      if (d < 0.0)
        refuse_state(file, "state/grains/position", k,
                     cat("the centre (", s.grains.position[3 * k], ", ", s.grains.position[3 * k + 1], ", ",
                         s.grains.position[3 * k + 2], ") lies ", -d, " m outside wall ", w,
                         " of specimen ", sp, " (point and normal in state/walls/point, setup/walls/normal)"));
    }
  }
}

std::string dem_state_digest(const DemEngineState& state) {
  uint64_t h = 14695981039346656037ULL;
  const auto add = [&h](const void* p, size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ULL;
  };
  for_each_dem_state_array(state, [&](const char*, const char*, const auto& v, size_t) {
    add(v.data(), v.size() * sizeof(v[0]));
  });
  for (const DemMaterial& m : state.setup.materials) add(&m.mu, sizeof m.mu);
  const int64_t rebuilds = state.rebuilds;
  add(&rebuilds, sizeof rebuilds), add(&state.steps, sizeof state.steps), add(&state.time, sizeof state.time);
  add(&state.dt, sizeof state.dt), add(&state.skin, sizeof state.skin);
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

void write_dem_checkpoint(const std::string& path, const DemEngineState& state,
                          const std::vector<morphology::LevelSetGrain>& morphologies) {
  validate_dem_state(state, "DEM checkpoint for '" + path + "'");
  io::AtomicFile file(path);
  {
    io::h5::Location root = io::h5::create_file(file.temp_path());
    io::h5::write_schema(root, kDemCheckpointFormat, kDemCheckpointSchemaVersion);
    write_setup(root, state.setup);
    {
      const io::h5::Location st = root.create_group("state");
      st.write_attr("time", state.time);
      st.write_attr("steps", state.steps);
      st.write_attr("dt", state.dt);
      st.write_attr("skin", state.skin);
      st.write_attr("rebuilds", int64_t(state.rebuilds));
      st.write_attr("state_digest", dem_state_digest(state));
    }
    root.create_group("lists");
    root.create_group("history");
    Groups groups(root, true);
    for_each_dem_state_array(state, [&](const char* group, const char* name, const auto& v, size_t cols) {
      write_rows(groups.get(group), name, v, cols);
    });
    morphology::MorphologyLibrary lib;
    lib.grains = morphologies;
    lib.provenance = "embedded in a DEM checkpoint";
    morphology::write_morphology_library(root.create_group("morphology"), lib);
    root.close();  // checked: a failed write throws before the rename
  }
  file.commit();
}

DemCheckpoint read_dem_checkpoint(const std::string& path) {
  const io::h5::Location root = io::h5::open_file(path);
  // Versions 1 (no periodic cells: its specimens are wall-bounded) and 2 (no first moments
  // of the pair forces) are still read.
  const int64_t version = root.has_attr("schema_version") ? root.read_attr_int("schema_version") : -1;
  io::h5::check_schema(root, kDemCheckpointFormat, 1, kDemCheckpointSchemaVersion);
  DemCheckpoint out;
  DemEngineState& s = out.state;
  s.setup = read_setup(root, version);
  std::string digest;  // absent in files of older builds
  {
    const io::h5::Location st = root.open_group("state");
    s.time = attr_double(st, "time");
    s.steps = attr_int(st, "steps");
    s.dt = attr_double(st, "dt");
    s.skin = attr_double(st, "skin");
    s.rebuilds = static_cast<int>(attr_int(st, "rebuilds"));
    if (st.has_attr("state_digest")) digest = st.read_attr_string("state_digest");
  }
  Groups groups(root, false);
  for_each_dem_state_array(s, [&](const char* group, const char* name, auto& v, size_t cols) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    if (version == 1 && is_schema2_array(group, name)) return;
    if (version <= 2 && is_schema3_array(name)) return;
    v = read_rows<T>(groups.get(group), name, -1, cols);
  });
  const std::string read_digest = dem_state_digest(s);  // of the arrays as stored
  if (version <= 2) {
    fill_moments(s, s.pairs.first, s.pair_results);
    fill_moments(s, s.wall_pairs.grain, s.wall_results);
  }
  if (version == 1) {  // no periodic cell: zero images, the setup's (unused) cells, no cell work
    s.pairs.image.assign(3 * s.pairs.first.size(), 0);
    for (const DemSpecimen& d : s.setup.specimens) {
      s.cell_h.insert(s.cell_h.end(), d.cell.begin(), d.cell.end());
      s.cell_h_at_build.insert(s.cell_h_at_build.end(), d.cell.begin(), d.cell.end());
      s.cell_velocity_gradient.insert(s.cell_velocity_gradient.end(), d.velocity_gradient.begin(),
                                      d.velocity_gradient.end());
      s.cell_work.push_back(0.0);
    }
  }
  validate_dem_state(s, "DEM checkpoint '" + path + "'");
  validate_dem_checkpoint_state(s, path);
  if (!digest.empty() && digest != read_digest)
    throw Error("DEM checkpoint '" + path + "': the state does not match its digest /state/state_digest (" +
                digest + " stored, " + read_digest + " read): the file is corrupt");
  out.morphologies = morphology::read_morphology_library(root.open_group("morphology")).grains;
  validate_dem_setup(s.setup, out.morphologies);
  return out;
}

}  // namespace dem
}  // namespace grainlab
