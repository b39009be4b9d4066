/// \file ShapeSdf.cpp
/// \brief Analytic signed distances: sphere, ellipsoid (exact), superellipsoid
///        (first order), convex polyhedron (exact).
#include "host/morphology/ShapeSdf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "host/common/Error.hpp"
#include "host/morphology/VecMath.hpp"

namespace grainlab {
namespace morphology {

double sphere_sdf(const Vec3d& x, double radius) { return vec::norm(x) - radius; }

namespace {

/// Root of G(s) = sum_i (n_i / (s + r_i))^2 - 1 on s > -min(r_i) (r_i >= 1, n_i > 0),
/// G decreasing and convex. Newton from the lower bound max_i(n_i - r_i), where G >= 0,
/// converges monotonically; a bracket guards against round-off.
template <int N>
double ellipsoid_root(const double (&r)[N], const double (&n)[N], double hi) {
  double lo = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < N; ++i) lo = std::max(lo, n[i] - r[i]);
  hi = std::max(hi, lo);
  double s = lo;
  for (int it = 0; it < 100; ++it) {
    double g = -1.0, dg = 0.0;
    for (int i = 0; i < N; ++i) {
      const double q = n[i] / (s + r[i]);
      g += q * q;
      dg -= 2.0 * q * q / (s + r[i]);
    }
    if (g == 0.0) return s;
    if (g > 0)
      lo = s;
    else
      hi = s;
    double next = s - g / dg;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::fabs(next - s) <= 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(s)))
      return next;
    s = next;
  }
  return s;
}

/// Closest point on the ellipse (x/e0)^2 + (y/e1)^2 = 1, e0 >= e1 > 0, y0, y1 >= 0.
double ellipse_distance(double e0, double e1, double y0, double y1, double& x0, double& x1) {
  if (y1 > 0) {
    if (y0 > 0) {
      const double z0 = y0 / e0, z1 = y1 / e1, g = z0 * z0 + z1 * z1 - 1.0;
      if (g != 0) {
        const double r0 = (e0 / e1) * (e0 / e1);
        const double rr[2] = {r0, 1.0}, nn[2] = {r0 * z0, z1};
        const double hi = g < 0 ? 0.0 : std::hypot(r0 * z0, z1) - 1.0;
        const double s = ellipsoid_root<2>(rr, nn, hi);
        x0 = r0 * y0 / (s + r0);
        x1 = y1 / (s + 1.0);
        return std::hypot(x0 - y0, x1 - y1);
      }
      x0 = y0;
      x1 = y1;
      return 0.0;
    }
    x0 = 0;
    x1 = e1;
    return std::fabs(y1 - e1);
  }
  const double numer0 = e0 * y0, denom0 = e0 * e0 - e1 * e1;
  if (numer0 < denom0) {
    const double xde0 = numer0 / denom0;
    x0 = e0 * xde0;
    x1 = e1 * std::sqrt(std::max(0.0, 1.0 - xde0 * xde0));
    return std::hypot(x0 - y0, x1);
  }
  x0 = e0;
  x1 = 0;
  return std::fabs(y0 - e0);
}

/// Closest point on the ellipsoid with e0 >= e1 >= e2 > 0 for y in the first octant.
double ellipsoid_distance(const double e[3], const double y[3], double x[3]) {
  if (y[2] > 0) {
    if (y[1] > 0) {
      if (y[0] > 0) {
        const double z0 = y[0] / e[0], z1 = y[1] / e[1], z2 = y[2] / e[2];
        const double g = z0 * z0 + z1 * z1 + z2 * z2 - 1.0;
        if (g != 0) {
          const double r0 = (e[0] / e[2]) * (e[0] / e[2]), r1 = (e[1] / e[2]) * (e[1] / e[2]);
          const double rr[3] = {r0, r1, 1.0}, nn[3] = {r0 * z0, r1 * z1, z2};
          const double hi = g < 0 ? 0.0 : std::sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]) - 1.0;
          const double s = ellipsoid_root<3>(rr, nn, hi);
          x[0] = r0 * y[0] / (s + r0);
          x[1] = r1 * y[1] / (s + r1);
          x[2] = y[2] / (s + 1.0);
          const double d0 = x[0] - y[0], d1 = x[1] - y[1], d2 = x[2] - y[2];
          return std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
        }
        x[0] = y[0], x[1] = y[1], x[2] = y[2];
        return 0.0;
      }
      x[0] = 0;
      return ellipse_distance(e[1], e[2], y[1], y[2], x[1], x[2]);
    }
    x[1] = 0;
    if (y[0] > 0) return ellipse_distance(e[0], e[2], y[0], y[2], x[0], x[2]);
    x[0] = 0;
    x[2] = e[2];
    return std::fabs(y[2] - e[2]);
  }
  const double denom0 = e[0] * e[0] - e[2] * e[2], denom1 = e[1] * e[1] - e[2] * e[2];
  const double numer0 = e[0] * y[0], numer1 = e[1] * y[1];
  if (numer0 < denom0 && numer1 < denom1) {
    const double xde0 = numer0 / denom0, xde1 = numer1 / denom1;
    const double discr = 1.0 - xde0 * xde0 - xde1 * xde1;
    if (discr > 0) {
      x[0] = e[0] * xde0;
      x[1] = e[1] * xde1;
      x[2] = e[2] * std::sqrt(discr);
      const double d0 = x[0] - y[0], d1 = x[1] - y[1];
      return std::sqrt(d0 * d0 + d1 * d1 + x[2] * x[2]);
    }
  }
  x[2] = 0;
  return ellipse_distance(e[0], e[1], y[0], y[1], x[0], x[1]);
}

}  // namespace

