#include "ddsolver/core/DataPoints.hpp"

#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {

namespace {

// Which columns of a data set the parametrization needs, and the copy of rows into the
// solver's arrays; shared by the in-memory and the streaming gather.
struct DataPointGather {
  int col[12];
  int colA = -1, colD = -1;
  std::vector<int> qcol;
  size_t nc = 0;

  DataPointGather(const io::MaterialDataSet& layout, const HistorySpec& history, const Metric& metric,
                  const std::string& where, DataPoints& d)
      : nc(layout.columns.size()) {
    const std::vector<std::string>& names = io::cauchy_state_columns();
    for (int c = 0; c < 12; ++c) col[c] = layout.require_column(names[static_cast<size_t>(c)], where);
    if (history.mode == HistoryMode::Energy) {
      colA = layout.require_column(history.free_energy_column, where + " (energy-based history)");
      colD = layout.require_column(history.dissipation_column, where + " (energy-based history)");
    }
    if (history.mode == HistoryMode::InternalVariables) {
      require(!history.groups.empty(), where,
              ": internal-variable history needs at least one group of columns");
      for (const auto& g : history.groups) {
        require(!g.columns.empty(), where, ": internal-variable group '", g.name, "' has no columns");
        require(std::isfinite(g.weight), where, ": internal-variable group '", g.name,
                "' has a non-finite weight");
        const double w = g.weight > 0 ? g.weight : std::sqrt(metric.scale());
        for (const auto& c : g.columns) {
          qcol.push_back(layout.require_column(c, where + " (internal-variable group '" + g.name + "')"));
          d.q_weight.push_back(w);
        }
      }
    }
    d.nq = static_cast<int>(qcol.size());
    for (const io::Trajectory& tr : layout.trajectories) d.trajectory_names.push_back(tr.name);
  }

  void reserve(DataPoints& d, int64_t total, const std::string& where, size_t trajectories) const {
    d.n = total;
    require(d.n > 0, where, ": the material data set is empty (", trajectories, " trajectories, no rows)");
    const size_t n = static_cast<size_t>(d.n);
    d.eps.reserve(6 * n);
    d.sig.reserve(6 * n);
    if (colA >= 0) {
      d.A.reserve(n);
      d.D.reserve(n);
    }
    d.q.reserve(qcol.size() * n);
    d.trajectory.reserve(n);
    d.row.reserve(n);
  }

  // Rows [first, first + count) of trajectory t, all columns, row-major.
  void add(DataPoints& d, size_t t, int64_t first, int64_t count, const double* values) const {
    for (int64_t r = 0; r < count; ++r) {
      const double* v = values + static_cast<size_t>(r) * nc;
      for (int c = 0; c < 6; ++c) d.eps.push_back(v[col[c]]);
      for (int c = 6; c < 12; ++c) d.sig.push_back(v[col[c]]);
      if (colA >= 0) {
        d.A.push_back(v[colA]);
        d.D.push_back(v[colD]);
      }
      for (int c : qcol) d.q.push_back(v[c]);
      d.trajectory.push_back(static_cast<int32_t>(t));
      d.row.push_back(first + r);
    }
  }
};

}  // namespace

DataPoints gather_data_points(const io::MaterialDataSet& ds, const HistorySpec& history, const Metric& metric,
                              const std::string& where) {
  ds.validate(where);
  DataPoints d;
  const DataPointGather g(ds, history, metric, where, d);
  g.reserve(d, ds.total_rows(), where, ds.trajectories.size());
  for (size_t t = 0; t < ds.trajectories.size(); ++t)
    g.add(d, t, 0, ds.rows(t), ds.trajectories[t].values.data());
  return d;
}

DataPoints read_data_points(const std::string& path, const HistorySpec& history, const Metric& metric,
                            int64_t block_rows) {
  const std::string where = "material data set '" + path + "'";
  const io::MaterialDataSetHeader h = io::read_material_dataset_header(path);
  DataPoints d;
  const DataPointGather g(h.layout, history, metric, where, d);
  g.reserve(d, h.total_rows(), where, h.layout.trajectories.size());
  io::stream_material_rows(path, h, block_rows,
                       [&](size_t t, int64_t first, int64_t count, const std::vector<double>& values) {
                         g.add(d, t, first, count, values.data());
                       });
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
