/// \file IsotropicMetric.hpp
/// \brief The isotropic metric of the Cauchy phase space, C = 3K P_vol + 2G P_dev in
///        Mandel notation, in the block form of core/BlockMetric.hpp: the orthonormal
///        spherical / deviatoric coordinates of a Mandel vector (the Cauchy "block basis"),
///        the map between block moduli (3K, 2G) and (K, G), and the fixed and
///        parameter-free distances (thesis Eq. 6.9 for the local continuum: the metric of
///        Eq. 4.5 minimised over K, G within a factor r of the reference moduli).
///        The Cauchy solver's states are full Mandel vectors in 3D and in 2D plane strain
///        (eps_33 = 0, sigma_33 a data component), so one basis serves both.
#pragma once

#include <array>
#include <string>

#include "ddsolver/core/BlockMetric.hpp"
#include "ddsolver/core/Mandel.hpp"
#include "ddsolver/core/Metric.hpp"

namespace grainlab {
namespace dd {

/// \brief Bulk and shear modulus of an isotropic metric C = 3K P_vol + 2G P_dev [Pa].
struct CauchyModuli {
  double bulk = 0;   ///< K
  double shear = 0;  ///< G
  bool operator==(const CauchyModuli& o) const { return bulk == o.bulk && shear == o.shear; }
  bool operator!=(const CauchyModuli& o) const { return !(*this == o); }
};

/// \brief Isotropic moduli from Young's modulus E [Pa] and Poisson's ratio nu:
///        K = E / (3 (1 - 2 nu)), G = E / (2 (1 + nu)).
CauchyModuli cauchy_moduli_young(double E, double nu);

/// \brief Orthonormal block coordinates of a Cauchy state (eps, sigma) in Mandel notation:
///        per half [sph | dev (5)] with sph = tr / sqrt(3) and the deviatoric part in the
///        basis (11 - 22) / sqrt(2), (11 + 22 - 2 33) / sqrt(6), the three shear
///        components; block moduli (3K, 2G).
struct CauchyBlockBasis {
  static constexpr int kHalf = 6;
  static constexpr int kBlocks = 2;
  /// \brief Blocks: spherical [0, 1), deviatoric [1, 6) of each half.
  static const BlockLayout& layout();
  /// \brief out[0 .. 12) = [eps blocks | sigma blocks] (norm preserving).
  static void coordinates(const Vec6& eps, const Vec6& sig, double* out);
  /// \brief (3K, 2G).
  static std::array<double, 2> block_moduli(const CauchyModuli& m) { return {3.0 * m.bulk, 2.0 * m.shear}; }
  /// \brief (a_sph / 3, a_dev / 2).
  static CauchyModuli moduli_from_blocks(const double* a) { return {a[0] / 3.0, a[1] / 2.0}; }
  /// \brief C v = 3K P_vol v + 2G P_dev v.
  static Vec6 apply(const CauchyModuli& m, const Vec6& v);
  /// \brief C^-1 v = P_vol v / 3K + P_dev v / 2G.
  static Vec6 apply_inverse(const CauchyModuli& m, const Vec6& v);
  /// \brief The Mandel matrix of C.
  static Mat6 matrix(const CauchyModuli& m);
  /// \brief Squared local distance C d_eps . d_eps + C^-1 d_sig . d_sig (Eq. 4.5) [Pa].
  static double squared_distance(const CauchyModuli& m, const Vec6& d_eps, const Vec6& d_sig);
};

/// \brief Parameters of the isotropic Cauchy metric.
struct CauchyMetricOptions {
  CauchyModuli reference;  ///< the fixed metric and the centre of the safeguard bounds
  /// \brief r >= 1: 3K and 2G of the parameter-free metric lie within [a_ref / r, a_ref r];
  ///        r = 1 is the fixed metric.
  double bound_ratio = 2.0;
};

/// \brief Fixed and parameter-free local distances of two Cauchy states.
class CauchyIsotropicMetric {
 public:
  /// \brief Throws grainlab::Error for r < 1 or non-finite, or K, G not positive and finite.
  explicit CauchyIsotropicMetric(const CauchyMetricOptions& options);
  /// \brief (K, G) of an isotropic SPD metric; throws naming `where` if C is not of the
  ///        form 3K P_vol + 2G P_dev (relative 1e-10 of its largest entry).
  static CauchyModuli moduli_of(const Metric& metric, const std::string& where);

  const CauchyMetricOptions& options() const { return options_; }
  const IsotropicBlockMetric& block_metric() const { return blocks_; }

  /// \brief Fixed (reference) distance of the states (eps_z, sig_z), (eps_y, sig_y) [Pa].
  double fixed_distance(const Vec6& eps_z, const Vec6& sig_z, const Vec6& eps_y, const Vec6& sig_y) const;
  /// \brief Parameter-free distance: min over K, G within the bounds; the minimiser goes
  ///        to *moduli when given.
  double optimal_distance(const Vec6& eps_z, const Vec6& sig_z, const Vec6& eps_y, const Vec6& sig_y,
                          CauchyModuli* moduli = nullptr) const;
  /// \brief The same from block coordinates (CauchyBlockBasis::coordinates): the minimising
  ///        block moduli (3K, 2G) go to `a`; with dref non-null also the fixed distance.
  double optimal_from_blocks(const double* z, const double* y, double* a, double* dref = nullptr) const;

 private:
  CauchyMetricOptions options_;
  IsotropicBlockMetric blocks_;
};

}  // namespace dd
}  // namespace grainlab
