/// \file Quaternion.hpp
/// \brief Unit quaternions for grain orientation: q = (w, x, y, z) maps body to world,
///        x_world = position + R(q) x_body (the convention of the morphology library).
#pragma once

#include "kernels/Vec3.hpp"

namespace grainlab {

/// \brief Quaternion (w, x, y, z); orientations are kept at unit norm.
struct Quat {
  double w, x, y, z;
};

/// \brief Hamilton product a * b (apply b first, then a, as rotations).
KOKKOS_INLINE_FUNCTION Quat operator*(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

/// \brief q scaled to unit norm (the identity when q is zero).
KOKKOS_INLINE_FUNCTION Quat normalized(const Quat& q) {
  const double n2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  if (!(n2 > 0.0)) return {1.0, 0.0, 0.0, 0.0};
  const double s = 1.0 / kmath::sqrt(n2);
  return {q.w * s, q.x * s, q.y * s, q.z * s};
}

/// \brief Rotation matrix R(q) of a unit quaternion (body -> world).
KOKKOS_INLINE_FUNCTION Mat3 rotation_matrix(const Quat& q) {
  const double ww = q.w * q.w, xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z, wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  Mat3 R;
  R.m[0][0] = ww + xx - yy - zz;
  R.m[0][1] = 2.0 * (xy - wz);
  R.m[0][2] = 2.0 * (xz + wy);
  R.m[1][0] = 2.0 * (xy + wz);
  R.m[1][1] = ww - xx + yy - zz;
  R.m[1][2] = 2.0 * (yz - wx);
  R.m[2][0] = 2.0 * (xz - wy);
  R.m[2][1] = 2.0 * (yz + wx);
  R.m[2][2] = ww - xx - yy + zz;
  return R;
}

/// \brief Rotation by angle |theta| about theta/|theta| (exact; identity for theta = 0).
KOKKOS_INLINE_FUNCTION Quat quat_from_rotation_vector(const Vec3& theta) {
  const double a = norm(theta);
  if (a == 0.0) return {1.0, 0.0, 0.0, 0.0};
  const double s = kmath::sin(0.5 * a) / a;
  return {kmath::cos(0.5 * a), s * theta.x, s * theta.y, s * theta.z};
}

/// \brief R(q) v.
KOKKOS_INLINE_FUNCTION Vec3 rotate(const Quat& q, const Vec3& v) { return rotation_matrix(q) * v; }
/// \brief R(q)^T v (world -> body).
KOKKOS_INLINE_FUNCTION Vec3 rotate_inverse(const Quat& q, const Vec3& v) {
  return transpose_times(rotation_matrix(q), v);
}

}  // namespace grainlab
