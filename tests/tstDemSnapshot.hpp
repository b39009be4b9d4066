/// \file tstDemSnapshot.hpp
/// \brief DEM snapshots: the HDF5 file read back against the engine state and against
///        independently recomputed surface nodes, force split and branch vectors; the
///        XDMF files checked for well-formed XML whose every DataItem names an existing
///        dataset of the stated shape; the series index.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "host/common/Error.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/dem/DemSnapshot.hpp"
#include "host/io/Hdf5.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "support/DemTestSupport.hpp"
#include "support/ErrorTestSupport.hpp"

namespace {

using namespace grainlab;

#define GRAINLAB_SNAPSHOT_STR2(x) #x
#define GRAINLAB_SNAPSHOT_STR(x) GRAINLAB_SNAPSHOT_STR2(x)

std::string snapshot_dir() {
  const std::string d = ::testing::TempDir() + "grainlab_snapshot_" + GRAINLAB_SNAPSHOT_STR(TEST_CATEGORY) +
                        "_" + std::to_string(::getpid());
  std::filesystem::create_directories(d);
  return d;
}

std::string slurp(const std::string& p) {
  std::ifstream is(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(is), {});
}

/// Remove the test's files unless GRAINLAB_KEEP_TEST_FILES is set (to open them in ParaView).
void remove_unless_kept(const std::string& dir) {
  if (std::getenv("GRAINLAB_KEEP_TEST_FILES") == nullptr) std::filesystem::remove_all(dir);
}

/// One XML element as the checker saw it.
struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attr;
  std::string text;  ///< character data directly inside (DataItem paths)
};

/// Minimal XML well-formedness check: declaration, comments, start/end/empty tags with
/// quoted attributes, properly nested, one root. Returns every element in document order.
std::vector<XmlElement> parse_xml(const std::string& s) {
  std::vector<XmlElement> all;
  std::vector<size_t> stack;
  int roots = 0;
  size_t i = 0;
  while (i < s.size()) {
    if (s[i] != '<') {
      const size_t j = s.find('<', i);
      const std::string txt = s.substr(i, j == std::string::npos ? std::string::npos : j - i);
      if (stack.empty()) {
        if (txt.find_first_not_of(" \t\r\n") != std::string::npos)
          throw Error("text outside the root element");
      } else {
        all[stack.back()].text += txt;
      }
      if (j == std::string::npos) break;
      i = j;
      continue;
    }
    if (s.compare(i, 5, "<?xml") == 0) {
      if (i != 0) throw Error("XML declaration not at the start");
      const size_t j = s.find("?>", i);
      if (j == std::string::npos) throw Error("unterminated XML declaration");
      i = j + 2;
      continue;
    }
    if (s.compare(i, 4, "<!--") == 0) {
      const size_t j = s.find("-->", i);
      if (j == std::string::npos) throw Error("unterminated comment");
      i = j + 3;
      continue;
    }
    const size_t close = s.find('>', i);
    if (close == std::string::npos) throw Error("unterminated tag");
    std::string tag = s.substr(i + 1, close - i - 1);
    i = close + 1;
    if (!tag.empty() && tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || all[stack.back()].name != name) throw Error("mismatched end tag </" + name + ">");
      stack.pop_back();
      continue;
    }
    const bool empty = !tag.empty() && tag.back() == '/';
    if (empty) tag.pop_back();
    XmlElement e;
    size_t k = 0;
    while (k < tag.size() && !std::isspace(static_cast<unsigned char>(tag[k]))) ++k;
    e.name = tag.substr(0, k);
    if (e.name.empty()) throw Error("tag without a name");
    while (true) {
      while (k < tag.size() && std::isspace(static_cast<unsigned char>(tag[k]))) ++k;
      if (k >= tag.size()) break;
      const size_t eq = tag.find('=', k);
      if (eq == std::string::npos || eq + 1 >= tag.size() || tag[eq + 1] != '"')
        throw Error("bad attribute in <" + e.name + ">");
      const size_t end = tag.find('"', eq + 2);
      if (end == std::string::npos) throw Error("unterminated attribute value in <" + e.name + ">");
      const std::string key = tag.substr(k, eq - k);
      if (e.attr.count(key)) throw Error("duplicate attribute " + key);
      e.attr[key] = tag.substr(eq + 2, end - eq - 2);
      k = end + 1;
    }
    if (stack.empty()) ++roots;
    all.push_back(e);
    if (!empty) stack.push_back(all.size() - 1);
  }
  if (!stack.empty()) throw Error("unclosed element <" + all[stack.back()].name + ">");
  if (roots != 1) throw Error("expected one root element, found " + std::to_string(roots));
  return all;
}

