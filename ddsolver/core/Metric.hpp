/// \file Metric.hpp
/// \brief The numerical metric of the local phase space (thesis Eq. 4.5),
///        |z|^2 = C eps . eps + C^-1 sigma . sigma, with C symmetric positive definite,
///        and the change of coordinates eps' = C^{1/2} eps, sigma' = C^{-1/2} sigma
///        (Mandel notation) under which that distance is the plain Euclidean distance
///        of the stacked vector (eps', sigma') used by the closest-point indices.
#pragma once

#include <string>

#include "ddsolver/core/Mandel.hpp"

namespace grainlab {
namespace dd {

/// \brief An SPD 6x6 metric C with its inverse and symmetric square roots.
class Metric {
 public:
  /// \brief Isotropic metric from Young's modulus E [Pa] and Poisson's ratio nu.
  static Metric isotropic(double E, double nu);
  /// \brief Metric from a given Mandel matrix; throws naming `where` if C is not finite,
  ///        not symmetric (relative 1e-10) or not positive definite (smallest eigenvalue
  ///        <= 1e-12 of the largest).
  static Metric from_matrix(const Mat6& C, const std::string& where = "metric");

  const Mat6& C() const { return C_; }
  /// \brief C^{1/2} (symmetric, from the eigen-decomposition).
  const Mat6& C_sqrt() const { return Csqrt_; }
  /// \brief C^{-1/2}.
  const Mat6& C_inverse_sqrt() const { return Cinvsqrt_; }
  /// \brief Mean eigenvalue of C [Pa]: the scale used to weigh non-mechanical
  ///        coordinates (energies, internal variables) against strains.
  double scale() const { return scale_; }

  /// \brief eps' = C^{1/2} eps [sqrt(Pa)].
  Vec6 strain_coordinates(const Vec6& eps) const { return Csqrt_ * eps; }
  /// \brief sigma' = C^{-1/2} sigma [sqrt(Pa)].
  Vec6 stress_coordinates(const Vec6& sigma) const { return Cinvsqrt_ * sigma; }
  /// \brief Squared local distance (Eq. 4.5) of a state difference (d_eps, d_sigma) [Pa].
  double squared_distance(const Vec6& d_eps, const Vec6& d_sigma) const {
    return d_eps.dot(C_ * d_eps) + d_sigma.dot(Cinv_ * d_sigma);
  }
  /// \brief One-line description, e.g. "isotropic E=2e9 nu=0.3" or "matrix".
  const std::string& description() const { return description_; }

 private:
  Metric() = default;
  void finish(const std::string& where);
  Mat6 C_, Cinv_, Csqrt_, Cinvsqrt_;
  double scale_ = 0;
  std::string description_;
};

}  // namespace dd
}  // namespace grainlab
