/// \file MicropolarMetric.hpp
/// \brief The local metric of the micropolar phase space (thesis Eq. 6.9) with the
///        isotropic tensors C, D of Eqs. 6.10-6.11: the orthogonal block decomposition
///        under which C and D are multiples of the identity (spherical,
///        symmetric-deviatoric and skew parts), the fixed-metric distance, and the
///        parameter-free distance minimised over the six coefficients in closed form,
///        safeguarded by bounds [a_ref / r, a_ref r] around a reference metric. The
///        distances and their minimisation are those of core/BlockMetric.hpp (one
///        implementation for both continua); this file supplies the micropolar blocks.
///        Derivation: docs/micropolar.md, section "Metric".
#pragma once

#include <array>

#include "ddsolver/core/BlockMetric.hpp"
#include "ddsolver/micropolar/MicropolarState.hpp"

namespace grainlab {
namespace dd {

/// \brief Orthonormal coordinates of the non-symmetric tensors of a local state, grouped
///        by the invariant subspaces of the isotropic C and D.
///        Strain-like blocks (eps, sigma): spherical, symmetric deviatoric, skew
///        (sizes 1, 5, 3 in 3D; 1, 2, 1 in 2D). Curvature-like blocks (kappa, mu): the same
///        three in 3D; in 2D the one block (kappa31, kappa32).
///        Block moduli: C = sum_b c_b P_b with c = (3 lambda + 2 mu, 2 mu, 2 kappa) in 3D,
///        (2 lambda + 2 mu, 2 mu, 2 kappa) in plane strain and
///        (2 mu (3 lambda + 2 mu) / (lambda + 2 mu), 2 mu, 2 kappa) in plane stress;
///        D = sum_b d_b P_b with d = (3 alpha + 2 gamma, 2 gamma, 2 beta) in 3D and
///        d = (gamma + beta) in 2D.
class MicropolarBlockBasis {
 public:
  /// \brief Basis of a plane or spatial problem (`plane` is ignored in 3D).
  explicit MicropolarBlockBasis(MicropolarDimension dimension, PlaneCondition plane = PlaneCondition::Strain);

  MicropolarDimension dimension() const { return dimension_; }
  PlaneCondition plane() const { return plane_; }
  MicropolarLayout layout() const { return layout_; }
  /// \brief Blocks of C (always 3) plus blocks of D (3 in 3D, 1 in 2D).
  int blocks() const { return 3 + curvature_blocks(); }
  /// \brief Blocks of D: 3 in 3D, 1 in 2D.
  int curvature_blocks() const { return dimension_ == MicropolarDimension::Spatial ? 3 : 1; }
  /// \brief First coordinate and size of block b (0..blocks()-1) within the kinematic
  ///        half [eps, kappa] of the block coordinates.
  int block_begin(int b) const { return blocks_.block_begin(b); }
  int block_size(int b) const { return blocks_.block_size(b); }
  /// \brief The blocks within the block coordinates (core/BlockMetric.hpp).
  const BlockLayout& block_layout() const { return blocks_; }

  /// \brief Block coordinates of a state (layout().state() values in, the same number
  ///        out): [eps, kappa, sigma, mu] each mapped to its orthonormal block basis, so
  ///        Euclidean norms are preserved.
  void coordinates(const double* state, double* out) const;
  /// \brief Squared block norms of the difference of two block-coordinate vectors:
  ///        x[b] = |P_b (eps or kappa difference)|^2, y[b] = |P_b (sigma or mu difference)|^2.
  void block_norms(const double* a, const double* b, double* x, double* y) const;

  /// \brief Block moduli (c_sph, c_dev, c_skew, d_...) of the isotropic C, D [Pa, Pa m^2].
  std::array<double, 6> block_moduli(const MicropolarModuli& m) const;
  /// \brief Moduli with the given block moduli. In 2D, where only gamma + beta enters D,
  ///        (alpha, beta, gamma) are those of `reference` scaled by d / (gamma + beta).
  MicropolarModuli moduli_from_blocks(const double* blocks, const MicropolarModuli& reference) const;

