#include "ddsolver/Mandel.hpp"

#include <cmath>

namespace grainlab {
namespace dd {

namespace {
const double kSqrt2 = std::sqrt(2.0);
}

Vec6 to_mandel(const Eigen::Matrix3d& t) {
  Vec6 v;
  v << t(0, 0), t(1, 1), t(2, 2), kSqrt2 * 0.5 * (t(1, 2) + t(2, 1)), kSqrt2 * 0.5 * (t(0, 2) + t(2, 0)),
      kSqrt2 * 0.5 * (t(0, 1) + t(1, 0));
  return v;
}

Eigen::Matrix3d from_mandel(const Vec6& v) {
  Eigen::Matrix3d t;
  const double s = 1.0 / kSqrt2;
  t << v(0), s * v(5), s * v(4), s * v(5), v(1), s * v(3), s * v(4), s * v(3), v(2);
  return t;
}

Mat6 isotropic_stiffness_mandel(double lambda, double mu) {
  Mat6 c = Mat6::Zero();
  c.topLeftCorner<3, 3>().setConstant(lambda);
  c.diagonal() += Vec6::Constant(2.0 * mu);
  return c;
}

}  // namespace dd
}  // namespace grainlab
