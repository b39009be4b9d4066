#include "host/lab/TriaxialSummary.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "host/common/Error.hpp"

namespace grainlab {
namespace lab {
namespace {

constexpr double kDeg = 180.0 / M_PI;

double stress_ratio(double sa, double sr) {
  const double p = (sa + 2.0 * sr) / 3.0, q = std::fabs(sa - sr);
  return p > 0 ? q / p : 0.0;
}

/// Least-squares slope of y over x for points with x in [x0, x1).
bool slope(const std::vector<double>& x, const std::vector<double>& y, double x0, double x1, double& s) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    if (x[i] < x0 || x[i] >= x1) continue;
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
    ++n;
  }
  if (n < 3) return false;
  const double d = n * sxx - sx * sx;
  if (!(std::fabs(d) > 0)) return false;
  s = (n * sxy - sx * sy) / d;
  return true;
}

}  // namespace

TriaxialFigures summarize_triaxial(const TriaxialCurve& c, double window) {
  const size_t n = c.eps_a.size();
  require(n >= 3 && c.eps_v.size() == n && c.sigma_a.size() == n && c.sigma_r.size() == n,
          "triaxial summary: needs at least 3 points with eps_a, eps_v, sigma_a, sigma_r each, got ", n);
  TriaxialFigures f;
  const double a0 = *std::min_element(c.eps_a.begin(), c.eps_a.end());
  const double a1 = *std::max_element(c.eps_a.begin(), c.eps_a.end());
  require(a1 > a0, "triaxial summary: the axial strain does not increase");
  size_t ip = 0;
  for (size_t i = 0; i < n; ++i)
    if (stress_ratio(c.sigma_a[i], c.sigma_r[i]) > stress_ratio(c.sigma_a[ip], c.sigma_r[ip])) ip = i;
  f.peak_stress_ratio = stress_ratio(c.sigma_a[ip], c.sigma_r[ip]);
  f.peak_axial_strain = c.eps_a[ip];
  f.peak_friction_angle =
      std::asin(std::clamp((c.sigma_a[ip] - c.sigma_r[ip]) / (c.sigma_a[ip] + c.sigma_r[ip]), -1.0, 1.0)) *
      kDeg;
  double sum_q = 0, sum_a = 0, sum_r = 0;
  int m = 0;
  for (size_t i = 0; i < n; ++i) {
    if (c.eps_a[i] < a1 - 0.1 * (a1 - a0)) continue;
    sum_q += stress_ratio(c.sigma_a[i], c.sigma_r[i]);
    sum_a += c.sigma_a[i];
    sum_r += c.sigma_r[i];
    ++m;
  }
  f.end_stress_ratio = sum_q / m;
  f.end_friction_angle = std::asin(std::clamp((sum_a - sum_r) / (sum_a + sum_r), -1.0, 1.0)) * kDeg;
  size_t ic = 0;
  for (size_t i = 0; i < n; ++i)
    if (c.eps_v[i] > c.eps_v[ic]) ic = i;
  f.max_contraction = std::max(0.0, c.eps_v[ic]);
  f.max_contraction_strain = c.eps_a[ic];
  f.final_volumetric_strain = c.eps_v[n - 1];
  f.dilatancy_window = window > 0 ? window : (a1 - a0) / 20.0;
  double psi = -90.0;
  for (double x0 = a0; x0 + f.dilatancy_window <= a1 + 1e-15; x0 += 0.5 * f.dilatancy_window) {
    double s;
    if (!slope(c.eps_a, c.eps_v, x0, x0 + f.dilatancy_window, s)) continue;
    psi = std::max(psi, std::asin(std::clamp(s / (s - 2.0), -1.0, 1.0)) * kDeg);
  }
  f.max_dilatancy_angle = psi;
  // A peak: the maximum lies before the last 10% of the test and exceeds the end value by 2%.
  f.has_peak = f.peak_axial_strain < a1 - 0.1 * (a1 - a0) && f.peak_stress_ratio > 1.02 * f.end_stress_ratio;
  f.dilates = c.eps_v[ic] - c.eps_v[n - 1] > 1e-3;
  return f;
}

std::string describe_triaxial(const TriaxialFigures& f, double p0) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << "Drained triaxial compression at " << p0 / 1e3 << " kPa confining pressure: ";
  if (f.has_peak)
    s << "the stress ratio q/p peaks at " << std::setprecision(3) << f.peak_stress_ratio
      << " (peak friction angle " << std::setprecision(1) << f.peak_friction_angle << " deg) at "
      << 100 * f.peak_axial_strain << "% axial strain and softens to " << std::setprecision(3)
      << f.end_stress_ratio << " (" << std::setprecision(1) << f.end_friction_angle
      << " deg) at the end of the test. ";
  else
    s << "the stress ratio q/p rises to " << std::setprecision(3) << f.peak_stress_ratio
      << " without a distinct peak (maximum friction angle " << std::setprecision(1) << f.peak_friction_angle
      << " deg at " << 100 * f.peak_axial_strain << "% axial strain; " << std::setprecision(3)
      << f.end_stress_ratio << " at the end). ";
  s << std::setprecision(2) << "The specimen contracts by " << 100 * f.max_contraction << "% up to "
    << 100 * f.max_contraction_strain << "% axial strain";
  if (f.dilates)
    s << " and then dilates (maximum dilatancy angle " << std::setprecision(1) << f.max_dilatancy_angle
      << " deg), ending at a volumetric strain of " << std::setprecision(2)
      << -100 * f.final_volumetric_strain << "% (expansion positive).";
  else
    s << " and does not dilate noticeably (volumetric strain at the end " << -100 * f.final_volumetric_strain
      << "%, expansion positive).";
  return s.str();
}

}  // namespace lab
}  // namespace grainlab
