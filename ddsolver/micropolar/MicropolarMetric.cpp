#include "ddsolver/micropolar/MicropolarMetric.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ddsolver/micropolar/MicropolarElasticity.hpp"
#include "ddsolver/core/Mandel.hpp"
#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {
namespace {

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

}  // namespace

MicropolarBlockBasis::MicropolarBlockBasis(MicropolarDimension dimension, PlaneCondition plane)
    : dimension_(dimension), plane_(plane), layout_(MicropolarLayout::of(dimension)) {
  blocks_.half = layout_.half();
  blocks_.blocks = blocks();
  if (dimension == MicropolarDimension::Spatial)
    blocks_.begin = {0, 1, 6, 9, 10, 15, 18};
  else
    blocks_.begin = {0, 1, 3, 4, 6, 6, 6};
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
  blocks_.norms(a, b, x, y);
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

namespace {

static_assert(kMaxMetricBlocks == 6, "the micropolar metric has up to 6 blocks");

/// The block form of the metric: validated in the order of the messages (bound ratio,
/// then the thesis' constraints), reference block moduli, and in 2D the coupling of the
/// spherical and deviatoric blocks.
IsotropicBlockMetric micropolar_block_metric(const MicropolarMetricOptions& options,
                                             const MicropolarBlockBasis& basis) {
  require(std::isfinite(options.bound_ratio) && options.bound_ratio >= 1.0,
          "micropolar metric: bound ratio r must be finite and >= 1 (r = 1: fixed metric), got ",
          options.bound_ratio);
  validate_micropolar_moduli(options.reference, options.dimension, "micropolar metric: reference moduli");
  const std::array<double, 6> ref = basis.block_moduli(options.reference);
  BlockRatioConstraint ratio;
  if (options.dimension == MicropolarDimension::Plane) {
    ratio.numerator = 0;
    ratio.denominator = 1;
    const double rho = ref[0] / ref[1];
    if (options.plane == PlaneCondition::Strain)
      ratio.lo = std::min(rho, (1.0 + kRatioMargin) / 3.0);
    else
      ratio.hi = std::max(rho, 3.0 / (1.0 + kRatioMargin));
  }
  return IsotropicBlockMetric(basis.block_layout(), ref.data(), options.bound_ratio, ratio,
                              "micropolar metric");
}

}  // namespace

MicropolarMetric::MicropolarMetric(const MicropolarMetricOptions& options)
    : options_(options),
      basis_(options.dimension, options.plane),
      blocks_(micropolar_block_metric(options, basis_)) {}

double MicropolarMetric::strain_scale() const {
  double s = 0;
  for (int b = 0; b < 3; ++b) s += blocks_.reference()[static_cast<size_t>(b)] * basis_.block_size(b);
  return s / basis_.layout().strain;
}

double MicropolarMetric::fixed_from_norms(const double* x, const double* y) const {
  return blocks_.fixed_from_norms(x, y);
}

double MicropolarMetric::optimal_from_norms(const double* x, const double* y, double* a) const {
  return blocks_.optimal_from_norms(x, y, a);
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
  blocks_.scale_to_reference(out);
}

}  // namespace dd
}  // namespace grainlab
