#include "ddsolver/core/ErrorNorms.hpp"

#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {

EnergyErrors energy_errors(const std::vector<double>& weights, const Mat6& C, const std::vector<Vec6>& eps,
                           const std::vector<Vec6>& sig, const std::vector<Vec6>& eps_ref,
                           const std::vector<Vec6>& sig_ref) {
  const size_t m = weights.size();
  require(eps.size() == m && sig.size() == m && eps_ref.size() == m && sig_ref.size() == m,
          "energy errors: arrays of different sizes");
  const Mat6 Cinv = C.inverse();
  double ne = 0, de = 0, ns = 0, ds = 0;
  for (size_t e = 0; e < m; ++e) {
    const Vec6 ee = eps[e] - eps_ref[e], es = sig[e] - sig_ref[e];
    ne += weights[e] * ee.dot(C * ee);
    de += weights[e] * eps_ref[e].dot(C * eps_ref[e]);
    ns += weights[e] * es.dot(Cinv * es);
    ds += weights[e] * sig_ref[e].dot(Cinv * sig_ref[e]);
  }
  require(de > 0 && ds > 0, "energy errors: the reference solution has zero energy");
  return {std::sqrt(ne / de), std::sqrt(ns / ds)};
}

}  // namespace dd
}  // namespace grainlab
