/// \file RadiusField.cpp
/// \brief Spherical-harmonic synthesis on a latitude-longitude table and its bilinear
///        interpolation.
#include "host/morphology/RadiusField.hpp"

#include <algorithm>
#include <cmath>

#include "host/common/Error.hpp"
#include "host/morphology/Random.hpp"

namespace grainlab {
namespace morphology {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

RadiusTable::RadiusTable(int n_theta, int n_phi)
    : n_theta_(n_theta),
      n_phi_(n_phi),
      dtheta_(kPi / n_theta),
      dphi_(2 * kPi / n_phi),
      r_(size_t(n_theta + 1) * n_phi, 1.0),
      weights_(n_theta + 1) {
  require(n_theta >= 4 && n_phi >= 8, "radius table: needs at least 4 x 8 intervals");
  const double cap = 2 * kPi * (1 - std::cos(0.5 * dtheta_)) / n_phi;
  for (int i = 0; i <= n_theta; ++i) {
    if (i == 0 || i == n_theta) {
      weights_[i] = cap;
    } else {
      // Band between the mid-latitudes around row i.
      weights_[i] = (std::cos((i - 0.5) * dtheta_) - std::cos((i + 0.5) * dtheta_)) * dphi_;
    }
  }
}

Vec3d RadiusTable::direction(int i, int j) const {
  const double t = i * dtheta_, p = j * dphi_;
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

double RadiusTable::min_radius() const { return *std::min_element(r_.begin(), r_.end()); }

double RadiusTable::radius(const Vec3d& u, Vec3d& grad) const {
  const double theta = std::acos(std::max(-1.0, std::min(1.0, u[2])));
  double phi = std::atan2(u[1], u[0]);
  if (phi < 0) phi += 2 * kPi;
  const double ft = theta / dtheta_;
  const int i = std::min(int(ft), n_theta_ - 1);
  const double a = ft - i;
  const double fp = phi / dphi_;
  int j = int(fp);
  const double b = fp - j;
  if (j >= n_phi_) j -= n_phi_;
  const int j1 = j + 1 == n_phi_ ? 0 : j + 1;
  const double r00 = at(i, j), r01 = at(i, j1), r10 = at(i + 1, j), r11 = at(i + 1, j1);
  const double r = (1 - a) * ((1 - b) * r00 + b * r01) + a * ((1 - b) * r10 + b * r11);
  const double rt = ((1 - b) * (r10 - r00) + b * (r11 - r01)) / dtheta_;
  const double rp = ((1 - a) * (r01 - r00) + a * (r11 - r10)) / dphi_;
  // sin and cos of theta and phi straight from u (no trigonometric calls).
  const double st = std::sqrt(u[0] * u[0] + u[1] * u[1]), ct = u[2];
  const double cp = st > 0 ? u[0] / st : 1.0, sp = st > 0 ? u[1] / st : 0.0;
  const double rps = st > 0 ? rp / st : 0.0;
  grad = {rt * ct * cp - rps * sp, rt * ct * sp + rps * cp, -rt * st};
  return r;
}

RadiusTable random_radius_table(const RadiusSpectrum& sp, uint64_t seed, int n_theta, int n_phi) {
  require(sp.max_degree >= 8 && sp.max_degree <= 64, "radius field: max_degree must be in [8, 64], got ",
          sp.max_degree);
  require(sp.irregularity >= 0 && sp.roughness >= 0, "radius field: irregularity and roughness must be >= 0");
  const int L = sp.max_degree;
  // Per-degree coefficient variance: band power delta^2 split as l^-beta over the band,
  // and (2l+1) sigma_l^2 / (4 pi) = power of degree l.
  std::vector<double> sigma(L + 1, 0.0);
  auto fill_band = [&](int l0, int l1, double delta) {
    double norm = 0;
    for (int l = l0; l <= l1; ++l) norm += std::pow(double(l), -sp.spectrum_exponent);
    for (int l = l0; l <= l1; ++l) {
      const double power = delta * delta * std::pow(double(l), -sp.spectrum_exponent) / norm;
      sigma[l] = std::sqrt(4 * kPi * power / (2 * l + 1));
    }
  };
  fill_band(3, 7, sp.irregularity);
  fill_band(8, L, sp.roughness);
  // Coefficients a[l][m] (cosine, m >= 0) and b[l][m] (sine, m >= 1), drawn in a fixed order.
  Rng rng(seed);
  std::vector<double> ca((L + 1) * (L + 1), 0.0), sa((L + 1) * (L + 1), 0.0);
  for (int l = 3; l <= L; ++l)
    for (int m = 0; m <= l; ++m) {
      ca[l * (L + 1) + m] = sigma[l] * rng.normal();
      if (m > 0) sa[l * (L + 1) + m] = sigma[l] * rng.normal();
    }

  RadiusTable table(n_theta, n_phi);
  std::vector<double> cosm(size_t(n_phi) * (L + 1)), sinm(size_t(n_phi) * (L + 1));
  for (int j = 0; j < n_phi; ++j)
    for (int m = 0; m <= L; ++m) {
      const double p = 2 * kPi * j / n_phi;
      cosm[size_t(j) * (L + 1) + m] = std::cos(m * p);
      sinm[size_t(j) * (L + 1) + m] = std::sin(m * p);
    }
  std::vector<double> plm((L + 1) * (L + 1));
  std::vector<double> cm(L + 1), sm(L + 1);
  for (int i = 0; i <= n_theta; ++i) {
    const double t = kPi * i / n_theta, x = std::cos(t), s = std::sin(t);
    // Fully normalised associated Legendre functions (orthonormal Y_lm with e^{im phi}).
    std::fill(plm.begin(), plm.end(), 0.0);
    plm[0] = std::sqrt(1.0 / (4 * kPi));
    for (int m = 1; m <= L; ++m)
      plm[m * (L + 1) + m] = std::sqrt((2.0 * m + 1) / (2.0 * m)) * s * plm[(m - 1) * (L + 1) + (m - 1)];
    for (int m = 0; m < L; ++m)
      plm[(m + 1) * (L + 1) + m] = std::sqrt(2.0 * m + 3) * x * plm[m * (L + 1) + m];
    for (int m = 0; m <= L; ++m)
      for (int l = m + 2; l <= L; ++l) {
        const double al = std::sqrt((4.0 * l * l - 1) / (double(l) * l - double(m) * m));
        const double bl =
            std::sqrt(((l - 1.0) * (l - 1.0) - double(m) * m) / (4.0 * (l - 1.0) * (l - 1.0) - 1));
        plm[l * (L + 1) + m] = al * (x * plm[(l - 1) * (L + 1) + m] - bl * plm[(l - 2) * (L + 1) + m]);
      }
    for (int m = 0; m <= L; ++m) {
      const double nm = m == 0 ? 1.0 : std::sqrt(2.0);
      double c = 0, d = 0;
      for (int l = std::max(m, 3); l <= L; ++l) {
        c += ca[l * (L + 1) + m] * plm[l * (L + 1) + m];
        d += sa[l * (L + 1) + m] * plm[l * (L + 1) + m];
      }
      cm[m] = nm * c;
      sm[m] = nm * d;
    }
    for (int j = 0; j < n_phi; ++j) {
      double r = 1.0;
      const double* cj = &cosm[size_t(j) * (L + 1)];
      const double* sj = &sinm[size_t(j) * (L + 1)];
      for (int m = 0; m <= L; ++m) r += cm[m] * cj[m] + sm[m] * sj[m];
      table.at(i, j) = r;
    }
  }
  return table;
}

}  // namespace morphology
}  // namespace grainlab
