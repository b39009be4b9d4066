/// \file DemFailureDiagnosis.cpp
/// \brief The failure message of a DEM run (see DemFailureDiagnosis.hpp).
#include "host/dem/DemFailureDiagnosis.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <sstream>
#include <string>

#include "host/common/Error.hpp"
#include "host/dem/DemFailure.hpp"
#include "kernels/FailureScan.hpp"

namespace grainlab {
namespace dem {

void throw_dem_failure(const DemFailureEvidence& e) {
  const DemConfig& cfg = e.config;
  const int n = e.n_grains;
  const auto pos = [&](int g, int d) { return e.position[size_t(g) * 3 + d]; };
  const auto ori = [&](int g, int d) { return e.orientation[size_t(g) * 4 + d]; };
  const auto vel = [&](int g, int d) { return e.velocity[size_t(g) * 3 + d]; };
  const auto om = [&](int g, int d) { return e.angular_velocity[size_t(g) * 3 + d]; };
  constexpr size_t kListed = 5;
  std::vector<DemFailureGrain> grains;
  auto add = [&](int g) {
    for (const DemFailureGrain& x : grains)
      if (x.grain == g) return;
    grains.push_back({g, e.specimen[size_t(g)]});
  };
  DemFailureCause cause;
  std::ostringstream what;
  what.precision(3);
  int n_bad = 0;
  if (e.nonfinite_grain != INT_MAX) {
    cause = DemFailureCause::NonFinite;
    for (int g = 0; g < n; ++g) {
      bool ok = true;
      for (int d = 0; d < 3; ++d)
        ok = ok && finite_value(pos(g, d)) && finite_value(vel(g, d)) && finite_value(om(g, d)) &&
             finite_value(ori(g, d));
      if (ok && finite_value(ori(g, 3))) continue;
      ++n_bad;
      if (grains.size() < kListed) add(g);
    }
    what << "non-finite position, orientation or velocity";
  } else if (e.step_ratio > cfg.max_step_fraction) {
    cause = DemFailureCause::Runaway;
    add(e.step_grain);
    for (int g = 0; g < n; ++g) {
      const double vv = std::sqrt(vel(g, 0) * vel(g, 0) + vel(g, 1) * vel(g, 1) + vel(g, 2) * vel(g, 2));
      const double ww = std::sqrt(om(g, 0) * om(g, 0) + om(g, 1) * om(g, 1) + om(g, 2) * om(g, 2));
      if (std::max(vv * e.dt / e.radius[size_t(g)], ww * e.dt) <= cfg.max_step_fraction) continue;
      ++n_bad;
      if (grains.size() < kListed) add(g);
    }
    what << "runaway velocity: grain " << e.step_grain << " moves " << e.step_ratio
         << " x its bounding radius per step (bound " << cfg.max_step_fraction << ")";
  } else {
    cause = DemFailureCause::Overlap;
    const int a = e.overlap_first, b = e.overlap_second;
    add(a);
    if (b >= 0) add(b);
    n_bad = static_cast<int>(grains.size());
    what << "overlap beyond bound: a node of " << (b >= 0 ? "grain pair (" : "grain ") << a;
    if (b >= 0)
      what << ", " << b << ")";
    else
      what << " against a wall";
    what << " penetrates " << e.overlap_ratio << " x the bounding radius (bound "
         << cfg.max_penetration_fraction << ")";
  }
  // Stability limit of the listed grains: sqrt(m / k_n) with their lightest mass and
  // the stiffest law of their materials.
  double m_min = 1e300, k_max = 0.0;
  for (const DemFailureGrain& x : grains) {
    m_min = std::min(m_min, e.mass[size_t(x.grain)]);
    for (int o = 0; o < e.n_materials; ++o)
      k_max = std::max(k_max, e.law_kn[size_t(e.material[size_t(x.grain)] * e.n_materials + o)]);
  }
  const double limit = std::sqrt(m_min / k_max);
  std::ostringstream msg;
  msg.precision(3);
  msg << "DEM run failed at step " << e.steps << " (t = " << e.time << " s): " << what.str() << "; grains";
  for (size_t k = 0; k < grains.size(); ++k)
    msg << (k ? ", " : " ") << grains[k].grain << " (specimen " << grains[k].specimen << ")";
  if (n_bad > static_cast<int>(grains.size()))
    msg << " and " << (n_bad - static_cast<int>(grains.size())) << " more";
  msg << ". Probable cause: ";
  const double ratio = e.dt / limit;
  if (cause == DemFailureCause::Overlap)
    msg << "stiffness too low for the loads (k_n = " << k_max << " N/m per node) or time step too large: ";
  else
    msg << "time step too large (or stiffness too high for dt): ";
  msg << "time step " << e.dt << " s is " << ratio << "x the stability limit sqrt(m_min/k_n) = " << limit
      << " s of these grains; pairs with many contacting nodes are stiffer still. Lower config.dt_safety "
         "(now "
      << cfg.dt_safety << ") or config.dt";
  if (cause == DemFailureCause::Overlap) msg << ", or raise the materials' kn";
  msg << ".";
  throw DemFailure(cause, e.steps, e.time, std::move(grains), msg.str());
}

void validate_dem_failure_config(const DemConfig& c) {
  require(c.check_interval >= 0, "DEM setup: config.check_interval must be >= 0 (0: no checks), got ",
          c.check_interval);
  require(c.wrap_interval >= 1, "DEM setup: config.wrap_interval must be >= 1 step, got ", c.wrap_interval);
  require(c.max_step_fraction > 0.0, "DEM setup: config.max_step_fraction must be > 0, got ",
          c.max_step_fraction);
  require(c.max_penetration_fraction > 0.0, "DEM setup: config.max_penetration_fraction must be > 0, got ",
          c.max_penetration_fraction);
}

}  // namespace dem
}  // namespace grainlab
