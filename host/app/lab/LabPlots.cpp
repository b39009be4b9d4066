#include "host/app/lab/LabPlots.hpp"

#include <algorithm>

#include "host/viz/Plot2D.hpp"

namespace grainlab {
namespace lab {

std::vector<std::string> write_lab_plots(const TimeSeries& ts, const std::vector<std::string>& compression,
                                         const std::vector<std::string>& skip, const std::string& dir) {
  std::vector<std::string> written;
  const auto percent = [](std::vector<double> v, double sign) {
    for (double& x : v) x *= 100.0 * sign;
    return v;
  };
  if (!compression.empty()) {
    std::vector<viz::PlotSeries> ratio, vol;
    int k = 0;
    for (const std::string& s : compression) {
      // Axial strain compression positive (-eps_zz); volumetric strain eps_v as in the
      // time series and the manifest (dilation positive).
      const std::vector<double> ea = percent(ts.values("eps_zz", s), -1.0);
      const std::vector<double> p = ts.values("p", s), q = ts.values("q", s);
      std::vector<double> qp(p.size());
      for (size_t i = 0; i < p.size(); ++i) qp[i] = p[i] > 0 ? q[i] / p[i] : 0.0;
      ratio.push_back({s, ea, qp, viz::plot_color(k)});
      vol.push_back({s, ea, percent(ts.values("eps_v", s), 1.0), viz::plot_color(k)});
      ++k;
    }
    const std::string a = dir + "/q_over_p.png", b = dir + "/volumetric_strain.png";
    viz::write_line_plot(a, ratio,
                    {"Stress ratio", "axial strain [%] (compression +)", "q / p", false, false, 800, 560});
    viz::write_line_plot(b, vol,
                    {"Volumetric strain", "axial strain [%] (compression +)",
                     "volumetric strain eps_v [%] (dilation +)", false, false, 800, 560});
    written.push_back(a);
    written.push_back(b);
  }
  std::vector<viz::PlotSeries> path, voids;
  int k = 0;
  for (const std::string& s : ts.stages()) {
    if (std::find(skip.begin(), skip.end(), s) != skip.end()) continue;
    std::vector<double> p = ts.values("p", s), q = ts.values("q", s);
    for (double& x : p) x *= 1e-3;
    for (double& x : q) x *= 1e-3;
    path.push_back({s, p, q, viz::plot_color(k)});
    voids.push_back({s, p, ts.values("void_ratio", s), viz::plot_color(k)});
    ++k;
  }
  if (!path.empty()) {
    const std::string a = dir + "/stress_path.png", b = dir + "/void_ratio.png";
    viz::write_line_plot(a, path, {"Stress path", "p [kPa]", "q [kPa]", false, false, 800, 560});
    viz::write_line_plot(b, voids, {"Compressibility", "p [kPa]", "void ratio e", false, false, 800, 560});
    written.push_back(a);
    written.push_back(b);
  }
  return written;
}

}  // namespace lab
}  // namespace grainlab