/// Every HDF DataItem of `xdmf` names "file.h5:/path" of an existing dataset whose shape
/// equals its Dimensions. Returns the number of DataItems checked.
int check_data_items(const std::string& xdmf) {
  const auto elements = parse_xml(slurp(xdmf));
  const std::string dir = std::filesystem::path(xdmf).parent_path().string();
  int count = 0;
  for (const XmlElement& e : elements) {
    if (e.name != "DataItem") continue;
    EXPECT_EQ(e.attr.at("Format"), "HDF");
    const std::string ref = e.text;
    const size_t colon = ref.find(':');
    EXPECT_NE(colon, std::string::npos) << ref;
    const std::string file = dir + "/" + ref.substr(0, colon), path = ref.substr(colon + 1);
    const io::h5::Location root = io::h5::open_file(file);
    const size_t slash = path.rfind('/');
    const io::h5::Location group = root.open_group(path.substr(0, slash));
    const std::string name = path.substr(slash + 1);
    EXPECT_TRUE(group.has(name)) << ref;
    const auto shape = group.shape(name);
    std::istringstream dims(e.attr.at("Dimensions"));
    std::vector<hsize_t> stated;
    for (hsize_t v; dims >> v;) stated.push_back(v);
    EXPECT_EQ(shape, stated) << ref;
    ++count;
  }
  return count;
}

/// Rotation of v by unit quaternion q as q v q* (Hamilton products), independent of the
/// matrix form used by the writer.
Vec3d rotate_by_quaternion(const std::array<double, 4>& q, const Vec3d& v) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  // t = q * (0, v)
  const double tw = -x * v[0] - y * v[1] - z * v[2];
  const double tx = w * v[0] + y * v[2] - z * v[1];
  const double ty = w * v[1] + z * v[0] - x * v[2];
  const double tz = w * v[2] + x * v[1] - y * v[0];
  // t * q^*, q^* = (w, -x, -y, -z)
  return {-tw * x + tx * w - ty * z + tz * y, -tw * y + ty * w - tz * x + tx * z,
          -tw * z + tz * w - tx * y + ty * x};
}

/// Two spheres and an ellipsoid, frictional, slightly overlapping each other and a wall,
/// moving sideways: after a few steps the contacts carry normal and tangential force.
struct SnapshotScene {
  std::vector<morphology::LevelSetGrain> morph;
  dem::DemSetup setup;
  SnapshotScene() {
    morphology::BuildOptions opt;
    opt.cells_per_diameter = 16;
    opt.nodes = 200;
    morph = {morphology::make_sphere(1.0e-3, opt), morphology::make_ellipsoid(1.2e-3, 0.9e-3, 0.8e-3, opt)};
    setup.materials = {test::material(2650.0, 1.0e4, 0.8e4, 0.5, 0.8)};
    // Overlaps of ~30 um (3% of the radius): the contacts last many steps.
    const auto q1 = test::axis_angle({0.36, 0.48, 0.8}, 1.4);
    double reach = 0.0;  // extent of the ellipsoid towards -x (its nodes' support)
    for (const Vec3d& p : morph[1].nodes) reach = std::max(reach, -rotate_by_quaternion(q1, p)[0]);
    const std::array<Vec3d, 3> x{Vec3d{0, 0, 0}, Vec3d{1.0e-3 + reach - 0.03e-3, 0, 0},
                                 Vec3d{0.3e-3, 0, std::sqrt(1.97e-3 * 1.97e-3 - 0.09e-6)}};
    const std::array<Vec3d, 3> v{Vec3d{0.01, 0.02, 0}, Vec3d{-0.01, -0.02, 0.01}, Vec3d{0.02, 0, -0.01}};
    for (int g = 0; g < 3; ++g) {
      dem::DemGrain gr;
      gr.position = x[g];
      gr.velocity = v[g];
      gr.morphology = g == 1 ? 1 : 0;
      gr.orientation = g == 1 ? q1 : test::axis_angle({0.36, 0.48, 0.8}, 0.7 * (g + 1));
      setup.grains.push_back(gr);
    }
    dem::DemWall w;
    w.point = {0, 0, -0.98e-3};
    w.normal = {0, 0, 1};
    setup.walls = {w};
  }
};

