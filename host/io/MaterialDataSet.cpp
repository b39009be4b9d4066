#include "host/io/MaterialDataSet.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "host/common/Error.hpp"
#include "host/common/Version.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/io/Hdf5.hpp"
#include "host/io/Hdf5Append.hpp"

namespace grainlab {
namespace io {
namespace {

const char* kOrderAttr = "index";

bool valid_name(const std::string& s, bool allow_dash) {
  if (s.empty()) return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '.' || (allow_dash && c == '-');
    if (!ok) return false;
  }
  return s != "." && s != "..";
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  size_t a = 0;
  while (a <= s.size()) {
    const size_t b = s.find(',', a);
    out.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return out;
}

/// All attributes of an object as strings (string, integer and float attributes).
Attributes read_attributes(const h5::Location& loc, const std::set<std::string>& skip) {
  std::vector<std::string> names;
  hsize_t idx = 0;
  H5Aiterate2(
      loc.id(), H5_INDEX_NAME, H5_ITER_INC, &idx,
      [](hid_t, const char* n, const H5A_info_t*, void* op) -> herr_t {
        static_cast<std::vector<std::string>*>(op)->push_back(n);
        return 0;
      },
      &names);
  Attributes out;
  for (const auto& n : names) {
    if (skip.count(n)) continue;
    h5::Handle a(H5Aopen(loc.id(), n.c_str(), H5P_DEFAULT));
    h5::Handle t(H5Aget_type(a.id()));
    const H5T_class_t cls = H5Tget_class(t.id());
    if (cls == H5T_STRING)
      out.emplace_back(n, loc.read_attr_string(n));
    else if (cls == H5T_INTEGER)
      out.emplace_back(n, std::to_string(loc.read_attr_int(n)));
    else if (cls == H5T_FLOAT)
      out.emplace_back(n, cat(loc.read_attr_double(n)));
  }
  return out;
}

void check_rows(const std::vector<std::string>& columns, const std::string& where, const std::string& traj,
                const std::vector<double>& values, int64_t first_row) {
  const size_t nc = columns.size();
  require(nc > 0, where, ": data set has no columns");
  require(values.size() % nc == 0, where, ": trajectory '", traj, "' holds ", values.size(),
          " values, not whole rows of ", nc, " columns");
  for (size_t i = 0; i < values.size(); ++i)
    require(std::isfinite(values[i]), where, ": trajectory '", traj, "' row ",
            first_row + static_cast<int64_t>(i / nc), " column '", columns[i % nc], "' is ", values[i],
            " (NaN or infinity)");
}

}  // namespace

const std::vector<std::string>& cauchy_state_columns() {
  static const std::vector<std::string> c{"eps_1", "eps_2", "eps_3", "eps_4", "eps_5", "eps_6",
                                          "sig_1", "sig_2", "sig_3", "sig_4", "sig_5", "sig_6"};
  return c;
}

int64_t MaterialDataSet::rows(size_t t) const {
  return columns.empty() ? 0 : static_cast<int64_t>(trajectories[t].values.size() / columns.size());
}

int64_t MaterialDataSet::total_rows() const {
  int64_t n = 0;
  for (size_t t = 0; t < trajectories.size(); ++t) n += rows(t);
  return n;
}

int MaterialDataSet::column_index(const std::string& name) const {
  auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

int MaterialDataSet::require_column(const std::string& name, const std::string& where) const {
  const int i = column_index(name);
  require(i >= 0, where, ": material data set has no column '", name,
          "' (columns: ", columns.empty() ? std::string("none") : join(columns), ")");
  return i;
}

Trajectory& MaterialDataSet::add_trajectory(const std::string& name, std::vector<double> values,
                                            Attributes attributes) {
  trajectories.push_back(Trajectory{name, std::move(attributes), std::move(values)});
  return trajectories.back();
}

void MaterialDataSet::validate(const std::string& where) const {
  require(!columns.empty(), where, ": material data set has no columns");
  std::set<std::string> seen;
  for (const auto& c : columns) {
    require(valid_name(c, false), where, ": invalid column name '", c,
            "' (letters, digits, '_' and '.' only)");
    require(seen.insert(c).second, where, ": column '", c, "' appears twice");
  }
  std::set<std::string> tnames;
  for (const auto& t : trajectories) {
    require(valid_name(t.name, true), where, ": invalid trajectory name '", t.name,
            "' (letters, digits, '_', '.', '-' only)");
    require(tnames.insert(t.name).second, where, ": trajectory '", t.name, "' appears twice");
    for (const auto& a : t.attributes)
      require(a.first != kOrderAttr && !a.first.empty(), where, ": trajectory '", t.name,
              "' attribute name '", a.first, "' is reserved or empty");
    check_rows(columns, where, t.name, t.values, 0);
  }
}

struct MaterialDataSetWriter::Impl {
  std::vector<std::string> columns;
  std::string where;
  AtomicFile out;
  std::unique_ptr<h5::Location> root, trajs, current;
  std::string current_name;
  std::set<std::string> names;
  int64_t current_rows = 0, total_rows = 0;

  explicit Impl(const std::string& path) : where("material data set '" + path + "'"), out(path) {}
};

MaterialDataSetWriter::MaterialDataSetWriter(const std::string& path, const std::vector<std::string>& columns,
                                             const Attributes& provenance)
    : impl_(std::make_unique<Impl>(path)) {
  MaterialDataSet layout;
  layout.columns = columns;
  layout.validate(impl_->where);  // column names
  impl_->columns = columns;
  impl_->root = std::make_unique<h5::Location>(h5::create_file(impl_->out.temp_path()));
  const h5::Location& root = *impl_->root;
  h5::write_schema(root, kMaterialDatasetFormat, kMaterialDatasetSchemaVersion);
  root.write_attr("columns", join(columns));
  root.write_attr("created_by", std::string("grainlab ") + version());
  h5::Location prov = root.create_group("provenance");
  for (const auto& a : provenance) prov.write_attr(a.first, a.second);
  impl_->trajs = std::make_unique<h5::Location>(root.create_group("trajectories"));
}

MaterialDataSetWriter::~MaterialDataSetWriter() = default;

void MaterialDataSetWriter::begin_trajectory(const std::string& name, const Attributes& attributes) {
  Impl& w = *impl_;
  require(w.trajs != nullptr, w.where, ": writer already committed");
  require(valid_name(name, true), w.where, ": invalid trajectory name '", name,
          "' (letters, digits, '_', '.', '-' only)");
  require(w.names.insert(name).second, w.where, ": trajectory '", name, "' appears twice");
  for (const auto& a : attributes)
    require(a.first != kOrderAttr && !a.first.empty(), w.where, ": trajectory '", name, "' attribute name '",
            a.first, "' is reserved or empty");
  w.current.reset();
  w.current = std::make_unique<h5::Location>(w.trajs->create_group(name));
  w.current->write_attr(kOrderAttr, static_cast<int64_t>(w.names.size() - 1));
  for (const auto& a : attributes) w.current->write_attr(a.first, a.second);
  h5::create_extendible_rows(*w.current, "states", static_cast<int64_t>(w.columns.size()), {});
  w.current_name = name;
  w.current_rows = 0;
}

void MaterialDataSetWriter::append_rows(const std::vector<double>& values) {
  Impl& w = *impl_;
  require(w.current != nullptr, w.where, ": append_rows before begin_trajectory");
  check_rows(w.columns, w.where, w.current_name, values, w.current_rows);
  w.current_rows = h5::append_rows(*w.current, "states", values);
  w.total_rows += static_cast<int64_t>(values.size() / w.columns.size());
}

int64_t MaterialDataSetWriter::total_rows() const { return impl_->total_rows; }

void MaterialDataSetWriter::commit() {
  Impl& w = *impl_;
  require(w.root != nullptr, w.where, ": writer already committed");
  w.current.reset();
  w.trajs.reset();
  // Checked close: a failed write throws here (the temporary is removed, no rename).
  std::unique_ptr<h5::Location> root = std::move(w.root);
  root->close();
  w.out.commit();
}

void write_material_dataset(const std::string& path, const MaterialDataSet& ds) {
  ds.validate("material data set '" + path + "'");
  MaterialDataSetWriter w(path, ds.columns, ds.provenance);
  for (const auto& t : ds.trajectories) {
    w.begin_trajectory(t.name, t.attributes);
    w.append_rows(t.values);
  }
  w.commit();
}

namespace {

// The trajectory groups of an open file in data-set order (their `index` attribute).
std::vector<std::string> ordered_trajectory_groups(const h5::Location& trajs) {
  std::vector<std::pair<int64_t, std::string>> ordered;
  for (const std::string& name : trajs.children()) {
    h5::Location g = trajs.open_group(name);
    const int64_t order =
        g.has_attr(kOrderAttr) ? g.read_attr_int(kOrderAttr) : static_cast<int64_t>(ordered.size());
    ordered.emplace_back(order, name);
  }
  std::stable_sort(ordered.begin(), ordered.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> names;
  for (auto& o : ordered) names.push_back(o.second);
  return names;
}

}  // namespace

int64_t MaterialDataSetHeader::total_rows() const {
  int64_t n = 0;
  for (int64_t r : rows) n += r;
  return n;
}

MaterialDataSetHeader read_material_dataset_header(const std::string& path) {
  const std::string where = "material data set '" + path + "'";
  h5::Location root = h5::open_file(path);
  h5::check_schema(root, kMaterialDatasetFormat, kMaterialDatasetSchemaVersion);
  MaterialDataSetHeader h;
  MaterialDataSet& ds = h.layout;
  require(root.has_attr("columns"), where, ": missing root attribute 'columns'");
  ds.columns = split(root.read_attr_string("columns"));
  if (root.has("provenance")) ds.provenance = read_attributes(root.open_group("provenance"), {});
  require(root.has("trajectories"), where, ": missing group /trajectories");
  h5::Location trajs = root.open_group("trajectories");
  for (const std::string& name : ordered_trajectory_groups(trajs)) {
    h5::Location g = trajs.open_group(name);
    const std::vector<hsize_t> shape = g.shape("states");
    require(shape.size() == 2 && shape[1] == ds.columns.size(), where, ": trajectory '", name,
            "' has states of shape ",
            shape.size() == 2 ? cat(shape[0], " x ", shape[1]) : cat("rank ", shape.size()),
            ", expected rows x ", ds.columns.size(), " (columns: ", join(ds.columns), ")");
    ds.add_trajectory(name, {}, read_attributes(g, {kOrderAttr}));
    h.rows.push_back(static_cast<int64_t>(shape[0]));
  }
  ds.validate(where);  // column names (no values yet)
  return h;
}

void stream_material_rows(const std::string& path, const MaterialDataSetHeader& header, int64_t block_rows,
                          const MaterialRowBlock& sink) {
  const std::string where = "material data set '" + path + "'";
  require(block_rows > 0, "stream_material_rows: block_rows must be positive (got ", block_rows, ")");
  h5::Location trajs = h5::open_file(path).open_group("trajectories");
  std::vector<double> block;
  for (size_t t = 0; t < header.layout.trajectories.size(); ++t) {
    const std::string& name = header.layout.trajectories[t].name;
    h5::Location g = trajs.open_group(name);
    for (int64_t first = 0; first < header.rows[t]; first += block_rows) {
      const int64_t count = std::min(block_rows, header.rows[t] - first);
      g.read_rows("states", static_cast<hsize_t>(first), static_cast<hsize_t>(count), block);
      check_rows(header.layout.columns, where, name, block, first);
      sink(t, first, count, block);
    }
  }
}

MaterialDataSet read_material_dataset(const std::string& path) {
  const std::string where = "material data set '" + path + "'";
  MaterialDataSetHeader h = read_material_dataset_header(path);
  MaterialDataSet ds = std::move(h.layout);
  h5::Location trajs = h5::open_file(path).open_group("trajectories");
  for (Trajectory& t : ds.trajectories) t.values = trajs.open_group(t.name).read<double>("states");
  ds.validate(where);
  return ds;
}

int64_t append_material_rows(const std::string& path, const std::string& name,
                             const std::vector<double>& values, const Attributes& attributes) {
  const std::string where = "material data set '" + path + "'";
  h5::Location root = h5::open_file_rw(path);
  h5::check_schema(root, kMaterialDatasetFormat, kMaterialDatasetSchemaVersion);
  const std::vector<std::string> columns = split(root.read_attr_string("columns"));
  require(valid_name(name, true), where, ": invalid trajectory name '", name, "'");
  h5::Location trajs = root.open_group("trajectories");
  if (!trajs.has(name)) {
    check_rows(columns, where, name, values, 0);
    const int64_t index = static_cast<int64_t>(trajs.children().size());
    h5::Location g = trajs.create_group(name);
    g.write_attr(kOrderAttr, index);
    for (const auto& a : attributes) {
      require(a.first != kOrderAttr && !a.first.empty(), where, ": attribute name '", a.first,
              "' is reserved or empty");
      g.write_attr(a.first, a.second);
    }
    h5::create_extendible_rows(g, "states", static_cast<int64_t>(columns.size()), values);
    root.close();
    return static_cast<int64_t>(values.size() / columns.size());
  }
  h5::Location g = trajs.open_group(name);
  const std::vector<hsize_t> shape = g.shape("states");
  require(shape.size() == 2 && shape[1] == columns.size(), where, ": trajectory '", name,
          "' has a wrong shape");
  check_rows(columns, where, name, values, static_cast<int64_t>(shape[0]));
  const int64_t rows = h5::append_rows(g, "states", values);
  root.close();
  return rows;
}

}  // namespace io
}  // namespace grainlab
