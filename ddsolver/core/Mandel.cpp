#include "ddsolver/core/Mandel.hpp"

#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {

Vec6 to_mandel(const Eigen::Matrix3d& t) {
  Vec6 v;
  v << t(0, 0), t(1, 1), t(2, 2), kSqrt2 * 0.5 * (t(1, 2) + t(2, 1)), kSqrt2 * 0.5 * (t(0, 2) + t(2, 0)),
      kSqrt2 * 0.5 * (t(0, 1) + t(1, 0));
  return v;
}

Mat6 isotropic_stiffness_mandel(double lambda, double mu) {
  Mat6 c = Mat6::Zero();
  c.topLeftCorner<3, 3>().setConstant(lambda);
  c.diagonal() += Vec6::Constant(2.0 * mu);
  return c;
}

Mat6 isotropic_stiffness_young(double E, double nu) {
  require(std::isfinite(E) && E > 0, "isotropic stiffness: Young's modulus must be positive, got ", E);
  require(std::isfinite(nu) && nu > -1.0 && nu < 0.5,
          "isotropic stiffness: Poisson's ratio must be in (-1, 0.5), got ", nu);
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double mu = E / (2 * (1 + nu));
  return isotropic_stiffness_mandel(lambda, mu);
}

Vec6 deviator(const Vec6& v) {
  Vec6 s = v;
  const double m = trace(v) / 3.0;
  s(0) -= m;
  s(1) -= m;
  s(2) -= m;
  return s;
}


const char* mandel_component_name(int i) {
  static const char* names[6] = {"11", "22", "33", "sqrt2*23", "sqrt2*13", "sqrt2*12"};
  return (i >= 0 && i < 6) ? names[i] : "?";
}

}  // namespace dd
}  // namespace grainlab
