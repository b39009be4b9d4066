/// \file CampaignSeries.cpp
/// \brief Campaign series files (see CampaignSeries.hpp).
#include "host/app/lab/CampaignSeries.hpp"

#include <cmath>

#include "host/common/Error.hpp"
#include "host/common/Version.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/io/Hdf5.hpp"

namespace grainlab {
namespace lab {

const std::vector<std::string>& campaign_columns() {
  static const std::vector<std::string> c = {
      "step",      "time",      "eps_xx",    "eps_yy",    "eps_zz",     "eps_yz",     "eps_xz",
      "eps_xy",    "eps_v",     "eps_q",     "sig_xx",    "sig_yy",     "sig_zz",     "sig_yz",
      "sig_xz",    "sig_xy",    "p",         "q",         "void_ratio", "coordination", "mechanical_coordination",
      "fabric_xx", "fabric_yy", "fabric_zz", "fabric_yz", "fabric_xz",  "fabric_xy",  "kinetic_energy",
      "elastic_energy", "friction_dissipation", "segment", "path_end", "wall_sig_xx", "wall_sig_yy", "wall_sig_zz"};
  return c;
}

std::vector<double> campaign_row(const PathRow& r, const dem::DemEnergyReport& e) {
  // Strain components from the row-major cell strain (tensor components, extension +).
  const std::array<double, 6> eps = {r.strain[0], r.strain[4], r.strain[8], r.strain[5], r.strain[2], r.strain[1]};
  const double ev = eps[0] + eps[1] + eps[2];
  double ee = 0;  // e : e of the deviatoric strain
  for (int a = 0; a < 3; ++a) ee += (eps[a] - ev / 3.0) * (eps[a] - ev / 3.0);
  for (int a = 3; a < 6; ++a) ee += 2.0 * eps[a] * eps[a];
  std::vector<double> row = {static_cast<double>(r.step), r.time};
  row.insert(row.end(), eps.begin(), eps.end());
  row.push_back(ev);
  row.push_back(std::sqrt(2.0 / 3.0 * ee));
  row.insert(row.end(), r.stress.begin(), r.stress.end());
  row.push_back(r.pressure);
  row.push_back(r.deviatoric);
  row.push_back(r.void_ratio);
  row.push_back(r.coordination);
  row.push_back(r.micro.mechanical_coordination);
  row.insert(row.end(), r.micro.fabric.begin(), r.micro.fabric.end());
  row.push_back(e.kinetic());
  row.push_back(e.elastic);
  row.push_back(e.friction);
  row.push_back(r.segment);
  row.push_back(r.path_end ? 1.0 : 0.0);
  row.insert(row.end(), r.wall_stress.begin(), r.wall_stress.end());
  return row;
}

void write_campaign_series(const std::string& path, const CampaignSeries& s) {
  const size_t nc = campaign_columns().size(), nm = s.material_columns.size();
  io::AtomicFile out(path);
  {
    io::h5::Location root = io::h5::create_file(out.temp_path());
    io::h5::write_schema(root, kCampaignSeriesFormat, kCampaignSeriesVersion);
    root.write_attr("created_by", "grainlab " + version());
    root.write_attr("columns", static_cast<int64_t>(nc));
    root.write_attr("material_columns", static_cast<int64_t>(nm));
    root.write_attr("specimens", static_cast<int64_t>(s.specimens.size()));
    io::h5::write_strings(root, "column_names", campaign_columns());
    io::h5::write_strings(root, "material_column_names", s.material_columns);
    std::vector<std::string> names;
    for (const SpecimenSeries& x : s.specimens) names.push_back(x.name);
    io::h5::write_strings(root, "specimen_names", names);
    const io::h5::Location all = root.create_group("specimens");
    for (const SpecimenSeries& x : s.specimens) {
      require(x.values.size() % nc == 0 && (nm == 0 ? x.material.empty() : x.material.size() == x.rows() * nm),
              "campaign series '", path, "': specimen '", x.name, "' holds partial rows");
      const io::h5::Location g = all.create_group(x.name);
      g.write_attr("path", x.path);
      g.write_attr("base", static_cast<int64_t>(x.base));
      g.write_attr("batch", static_cast<int64_t>(x.batch));
      g.write_attr("trajectory_id", x.trajectory_id);
      g.write_attr("status", x.status);
      g.write_attr("rows", static_cast<int64_t>(x.rows()));
      std::vector<std::string> keys, values;
      for (const auto& kv : x.attributes) {
        keys.push_back(kv.first);
        values.push_back(kv.second);
      }
      g.write_attr("attributes", static_cast<int64_t>(keys.size()));
      io::h5::write_strings(g, "attribute_keys", keys);
      io::h5::write_strings(g, "attribute_values", values);
      if (x.rows() == 0) continue;
      g.write<double>("values", x.values, {static_cast<hsize_t>(x.rows()), static_cast<hsize_t>(nc)});
      if (nm > 0) g.write<double>("material", x.material, {static_cast<hsize_t>(x.rows()), static_cast<hsize_t>(nm)});
    }
    root.close();
  }
  out.commit();
}

CampaignSeries read_campaign_series(const std::string& path) {
  const io::h5::Location root = io::h5::open_file(path);
  io::h5::check_schema(root, kCampaignSeriesFormat, kCampaignSeriesVersion);
  const int64_t nc = root.read_attr_int("columns"), nm = root.read_attr_int("material_columns");
  require(io::h5::read_strings(root, "column_names", nc) == campaign_columns(), "campaign series '", path,
          "': its columns are not those of this grainlab");
  CampaignSeries s;
  s.material_columns = io::h5::read_strings(root, "material_column_names", nm);
  const int64_t n = root.read_attr_int("specimens");
  require(n >= 0 && n <= 100000000, "campaign series '", path, "': ", n, " specimens");
  const std::vector<std::string> names = io::h5::read_strings(root, "specimen_names", n);
  const io::h5::Location all = root.open_group("specimens");
  for (const std::string& name : names) {
    const io::h5::Location g = all.open_group(name);
    SpecimenSeries x;
    x.name = name;
    x.path = g.read_attr_string("path");
    x.base = static_cast<int>(g.read_attr_int("base"));
    x.batch = static_cast<int>(g.read_attr_int("batch"));
    x.trajectory_id = g.read_attr_int("trajectory_id");
    x.status = g.read_attr_string("status");
    const int64_t na = g.read_attr_int("attributes");
    const std::vector<std::string> keys = io::h5::read_strings(g, "attribute_keys", na),
                                   values = io::h5::read_strings(g, "attribute_values", na);
    for (int64_t k = 0; k < na; ++k) x.attributes.emplace_back(keys[k], values[k]);
    const int64_t rows = g.read_attr_int("rows");
    if (rows > 0) {
      x.values = io::h5::read_shaped<double>(g, "values", {rows, nc});
      if (nm > 0) x.material = io::h5::read_shaped<double>(g, "material", {rows, nm});
    }
    s.specimens.push_back(std::move(x));
  }
  return s;
}

}  // namespace lab
}  // namespace grainlab
