#include "ddsolver/core/Metric.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {

Metric Metric::isotropic(double E, double nu) {
  Metric m;
  m.C_ = isotropic_stiffness_young(E, nu);
  m.finish("isotropic metric");
  m.description_ = cat("isotropic E=", E, " nu=", nu);
  return m;
}

Metric Metric::from_matrix(const Mat6& C, const std::string& where) {
  Metric m;
  m.C_ = C;
  m.finish(where);
  m.description_ = "matrix";
  return m;
}

void Metric::finish(const std::string& where) {
  for (int i = 0; i < 36; ++i)
    require(std::isfinite(C_.data()[i]), where, ": metric C has a non-finite entry");
  const double cmax = C_.cwiseAbs().maxCoeff();
  require(cmax > 0, where, ": metric C is zero");
  require((C_ - C_.transpose()).cwiseAbs().maxCoeff() <= 1e-10 * cmax, where,
          ": metric C is not symmetric (largest asymmetry ", (C_ - C_.transpose()).cwiseAbs().maxCoeff(),
          ")");
  const Mat6 Cs = 0.5 * (C_ + C_.transpose());
  Eigen::SelfAdjointEigenSolver<Mat6> es(Cs);
  const Vec6 ev = es.eigenvalues();
  require(ev.minCoeff() > 1e-12 * ev.cwiseAbs().maxCoeff(), where,
          ": metric C is not positive definite (eigenvalues from ", ev.minCoeff(), " to ", ev.maxCoeff(),
          " Pa); the data-driven distance needs an SPD C (e.g. isotropic with E > 0, -1 < nu < 0.5)");
  C_ = Cs;
  const Mat6 V = es.eigenvectors();
  Cinv_ = V * ev.cwiseInverse().asDiagonal() * V.transpose();
  Csqrt_ = V * ev.cwiseSqrt().asDiagonal() * V.transpose();
  Cinvsqrt_ = V * ev.cwiseSqrt().cwiseInverse().asDiagonal() * V.transpose();
  scale_ = ev.mean();
}

}  // namespace dd
}  // namespace grainlab
