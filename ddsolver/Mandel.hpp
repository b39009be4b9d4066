/// \file Mandel.hpp
/// \brief Mandel notation for symmetric second-order tensors: 6 components
///        (11, 22, 33, sqrt2*23, sqrt2*13, sqrt2*12), so that the Euclidean norm of the
///        vector equals the Frobenius norm of the tensor and a:b = dot(a_M, b_M).
#pragma once

#include <Eigen/Dense>

namespace grainlab {
namespace dd {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// \brief Symmetric part of t in Mandel notation.
Vec6 to_mandel(const Eigen::Matrix3d& t);
/// \brief Symmetric tensor from its Mandel vector.
Eigen::Matrix3d from_mandel(const Vec6& v);
/// \brief Isotropic stiffness lambda I(x)I + 2 mu I_sym as a 6x6 Mandel matrix.
Mat6 isotropic_stiffness_mandel(double lambda, double mu);

}  // namespace dd
}  // namespace grainlab
