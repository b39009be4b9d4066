/// \file StrainPath.cpp
/// \brief Strain-path tables of periodic cells (see StrainPath.hpp).
#include "host/lab/StrainPath.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
#include "host/common/Names.hpp"
#include "host/common/Version.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/io/Hdf5.hpp"

namespace grainlab {
namespace lab {

namespace {

constexpr const char* kHeader = "t,eps_xx,eps_yy,eps_zz,eps_yz,eps_xz,eps_xy";
constexpr const char* kComponents[6] = {"xx", "yy", "zz", "yz", "xz", "xy"};

/// The column name of component c of a table: eps_.. or sig_...
std::string column(const StrainPathTable& p, int c) {
  return std::string(p.stress[c] ? "sig_" : "eps_") + kComponents[c];
}

/// The header line of a table.
std::string header_of(const StrainPathTable& p) {
  std::string h = "t";
  for (int c = 0; c < 6; ++c) h += "," + column(p, c);
  if (!p.settle.empty()) h += ",settle";
  return h;
}

/// Parse a compact header into the stress flags and whether it has the settle column;
/// false when it is not a header.
bool parse_header(const std::string& compact, std::array<uint8_t, 6>& stress, bool& settle) {
  std::stringstream ss(compact);
  std::string cell;
  int c = -1;
  settle = false;
  while (std::getline(ss, cell, ',')) {
    if (c == -1) {
      if (cell != "t") return false;
    } else if (c == 6) {
      if (cell != "settle") return false;
      settle = true;
    } else {
      if (c > 6) return false;
      if (cell == std::string("eps_") + kComponents[c])
        stress[c] = 0;
      else if (cell == std::string("sig_") + kComponents[c])
        stress[c] = 1;
      else
        return false;
    }
    ++c;
  }
  return (c == 6 || (c == 7 && settle)) && compact.back() != ',';
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

}  // namespace

StrainPathTable read_strain_path_csv(const std::string& path) {
  std::ifstream in(path);
  require(in.good(), "strain path '", path, "': cannot open");
  StrainPathTable p;
  p.name = std::filesystem::path(path).stem().string();
  std::string line;
  int lineno = 0;
  bool header = false, settle = false;
  int columns = 7;
  std::string head;
  while (std::getline(in, line)) {
    ++lineno;
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      std::string compact;
      for (char c : line)
        if (c != ' ' && c != '\t') compact += c;
      require(parse_header(compact, p.stress, settle), "strain path '", path, "' line ", lineno,
              ": the header must be 't' and the components xx, yy, zz, yz, xz, xy in this order, each as eps_.. "
              "(strain) or sig_.. (stress), optionally followed by 'settle', e.g. '",
              kHeader, "', got '", line, "'");
      header = true;
      columns = settle ? 8 : 7;
      head = compact;
      continue;
    }
    require(p.t.size() < kMaxStrainPathRows, "strain path '", path, "': more than ", kMaxStrainPathRows, " rows");
    std::stringstream ss(line);
    std::string cell;
    std::array<double, 8> v{};
    int c = 0;
    while (std::getline(ss, cell, ',')) {
      require(c < columns, "strain path '", path, "' line ", lineno, ": more than ", columns, " columns");
      const std::string name = c == 0 ? std::string("t") : c == 7 ? std::string("settle") : column(p, c - 1);
      v[c] = c == 7 ? double(parse_int_in(trim(cell), 0, 1, cat("strain path '", path, "' line ", lineno,
                                                                 " column 'settle'")))
                    : parse_number_in(trim(cell), -1e300, 1e300,
                                      cat("strain path '", path, "' line ", lineno, " column '", name, "'"));
      ++c;
    }
    require(c == columns, "strain path '", path, "' line ", lineno, ": ", c, " columns, expected ", columns, " (", head, ")");
    if (settle) p.settle.push_back(static_cast<uint8_t>(v[7]));
    p.t.push_back(v[0]);
    std::array<double, 6> e{}, g{};
    for (int k = 0; k < 6; ++k) (p.stress[k] ? g : e)[k] = v[k + 1];
    p.eps.push_back(e);
    if (p.mixed()) p.sig.push_back(g);
  }
  require(!in.bad(), "strain path '", path, "': read error");
  require(header, "strain path '", path, "': no header line '", kHeader, "'");
  validate_strain_path(p, cat("strain path '", path, "'"));
  return p;
}

void validate_strain_path(const StrainPathTable& p, const std::string& what) {
  require(p.t.size() == p.eps.size(), what, ": ", p.t.size(), " times for ", p.eps.size(), " strains");
  require(p.mixed() ? p.sig.size() == p.t.size() : p.sig.empty(), what, ": ", p.sig.size(),
          " rows of stress for ", p.t.size(), " times and ", p.mixed() ? "" : "no ", "stress-controlled components");
  require(p.t.size() >= 2, what, ": needs at least two rows (a start and an end), got ", p.t.size());
  require(p.settle.empty() || p.settle.size() == p.t.size(), what, ": ", p.settle.size(), " settle flags for ",
          p.t.size(), " rows");
  require(p.t[0] == 0.0, what, ": the first time must be 0, got ", p.t[0]);
  const auto value = [&](size_t k, int c) { return p.stress[c] ? p.sig[k][c] : p.eps[k][c]; };
  for (int c = 0; c < 6; ++c) {
    require(p.stress[c] <= 1, what, ": stress flag of component ", kComponents[c], " must be 0 or 1");
    require(value(0, c) == 0.0, what, ": the first row must be zero (the change since the path's start); column '",
            column(p, c), "' = ", value(0, c));
  }
  require(p.settle.empty() || p.settle[0] == 0, what, ": the first row cannot settle (column 'settle' = ",
          p.settle.empty() ? 0 : int(p.settle[0]), ")");
  for (size_t k = 1; k < p.t.size(); ++k) {
    require(std::isfinite(p.t[k]) && p.t[k] > p.t[k - 1], what, ": times must increase strictly; row ", k + 1,
            " has t = ", p.t[k], " after ", p.t[k - 1]);
    if (!p.settle.empty()) {
      require(p.settle[k] <= 1, what, ": row ", k + 1, " column 'settle' = ", int(p.settle[k]), " (0 or 1 allowed)");
      for (int c = 0; c < 6 && p.settle[k]; ++c)
        require(value(k, c) == value(k - 1, c), what, ": row ", k + 1, " settles, so it must repeat row ", k,
                "; column '", column(p, c), "' = ", value(k, c), " after ", value(k - 1, c));
    }
    for (int c = 0; c < 6; ++c) {
      const double x = value(k, c), bound = p.stress[c] ? kMaxPathStress : 1.0;
      require(std::isfinite(x) && std::fabs(x) <= bound, what, ": row ", k + 1, " column '", column(p, c), "' = ", x,
              " is out of range [", -bound, ", ", bound, "]");
      if (p.stress[c]) continue;
      const double rate = (p.eps[k][c] - p.eps[k - 1][c]) / (p.t[k] - p.t[k - 1]);
      require(std::fabs(rate) <= 1e6, what, ": segment ", k, " column '", column(p, c), "' has a rate of ", rate,
              " 1/s, out of range [-1e6, 1e6]");
    }
  }
}

void validate_box_path(const StrainPathTable& p, const std::string& what) {
  for (int c = 3; c < 6; ++c)
    for (size_t k = 0; k < p.t.size(); ++k) {
      const double x = p.stress[c] ? p.sig[k][c] : p.eps[k][c];
      require(x == 0.0, what, ": a wall box neither shears nor holds a shear stress; row ", k + 1, " column '",
              column(p, c), "' = ", x, " must be 0");
    }
}

dem::Mat3d strain_path_rate(const StrainPathTable& p, size_t k) {
  require(k + 1 < p.t.size(), "strain_path_rate: segment ", k, " of a path of ", p.t.size() - 1, " segments");
  const double dt = p.t[k + 1] - p.t[k];
  std::array<double, 6> d;
  for (int c = 0; c < 6; ++c) d[c] = p.stress[c] ? 0.0 : (p.eps[k + 1][c] - p.eps[k][c]) / dt;
  // Voigt order xx, yy, zz, yz, xz, xy into the symmetric row-major matrix.
  return {d[0], d[5], d[4], d[5], d[1], d[3], d[4], d[3], d[2]};
}

std::vector<StrainPathTable> read_strain_paths_hdf5(const std::string& path) {
  const io::h5::Location root = io::h5::open_file(path);
  const int64_t version = io::h5::check_schema(root, kStrainPathsFormat, 1, kStrainPathsVersion);
  const int64_t n = root.read_attr_int("paths");
  require(n >= 1 && n <= kMaxStrainPaths, "strain-path set '", path, "': ", n, " paths (1 to ", kMaxStrainPaths,
          " allowed)");
  const std::vector<std::string> names = io::h5::read_strings(root, "path_names", n);
  const io::h5::Location all = root.open_group("paths");
  std::vector<StrainPathTable> out;
  for (const std::string& name : names) {
    const std::string what = cat("strain-path set '", path, "', path '", name, "'");
    require(all.has(name), what, ": no group /paths/", name);
    const io::h5::Location g = all.open_group(name);
    StrainPathTable p;
    p.name = name;
    p.t = io::h5::read_shaped<double>(g, "t", {-1});
    require(p.t.size() >= 2 && p.t.size() <= kMaxStrainPathRows, what, ": ", p.t.size(), " rows (2 to ",
            kMaxStrainPathRows, " allowed)");
    const std::vector<double> e =
        io::h5::read_shaped<double>(g, "eps", {static_cast<int64_t>(p.t.size()), 6});
    p.eps.resize(p.t.size());
    for (size_t r = 0; r < p.t.size(); ++r)
      for (int c = 0; c < 6; ++c) p.eps[r][c] = e[6 * r + c];
    if (version >= 2 && g.has("stress_controlled")) {
      const std::vector<int32_t> flags = io::h5::read_shaped<int32_t>(g, "stress_controlled", {6});
      for (int c = 0; c < 6; ++c) {
        require(flags[c] == 0 || flags[c] == 1, what, ": stress_controlled[", c, "] = ", flags[c], " (0 or 1 allowed)");
        p.stress[c] = static_cast<uint8_t>(flags[c]);
      }
      const std::vector<double> sg =
          io::h5::read_shaped<double>(g, "sig", {static_cast<int64_t>(p.t.size()), 6});
      p.sig.resize(p.t.size());
      for (size_t r = 0; r < p.t.size(); ++r)
        for (int c = 0; c < 6; ++c) p.sig[r][c] = sg[6 * r + c];
      if (!p.mixed()) p.sig.clear();
    }
    if (version >= 3 && g.has("settle")) {
      const std::vector<int32_t> st = io::h5::read_shaped<int32_t>(g, "settle", {static_cast<int64_t>(p.t.size())});
      for (size_t r = 0; r < st.size(); ++r) {
        require(st[r] == 0 || st[r] == 1, what, ": settle[", r, "] = ", st[r], " (0 or 1 allowed)");
        p.settle.push_back(static_cast<uint8_t>(st[r]));
      }
    }
    validate_strain_path(p, what);
    out.push_back(std::move(p));
  }
  return out;
}

void write_strain_paths_hdf5(const std::string& path, const std::vector<StrainPathTable>& paths) {
  require(!paths.empty() && static_cast<int64_t>(paths.size()) <= kMaxStrainPaths, "strain-path set '", path,
          "': ", paths.size(), " paths (1 to ", kMaxStrainPaths, " allowed)");
  std::vector<std::string> names;
  for (const StrainPathTable& p : paths) {
    validate_strain_path(p, cat("strain-path set '", path, "', path '", p.name, "'"));
    require(is_plain_name(p.name), "strain-path set '", path, "': path name '", p.name,
            "' must be 1-64 letters, digits, '_', '-', '.' (not only dots)");
    require(std::find(names.begin(), names.end(), p.name) == names.end(), "strain-path set '", path,
            "': two paths are named '", p.name, "'");
    names.push_back(p.name);
  }
  io::AtomicFile out(path);
  {
    io::h5::Location root = io::h5::create_file(out.temp_path());
    io::h5::write_schema(root, kStrainPathsFormat, kStrainPathsVersion);
    root.write_attr("created_by", "grainlab " + version());
    root.write_attr("paths", static_cast<int64_t>(paths.size()));
    io::h5::write_strings(root, "path_names", names);
    const io::h5::Location all = root.create_group("paths");
    for (const StrainPathTable& p : paths) {
      const io::h5::Location g = all.create_group(p.name);
      std::vector<double> e;
      for (const auto& row : p.eps) e.insert(e.end(), row.begin(), row.end());
      g.write<double>("t", p.t, {static_cast<hsize_t>(p.t.size())});
      g.write<double>("eps", e, {static_cast<hsize_t>(p.t.size()), 6});
      if (p.mixed()) {
        std::vector<double> sg;
        for (const auto& row : p.sig) sg.insert(sg.end(), row.begin(), row.end());
        g.write<double>("sig", sg, {static_cast<hsize_t>(p.t.size()), 6});
        g.write<int32_t>("stress_controlled", std::vector<int32_t>(p.stress.begin(), p.stress.end()), {6});
      }
      if (!p.settle.empty())
        g.write<int32_t>("settle", std::vector<int32_t>(p.settle.begin(), p.settle.end()),
                         {static_cast<hsize_t>(p.t.size())});
    }
    root.close();
  }
  out.commit();
}

void write_strain_path_csv(const std::string& path, const StrainPathTable& p) {
  std::ostringstream out;
  out.precision(17);
  out << "# strain path '" << p.name << "' (docs/formats/strain-path.md)\n" << header_of(p) << "\n";
  for (size_t i = 0; i < p.t.size(); ++i) {
    out << p.t[i];
    for (int c = 0; c < 6; ++c) out << "," << (p.stress[c] ? p.sig[i][c] : p.eps[i][c]);
    if (!p.settle.empty()) out << "," << int(p.settle[i]);
    out << "\n";
  }
  io::write_text_file_atomic(path, out.str());
}

ProbePlane probe_plane(const std::string& name, const std::string& what) {
  if (name == "rendulic") return ProbePlane::rendulic;
  if (name == "deviatoric") return ProbePlane::deviatoric;
  throw Error(cat(what, " must be \"rendulic\" or \"deviatoric\", got '", name, "'"));
}

ProbeControl probe_control(const std::string& name, const std::string& what) {
  if (name == "strain") return ProbeControl::strain;
  if (name == "stress") return ProbeControl::stress;
  throw Error(cat(what, " must be \"strain\" or \"stress\", got '", name, "'"));
}

StrainPathTable probe_path(std::string name, ProbeControl control, ProbePlane plane, double angle_deg,
                           double magnitude, double duration, bool unload, double settle) {
  const double pi = std::acos(-1.0), a = angle_deg * pi / 180.0;
  std::array<double, 6> e{};  // extension (tension) positive, the table's convention
  if (plane == ProbePlane::rendulic) {
    e[2] = -magnitude * std::sin(a);
    e[0] = e[1] = -magnitude * std::cos(a) / std::sqrt(2.0);
  } else {
    const double r = std::sqrt(2.0 / 3.0) * magnitude;
    e[2] = -r * std::cos(a);
    e[0] = -r * std::cos(a - 2.0 * pi / 3.0);
    e[1] = -r * std::cos(a + 2.0 * pi / 3.0);
  }
  StrainPathTable p;
  p.name = std::move(name);
  p.t = {0.0, duration};
  p.eps = {std::array<double, 6>{}, std::array<double, 6>{}};
  if (control == ProbeControl::stress) {
    p.stress = {1, 1, 1, 1, 1, 1};  // the shear stresses held at their start values
    p.sig = {std::array<double, 6>{}, e};
  } else {
    p.eps[1] = e;
  }
  // A settle row repeats the last one, at most `settle` later.
  const auto add_settle = [&]() {
    if (!(settle > 0)) return;
    p.settle.resize(p.t.size(), 0);
    p.t.push_back(p.t.back() + settle);
    p.eps.push_back(p.eps.back());
    if (p.mixed()) p.sig.push_back(p.sig.back());
    p.settle.push_back(1);
  };
  add_settle();
  if (unload) {
    p.t.push_back(p.t.back() + duration);
    p.eps.push_back(std::array<double, 6>{});
    if (p.mixed()) p.sig.push_back(std::array<double, 6>{});
    if (!p.settle.empty()) p.settle.push_back(0);
    add_settle();
  }
  validate_strain_path(p, cat("probe '", p.name, "'"));
  return p;
}

std::vector<int64_t> strain_path_steps(const StrainPathTable& p, double dt) {
  require(dt > 0, "strain_path_steps: dt must be > 0, got ", dt);
  std::vector<int64_t> n;
  for (size_t k = 0; k + 1 < p.t.size(); ++k)
    n.push_back(std::max<int64_t>(
        1, checked_count(std::round((p.t[k + 1] - p.t[k]) / dt), kMaxSteps, cat("strain path '", p.name, "' segment ", k + 1, ": steps"),
                         "the most steps a stage may take")));
  return n;
}

int64_t strain_path_total_steps(const StrainPathTable& p, double dt) {
  int64_t n = 0;
  for (int64_t k : strain_path_steps(p, dt)) n += k;
  return n;
}

}  // namespace lab
}  // namespace grainlab
