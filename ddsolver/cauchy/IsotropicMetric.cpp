#include "ddsolver/cauchy/IsotropicMetric.hpp"

#include <cmath>

#include "ddsolver/core/Mandel.hpp"
#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {
namespace {

void mandel_coordinates(const Vec6& v, double* o) {
  o[0] = (v[0] + v[1] + v[2]) / kSqrt3;
  o[1] = (v[0] - v[1]) / kSqrt2;
  o[2] = (v[0] + v[1] - 2.0 * v[2]) / kSqrt6;
  o[3] = v[3];
  o[4] = v[4];
  o[5] = v[5];
}

BlockLayout make_layout() {
  BlockLayout l;
  l.half = CauchyBlockBasis::kHalf;
  l.blocks = CauchyBlockBasis::kBlocks;
  l.begin = {0, 1, 6, 6, 6, 6, 6};
  return l;
}

IsotropicBlockMetric make_block_metric(const CauchyMetricOptions& o) {
  require(std::isfinite(o.reference.bulk) && o.reference.bulk > 0 && std::isfinite(o.reference.shear) &&
              o.reference.shear > 0,
          "isotropic Cauchy metric: reference bulk and shear moduli must be positive and finite, got K=",
          o.reference.bulk, " G=", o.reference.shear);
  const std::array<double, 2> a = CauchyBlockBasis::block_moduli(o.reference);
  return IsotropicBlockMetric(CauchyBlockBasis::layout(), a.data(), o.bound_ratio, {},
                              "isotropic Cauchy metric");
}

}  // namespace

CauchyModuli cauchy_moduli_young(double E, double nu) {
  require(std::isfinite(E) && E > 0 && std::isfinite(nu) && nu > -1.0 && nu < 0.5,
          "isotropic moduli: need E > 0 and -1 < nu < 0.5, got E=", E, " nu=", nu);
  return {E / (3.0 * (1.0 - 2.0 * nu)), E / (2.0 * (1.0 + nu))};
}

const BlockLayout& CauchyBlockBasis::layout() {
  static const BlockLayout l = make_layout();
  return l;
}

void CauchyBlockBasis::coordinates(const Vec6& eps, const Vec6& sig, double* out) {
  mandel_coordinates(eps, out);
  mandel_coordinates(sig, out + kHalf);
}

Vec6 CauchyBlockBasis::apply(const CauchyModuli& m, const Vec6& v) {
  const double t = (v[0] + v[1] + v[2]) / 3.0;
  Vec6 out = 2.0 * m.shear * v;
  const double s = (3.0 * m.bulk - 2.0 * m.shear) * t;
  for (int i = 0; i < 3; ++i) out[i] += s;
  return out;
}

Vec6 CauchyBlockBasis::apply_inverse(const CauchyModuli& m, const Vec6& v) {
  const double t = (v[0] + v[1] + v[2]) / 3.0;
  Vec6 out = v / (2.0 * m.shear);
  const double s = (1.0 / (3.0 * m.bulk) - 1.0 / (2.0 * m.shear)) * t;
  for (int i = 0; i < 3; ++i) out[i] += s;
  return out;
}

Mat6 CauchyBlockBasis::matrix(const CauchyModuli& m) {
  Mat6 C = 2.0 * m.shear * Mat6::Identity();
  const double s = m.bulk - 2.0 * m.shear / 3.0;  // lambda
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) C(i, j) += s;
  return C;
}

double CauchyBlockBasis::squared_distance(const CauchyModuli& m, const Vec6& d_eps, const Vec6& d_sig) {
  return d_eps.dot(apply(m, d_eps)) + d_sig.dot(apply_inverse(m, d_sig));
}

CauchyIsotropicMetric::CauchyIsotropicMetric(const CauchyMetricOptions& options)
    : options_(options), blocks_(make_block_metric(options)) {}

CauchyModuli CauchyIsotropicMetric::moduli_of(const Metric& metric, const std::string& where) {
  const Mat6& C = metric.C();
  const Vec6 one = (Vec6() << 1, 1, 1, 0, 0, 0).finished();
  const CauchyModuli m{one.dot(C * one) / 9.0, C(5, 5) / 2.0};
  const double tol = 1e-10 * C.cwiseAbs().maxCoeff();
  require(m.bulk > 0 && m.shear > 0 && (C - CauchyBlockBasis::matrix(m)).cwiseAbs().maxCoeff() <= tol, where,
          ": the parameter-free metric needs an isotropic reference C = 3K P_vol + 2G P_dev (metric ",
          metric.description(), " is not)");
  return m;
}

double CauchyIsotropicMetric::optimal_from_blocks(const double* z, const double* y, double* a,
                                                  double* dref) const {
  double x[2], s[2];
  CauchyBlockBasis::layout().norms(z, y, x, s);
  if (dref) *dref = blocks_.fixed_from_norms(x, s);
  return blocks_.optimal_from_norms(x, s, a);
}

double CauchyIsotropicMetric::fixed_distance(const Vec6& eps_z, const Vec6& sig_z, const Vec6& eps_y,
                                             const Vec6& sig_y) const {
  double cz[12], cy[12], x[2], s[2];
  CauchyBlockBasis::coordinates(eps_z, sig_z, cz);
  CauchyBlockBasis::coordinates(eps_y, sig_y, cy);
  CauchyBlockBasis::layout().norms(cz, cy, x, s);
  return blocks_.fixed_from_norms(x, s);
}

double CauchyIsotropicMetric::optimal_distance(const Vec6& eps_z, const Vec6& sig_z, const Vec6& eps_y,
                                               const Vec6& sig_y, CauchyModuli* moduli) const {
  double cz[12], cy[12], a[kMaxMetricBlocks];
  CauchyBlockBasis::coordinates(eps_z, sig_z, cz);
  CauchyBlockBasis::coordinates(eps_y, sig_y, cy);
  const double d = optimal_from_blocks(cz, cy, a);
  if (moduli) *moduli = CauchyBlockBasis::moduli_from_blocks(a);
  return d;
}

}  // namespace dd
}  // namespace grainlab
