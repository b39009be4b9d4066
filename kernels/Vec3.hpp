/// \file Vec3.hpp
/// \brief Fixed-size 3-vector and 3x3-matrix algebra in double precision for device
///        code (POD, by value, no allocation).
#pragma once

#include "kernels/KokkosCompat.hpp"

namespace grainlab {

/// \brief A 3-vector of doubles [units of whatever it holds].
struct Vec3 {
  double x, y, z;
};

KOKKOS_INLINE_FUNCTION Vec3 operator+(const Vec3& a, const Vec3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
KOKKOS_INLINE_FUNCTION Vec3 operator-(const Vec3& a, const Vec3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
KOKKOS_INLINE_FUNCTION Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
KOKKOS_INLINE_FUNCTION Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
KOKKOS_INLINE_FUNCTION Vec3 operator*(const Vec3& a, double s) { return {s * a.x, s * a.y, s * a.z}; }
KOKKOS_INLINE_FUNCTION Vec3& operator+=(Vec3& a, const Vec3& b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
KOKKOS_INLINE_FUNCTION Vec3& operator-=(Vec3& a, const Vec3& b) {
  a.x -= b.x;
  a.y -= b.y;
  a.z -= b.z;
  return a;
}
/// \brief Dot product.
KOKKOS_INLINE_FUNCTION double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
/// \brief Cross product a x b.
KOKKOS_INLINE_FUNCTION Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// \brief Squared Euclidean norm.
KOKKOS_INLINE_FUNCTION double norm2(const Vec3& a) { return dot(a, a); }
/// \brief Euclidean norm.
KOKKOS_INLINE_FUNCTION double norm(const Vec3& a) { return kmath::sqrt(dot(a, a)); }

/// \brief Row-major 3x3 matrix of doubles.
struct Mat3 {
  double m[3][3];
};

/// \brief A v.
KOKKOS_INLINE_FUNCTION Vec3 operator*(const Mat3& A, const Vec3& v) {
  return {A.m[0][0] * v.x + A.m[0][1] * v.y + A.m[0][2] * v.z,
          A.m[1][0] * v.x + A.m[1][1] * v.y + A.m[1][2] * v.z,
          A.m[2][0] * v.x + A.m[2][1] * v.y + A.m[2][2] * v.z};
}
/// \brief A^T v.
KOKKOS_INLINE_FUNCTION Vec3 transpose_times(const Mat3& A, const Vec3& v) {
  return {A.m[0][0] * v.x + A.m[1][0] * v.y + A.m[2][0] * v.z,
          A.m[0][1] * v.x + A.m[1][1] * v.y + A.m[2][1] * v.z,
          A.m[0][2] * v.x + A.m[1][2] * v.y + A.m[2][2] * v.z};
}
/// \brief A^T B.
KOKKOS_INLINE_FUNCTION Mat3 transpose_times(const Mat3& A, const Mat3& B) {
  Mat3 C;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      C.m[r][c] = A.m[0][r] * B.m[0][c] + A.m[1][r] * B.m[1][c] + A.m[2][r] * B.m[2][c];
  return C;
}

}  // namespace grainlab
