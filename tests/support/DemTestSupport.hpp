/// \file DemTestSupport.hpp
/// \brief Helpers for the DEM tests: a box-shaped level-set grain with regular face
///        nodes, surface points along body axes, quaternions aligning a node with a
///        direction, and a one-material setup.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "host/dem/DemTypes.hpp"
#include "host/morphology/GridInterp.hpp"
#include "host/morphology/LevelSetGrain.hpp"
#include "kernels/LevelSetCubic.hpp"
#include "kernels/LevelSetInterp.hpp"

namespace grainlab {
namespace test {

/// \brief Euclidean norm of a host vector.
inline double norm3(const Vec3d& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

/// \brief Level set of `g` at body-frame point x as the contact kernels interpolate it by
///        default (tricubic where its stencil fits, else trilinear; +inf outside the grid).
inline double grain_phi(const morphology::LevelSetGrain& g, const Vec3d& x) {
  const LevelSetHeader h = morphology::make_level_set_header(g.grid);
  LevelSetSample s;
  if (LevelSetCubic::sample(g.phi.data(), h, x[0], x[1], x[2], s)) return s.value;
  if (!LevelSetInterp::probe(g.phi.data(), h, x[0], x[1], x[2], std::numeric_limits<double>::infinity(), s))
    return std::numeric_limits<double>::infinity();
  return s.value;
}

/// \brief Point where the ray from the centroid along unit `dir` crosses the grain's
///        interpolated zero set (grain_phi; bisection to 1e-12 of the grid spacing).
inline Vec3d surface_point_along(const morphology::LevelSetGrain& g, const Vec3d& dir) {
  double lo = 0.0, hi = 2.0 * g.bounding_radius + 2.0 * g.grid.spacing;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * g.grid.spacing; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (grain_phi(g, {mid * dir[0], mid * dir[1], mid * dir[2]}) < 0.0)
      lo = mid;
    else
      hi = mid;
  }
  const double t = 0.5 * (lo + hi);
  return {t * dir[0], t * dir[1], t * dir[2]};
}

/// \brief Unit quaternion (w, x, y, z) of the shortest rotation taking unit u onto unit v.
inline std::array<double, 4> rotation_between(const Vec3d& u, const Vec3d& v) {
  const double c = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  Vec3d ax{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  std::array<double, 4> q{1.0 + c, ax[0], ax[1], ax[2]};
  if (1.0 + c < 1e-12) {  // opposite: any perpendicular axis
    const Vec3d p = std::fabs(u[0]) < 0.9 ? Vec3d{0, -u[2], u[1]} : Vec3d{-u[2], 0, u[0]};
    q = {0.0, p[0], p[1], p[2]};
  }
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& x : q) x /= n;
  return q;
}

/// \brief Quaternion of a rotation by `angle` about unit `axis`.
inline std::array<double, 4> axis_angle(const Vec3d& axis, double angle) {
  const double s = std::sin(0.5 * angle);
  return {std::cos(0.5 * angle), s * axis[0], s * axis[1], s * axis[2]};
}

/// \brief Index of the node whose direction from the centroid is closest to unit `dir`.
inline int node_closest_to_direction(const morphology::LevelSetGrain& g, const Vec3d& dir) {
  int best = 0;
  double best_c = -2.0;
  for (size_t k = 0; k < g.nodes.size(); ++k) {
    const Vec3d& p = g.nodes[k];
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    const double c = (p[0] * dir[0] + p[1] * dir[1] + p[2] * dir[2]) / n;
    if (c > best_c) {
      best_c = c;
      best = static_cast<int>(k);
    }
  }
  return best;
}

/// \brief Rectangular block with half-extents hx >= hy >= hz (principal frame, centroid
///        at the origin): exact box signed distance on a grid of spacing h with 3 margin
///        cells; nodes on a regular lattice of spacing ~node_spacing on every face
///        (edges and corners included once).
inline morphology::LevelSetGrain make_box_grain(double hx, double hy, double hz, double h, double node_spacing) {
  morphology::LevelSetGrain g;
  const double half[3] = {hx, hy, hz};
  for (int d = 0; d < 3; ++d) {
    const int cells = static_cast<int>(std::ceil(2.0 * (half[d] + 3.0 * h) / h));
    g.grid.dims[d] = cells + 1;
    g.grid.origin[d] = -0.5 * cells * h;
  }
  g.grid.spacing = h;
  g.phi.resize(g.grid.size());
  for (int k = 0; k < g.grid.dims[2]; ++k)
    for (int j = 0; j < g.grid.dims[1]; ++j)
      for (int i = 0; i < g.grid.dims[0]; ++i) {
        const Vec3d p = g.grid.point(i, j, k);
        double q[3], out2 = 0.0, in = -std::numeric_limits<double>::infinity();
        for (int d = 0; d < 3; ++d) {
          q[d] = std::fabs(p[d]) - half[d];
          out2 += std::max(q[d], 0.0) * std::max(q[d], 0.0);
          in = std::max(in, q[d]);
        }
        g.phi[g.grid.index(i, j, k)] = static_cast<float>(in > 0.0 ? std::sqrt(out2) : in);
      }
  int n[3];
  for (int d = 0; d < 3; ++d) n[d] = std::max(1, static_cast<int>(std::round(2.0 * half[d] / node_spacing)));
  for (int a = 0; a <= n[0]; ++a)
    for (int b = 0; b <= n[1]; ++b)
      for (int c = 0; c <= n[2]; ++c) {
        if (a != 0 && a != n[0] && b != 0 && b != n[1] && c != 0 && c != n[2]) continue;
        g.nodes.push_back({-hx + 2.0 * hx * a / n[0], -hy + 2.0 * hy * b / n[1], -hz + 2.0 * hz * c / n[2]});
      }
  g.volume = 8.0 * hx * hy * hz;
  g.principal_inertia = {g.volume / 3.0 * (hy * hy + hz * hz), g.volume / 3.0 * (hx * hx + hz * hz),
                         g.volume / 3.0 * (hx * hx + hy * hy)};
  g.bounding_radius = std::sqrt(hx * hx + hy * hy + hz * hz);
  g.kind = "box";
  return g;
}

/// \brief One material with the given node stiffness, friction and restitution.
inline dem::DemMaterial material(double density, double kn, double kt, double mu, double restitution) {
  dem::DemMaterial m;
  m.name = "test";
  m.density = density;
  m.kn = kn;
  m.kt = kt;
  m.mu = mu;
  m.restitution = restitution;
  m.friction = mu > 0.0;
  return m;
}

}  // namespace test
}  // namespace grainlab
