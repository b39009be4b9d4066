/// \file PeriodicStrain.cpp
/// \brief Cell strain measures (see PeriodicStrain.hpp).
#include "host/dem/PeriodicStrain.hpp"

#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dem {

namespace {

Mat3d inverse3(const Mat3d& m) {
  const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                     m[2] * (m[3] * m[7] - m[4] * m[6]);
  require(det != 0.0 && std::isfinite(det), "cell_strain: the reference cell is singular (det h0 = ", det,
          ")");
  const double i = 1.0 / det;
  return {(m[4] * m[8] - m[5] * m[7]) * i, (m[2] * m[7] - m[1] * m[8]) * i, (m[1] * m[5] - m[2] * m[4]) * i,
          (m[5] * m[6] - m[3] * m[8]) * i, (m[0] * m[8] - m[2] * m[6]) * i, (m[2] * m[3] - m[0] * m[5]) * i,
          (m[3] * m[7] - m[4] * m[6]) * i, (m[1] * m[6] - m[0] * m[7]) * i, (m[0] * m[4] - m[1] * m[3]) * i};
}

}  // namespace

Mat3d cell_matrix(const PeriodicCell& cell) {
  Mat3d h{};
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) h[3 * r + k] = cell.h[r][k];
  return h;
}

Mat3d cell_deformation_gradient(const PeriodicCell& cell, const Mat3d& h0) {
  const Mat3d inv = inverse3(h0);
  Mat3d F{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) F[3 * i + j] += cell.h[i][k] * inv[3 * k + j];
  return F;
}

Mat3d cell_strain(const PeriodicCell& cell, const Mat3d& h0) {
  const Mat3d F = cell_deformation_gradient(cell, h0);
  Mat3d e{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e[3 * i + j] = 0.5 * (F[3 * i + j] + F[3 * j + i]) - (i == j ? 1.0 : 0.0);
  return e;
}

std::array<double, 6> periodic_mandel_strain(const PeriodicCell& cell, const Mat3d& h0) {
  return mandel_strain(cell_strain(cell, h0));
}

std::array<double, 6> mandel_strain(const Mat3d& e) {
  const double r2 = std::sqrt(2.0);
  return {e[0], e[4], e[8], r2 * e[5], r2 * e[2], r2 * e[1]};
}

}  // namespace dem
}  // namespace grainlab