 private:
  MicropolarDimension dimension_;
  PlaneCondition plane_;
  MicropolarLayout layout_;
  BlockLayout blocks_;
};

/// \brief Parameters of the micropolar metric.
struct MicropolarMetricOptions {
  MicropolarDimension dimension = MicropolarDimension::Plane;
  /// \brief 2D family of C: Strain = Eq. 6.10 restricted to the plane (the solver's
  ///        metric family, micropolar_block), Stress = with the plane-stress lambda.
  PlaneCondition plane = PlaneCondition::Strain;
  MicropolarModuli reference;  ///< the fixed metric and the centre of the safeguard bounds
  /// \brief r >= 1: each block modulus of the parameter-free metric lies in
  ///        [a_ref / r, a_ref r]; r = 1 is the fixed metric.
  double bound_ratio = 2.0;
};

/// \brief Fixed and parameter-free local distances (Eq. 6.9) between two states.
///        "Distance" is the quadratic form of Eq. 6.9 (a squared distance, [Pa]).
class MicropolarMetric {
 public:
  /// \brief Throws grainlab::Error for r < 1 or non-finite, or a reference violating the
  ///        thesis' constraints (validate_micropolar_moduli: kappa, mu, beta, gamma > 0,
  ///        lambda > -2 mu / 3, alpha > -2 gamma / 3, strict; in 2D beta + gamma > 0).
  explicit MicropolarMetric(const MicropolarMetricOptions& options);

  const MicropolarMetricOptions& options() const { return options_; }
  const MicropolarBlockBasis& basis() const { return basis_; }
  /// \brief Mean eigenvalue of the reference C over the strain components [Pa]: the scale
  ///        that weighs the dissipation coordinate of the energy history, as the Cauchy
  ///        Metric::scale() does.
  double strain_scale() const;
  /// \brief Block moduli of the reference metric.
  const std::array<double, 6>& reference_blocks() const { return blocks_.reference(); }
  /// \brief The block form of the metric (core/BlockMetric.hpp).
  const IsotropicBlockMetric& block_metric() const { return blocks_; }

  /// \brief Fixed (reference) metric distance of states z, y (layout().state() values).
  double fixed_distance(const double* z, const double* y) const;
  /// \brief Parameter-free distance: min over admissible isotropic C, D of Eq. 6.9;
  ///        the minimising coefficients go to *moduli when given.
  double optimal_distance(const double* z, const double* y, MicropolarModuli* moduli = nullptr) const;

  /// \brief Fixed distance from squared block norms (MicropolarBlockBasis::block_norms).
  double fixed_from_norms(const double* x, const double* y) const;
  /// \brief Parameter-free distance from squared block norms; the minimising block
  ///        moduli go to `a` (blocks() values). Exact constrained minimiser: per block
  ///        a = clamp(sqrt(y / x), a_ref / r, a_ref r); in 2D the spherical/deviatoric
  ///        pair is kept inside the thesis' constraint on their ratio (plane strain
  ///        c_sph > c_dev / 3, plane stress c_sph < 3 c_dev) by the closed-form minimiser
  ///        on the active line when the clamped pair violates it.
  double optimal_from_norms(const double* x, const double* y, double* a) const;

  /// \brief Coordinates in which the fixed distance is Euclidean: block coordinates of
  ///        eps, kappa times sqrt(a_ref), of sigma, mu divided by sqrt(a_ref)
  ///        (x' = M^{1/2} x, y' = M^{-1/2} y in the orthonormal block basis).
  void reference_coordinates(const double* state, double* out) const;

 private:
  MicropolarMetricOptions options_;
  MicropolarBlockBasis basis_;
  IsotropicBlockMetric blocks_;  ///< reference, bounds and the 2D bounds on c_sph / c_dev
};

}  // namespace dd
}  // namespace grainlab
