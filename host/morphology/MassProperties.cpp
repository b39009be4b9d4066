/// \file MassProperties.cpp
/// \brief Smoothed-Heaviside integration with a second-order distance estimate and a
///        curvature correction of the O(eps^2) smoothing bias.
#include "host/morphology/MassProperties.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace morphology {
namespace {

constexpr double kPi = 3.14159265358979323846;

void check_grid(const GridGeometry& grid, const std::vector<float>& phi, const std::string& name) {
  require(grid.spacing > 0 && std::isfinite(grid.spacing), name, ": grid spacing must be positive, got ",
          grid.spacing);
  require(grid.dims[0] >= 3 && grid.dims[1] >= 3 && grid.dims[2] >= 3, name,
          ": grid must have at least 3 points "
          "per direction, got ",
          grid.dims[0], "x", grid.dims[1], "x", grid.dims[2]);
  require(int64_t(phi.size()) == grid.size(), name, ": ", phi.size(), " level-set values for a grid of ",
          grid.size(), " points");
  const int nx = grid.dims[0], ny = grid.dims[1], nz = grid.dims[2];
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const bool boundary = i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1;
        if (!boundary) continue;
        const float v = phi[grid.index(i, j, k)];
        require(v > 0 && std::isfinite(v), name, ": the body reaches the grid boundary at point (", i, ",", j,
                ",", k, ") where phi = ", v, "; the grid needs padding beyond the shape");
      }
}

}  // namespace

