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

/// \brief sqrt(2) (the Mandel factor of the shear components), sqrt(3) and sqrt(6) (the
///        spherical and deviatoric unit bases), correctly rounded doubles.
inline constexpr double kSqrt2 = 1.4142135623730951;
inline constexpr double kSqrt3 = 1.7320508075688772;
inline constexpr double kSqrt6 = 2.449489742783178;

/// \brief Symmetric part of t in Mandel notation.
Vec6 to_mandel(const Eigen::Matrix3d& t);
/// \brief Isotropic stiffness lambda I(x)I + 2 mu I_sym as a 6x6 Mandel matrix.
Mat6 isotropic_stiffness_mandel(double lambda, double mu);
/// \brief Isotropic stiffness from Young's modulus E [Pa] and Poisson's ratio nu;
///        throws unless E > 0 and -1 < nu < 0.5.
Mat6 isotropic_stiffness_young(double E, double nu);
/// \brief Deviatoric part of a Mandel vector (subtracts the mean of the normal components).
Vec6 deviator(const Vec6& v);
/// \brief Trace of a Mandel vector.
inline double trace(const Vec6& v) { return v(0) + v(1) + v(2); }
/// \brief Name of Mandel component i (0..5) with the scaling: "11", "22", "33",
///        "sqrt2*23", "sqrt2*13", "sqrt2*12".
const char* mandel_component_name(int i);

}  // namespace dd
}  // namespace grainlab
