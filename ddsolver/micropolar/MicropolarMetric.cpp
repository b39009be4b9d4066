#include "ddsolver/micropolar/MicropolarMetric.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ddsolver/micropolar/MicropolarElasticity.hpp"
#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;
constexpr double kSqrt3 = 1.7320508075688772;
constexpr double kSqrt6 = 2.449489742783178;

/// Relative margin keeping the 2D ratio c_sph / c_dev strictly inside the thesis'
/// constraint (plane strain > 1/3, plane stress < 3), so the returned moduli satisfy
/// lambda > -2 mu / 3 strictly; a reference closer to the limit keeps its own ratio.
constexpr double kRatioMargin = 1e-3;

/// Orthonormal block coordinates of a 3x3 row-major tensor: [sph | dev (5) | skew (3)].
void tensor3_coordinates(const double* t, double* o) {
  o[0] = (t[0] + t[4] + t[8]) / kSqrt3;
  o[1] = (t[0] - t[4]) / kSqrt2;
  o[2] = (t[0] + t[4] - 2.0 * t[8]) / kSqrt6;
  o[3] = (t[1] + t[3]) / kSqrt2;
  o[4] = (t[2] + t[6]) / kSqrt2;
  o[5] = (t[5] + t[7]) / kSqrt2;
  o[6] = (t[5] - t[7]) / kSqrt2;
  o[7] = (t[6] - t[2]) / kSqrt2;
  o[8] = (t[1] - t[3]) / kSqrt2;
}

/// Orthonormal block coordinates of an in-plane tensor [t11, t12, t21, t22]:
/// [sph | dev (2) | skew (1)].
void tensor2_coordinates(const double* t, double* o) {
  o[0] = (t[0] + t[3]) / kSqrt2;
  o[1] = (t[0] - t[3]) / kSqrt2;
  o[2] = (t[1] + t[2]) / kSqrt2;
  o[3] = (t[1] - t[2]) / kSqrt2;
}

/// Minimiser of a x + y / a over [lo, hi] (convex in log a): the clamped closed form
/// sqrt(y / x); `fallback` (the reference) when x = y = 0 and every a is optimal.
double clamped_minimiser(double x, double y, double fallback, double lo, double hi) {
  if (x <= 0 && y <= 0) return fallback;
  if (x <= 0) return hi;
  if (y <= 0) return lo;
  return std::min(hi, std::max(lo, std::sqrt(y / x)));
}

}  // namespace

MicropolarBlockBasis::MicropolarBlockBasis(MicropolarDimension dimension, PlaneCondition plane)
    : dimension_(dimension), plane_(plane), layout_(MicropolarLayout::of(dimension)) {
  if (dimension == MicropolarDimension::Spatial)
    begin_ = {0, 1, 6, 9, 10, 15, 18};
  else
    begin_ = {0, 1, 3, 4, 6, 6, 6};
}

void MicropolarBlockBasis::coordinates(const double* s, double* out) const {
  const int ns = layout_.strain, nc = layout_.curvature, h = layout_.half();
  for (int half = 0; half < 2; ++half) {
    const double* t = s + half * h;
    double* o = out + half * h;
    if (dimension_ == MicropolarDimension::Spatial) {
      tensor3_coordinates(t, o);
      tensor3_coordinates(t + ns, o + ns);
    } else {
      tensor2_coordinates(t, o);
      for (int c = 0; c < nc; ++c) o[ns + c] = t[ns + c];
    }
  }
}

void MicropolarBlockBasis::block_norms(const double* a, const double* b, double* x, double* y) const {
  const int h = layout_.half();
  for (int k = 0; k < blocks(); ++k) {
    double sx = 0, sy = 0;
    for (int i = begin_[static_cast<size_t>(k)]; i < begin_[static_cast<size_t>(k) + 1]; ++i) {
      const double dx = a[i] - b[i], dy = a[h + i] - b[h + i];
      sx += dx * dx;
      sy += dy * dy;
    }
    x[k] = sx;
    y[k] = sy;
  }
}

std::array<double, 6> MicropolarBlockBasis::block_moduli(const MicropolarModuli& m) const {
  std::array<double, 6> a{};
  a[1] = 2.0 * m.mu;
  a[2] = 2.0 * m.kappa;
  if (dimension_ == MicropolarDimension::Spatial) {
    a[0] = 3.0 * m.lambda + 2.0 * m.mu;
    a[3] = 3.0 * m.alpha + 2.0 * m.gamma;
    a[4] = 2.0 * m.gamma;
    a[5] = 2.0 * m.beta;
  } else {
    a[0] = plane_ == PlaneCondition::Strain
               ? 2.0 * (m.lambda + m.mu)
               : 2.0 * m.mu * (3.0 * m.lambda + 2.0 * m.mu) / (m.lambda + 2.0 * m.mu);
    a[3] = m.gamma + m.beta;
  }
  return a;
}

