#include "ddsolver/core/BlockMetric.hpp"

#include <algorithm>
#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {
namespace {

/// Minimiser of a x + y / a over [lo, hi] (convex in log a): the clamped closed form
/// sqrt(y / x); `fallback` (the reference) when x = y = 0 and every a is optimal.
double clamped_minimiser(double x, double y, double fallback, double lo, double hi) {
  if (x <= 0 && y <= 0) return fallback;
  if (x <= 0) return hi;
  if (y <= 0) return lo;
  return std::min(hi, std::max(lo, std::sqrt(y / x)));
}

}  // namespace

void BlockLayout::norms(const double* a, const double* b, double* x, double* y) const {
  for (int k = 0; k < blocks; ++k) {
    double sx = 0, sy = 0;
    for (int i = begin[static_cast<size_t>(k)]; i < begin[static_cast<size_t>(k) + 1]; ++i) {
      const double dx = a[i] - b[i], dy = a[half + i] - b[half + i];
      sx += dx * dx;
      sy += dy * dy;
    }
    x[k] = sx;
    y[k] = sy;
  }
}

IsotropicBlockMetric::IsotropicBlockMetric(const BlockLayout& layout, const double* reference,
                                           double bound_ratio, const BlockRatioConstraint& ratio,
                                           const std::string& where)
    : layout_(layout), r_(bound_ratio), ratio_(ratio) {
  require(layout.blocks >= 1 && layout.blocks <= kMaxMetricBlocks, "internal: ", where, " with ",
          layout.blocks, " blocks");
  require(std::isfinite(bound_ratio) && bound_ratio >= 1.0, where,
          ": bound ratio r must be finite and >= 1 (r = 1: fixed metric), got ", bound_ratio);
  require(!ratio.active() || (ratio.numerator < layout.blocks && ratio.denominator >= 0 &&
                              ratio.denominator < layout.blocks && ratio.numerator != ratio.denominator),
          "internal: ", where, ": ratio constraint on blocks ", ratio.numerator, ", ", ratio.denominator);
  for (int b = 0; b < layout.blocks; ++b) {
    const size_t s = static_cast<size_t>(b);
    require(std::isfinite(reference[b]) && reference[b] > 0, where, ": reference block modulus ", b,
            " must be positive and finite, got ", reference[b]);
    ref_[s] = reference[b];
    lo_[s] = ref_[s] / bound_ratio;
    hi_[s] = ref_[s] * bound_ratio;
  }
}

double IsotropicBlockMetric::fixed_from_norms(const double* x, const double* y) const {
  double d = 0;
  for (int b = 0; b < layout_.blocks; ++b)
    d += ref_[static_cast<size_t>(b)] * x[b] + y[b] / ref_[static_cast<size_t>(b)];
  return d;
}

double IsotropicBlockMetric::optimal_from_norms(const double* x, const double* y, double* a) const {
  for (int b = 0; b < layout_.blocks; ++b)
    a[b] = clamped_minimiser(x[b], y[b], ref_[static_cast<size_t>(b)], lo_[static_cast<size_t>(b)],
                             hi_[static_cast<size_t>(b)]);
  if (ratio_.active()) {
    const int i = ratio_.numerator, j = ratio_.denominator;
    const size_t si = static_cast<size_t>(i), sj = static_cast<size_t>(j);
    const double rho = a[i] / a[j];
    if (rho < ratio_.lo || rho > ratio_.hi) {
      // The coupling constraint is active: a_i = c a_j, and the pair's terms
      // (c x_i + x_j) a_j + (y_i / c + y_j) / a_j form the same one-dimensional problem.
      const double c = rho < ratio_.lo ? ratio_.lo : ratio_.hi;
      const double lo = std::max(lo_[sj], lo_[si] / c), hi = std::min(hi_[sj], hi_[si] / c);
      require(lo <= hi * (1.0 + 1e-12), "internal: isotropic block metric bounds miss the ratio constraint");
      a[j] = clamped_minimiser(c * x[i] + x[j], y[i] / c + y[j], std::min(hi, std::max(lo, ref_[sj])), lo,
                               std::max(lo, hi));
      a[i] = c * a[j];
    }
  }
  double d = 0;
  for (int b = 0; b < layout_.blocks; ++b) d += a[b] * x[b] + y[b] / a[b];
  return d;
}

void IsotropicBlockMetric::scale_to_reference(double* out) const {
  const int h = layout_.half;
  for (int b = 0; b < layout_.blocks; ++b) {
    const double s = std::sqrt(ref_[static_cast<size_t>(b)]);
    for (int i = layout_.block_begin(b); i < layout_.block_begin(b) + layout_.block_size(b); ++i) {
      out[i] *= s;
      out[h + i] /= s;
    }
  }
}

}  // namespace dd
}  // namespace grainlab