std::vector<Vec3d> read_vec3(const io::h5::Location& g, const std::string& name, size_t n) {
  std::vector<hsize_t> dims;
  const auto v = g.read<double>(name, &dims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{n, 3})) << name;
  std::vector<Vec3d> out(n);
  for (size_t i = 0; i < n; ++i) out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return out;
}

using test::norm3;

TEST(TEST_CATEGORY, dem_snapshot_hdf5_matches_engine_and_independent_geometry) {
  SnapshotScene sc;
  dem::DemEngine<TEST_EXECSPACE> e(sc.morph, sc.setup);
  e.run(3);
  const dem::DemSnapshotData d = dem::dem_snapshot_data(e);
  ASSERT_GE(d.contacts.first.size(), 2u);  // 0-1 and 0-2 overlap
  ASSERT_EQ(d.wall_point.size(), 1u);
  const std::string dir = snapshot_dir(), base = dir + "/snap";
  write_dem_snapshot(base, d, sc.morph);
  ASSERT_TRUE(std::filesystem::exists(base + ".h5"));
  ASSERT_TRUE(std::filesystem::exists(base + ".xdmf"));
  // No temporaries left behind (AtomicFile renamed them).
  for (const auto& f : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(f.path().string().find(".tmp-"), std::string::npos) << f.path();

  const io::h5::Location root = io::h5::open_file(base + ".h5");
  io::h5::check_schema(root, dem::kDemSnapshotFormat, dem::kDemSnapshotSchemaVersion);
  EXPECT_EQ(root.read_attr_double("time"), e.time());
  EXPECT_EQ(root.read_attr_int("step"), 3);
  const size_t n = 3;
  const dem::DemHostGrains h = e.grains_to_host();

  // Grains: stored bit for bit.
  const io::h5::Location gr = root.open_group("grains");
  const auto pos = read_vec3(gr, "position", n), vel = read_vec3(gr, "velocity", n);
  const auto force = read_vec3(gr, "force", n);
  std::vector<hsize_t> qd;
  const auto q = gr.read<double>("orientation", &qd);
  EXPECT_EQ(qd, (std::vector<hsize_t>{n, 4}));
  for (size_t g = 0; g < n; ++g) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(pos[g][k], h.position[g][k]);
      EXPECT_EQ(vel[g][k], h.velocity[g][k]);
      EXPECT_EQ(force[g][k], h.force[g][k]);
    }
    for (int k = 0; k < 4; ++k) EXPECT_EQ(q[4 * g + k], h.orientation[g][k]);
  }
  EXPECT_EQ(gr.read<int32_t>("id"), (std::vector<int32_t>{0, 1, 2}));
  EXPECT_EQ(gr.read<int32_t>("morphology"), (std::vector<int32_t>{0, 1, 0}));
  const auto radius = gr.read<double>("radius"), speed = gr.read<double>("speed");
  for (size_t g = 0; g < n; ++g) {
    EXPECT_EQ(radius[g], sc.morph[h.morphology[g]].bounding_radius);
    EXPECT_NEAR(speed[g], norm3(h.velocity[g]), 1e-15 * norm3(h.velocity[g]));  // round-off of one sqrt
  }

  // Surface nodes: x + R(q) p with the rotation recomputed as q p q*. The two forms
  // differ by round-off only (a few ulp of 1 mm): 1e-15 m.
  const io::h5::Location sf = root.open_group("surface");
  const size_t m = 2 * sc.morph[0].nodes.size() + sc.morph[1].nodes.size();
  const auto xs = read_vec3(sf, "position", m);
  const auto sg = sf.read<int32_t>("grain");
  ASSERT_EQ(sg.size(), m);
  size_t k = 0;
  for (size_t g = 0; g < n; ++g)
    for (const Vec3d& p : sc.morph[h.morphology[g]].nodes) {
      const Vec3d r = rotate_by_quaternion(h.orientation[g], p);
      EXPECT_EQ(sg[k], static_cast<int32_t>(g));
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(xs[k][c], h.position[g][c] + r[c], 1e-15);
      ++k;
    }

  // Contacts: same pairs as the engine; f = (f.n) n + f_t to 1e-12 |f| (round-off of one
  // dot product and one axpy), f_t perpendicular to n to the same bound; branch vectors
  // are plain differences of the stored positions (exact).
  const dem::DemHostContacts c = e.contacts_to_host();
  const size_t nc = c.first.size();
  const io::h5::Location cg = root.open_group("contacts");
  EXPECT_EQ(cg.read<int32_t>("first"), std::vector<int32_t>(c.first.begin(), c.first.end()));
  EXPECT_EQ(cg.read<int32_t>("second"), std::vector<int32_t>(c.second.begin(), c.second.end()));
  const auto cf = read_vec3(cg, "force", nc), cn = read_vec3(cg, "normal", nc),
             cp = read_vec3(cg, "point", nc);
  const auto ft = read_vec3(cg, "tangential_force", nc), br = read_vec3(cg, "branch", nc);
  const auto b1 = read_vec3(cg, "branch_first", nc), b2 = read_vec3(cg, "branch_second", nc);
  const auto fn = cg.read<double>("normal_force");
  const auto pair = cg.read<int32_t>("pair");
  bool some_tangential = false;
  for (size_t j = 0; j < nc; ++j) {
    const int a = c.first[j], b = c.second[j];
    EXPECT_EQ(pair[2 * j], a);
    EXPECT_EQ(pair[2 * j + 1], b);
    const double f = norm3(cf[j]);
    ASSERT_GT(f, 0.0);
    EXPECT_GT(fn[j], 0.0);  // compressive contacts push first away from second
    double tn = 0.0;
    for (int d3 = 0; d3 < 3; ++d3) {
      EXPECT_EQ(cf[j][d3], c.force[j][d3]);
      EXPECT_EQ(cn[j][d3], c.normal[j][d3]);
      EXPECT_NEAR(fn[j] * cn[j][d3] + ft[j][d3], cf[j][d3], 1e-12 * f);
      tn += ft[j][d3] * cn[j][d3];
      EXPECT_EQ(br[j][d3], h.position[b][d3] - h.position[a][d3]);
      EXPECT_EQ(b1[j][d3], cp[j][d3] - h.position[a][d3]);
      EXPECT_EQ(b2[j][d3], cp[j][d3] - h.position[b][d3]);
    }
    EXPECT_NEAR(tn, 0.0, 1e-12 * f);
    if (norm3(ft[j]) > 1e-3 * f) some_tangential = true;
  }
  EXPECT_TRUE(some_tangential);  // sliding grains: friction is mobilized

  const io::h5::Location wg = root.open_group("walls");
  const auto wp = read_vec3(wg, "point", 1), wn = read_vec3(wg, "normal", 1);
  EXPECT_EQ(wp[0], e.wall_position(0));
  EXPECT_EQ(wn[0], (Vec3d{0, 0, 1}));

  // XDMF: well formed, every DataItem an existing dataset of the stated shape; grains,
  // surface nodes, contact segments, contact points and walls all present.
  // (attributes + geometry + Polyvertex/Polyline connectivity per grid)
  EXPECT_EQ(check_data_items(base + ".xdmf"), (12 + 2) + (2 + 2) + (7 + 2) + (3 + 2) + (3 + 2));
  std::map<std::string, int> grids;
  for (const XmlElement& el : parse_xml(slurp(base + ".xdmf")))
    if (el.name == "Grid") ++grids[el.attr.at("Name")];
  for (const char* name : {"dem_snapshot", "grains", "surface_nodes", "contacts", "contact_points", "walls"})
    EXPECT_EQ(grids[name], 1) << name;
  remove_unless_kept(dir);
}

