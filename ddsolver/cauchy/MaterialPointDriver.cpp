#include "ddsolver/cauchy/MaterialPointDriver.hpp"

#include <cmath>

#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"

namespace grainlab {
namespace dd {

std::vector<Vec6> linear_cycle_path(const Vec6& direction, double peak, double end, double step) {
  require(std::isfinite(peak) && std::isfinite(end) && std::isfinite(step) && step > 0,
          "material-point path: need a positive step and finite peak/end");
  require(direction.norm() > 0, "material-point path: zero direction");
  // Checked before the casts: a step of 2^-32 of the peak must not wrap to one step.
  const int n_up = static_cast<int>(checked_count(std::round(std::abs(peak) / step), 1000000,
                                                  "material-point path: steps |peak| / step", "at most 1e6"));
  const int n_down = static_cast<int>(checked_count(std::round(std::abs(peak - end) / step), 1000000,
                                                    "material-point path: steps |peak - end| / step", "at most 1e6"));
  require(n_up >= 1 && n_up + n_down <= 1000000, "material-point path: ", n_up + n_down,
          " steps (need 1 to 1e6; check peak/end/step)");
  std::vector<Vec6> p;
  for (int i = 1; i <= n_up; ++i) p.push_back(direction * (peak * i / n_up));
  for (int i = 1; i <= n_down; ++i) p.push_back(direction * (peak + (end - peak) * i / n_down));
  return p;
}

std::vector<DriverStep> drive_material_point(DataAssigner& assigner, const Metric& metric, DrivingMode mode,
                                             const std::vector<Vec6>& path) {
  const DataPoints& data = assigner.data();
  std::vector<HistoryState> hist{initial_history_state(data)};
  std::vector<int64_t> assignment{-1};
  std::vector<double> sqd(1);
  std::vector<DriverStep> out;
  for (size_t k = 0; k < path.size(); ++k) {
    const Vec6& x = path[k];
    for (int c = 0; c < 6; ++c)
      require(std::isfinite(x[c]), "material-point driver: path step ", k, " is not finite");
    const std::vector<Vec6> eps{mode == DrivingMode::Strain ? x : Vec6::Zero()};
    const std::vector<Vec6> sig{mode == DrivingMode::Stress ? x : Vec6::Zero()};
    assigner.assign(eps, sig, hist, assignment, sqd);
    const int64_t id = assignment[0];
    DriverStep s;
    s.imposed = x;
    s.data_id = id;
    s.trajectory = data.trajectory[static_cast<size_t>(id)];
    s.row = data.row[static_cast<size_t>(id)];
    s.eps = data.strain(id);
    s.sig = data.stress(id);
    s.distance = mode == DrivingMode::Strain ? (metric.strain_coordinates(x - s.eps)).norm()
                                             : (metric.stress_coordinates(x - s.sig)).norm();
    const HistoryState& h = hist[0];
    if (data.has_energy()) {
      s.A = data.A[static_cast<size_t>(id)];
      s.D = data.D[static_cast<size_t>(id)];
      s.dD = dissipation_increment(h.eps, h.sig, h.A, s.eps, s.sig, s.A);
    }
    s.D_accumulated = h.D_accumulated + s.dD;
    hist[0] = history_state_of(data, id, s.D_accumulated);
    out.push_back(s);
  }
  return out;
}

}  // namespace dd
}  // namespace grainlab
