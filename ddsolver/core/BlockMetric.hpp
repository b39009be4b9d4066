/// \file BlockMetric.hpp
/// \brief The isotropic metric of the local phase space of either continuum in block form,
///        and its parameter-free minimisation (thesis Eq. 6.9), written once for both.
///
/// An isotropic metric tensor is a sum c_b P_b of orthogonal projections P_b onto the
/// invariant subspaces of the isotropy group ("blocks"): for the Cauchy continuum
/// C = 3K P_vol + 2G P_dev (two blocks of the Mandel vector, sizes 1 and 5); for the
/// micropolar continuum the spherical, symmetric-deviatoric and skew parts of eps and
/// kappa (MicropolarMetric.hpp). In orthonormal coordinates of the blocks the local
/// distance of a state difference (d_kin, d_kin*) is
///   sum_b c_b x_b + y_b / c_b,   x_b = |P_b d_kin|^2,  y_b = |P_b d_kin*|^2,
/// (C d_eps . d_eps + C^-1 d_sigma . d_sigma), and the parameter-free distance minimises
/// it over the block moduli c_b in [c_ref / r, c_ref r] (optionally with one coupling of
/// two blocks' ratio): each term is convex in log c_b with the clamped minimiser
/// sqrt(y_b / x_b). Each continuum supplies the block coordinates of its states (its
/// "block basis") and the map between block moduli and its material coefficients.
#pragma once

#include <array>
#include <limits>
#include <string>

namespace grainlab {
namespace dd {

/// \brief Most blocks of an isotropic metric (micropolar 3D: 3 of C plus 3 of D).
inline constexpr int kMaxMetricBlocks = 6;

/// \brief Where the blocks lie in the block coordinates of a state [kinematic half |
///        kinetic half]: block b is coordinates [begin[b], begin[b + 1]) of each half.
struct BlockLayout {
  int half = 0;    ///< coordinates per half (kinematic, kinetic)
  int blocks = 0;  ///< number of blocks (<= kMaxMetricBlocks)
  std::array<int, kMaxMetricBlocks + 1> begin{};

  int block_begin(int b) const { return begin[static_cast<size_t>(b)]; }
  int block_size(int b) const { return begin[static_cast<size_t>(b) + 1] - begin[static_cast<size_t>(b)]; }
  /// \brief Squared block norms of the difference of two block-coordinate vectors:
  ///        x[b] = |P_b (kinematic difference)|^2, y[b] = |P_b (kinetic difference)|^2.
  void norms(const double* a, const double* b, double* x, double* y) const;
};

/// \brief Optional coupling of two block moduli: c[numerator] / c[denominator] in
///        [lo, hi] (the 2D micropolar constraint lambda > -2 mu / 3); inactive when
///        numerator < 0.
struct BlockRatioConstraint {
  int numerator = -1;
  int denominator = -1;
  double lo = 0;
  double hi = std::numeric_limits<double>::infinity();
  bool active() const { return numerator >= 0; }
};

/// \brief Fixed and parameter-free distances from squared block norms, and the
///        coordinates in which the fixed (reference) distance is Euclidean.
class IsotropicBlockMetric {
 public:
  /// \brief Reference block moduli c_ref (layout.blocks values, each > 0 and finite) and
  ///        bound ratio r >= 1 (r = 1: the fixed metric). Throws grainlab::Error prefixed
  ///        with `where` on bad input.
  IsotropicBlockMetric(const BlockLayout& layout, const double* reference, double bound_ratio,
                       const BlockRatioConstraint& ratio = {}, const std::string& where = "isotropic metric");

  const BlockLayout& layout() const { return layout_; }
  int blocks() const { return layout_.blocks; }
  double bound_ratio() const { return r_; }
  /// \brief Reference block moduli (entries beyond blocks() are 0).
  const std::array<double, kMaxMetricBlocks>& reference() const { return ref_; }
  /// \brief Safeguard bounds c_ref / r and c_ref r of block b.
  double lower(int b) const { return lo_[static_cast<size_t>(b)]; }
  double upper(int b) const { return hi_[static_cast<size_t>(b)]; }

  /// \brief Fixed (reference) distance sum_b c_ref x_b + y_b / c_ref.
  double fixed_from_norms(const double* x, const double* y) const;
  /// \brief Parameter-free distance: min over admissible block moduli; the minimiser goes
  ///        to `a` (blocks() values). Exact constrained minimiser: per block
  ///        a = clamp(sqrt(y / x), c_ref / r, c_ref r) (the reference where x = y = 0);
  ///        with an active ratio constraint violated by the clamped pair, the closed-form
  ///        minimiser on the constraint's active line.
  double optimal_from_norms(const double* x, const double* y, double* a) const;
  /// \brief Block coordinates -> coordinates of the reference metric, in place: the
  ///        kinematic half times sqrt(c_ref), the kinetic half over sqrt(c_ref), block by block.
  void scale_to_reference(double* coordinates) const;

 private:
  BlockLayout layout_;
  double r_ = 1;
  std::array<double, kMaxMetricBlocks> ref_{}, lo_{}, hi_{};
  BlockRatioConstraint ratio_;
};

}  // namespace dd
}  // namespace grainlab
