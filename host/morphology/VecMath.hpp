/// \file VecMath.hpp
/// \brief Small inline helpers for Vec3d (std::array<double,3>) used by the morphology code.
#pragma once

#include <array>
#include <cmath>

#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace morphology {
namespace vec {

inline Vec3d add(const Vec3d& a, const Vec3d& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3d scale(const Vec3d& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
/// \brief a + s*b
inline Vec3d axpy(const Vec3d& a, double s, const Vec3d& b) {
  return {a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]};
}
inline double dot(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double norm2(const Vec3d& a) { return dot(a, a); }
inline double norm(const Vec3d& a) { return std::sqrt(dot(a, a)); }
inline double distance(const Vec3d& a, const Vec3d& b) { return norm(sub(a, b)); }

/// \brief y = M x with M a row-major 3x3 matrix.
inline Vec3d mul(const std::array<double, 9>& m, const Vec3d& x) {
  return {m[0] * x[0] + m[1] * x[1] + m[2] * x[2], m[3] * x[0] + m[4] * x[1] + m[5] * x[2],
          m[6] * x[0] + m[7] * x[1] + m[8] * x[2]};
}
/// \brief y = M^T x with M a row-major 3x3 matrix.
inline Vec3d mul_transpose(const std::array<double, 9>& m, const Vec3d& x) {
  return {m[0] * x[0] + m[3] * x[1] + m[6] * x[2], m[1] * x[0] + m[4] * x[1] + m[7] * x[2],
          m[2] * x[0] + m[5] * x[1] + m[8] * x[2]};
}

}  // namespace vec
}  // namespace morphology
}  // namespace grainlab
