#include "ddsolver/DataPoints.hpp"

#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {

DataPoints gather_data_points(const MaterialDataSet& ds, const HistorySpec& history, const Metric& metric,
                              const std::string& where) {
  ds.validate(where);
  const std::vector<std::string>& names = cauchy_state_columns();
  int col[12];
  for (int c = 0; c < 12; ++c) col[c] = ds.require_column(names[static_cast<size_t>(c)], where);
  const bool energy = history.mode == HistoryMode::Energy;
  const int colA =
      energy ? ds.require_column(history.free_energy_column, where + " (energy-based history)") : -1;
  const int colD =
      energy ? ds.require_column(history.dissipation_column, where + " (energy-based history)") : -1;
  std::vector<int> qcol;
  DataPoints d;
  if (history.mode == HistoryMode::InternalVariables) {
    require(!history.groups.empty(), where,
            ": internal-variable history needs at least one group of columns");
    for (const auto& g : history.groups) {
      require(!g.columns.empty(), where, ": internal-variable group '", g.name, "' has no columns");
      require(std::isfinite(g.weight), where, ": internal-variable group '", g.name,
              "' has a non-finite weight");
      const double w = g.weight > 0 ? g.weight : std::sqrt(metric.scale());
      for (const auto& c : g.columns) {
        qcol.push_back(ds.require_column(c, where + " (internal-variable group '" + g.name + "')"));
        d.q_weight.push_back(w);
      }
    }
  }
  d.nq = static_cast<int>(qcol.size());
  d.n = ds.total_rows();
  require(d.n > 0, where, ": the material data set is empty (", ds.trajectories.size(),
          " trajectories, no rows)");
  const size_t n = static_cast<size_t>(d.n), nc = ds.columns.size();
  d.eps.reserve(6 * n);
  d.sig.reserve(6 * n);
  d.trajectory.reserve(n);
  d.row.reserve(n);
  for (size_t t = 0; t < ds.trajectories.size(); ++t) {
    const Trajectory& tr = ds.trajectories[t];
    d.trajectory_names.push_back(tr.name);
    const int64_t rows = ds.rows(t);
    for (int64_t r = 0; r < rows; ++r) {
      const double* v = &tr.values[static_cast<size_t>(r) * nc];
      for (int c = 0; c < 6; ++c) d.eps.push_back(v[col[c]]);
      for (int c = 6; c < 12; ++c) d.sig.push_back(v[col[c]]);
      if (energy) {
        d.A.push_back(v[colA]);
        d.D.push_back(v[colD]);
      }
      for (int c : qcol) d.q.push_back(v[c]);
      d.trajectory.push_back(static_cast<int32_t>(t));
      d.row.push_back(r);
    }
  }
  return d;
}

HistoryState initial_history_state(const DataPoints& data) {
  HistoryState h;
  h.q.assign(static_cast<size_t>(data.nq), 0.0);
  if (data.nq == 0) return h;
  int64_t count = 0;
  for (int64_t i = 0; i < data.n; ++i) {
    if (data.row[static_cast<size_t>(i)] != 0) continue;
    for (int c = 0; c < data.nq; ++c)
      h.q[static_cast<size_t>(c)] += data.q[static_cast<size_t>(i * data.nq + c)];
    ++count;
  }
  for (double& v : h.q) v /= static_cast<double>(count);
  return h;
}

HistoryState history_state_of(const DataPoints& data, int64_t i, double D_accumulated) {
  HistoryState h;
  h.eps = data.strain(i);
  h.sig = data.stress(i);
  if (data.has_energy()) {
    h.A = data.A[static_cast<size_t>(i)];
    h.D = data.D[static_cast<size_t>(i)];
  }
  h.D_accumulated = D_accumulated;
  h.q.assign(data.q.begin() + i * data.nq, data.q.begin() + (i + 1) * data.nq);
  return h;
}

}  // namespace dd
}  // namespace grainlab
