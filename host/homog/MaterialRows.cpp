/// \file MaterialRows.cpp
/// \brief DEM material data set rows.
#include "host/homog/MaterialRows.hpp"

#include <cmath>
#include <fstream>

#include "host/common/Error.hpp"

namespace grainlab {
namespace homog {

namespace {

void add_tensor9_names(std::vector<std::string>& c, const std::string& prefix) {
  for (int i = 1; i <= 3; ++i)
    for (int j = 1; j <= 3; ++j) c.push_back(prefix + std::to_string(i) + std::to_string(j));
}

}  // namespace

const std::vector<std::string>& dem_material_columns(bool kinematics) {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> c;
    const auto six = [&](const std::string& prefix) {
      for (int k = 1; k <= 6; ++k) c.push_back(prefix + std::to_string(k));
    };
    six("eps_");
    six("sig_");
    for (const char* n : {"A", "D", "dD", "void_ratio", "packing_fraction"}) c.push_back(n);
    six("fabric_n_");
    six("fabric_fn_");
    six("fabric_ft_");
    for (const char* n : {"Z", "Z_m", "p", "q", "mean_fn", "force_scale", "sliding_fraction",
                          "mobilized_friction", "strong_fraction"})
      c.push_back(n);
    add_tensor9_names(c, "mu_");
    add_tensor9_names(c, "mucg_");
    return c;
  }();
  // Declared after `cols` and built from it: no recursive static initialization.
  static const std::vector<std::string> with = [] {
    std::vector<std::string> c = cols;
    add_tensor9_names(c, "gam_");
    add_tensor9_names(c, "kap_");
    add_tensor9_names(
        c, "tau_");  // full (non-symmetric) Love-Weber stress: with gam_, kap_, mu_ a micropolar state
    return c;
  }();
  return kinematics ? with : cols;
}

std::vector<double> dem_material_row(const MicroState& s, const std::array<double, 6>& strain_mandel) {
  std::vector<double> r;
  const auto& cols = dem_material_columns(s.kinematics);
  r.reserve(cols.size());
  const auto add6 = [&](const std::array<double, 6>& v) { r.insert(r.end(), v.begin(), v.end()); };
  add6(strain_mandel);
  add6(mandel(s.stress_sym));
  for (double v : {s.free_energy, s.dissipation, s.dissipation_increment, s.void_ratio, s.packing_fraction})
    r.push_back(v);
  add6(mandel(s.alpha_n));
  add6(mandel(s.alpha_fn));
  add6(mandel(s.alpha_ft));
  for (double v : {s.coordination, s.mechanical_coordination, s.pressure, s.deviatoric, s.mean_normal_force,
                   s.force_scale, s.sliding_fraction, s.mobilized_friction, s.strong_fraction})
    r.push_back(v);
  r.insert(r.end(), s.couple_stress_boundary.begin(), s.couple_stress_boundary.end());
  r.insert(r.end(), s.couple_stress.begin(), s.couple_stress.end());
  if (s.kinematics) {
    r.insert(r.end(), s.kinematic_strain.begin(), s.kinematic_strain.end());
    r.insert(r.end(), s.curvature.begin(), s.curvature.end());
    r.insert(r.end(), s.stress.begin(), s.stress.end());
  }
  for (size_t k = 0; k < r.size(); ++k)
    require(std::isfinite(r[k]), "dem_material_row: region ", s.region, ": column '", cols[k], "' is ", r[k],
            (s.grains == 0 ? " (the region has no grains)" : ""));
  return r;
}

int64_t append_dem_material_rows(const std::string& path, const std::string& trajectory,
                                 const std::vector<MicroState>& states,
                                 const std::vector<std::array<double, 6>>& strains,
                                 const io::Attributes& trajectory_attributes,
                                 const io::Attributes& provenance) {
  require(states.size() == strains.size(), "append_dem_material_rows: ", states.size(), " states but ",
          strains.size(), " strains for '", path, "'");
  std::vector<double> values;
  const bool kin = !states.empty() && states.front().kinematics;
  for (size_t k = 0; k < states.size(); ++k) {
    require(states[k].kinematics == kin, "append_dem_material_rows: region ", states[k].region,
            (kin ? " has no kinematic strain" : " has a kinematic strain"), ", region ",
            states.front().region, (kin ? " has one" : " has none"), " (one column set per file '", path,
            "')");
    const auto row = dem_material_row(states[k], strains[k]);
    values.insert(values.end(), row.begin(), row.end());
  }
  if (!std::ifstream(path).good()) {
    io::MaterialDataSet ds;
    ds.columns = dem_material_columns(kin);
    ds.provenance = provenance;
    ds.provenance.emplace_back("producer", "grainlab DEM homogenization (host/homog)");
    io::write_material_dataset(path, ds);
  }
  return io::append_material_rows(path, trajectory, values, trajectory_attributes);
}

}  // namespace homog
}  // namespace grainlab
