#include "ddsolver/micropolar/MicropolarData.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "ddsolver/micropolar/MicropolarElasticity.hpp"
#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {
namespace {

/// Component names "ij" of the strain-like and curvature-like blocks in layout order.
std::vector<std::string> component_names(MicropolarDimension d, bool curvature) {
  if (d == MicropolarDimension::Spatial) return {"11", "12", "13", "21", "22", "23", "31", "32", "33"};
  if (curvature) return {"31", "32"};
  return {"11", "12", "21", "22"};
}

}  // namespace

void MicropolarDataPoints::validate(const std::string& where) const {
  const int w = layout().state();
  require(n > 0, where, ": micropolar data set is empty");
  require(static_cast<int64_t>(values.size()) == n * w, where, ": micropolar data hold ", values.size(),
          " values for ", n, " points of ", w, " components (", layout().strain, " strain, ",
          layout().curvature, " curvature, the same for stress and couple stress)");
  for (int64_t i = 0; i < n * w; ++i)
    require(std::isfinite(values[static_cast<size_t>(i)]), where, ": micropolar data point (row) ", i / w,
            " has a non-finite value in state component ", i % w);
}

std::vector<std::string> micropolar_columns(MicropolarDimension d, const MicropolarColumnNames& names) {
  std::vector<std::string> c;
  for (const std::string* prefix : {&names.strain, &names.curvature, &names.stress, &names.couple}) {
    const bool curv = prefix == &names.curvature || prefix == &names.couple;
    for (const std::string& ij : component_names(d, curv)) c.push_back(*prefix + "_" + ij);
  }
  return c;
}

MicropolarDataPoints gather_micropolar_points(const io::MaterialDataSet& ds, MicropolarDimension d,
                                              const std::string& where, const MicropolarColumnNames& names) {
  const std::vector<std::string> cols = micropolar_columns(d, names);
  std::vector<int> idx;
  for (const std::string& c : cols) {
    if (ds.column_index(c) < 0 && ds.column_index("sig_1") >= 0)
      throw Error(
          cat(where, ": material data set has no column '", c,
              "': it holds Cauchy states (eps_1..6, sig_1..6) without the micropolar strain, curvature, ",
              "stress and couple-stress columns (", names.strain, "_ij, ", names.curvature, "_ij, ",
              names.stress, "_ij, ", names.couple, "_ij) a micropolar solve needs"));
    idx.push_back(ds.require_column(c, where));
  }
  MicropolarDataPoints p;
  p.dimension = d;
  p.n = ds.total_rows();
  p.values.reserve(static_cast<size_t>(p.n) * cols.size());
  const size_t nc = static_cast<size_t>(ds.column_count());
  for (const io::Trajectory& t : ds.trajectories)
    for (size_t r = 0; r < t.values.size() / nc; ++r)
      for (int i : idx) p.values.push_back(t.values[r * nc + static_cast<size_t>(i)]);
  p.validate(where);
  return p;
}

void gather_energy_columns(const io::MaterialDataSet& ds, const HistorySpec& history, const std::string& where,
                           std::vector<double>& A, std::vector<double>& D) {
  std::string missing, all;
  for (const std::string* c : {&history.free_energy_column, &history.dissipation_column})
    if (ds.column_index(*c) < 0) missing += (missing.empty() ? "'" : ", '") + *c + "'";
  for (const std::string& c : ds.columns) all += (all.empty() ? "" : ",") + c;
  require(missing.empty(), where, ": material data set has no column ", missing,
          " (the energy-based history needs the free energy and dissipation columns [history] ",
          "free_energy_column, dissipation_column; columns: ", all, ")");
  const size_t ia = static_cast<size_t>(ds.column_index(history.free_energy_column));
  const size_t id = static_cast<size_t>(ds.column_index(history.dissipation_column));
  const size_t nc = static_cast<size_t>(ds.column_count());
  A.clear();
  D.clear();
  for (const io::Trajectory& t : ds.trajectories)
    for (size_t r = 0; r < t.values.size() / nc; ++r) {
      A.push_back(t.values[r * nc + ia]);
      D.push_back(t.values[r * nc + id]);
    }
}