MassProperties compute_mass_properties(const GridGeometry& grid, const std::vector<float>& phi,
                                       const std::string& name) {
  check_grid(grid, phi, name);
  const int nx = grid.dims[0], ny = grid.dims[1], nz = grid.dims[2];
  const double h = grid.spacing, inv_h = 1.0 / h, h3 = h * h * h;
  const double eps = kHeavisideHalfWidthCells * h;
  const double band = 3.0 * eps;                                  // in phi units; covers |grad phi| >= 1/3
  const double m1 = (1.0 / 6.0 - 1.0 / (kPi * kPi)) * eps * eps;  // int D(s) s ds
  const double kappa_max = inv_h;
  // Moments about the grid centre for conditioning.
  const Vec3d ref = grid.point(nx / 2, ny / 2, nz / 2);
  const int64_t sy = nx, sz = int64_t(nx) * ny;

  double w0 = 0, area = 0;
  double w1[3] = {0, 0, 0};
  double w2[6] = {0, 0, 0, 0, 0, 0};  // xx yy zz xy xz yz
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const double y = grid.origin[1] + h * j - ref[1];
      const double z = grid.origin[2] + h * k - ref[2];
      for (int i = 0; i < nx; ++i) {
        const int64_t c = grid.index(i, j, k);
        const double p = phi[c];
        if (p >= band) continue;
        const double x = grid.origin[0] + h * i - ref[0];
        if (p <= -band) {
          w0 += 1;
          w1[0] += x, w1[1] += y, w1[2] += z;
          w2[0] += x * x, w2[1] += y * y, w2[2] += z * z, w2[3] += x * y, w2[4] += x * z, w2[5] += y * z;
          continue;
        }
        // Neighbour offsets, one-sided on the boundary (only far-outside points live there).
        const int64_t xm = i > 0 ? -1 : 0, xp = i < nx - 1 ? 1 : 0;
        const int64_t ym = j > 0 ? -sy : 0, yp = j < ny - 1 ? sy : 0;
        const int64_t zm = k > 0 ? -sz : 0, zp = k < nz - 1 ? sz : 0;
        auto at = [&](int64_t off) { return double(phi[c + off]); };
        const double gx = (at(xp) - at(xm)) / (double(xp - xm) * h);
        const double gy = (at(yp) - at(ym)) / (double((yp - ym) / sy) * h);
        const double gz = (at(zp) - at(zm)) / (double((zp - zm) / sz) * h);
        const double g = std::sqrt(gx * gx + gy * gy + gz * gz);
        double d = p, kappa = 0, n[3] = {0, 0, 0};
        if (g > 0.25) {
          n[0] = gx / g, n[1] = gy / g, n[2] = gz / g;
          const double ih2 = inv_h * inv_h;
          const double hxx = (at(xp) - 2 * p + at(xm)) * ih2, hyy = (at(yp) - 2 * p + at(ym)) * ih2,
                       hzz = (at(zp) - 2 * p + at(zm)) * ih2;
          const double hxy = (at(xp + yp) - at(xp + ym) - at(xm + yp) + at(xm + ym)) * 0.25 * ih2;
          const double hxz = (at(xp + zp) - at(xp + zm) - at(xm + zp) + at(xm + zm)) * 0.25 * ih2;
          const double hyz = (at(yp + zp) - at(yp + zm) - at(ym + zp) + at(ym + zm)) * 0.25 * ih2;
          const double nhn = n[0] * n[0] * hxx + n[1] * n[1] * hyy + n[2] * n[2] * hzz +
                             2 * (n[0] * n[1] * hxy + n[0] * n[2] * hxz + n[1] * n[2] * hyz);
          const double d1 = p / g;
          double corr = p * p * nhn / (2 * g * g * g);
          corr = std::max(-0.5 * std::fabs(d1), std::min(0.5 * std::fabs(d1), corr));
          d = d1 + corr;
          kappa = std::max(-kappa_max, std::min(kappa_max, (hxx + hyy + hzz - nhn) / g));
        }
        double H, delta = 0;
        if (d <= -eps) {
          H = 1;
        } else if (d >= eps) {
          continue;
        } else {
          const double t = d / eps;
          H = 0.5 * (1 - t - std::sin(kPi * t) / kPi);
          delta = 0.5 / eps * (1 + std::cos(kPi * t));
        }
        const double wc = H - m1 * delta * kappa;  // weight of f
        const double wn = -m1 * delta;             // weight of grad f . n
        w0 += wc;
        w1[0] += wc * x + wn * n[0], w1[1] += wc * y + wn * n[1], w1[2] += wc * z + wn * n[2];
        w2[0] += wc * x * x + wn * 2 * n[0] * x;
        w2[1] += wc * y * y + wn * 2 * n[1] * y;
        w2[2] += wc * z * z + wn * 2 * n[2] * z;
        w2[3] += wc * x * y + wn * (n[0] * y + n[1] * x);
        w2[4] += wc * x * z + wn * (n[0] * z + n[2] * x);
        w2[5] += wc * y * z + wn * (n[1] * z + n[2] * y);
        area += delta;
      }
    }
  MassProperties mp;
  mp.volume = w0 * h3;
  require(mp.volume > 0, name, ": the level set has no interior (phi < 0 nowhere)");
  const double cx = w1[0] / w0, cy = w1[1] / w0, cz = w1[2] / w0;
  mp.centroid = {ref[0] + cx, ref[1] + cy, ref[2] + cz};
  // Central second moments C_ij, then I = tr(C) 1 - C.
  const double cxx = w2[0] * h3 - mp.volume * cx * cx, cyy = w2[1] * h3 - mp.volume * cy * cy,
               czz = w2[2] * h3 - mp.volume * cz * cz;
  const double cxy = w2[3] * h3 - mp.volume * cx * cy, cxz = w2[4] * h3 - mp.volume * cx * cz,
               cyz = w2[5] * h3 - mp.volume * cy * cz;
  mp.inertia = {cyy + czz, -cxy, -cxz, -cxy, cxx + czz, -cyz, -cxz, -cyz, cxx + cyy};
  mp.surface_area = area * h3;
  return mp;
}

PrincipalAxes principal_axes(const std::array<double, 9>& inertia) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = 0.5 * (inertia[3 * r + c] + inertia[3 * c + r]);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(m);
  require(solver.info() == Eigen::Success,
          "principal axes: eigen-decomposition of the inertia tensor failed");
  Eigen::Matrix3d v = solver.eigenvectors();
  for (int c = 0; c < 2; ++c) {
    int big = 0;
    for (int r = 1; r < 3; ++r)
      if (std::fabs(v(r, c)) > std::fabs(v(big, c))) big = r;
    if (v(big, c) < 0) v.col(c) *= -1.0;
  }
  v.col(2) = v.col(0).cross(v.col(1));
  PrincipalAxes axes;
  for (int c = 0; c < 3; ++c) axes.moments[c] = solver.eigenvalues()(c);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) axes.rotation[3 * r + c] = v(r, c);
  return axes;
}

}  // namespace morphology
}  // namespace grainlab