TEST(TEST_CATEGORY, dem_snapshot_options_and_series_index) {
  SnapshotScene sc;
  dem::DemEngine<TEST_EXECSPACE> e(sc.morph, sc.setup);
  const std::string dir = snapshot_dir();
  dem::DemSnapshotOptions lean;
  lean.surface_nodes = false;
  lean.contacts = false;
  std::vector<std::pair<double, std::string>> series;
  for (int s = 0; s < 3; ++s) {
    const std::string base = dir + "/series_" + std::to_string(s);
    write_dem_snapshot(base, dem::dem_snapshot_data(e), sc.morph, s == 1 ? lean : dem::DemSnapshotOptions{});
    series.push_back({e.time(), base + ".xdmf"});
    e.run(5);
  }
  // The lean snapshot has neither /surface nor /contacts, and its XDMF does not mention them.
  {
    const io::h5::Location root = io::h5::open_file(dir + "/series_1.h5");
    EXPECT_FALSE(root.has("surface"));
    EXPECT_FALSE(root.has("contacts"));
    EXPECT_TRUE(root.has("grains"));
    const std::string x = slurp(dir + "/series_1.xdmf");
    EXPECT_EQ(x.find("/surface/"), std::string::npos);
    EXPECT_EQ(x.find("/contacts/"), std::string::npos);
    EXPECT_EQ(check_data_items(dir + "/series_1.xdmf"), (12 + 2) + (3 + 2));
  }
  const std::string index = dir + "/series.xdmf";
  dem::write_dem_series_index(index, series);
  const auto elements = parse_xml(slurp(index));
  std::vector<std::string> hrefs;
  for (const XmlElement& el : elements) {
    if (el.name == "Grid") {
      EXPECT_EQ(el.attr.at("CollectionType"), "Temporal");
    }
    if (el.name == "xi:include") hrefs.push_back(el.attr.at("href"));
  }
  ASSERT_EQ(hrefs, (std::vector<std::string>{"series_0.xdmf", "series_1.xdmf", "series_2.xdmf"}));
  for (const auto& h : hrefs) EXPECT_TRUE(std::filesystem::exists(dir + "/" + h));
  // Each snapshot's Time is the engine time it was taken at.
  for (size_t s = 0; s < series.size(); ++s) {
    const auto el = parse_xml(slurp(series[s].second));
    ASSERT_EQ(el[3].name, "Time");                                  // Xdmf, Domain, Grid, Time
    EXPECT_EQ(std::stod(el[3].attr.at("Value")), series[s].first);  // printed with 17 digits: exact
  }
  // Refused: decreasing times, missing snapshots, snapshots in another directory.
  test::expect_error_containing(
      [&] {
        dem::write_dem_series_index(index, {series[1], series[0]});
      },
      "must be finite and not decrease");
  test::expect_error_containing(
      [&] {
        dem::write_dem_series_index(index, {{0.0, dir + "/nope.xdmf"}});
      },
      "does not exist");
  std::filesystem::create_directories(dir + "/sub");
  std::filesystem::copy_file(series[0].second, dir + "/sub/a.xdmf",
                             std::filesystem::copy_options::overwrite_existing);
  test::expect_error_containing(
      [&] {
        dem::write_dem_series_index(index, {{0.0, dir + "/sub/a.xdmf"}});
      },
      "not in the index's directory");
  // No walls and no contacts: empty datasets in the HDF5 file, no grids for them in the XDMF.
  dem::DemSnapshotData bare = dem::dem_snapshot_data(e);
  bare.wall_point.clear();
  bare.wall_normal.clear();
  bare.wall_specimen.clear();
  bare.wall_force.clear();
  bare.contacts = dem::DemHostContacts{};
  write_dem_snapshot(dir + "/bare", bare, sc.morph);
  {
    const io::h5::Location root = io::h5::open_file(dir + "/bare.h5");
    EXPECT_EQ(root.open_group("walls").shape("point"), (std::vector<hsize_t>{0, 3}));
    EXPECT_EQ(root.open_group("contacts").shape("force"), (std::vector<hsize_t>{0, 3}));
    EXPECT_EQ(root.read_attr_int("contact_count"), 0);
    EXPECT_EQ(check_data_items(dir + "/bare.xdmf"), (12 + 2) + (2 + 2));
  }
  // A grain whose morphology is not in the library is named.
  dem::DemSnapshotData bad = dem::dem_snapshot_data(e);
  bad.grains.morphology[2] = 7;
  test::expect_error_containing([&] { write_dem_snapshot(dir + "/bad", bad, sc.morph); },
                                "grain 2 has morphology 7");
  remove_unless_kept(dir);
}

}  // namespace