void gather_internal_variables(const io::MaterialDataSet& ds, const HistorySpec& history,
                               const std::string& where, int& nq, std::vector<double>& q,
                               std::vector<double>& weights, std::vector<double>& initial) {
  require(!history.groups.empty(), where, ": internal-variable history needs at least one group of columns");
  std::vector<size_t> cols;
  weights.clear();
  for (const InternalVariableGroup& g : history.groups) {
    require(!g.columns.empty(), where, ": internal-variable group '", g.name, "' has no columns");
    require(std::isfinite(g.weight), where, ": internal-variable group '", g.name,
            "' has a non-finite weight");
    for (const std::string& c : g.columns) {
      cols.push_back(
          static_cast<size_t>(ds.require_column(c, where + " (internal-variable group '" + g.name + "')")));
      weights.push_back(g.weight);
    }
  }
  nq = static_cast<int>(cols.size());
  const size_t nc = static_cast<size_t>(ds.column_count());
  q.clear();
  initial.assign(cols.size(), 0.0);
  int64_t first_rows = 0;
  for (const io::Trajectory& t : ds.trajectories)
    for (size_t r = 0; r < t.values.size() / nc; ++r) {
      for (size_t c = 0; c < cols.size(); ++c) {
        q.push_back(t.values[r * nc + cols[c]]);
        if (r == 0) initial[c] += t.values[cols[c]];
      }
      if (r == 0) ++first_rows;
    }
  require(first_rows > 0, where, ": the material data set is empty");
  for (double& v : initial) v /= static_cast<double>(first_rows);
}

io::MaterialDataSet micropolar_dataset(const MicropolarDataPoints& points, const MicropolarColumnNames& names) {
  points.validate("micropolar data set");
  io::MaterialDataSet ds;
  ds.columns = micropolar_columns(points.dimension, names);
  ds.provenance = {{"generator", "micropolar"},
                   {"dimension", points.dimension == MicropolarDimension::Plane ? "2" : "3"}};
  ds.add_trajectory("grid", points.values);
  return ds;
}

MicropolarDataPoints micropolar_plane_grid_points(const MicropolarModuli& moduli, PlaneCondition plane,
                                                  const MicropolarPlaneGrid& grid) {
  require(grid.n >= 1, "micropolar grid: points per dimension must be >= 1, got ", grid.n);
  for (size_t i = 0; i < 6; ++i)
    require(std::isfinite(grid.lo[i]) && std::isfinite(grid.hi[i]) && grid.hi[i] >= grid.lo[i],
            "micropolar grid: bad range [", grid.lo[i], ", ", grid.hi[i], "] in dimension ", i);
  const double total = std::pow(static_cast<double>(grid.n), 6.0);
  require(total <= 5e7, "micropolar grid: ", grid.n, "^6 points exceed the 5e7 limit");
  // The material law (not a metric): C, D of the given plane condition, inverted.
  validate_micropolar_moduli(moduli, MicropolarDimension::Plane, "micropolar grid: material moduli");
  const Eigen::Matrix4d Cinv = micropolar_C(moduli, MicropolarDimension::Plane, plane).inverse();
  const Eigen::Matrix2d Dinv = micropolar_D(moduli, MicropolarDimension::Plane).inverse();
  MicropolarDataPoints p;
  p.dimension = MicropolarDimension::Plane;
  p.n = static_cast<int64_t>(total);
  p.values.resize(static_cast<size_t>(p.n) * 12);
  std::array<double, 6> axis_step{};
  for (size_t i = 0; i < 6; ++i) axis_step[i] = grid.n == 1 ? 0.0 : (grid.hi[i] - grid.lo[i]) / (grid.n - 1);
#pragma omp parallel for schedule(static) if (p.n > 4096)
  for (int64_t r = 0; r < p.n; ++r) {
    double s[6];
    int64_t rem = r;
    for (size_t i = 0; i < 6; ++i) {
      const int64_t k = rem % grid.n;
      rem /= grid.n;
      s[i] =
          grid.n == 1 ? 0.5 * (grid.lo[i] + grid.hi[i]) : grid.lo[i] + axis_step[i] * static_cast<double>(k);
    }
    double* v = &p.values[static_cast<size_t>(r) * 12];
    const Eigen::Map<const Eigen::Vector4d> sigma(s);
    const Eigen::Map<const Eigen::Vector2d> mu(s + 4);
    Eigen::Map<Eigen::Vector4d> eps(v);
    Eigen::Map<Eigen::Vector2d> kappa(v + 4);
    eps = Cinv * sigma;
    kappa = Dinv * mu;
    for (int c = 0; c < 6; ++c) v[6 + c] = s[c];
  }
  return p;
}

}  // namespace dd
}  // namespace grainlab
