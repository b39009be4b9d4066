/// \file KinematicsTestSupport.hpp
/// \brief Tensor helpers of the homogenization kinematics tests (tstHomogKinematics.hpp,
///        tstHomogPeriodicKinematics.hpp): e . theta and max-norm differences of row-major
///        3 x 3 tensors.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "host/homog/MicroState.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace test {

/// \brief Sphere radius [m] of the kinematics tests' lattices.
inline constexpr double kRadius = 0.5e-3;
/// \brief Lattice spacing [m] of those lattices: no two spheres touch.
inline constexpr double kSpacing = 1.25e-3;

/// \brief The one sphere morphology of those lattices (radius kRadius, a coarse grid: the
///        kinematic measures read positions and orientations only).
inline std::vector<morphology::LevelSetGrain> kinematics_library() {
  morphology::BuildOptions opt;
  opt.cells_per_diameter = 10;
  opt.nodes = 20;
  return {morphology::make_sphere(kRadius, opt)};
}

/// \brief e_ijk t_k, row-major (the microrotation term of the micropolar strain, Eq. 6.1).
inline homog::Tensor9 permutation_dot(const Vec3d& t) { return {0, t[2], -t[1], -t[2], 0, t[0], t[1], -t[0], 0}; }

/// \brief max_k |a_k - b_k|.
inline double max_abs_diff(const homog::Tensor9& a, const homog::Tensor9& b) {
  double m = 0;
  for (int k = 0; k < 9; ++k) m = std::max(m, std::fabs(a[k] - b[k]));
  return m;
}

/// \brief max_k |a_k|.
inline double max_abs(const homog::Tensor9& a) { return max_abs_diff(a, homog::Tensor9{}); }

}  // namespace test
}  // namespace grainlab
