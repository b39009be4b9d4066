/// \file BoundaryParticles.cpp
/// \brief Boundary area vectors of regions (face sampling + exact divergence correction).
#include "host/homog/BoundaryParticles.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace homog {

namespace {

/// Raw area vectors of one region: face samples to their nearest grain.
void raw_face_areas(const RegionBox& cell, const std::vector<int>& grains, const std::vector<Vec3d>& x,
                    double spacing, std::vector<Vec3d>& area, std::vector<double>& weight) {
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      const int a = (d + 1) % 3, b = (d + 2) % 3;
      const double La = cell.hi[a] - cell.lo[a], Lb = cell.hi[b] - cell.lo[b];
      const int na = std::clamp(static_cast<int>(std::ceil(La / spacing)), 1, 64);
      const int nb = std::clamp(static_cast<int>(std::ceil(Lb / spacing)), 1, 64);
      const double dA = La * Lb / (na * nb), sign = side == 0 ? -1.0 : 1.0;
      for (int i = 0; i < na; ++i)
        for (int j = 0; j < nb; ++j) {
          Vec3d s;
          s[d] = side == 0 ? cell.lo[d] : cell.hi[d];
          s[a] = cell.lo[a] + La * (i + 0.5) / na;
          s[b] = cell.lo[b] + Lb * (j + 0.5) / nb;
          size_t best = 0;
          double best_d2 = INFINITY;
          for (size_t k = 0; k < grains.size(); ++k) {
            const Vec3d& p = x[grains[k]];
            const double d2 =
                (p[0] - s[0]) * (p[0] - s[0]) + (p[1] - s[1]) * (p[1] - s[1]) + (p[2] - s[2]) * (p[2] - s[2]);
            if (d2 < best_d2) {
              best_d2 = d2;
              best = k;
            }
          }
          area[best][d] += sign * dA;
          weight[best] += dA;
        }
    }
}

/// Area vectors of region r (members `grains`, cell `cell` of volume V) into out.
void region_area_vectors(int r, const RegionBox& cell, double V, const std::vector<int>& grains,
                         const std::vector<Vec3d>& positions, std::vector<Vec3d>& out) {
  require(grains.size() >= 4, "boundary_area_vectors: region ", r, " has ", grains.size(),
          " grains (at least 4 non-coplanar ones are needed for its boundary)");
  const double spacing = 0.5 * std::cbrt(cell.volume() / grains.size());
  std::vector<Vec3d> raw(grains.size(), Vec3d{0, 0, 0});
  std::vector<double> w(grains.size(), 0.0);
  raw_face_areas(cell, grains, positions, spacing, raw, w);
  // Correction delta_k = w_k (alpha + beta . Y_k) per component j (Y = X - c): the
  // smallest in sum |delta|^2 / w that satisfies the 4 constraints of each component.
  const Vec3d c{0.5 * (cell.lo[0] + cell.hi[0]), 0.5 * (cell.lo[1] + cell.hi[1]),
                0.5 * (cell.lo[2] + cell.hi[2])};
  Eigen::Matrix4d G = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 4, 3> Ma = Eigen::Matrix<double, 4, 3>::Zero();
  std::vector<Eigen::Vector4d> m(grains.size());
  for (size_t k = 0; k < grains.size(); ++k) {
    const Vec3d& X = positions[grains[k]];
    m[k] = Eigen::Vector4d(1.0, X[0] - c[0], X[1] - c[1], X[2] - c[2]);
    G += w[k] * m[k] * m[k].transpose();
    for (int j = 0; j < 3; ++j) Ma.col(j) += m[k] * raw[k][j];
  }
  Eigen::Matrix<double, 4, 3> rhs = Eigen::Matrix<double, 4, 3>::Zero();
  for (int j = 0; j < 3; ++j) rhs(1 + j, j) = V;
  // G mixes [m^2] and [m^4] entries: solve the rescaled system S G S (S = diag(1, 1/L,
  // 1/L, 1/L)) so that the rank test compares like with like.
  const double L = std::cbrt(cell.volume());
  const Eigen::Vector4d sd(1.0, 1.0 / L, 1.0 / L, 1.0 / L);
  Eigen::FullPivLU<Eigen::Matrix4d> lu(sd.asDiagonal() * G * sd.asDiagonal());
  lu.setThreshold(1e-10);
  require(lu.rank() == 4, "boundary_area_vectors: the boundary grains of region ", r,
          " do not span three dimensions (coplanar or too few)");
  const Eigen::Matrix<double, 4, 3> coef = sd.asDiagonal() * lu.solve(sd.asDiagonal() * (rhs - Ma));
  for (size_t k = 0; k < grains.size(); ++k) {
    if (!(w[k] > 0.0)) continue;
    const Eigen::Vector3d delta = w[k] * (coef.transpose() * m[k]);
    for (int j = 0; j < 3; ++j) out[grains[k]][j] = raw[k][j] + delta[j];
  }
}

/// Region r bounded by the parallelepiped `frame`: the unit-cube construction in the
/// fractional coordinates s = h^-1 (X - o), mapped back by b = V h^-T b' (then
/// sum b = 0 and sum (X - c) (x) b = V h (sum (s - c') (x) b') h^-1 = V I).
void frame_area_vectors(int r, const RegionFrame& frame, double V, const std::vector<int>& grains,
                        const std::vector<Vec3d>& positions, std::vector<Vec3d>& out) {
  std::vector<Vec3d> s(positions.size(), Vec3d{0, 0, 0}), unit(positions.size(), Vec3d{0, 0, 0});
  for (int g : grains) s[g] = frame.fractional(positions[g]);
  RegionBox cube;
  cube.hi = {1.0, 1.0, 1.0};
  region_area_vectors(r, cube, 1.0, grains, s, unit);
  const std::array<double, 9> a = frame.inverse();  // b_j = V (h^-T b')_j = V sum_i (h^-1)_ij b'_i
  for (int g : grains)
    for (int j = 0; j < 3; ++j)
      out[g][j] = V * (a[j] * unit[g][0] + a[3 + j] * unit[g][1] + a[6 + j] * unit[g][2]);
}

}  // namespace

std::vector<Vec3d> boundary_area_vectors(const RegionSet& regions, const std::vector<Vec3d>& positions) {
  const int nr = regions.size();
  require(static_cast<int>(regions.cells.size()) == nr || static_cast<int>(regions.frames.size()) == nr,
          "boundary_area_vectors: ", regions.cells.size(), " region cells and ", regions.frames.size(),
          " region frames for ", nr, " regions (the kinematic strain needs every region's box or frame)");
  std::vector<std::vector<int>> members(nr);
  for (size_t g = 0; g < positions.size(); ++g)
    if (regions.grain_region[g] >= 0) members[regions.grain_region[g]].push_back(static_cast<int>(g));
  std::vector<Vec3d> out(positions.size(), Vec3d{0, 0, 0});
  for (int r = 0; r < nr; ++r) {
    if (static_cast<int>(regions.frames.size()) == nr)
      frame_area_vectors(r, regions.frames[r], regions.volume[r], members[r], positions, out);
    else
      region_area_vectors(r, regions.cells[r], regions.volume[r], members[r], positions, out);
  }
  return out;
}

}  // namespace homog
}  // namespace grainlab
