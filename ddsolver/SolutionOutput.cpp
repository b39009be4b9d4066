#include "ddsolver/SolutionOutput.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "host/common/Error.hpp"
#include "host/fem/VtkWriter.hpp"
#include "host/viz/Plot2D.hpp"

namespace grainlab {
namespace dd {

std::vector<std::string> write_step_fields(const std::string& dir, int step, const fem::Mesh& mesh,
                                           const fem::MaterialPoints& mp, const FixedPointSolver& solver) {
  const DataPoints& data = solver.assigner().data();
  const int64_t m = mp.count(), ne = mesh.element_count(), nn = mesh.node_count();
  const int d = mesh.dim;
  const std::vector<double> dist = solver.local_distance();
  // Nodal displacement (3 components for ParaView).
  fem::VtkField u{"displacement", 3, std::vector<double>(static_cast<size_t>(3 * nn), 0.0)};
  for (int64_t n = 0; n < nn; ++n)
    for (int c = 0; c < d; ++c) u.values[static_cast<size_t>(3 * n + c)] = solver.displacement()[n * d + c];
  // Element averages (weighted) of the material-point fields.
  fem::VtkField es{"strain", 6, std::vector<double>(static_cast<size_t>(6 * ne), 0.0)};
  fem::VtkField ss{"stress", 6, std::vector<double>(static_cast<size_t>(6 * ne), 0.0)};
  fem::VtkField ed{"local_distance", 1, std::vector<double>(static_cast<size_t>(ne), 0.0)};
  std::vector<double> wsum(static_cast<size_t>(ne), 0.0);
  // Material-point fields.
  fem::VtkField ps{"strain", 6, {}}, pt{"stress", 6, {}}, pa{"data_id", 1, {}}, ptr{"data_trajectory", 1, {}},
      pd{"local_distance", 1, {}}, pD{"dissipation", 1, {}}, pw{"weight", 1, {}};
  std::vector<double> xyz;
  for (int64_t e = 0; e < m; ++e) {
    const size_t el = static_cast<size_t>(mp.element[static_cast<size_t>(e)]);
    const double w = mp.weight[static_cast<size_t>(e)];
    const Vec6& eps = solver.strain()[static_cast<size_t>(e)];
    const Vec6& sig = solver.stress()[static_cast<size_t>(e)];
    for (int c = 0; c < 6; ++c) {
      es.values[6 * el + c] += w * eps[c];
      ss.values[6 * el + c] += w * sig[c];
      ps.values.push_back(eps[c]);
      pt.values.push_back(sig[c]);
    }
    ed.values[el] += w * dist[static_cast<size_t>(e)];
    wsum[el] += w;
    const int64_t id = solver.assignment()[static_cast<size_t>(e)];
    pa.values.push_back(static_cast<double>(id));
    ptr.values.push_back(static_cast<double>(data.trajectory[static_cast<size_t>(id)]));
    pd.values.push_back(dist[static_cast<size_t>(e)]);
    pD.values.push_back(solver.history()[static_cast<size_t>(e)].D_accumulated);
    pw.values.push_back(w);
    for (int c = 0; c < 3; ++c) xyz.push_back(mp.position[static_cast<size_t>(3 * e + c)]);
  }
  for (size_t el = 0; el < static_cast<size_t>(ne); ++el) {
    const double inv = wsum[el] > 0 ? 1.0 / wsum[el] : 0.0;
    for (int c = 0; c < 6; ++c) {
      es.values[6 * el + c] *= inv;
      ss.values[6 * el + c] *= inv;
    }
    ed.values[el] *= inv;
  }
  char name[64];
  std::snprintf(name, sizeof name, "mesh_%05d.vtu", step);
  const std::string mesh_file = name;
  std::snprintf(name, sizeof name, "points_%05d.vtu", step);
  const std::string points_file = name;
  fem::write_vtu_mesh(dir + "/" + mesh_file, mesh, {u}, {es, ss, ed});
  fem::write_vtu_points(dir + "/" + points_file, xyz, {ps, pt, pa, ptr, pd, pD, pw});
  return {mesh_file, points_file};
}

std::string convergence_csv(const std::vector<IterationRecord>& records) {
  std::ostringstream os;
  os.precision(10);
  os << "step,iteration,changed,global_distance,relative_distance,solve_ms,search_ms\n";
  for (const auto& r : records)
    os << r.step << "," << r.iteration << "," << r.changed << "," << r.global_distance << ","
       << r.relative_distance << "," << r.solve_ms << "," << r.search_ms << "\n";
  return os.str();
}

void write_convergence_plot(const std::string& path, const std::vector<IterationRecord>& records) {
  std::map<int, PlotSeries> by_step;
  for (const auto& r : records) {
    PlotSeries& s = by_step[r.step];
    s.x.push_back(r.iteration);
    s.y.push_back(r.relative_distance > 0 ? r.relative_distance : NAN);
  }
  std::vector<int> steps;
  for (const auto& kv : by_step) steps.push_back(kv.first);
  std::vector<int> pick;
  const size_t n = steps.size();
  const size_t shown = std::min<size_t>(10, n);
  for (size_t i = 0; i < shown; ++i) pick.push_back(steps[shown == 1 ? 0 : i * (n - 1) / (shown - 1)]);
  pick.erase(std::unique(pick.begin(), pick.end()), pick.end());
  std::vector<PlotSeries> series;
  bool any = false;
  for (size_t i = 0; i < pick.size(); ++i) {
    PlotSeries s = by_step[pick[i]];
    s.label = cat("step ", pick[i]);
    s.color = plot_color(static_cast<int>(i));
    s.markers = true;
    for (double y : s.y) any = any || std::isfinite(y);
    series.push_back(s);
  }
  if (!any) return;  // exact solution at every iteration: nothing to draw on a log axis
  PlotOptions o;
  o.title = "data-driven convergence";
  o.x_label = "iteration";
  o.y_label = "relative global distance d/|z|";
  o.log_y = true;
  write_line_plot(path, series, o);
}

}  // namespace dd
}  // namespace grainlab