double ellipsoid_sdf(const Vec3d& p, double a, double b, double c, Vec3d* closest) {
  const double axes[3] = {a, b, c};
  int perm[3] = {0, 1, 2};
  std::sort(perm, perm + 3, [&](int i, int j) { return axes[i] > axes[j] || (axes[i] == axes[j] && i < j); });
  double e[3], y[3], x[3];
  for (int i = 0; i < 3; ++i) {
    e[i] = axes[perm[i]];
    y[i] = std::fabs(p[perm[i]]);
  }
  const double dist = ellipsoid_distance(e, y, x);
  const double level =
      (y[0] / e[0]) * (y[0] / e[0]) + (y[1] / e[1]) * (y[1] / e[1]) + (y[2] / e[2]) * (y[2] / e[2]);
  if (closest)
    for (int i = 0; i < 3; ++i) (*closest)[perm[i]] = std::copysign(x[i], p[perm[i]]);
  return level < 1.0 ? -dist : dist;
}

double superellipsoid_sdf(const Vec3d& x, double a, double b, double c, double e1, double e2) {
  const double X0 = std::fabs(x[0]) / a, Y0 = std::fabs(x[1]) / b, Z0 = std::fabs(x[2]) / c;
  const double m = std::max(X0, std::max(Y0, Z0));
  if (m == 0.0) return -std::min(a, std::min(b, c));
  // rho is homogeneous of degree one and its gradient of degree zero: evaluate at x/m.
  const double X = X0 / m, Y = Y0 / m, Z = Z0 / m;
  const double p = 2.0 / e2, q = 2.0 / e1;
  const double A = std::pow(X, p) + std::pow(Y, p);
  const double B = A > 0 ? std::pow(A, q / p) : 0.0;
  const double S = B + std::pow(Z, q);
  const double rho = m * std::pow(S, 1.0 / q);
  const double sfac = std::pow(S, 1.0 / q - 1.0);
  const double afac = A > 0 ? std::pow(A, q / p - 1.0) : 0.0;
  const double gx = A > 0 ? sfac * afac * std::pow(X, p - 1.0) / a : 0.0;
  const double gy = A > 0 ? sfac * afac * std::pow(Y, p - 1.0) / b : 0.0;
  const double gz = Z > 0 ? sfac * std::pow(Z, q - 1.0) / c : 0.0;
  const double grad = std::sqrt(gx * gx + gy * gy + gz * gz);
  return (rho - 1.0) / grad;
}

Vec3d closest_point_on_triangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  using namespace vec;
  const Vec3d ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3d bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return axpy(a, d1 / (d1 - d3), ab);
  const Vec3d cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return axpy(a, d2 / (d2 - d6), ac);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return axpy(b, (d4 - d3) / ((d4 - d3) + (d5 - d6)), sub(c, b));
  const double denom = 1.0 / (va + vb + vc);
  return add(a, add(scale(ab, vb * denom), scale(ac, vc * denom)));
}

ConvexPolyhedronSdf::ConvexPolyhedronSdf(const std::vector<Vec3d>& points, const char* what)
    : hull_(convex_hull(points, what)) {
  lo_ = hi_ = hull_.vertices.at(0);
  for (const auto& v : hull_.vertices)
    for (int a = 0; a < 3; ++a) {
      lo_[a] = std::min(lo_[a], v[a]);
      hi_[a] = std::max(hi_[a], v[a]);
    }
  for (const auto& t : hull_.triangles) {
    const Vec3d& a = hull_.vertices[t[0]];
    Vec3d n = vec::cross(vec::sub(hull_.vertices[t[1]], a), vec::sub(hull_.vertices[t[2]], a));
    const double len = vec::norm(n);
    n = len > 0 ? vec::scale(n, 1.0 / len) : Vec3d{0, 0, 0};
    normals_.push_back(n);
    offsets_.push_back(vec::dot(n, a));
  }
}

double ConvexPolyhedronSdf::operator()(const Vec3d& x) const {
  double inside = -std::numeric_limits<double>::infinity();
  for (size_t f = 0; f < normals_.size(); ++f)
    inside = std::max(inside, vec::dot(normals_[f], x) - offsets_[f]);
  if (inside <= 0) return inside;
  double best2 = std::numeric_limits<double>::infinity();
  for (size_t f = 0; f < normals_.size(); ++f) {
    if (vec::dot(normals_[f], x) - offsets_[f] <= 0) continue;
    const auto& t = hull_.triangles[f];
    const Vec3d q =
        closest_point_on_triangle(x, hull_.vertices[t[0]], hull_.vertices[t[1]], hull_.vertices[t[2]]);
    best2 = std::min(best2, vec::norm2(vec::sub(x, q)));
  }
  return std::sqrt(best2);
}

}  // namespace morphology
}  // namespace grainlab