MicropolarModuli MicropolarBlockBasis::moduli_from_blocks(const double* a,
                                                          const MicropolarModuli& reference) const {
  MicropolarModuli m;
  m.mu = 0.5 * a[1];
  m.kappa = 0.5 * a[2];
  if (dimension_ == MicropolarDimension::Spatial) {
    m.lambda = (a[0] - a[1]) / 3.0;
    m.gamma = 0.5 * a[4];
    m.beta = 0.5 * a[5];
    m.alpha = (a[3] - a[4]) / 3.0;
  } else {
    m.lambda =
        plane_ == PlaneCondition::Strain ? 0.5 * (a[0] - a[1]) : a[1] * (a[0] - a[1]) / (3.0 * a[1] - a[0]);
    const double s = a[3] / (reference.gamma + reference.beta);
    m.alpha = s * reference.alpha;
    m.beta = s * reference.beta;
    m.gamma = s * reference.gamma;
  }
  return m;
}

MicropolarMetric::MicropolarMetric(const MicropolarMetricOptions& options)
    : options_(options), basis_(options.dimension, options.plane) {
  require(std::isfinite(options.bound_ratio) && options.bound_ratio >= 1.0,
          "micropolar metric: bound ratio r must be finite and >= 1 (r = 1: fixed metric), got ",
          options.bound_ratio);
  validate_micropolar_moduli(options.reference, options.dimension, "micropolar metric: reference moduli");
  ref_ = basis_.block_moduli(options.reference);
  for (int b = 0; b < basis_.blocks(); ++b) {
    lo_[static_cast<size_t>(b)] = ref_[static_cast<size_t>(b)] / options.bound_ratio;
    hi_[static_cast<size_t>(b)] = ref_[static_cast<size_t>(b)] * options.bound_ratio;
  }
  ratio_lo_ = 0;
  ratio_hi_ = std::numeric_limits<double>::infinity();
  if (options.dimension == MicropolarDimension::Plane) {
    const double rho = ref_[0] / ref_[1];
    if (options.plane == PlaneCondition::Strain)
      ratio_lo_ = std::min(rho, (1.0 + kRatioMargin) / 3.0);
    else
      ratio_hi_ = std::max(rho, 3.0 / (1.0 + kRatioMargin));
  }
}

double MicropolarMetric::strain_scale() const {
  double s = 0;
  for (int b = 0; b < 3; ++b) s += ref_[static_cast<size_t>(b)] * basis_.block_size(b);
  return s / basis_.layout().strain;
}

double MicropolarMetric::fixed_from_norms(const double* x, const double* y) const {
  double d = 0;
  for (int b = 0; b < basis_.blocks(); ++b)
    d += ref_[static_cast<size_t>(b)] * x[b] + y[b] / ref_[static_cast<size_t>(b)];
  return d;
}

double MicropolarMetric::optimal_from_norms(const double* x, const double* y, double* a) const {
  for (int b = 0; b < basis_.blocks(); ++b)
    a[b] = clamped_minimiser(x[b], y[b], ref_[static_cast<size_t>(b)], lo_[static_cast<size_t>(b)],
                             hi_[static_cast<size_t>(b)]);
  const double rho = a[0] / a[1];
  if (rho < ratio_lo_ || rho > ratio_hi_) {
    // The coupling constraint is active: a_sph = c a_dev, and the pair's terms
    // (c x0 + x1) a_dev + (y0 / c + y1) / a_dev form the same one-dimensional problem.
    const double c = rho < ratio_lo_ ? ratio_lo_ : ratio_hi_;
    const double lo = std::max(lo_[1], lo_[0] / c), hi = std::min(hi_[1], hi_[0] / c);
    require(lo <= hi * (1.0 + 1e-12), "internal: micropolar metric bounds miss the ratio constraint");
    a[1] = clamped_minimiser(c * x[0] + x[1], y[0] / c + y[1], std::min(hi, std::max(lo, ref_[1])), lo,
                             std::max(lo, hi));
    a[0] = c * a[1];
  }
  double d = 0;
  for (int b = 0; b < basis_.blocks(); ++b) d += a[b] * x[b] + y[b] / a[b];
  return d;
}

double MicropolarMetric::fixed_distance(const double* z, const double* y) const {
  double cz[36], cy[36], bx[6], by[6];
  basis_.coordinates(z, cz);
  basis_.coordinates(y, cy);
  basis_.block_norms(cz, cy, bx, by);
  return fixed_from_norms(bx, by);
}

double MicropolarMetric::optimal_distance(const double* z, const double* y, MicropolarModuli* moduli) const {
  double cz[36], cy[36], bx[6], by[6], a[6];
  basis_.coordinates(z, cz);
  basis_.coordinates(y, cy);
  basis_.block_norms(cz, cy, bx, by);
  const double d = optimal_from_norms(bx, by, a);
  if (moduli) *moduli = basis_.moduli_from_blocks(a, options_.reference);
  return d;
}

void MicropolarMetric::reference_coordinates(const double* state, double* out) const {
  basis_.coordinates(state, out);
  const int h = basis_.layout().half();
  for (int b = 0; b < basis_.blocks(); ++b) {
    const double s = std::sqrt(ref_[static_cast<size_t>(b)]);
    for (int i = basis_.block_begin(b); i < basis_.block_begin(b) + basis_.block_size(b); ++i) {
      out[i] *= s;
      out[h + i] /= s;
    }
  }
}

}  // namespace dd
}  // namespace grainlab
