/// \file GrainOverlap.cpp
/// \brief Overlap of two placed level-set grains (see GrainOverlap.hpp).
#include "host/morphology/GrainOverlap.hpp"

#include <cmath>

#include "host/morphology/GridInterp.hpp"
#include "kernels/LevelSetInterp.hpp"
#include "kernels/Quaternion.hpp"

namespace grainlab {
namespace morphology {

namespace {

constexpr double kPi = 3.14159265358979323846;

Quat quat(const std::array<double, 4>& q) { return Quat{q[0], q[1], q[2], q[3]}; }

/// Whether a node of `a` lies inside `b`; `b_minus_a` = x_b - x_a.
bool node_inside(const LevelSetGrain& a, const Quat& qa, const LevelSetGrain& b, const Quat& qb,
                 const Vec3d& b_minus_a) {
  const LevelSetHeader hb = make_level_set_header(b.grid);
  const double rb2 = b.bounding_radius * b.bounding_radius;
  const Vec3 d{b_minus_a[0], b_minus_a[1], b_minus_a[2]};
  for (const Vec3d& n : a.nodes) {
    const Vec3 w = rotate(qa, Vec3{n[0], n[1], n[2]}) - d;  // node relative to b's centre
    if (dot(w, w) > rb2) continue;
    const Vec3 p = rotate_inverse(qb, w);
    LevelSetSample s;
    // Threshold one grid spacing: the nearest-corner exit may not drop a node inside.
    if (LevelSetInterp::probe(b.phi.data(), hb, p.x, p.y, p.z, b.grid.spacing, s) && s.value < 0.0) return true;
  }
  return false;
}

}  // namespace

bool level_sets_overlap(const LevelSetGrain& a, const std::array<double, 4>& qa, const LevelSetGrain& b,
                        const std::array<double, 4>& qb, const Vec3d& b_minus_a) {
  const double d2 = b_minus_a[0] * b_minus_a[0] + b_minus_a[1] * b_minus_a[1] + b_minus_a[2] * b_minus_a[2];
  const double reach = a.bounding_radius + b.bounding_radius;
  if (d2 >= reach * reach) return false;
  const Quat ua = quat(qa), ub = quat(qb);
  return node_inside(a, ua, b, ub, b_minus_a) ||
         node_inside(b, ub, a, ua, {-b_minus_a[0], -b_minus_a[1], -b_minus_a[2]});
}

bool fills_bounding_sphere(const LevelSetGrain& g) {
  const double r = g.bounding_radius;
  return g.volume >= 0.97 * (4.0 / 3.0) * kPi * r * r * r;
}

}  // namespace morphology
}  // namespace grainlab
