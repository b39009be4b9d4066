#include "host/app/dd/SolutionOutput.hpp"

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

fem::VtkField element_average_field(const std::string& name, int components,
                                    const std::vector<double>& values, const std::vector<int64_t>& element,
                                    const std::vector<double>& weight, int64_t elements) {
  const size_t nc = static_cast<size_t>(components);
  require(values.size() == nc * weight.size() && element.size() == weight.size(), "internal: field '", name,
          "' has ", values.size(), " values for ", weight.size(), " points of ", components, " components");
  fem::VtkField f{name, components, std::vector<double>(nc * static_cast<size_t>(elements), 0.0)};
  std::vector<double> wsum(static_cast<size_t>(elements), 0.0);
  for (size_t e = 0; e < weight.size(); ++e) {
    const size_t el = static_cast<size_t>(element[e]);
    for (size_t c = 0; c < nc; ++c) f.values[nc * el + c] += weight[e] * values[nc * e + c];
    wsum[el] += weight[e];
  }
  for (size_t el = 0; el < wsum.size(); ++el) {
    const double inv = wsum[el] > 0 ? 1.0 / wsum[el] : 0.0;
    for (size_t c = 0; c < nc; ++c) f.values[nc * el + c] *= inv;
  }
  return f;
}

fem::VtkField nodal_vector_field(const std::string& name, const Eigen::VectorXd& dofs, int64_t nodes,
                                 int stride, int offset, int count, int first) {
  fem::VtkField f{name, 3, std::vector<double>(static_cast<size_t>(3 * nodes), 0.0)};
  for (int64_t n = 0; n < nodes; ++n)
    for (int c = 0; c < count; ++c)
      f.values[static_cast<size_t>(3 * n + first + c)] = dofs[n * stride + offset + c];
  return f;
}

std::vector<std::string> step_file_names(int step) {
  char mesh_file[64], points_file[64];
  std::snprintf(mesh_file, sizeof mesh_file, "mesh_%05d.vtu", step);
  std::snprintf(points_file, sizeof points_file, "points_%05d.vtu", step);
  return {mesh_file, points_file};
}

std::vector<std::string> write_step_fields(const std::string& dir, int step, const fem::Mesh& mesh,
                                           const fem::MaterialPoints& mp, const FixedPointSolver& solver) {
  const DataPoints& data = solver.assigner().data();
  const int64_t m = mp.count();
  const std::vector<double> dist = solver.local_distance();
  // Material-point fields.
  fem::VtkField ps{"strain", 6, {}}, pt{"stress", 6, {}}, pa{"data_id", 1, {}}, ptr{"data_trajectory", 1, {}},
      pd{"local_distance", 1, dist}, pD{"dissipation", 1, {}}, pw{"weight", 1, mp.weight};
  for (int64_t e = 0; e < m; ++e) {
    const Vec6& eps = solver.strain()[static_cast<size_t>(e)];
    const Vec6& sig = solver.stress()[static_cast<size_t>(e)];
    for (int c = 0; c < 6; ++c) {
      ps.values.push_back(eps[c]);
      pt.values.push_back(sig[c]);
    }
    const int64_t id = solver.assignment()[static_cast<size_t>(e)];
    pa.values.push_back(static_cast<double>(id));
    ptr.values.push_back(static_cast<double>(data.trajectory[static_cast<size_t>(id)]));
    pD.values.push_back(solver.history()[static_cast<size_t>(e)].D_accumulated);
  }
  const int64_t ne = mesh.element_count();
  const std::vector<std::string> files = step_file_names(step);
  fem::write_vtu_mesh(
      dir + "/" + files[0], mesh,
      {nodal_vector_field("displacement", solver.displacement(), mesh.node_count(), mesh.dim, 0, mesh.dim)},
      {element_average_field("strain", 6, ps.values, mp.element, mp.weight, ne),
       element_average_field("stress", 6, pt.values, mp.element, mp.weight, ne),
       element_average_field("local_distance", 1, dist, mp.element, mp.weight, ne)});
  fem::write_vtu_points(dir + "/" + files[1], mp.position, {ps, pt, pa, ptr, pd, pD, pw});
  return files;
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
  std::map<int, viz::PlotSeries> by_step;
  for (const auto& r : records) {
    viz::PlotSeries& s = by_step[r.step];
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
  std::vector<viz::PlotSeries> series;
  bool any = false;
  for (size_t i = 0; i < pick.size(); ++i) {
    viz::PlotSeries s = by_step[pick[i]];
    s.label = cat("step ", pick[i]);
    s.color = viz::plot_color(static_cast<int>(i));
    s.markers = true;
    for (double y : s.y) any = any || std::isfinite(y);
    series.push_back(s);
  }
  if (!any) return;  // exact solution at every iteration: nothing to draw on a log axis
  viz::PlotOptions o;
  o.title = "data-driven convergence";
  o.x_label = "iteration";
  o.y_label = "relative global distance d/|z|";
  o.log_y = true;
  viz::write_line_plot(path, series, o);
}

}  // namespace dd
}  // namespace grainlab
