/// \file RadiusField.hpp
/// \brief Star-shaped surfaces r(u) on the unit sphere: a random spherical-harmonic
///        radius field tabulated on a latitude-longitude grid (pole rows included) and
///        interpolated bilinearly in (theta, phi).
#pragma once

#include <cstdint>
#include <vector>

#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace morphology {

/// \brief Spectrum of the random radius field r(u) = 1 + sum_{l,m} a_lm Y_lm(u) (real,
///        orthonormal Y_lm). Degree 1 (a translation) and degree 2 (an affine stretch,
///        set separately) are left out. Degrees [3, 7] carry the RMS relative deviation
///        `irregularity`, degrees [8, max_degree] carry `roughness`; inside each band the
///        power of degree l decays as l^-spectrum_exponent.
struct RadiusSpectrum {
  double irregularity = 0.1;
  double roughness = 0.02;
  int max_degree = 24;
  double spectrum_exponent = 2.0;
};

/// \brief Radius table r(theta_i, phi_j), theta_i = i pi / n_theta (i = 0..n_theta),
///        phi_j = 2 pi j / n_phi (periodic); bilinear in (theta, phi), continuous at the
///        poles (the pole rows are constant).
class RadiusTable {
 public:
  RadiusTable(int n_theta, int n_phi);
  int n_theta() const { return n_theta_; }
  int n_phi() const { return n_phi_; }
  double& at(int i, int j) { return r_[size_t(i) * n_phi_ + j]; }
  double at(int i, int j) const { return r_[size_t(i) * n_phi_ + j]; }
  /// \brief Unit direction of table node (i, j).
  Vec3d direction(int i, int j) const;
  /// \brief Solid-angle quadrature weight of node (i, j) (sum 4 pi).
  double weight(int i) const { return weights_[i]; }
  /// \brief Interpolated r at unit direction u and its tangential (surface) gradient.
  double radius(const Vec3d& u, Vec3d& surface_gradient) const;
  double min_radius() const;

 private:
  int n_theta_, n_phi_;
  double dtheta_, dphi_;
  std::vector<double> r_;
  std::vector<double> weights_;
};

/// \brief Sample the random field with seeded Gaussian coefficients on a table.
RadiusTable random_radius_table(const RadiusSpectrum& spectrum, uint64_t seed, int n_theta = 96,
                                int n_phi = 192);

}  // namespace morphology
}  // namespace grainlab
