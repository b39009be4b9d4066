/// \file DemEngineWalls.hpp
/// \brief DemEngine members of the planar walls: prescribed velocity and position, the
///        host-side wall motion and its deferred upload, the list-rebuild bound of the
///        wall motion, and the loads of the grains on the walls. Included only by
///        host/dem/DemEngine.cpp.
#pragma once

#include <algorithm>
#include <cmath>

#include "host/dem/DemEngine.hpp"

namespace grainlab {
namespace dem {

template <class ExecSpace>
std::vector<Vec3d> DemEngine<ExecSpace>::wall_forces() const {
  const auto f = wall_loads();
  std::vector<Vec3d> out(f.size());
  for (size_t w = 0; w < f.size(); ++w) out[w] = {f[w].force.x, f[w].force.y, f[w].force.z};
  return out;
}

template <class ExecSpace>
std::vector<typename EnergyTally<ExecSpace>::WallLoad> DemEngine<ExecSpace>::wall_loads() const {
  return EnergyTally<ExecSpace>::wall_loads(n_walls(), wpairs_, wres_, wall_load_scratch_);
}

template <class ExecSpace>
void DemEngine<ExecSpace>::set_wall_velocity(int w, const Vec3d& v) {
  require(w >= 0 && w < n_walls(), "DemEngine::set_wall_velocity: wall ", w, " out of range (", n_walls(),
          ")");
  for (int d = 0; d < 3; ++d) wall_vel_h_(w, d) = v[d];
  walls_stale_ = true;  // uploaded once before the next device use (a servo sets six per step)
}

template <class ExecSpace>
void DemEngine<ExecSpace>::set_wall_position(int w, const Vec3d& p) {
  require(w >= 0 && w < n_walls(), "DemEngine::set_wall_position: wall ", w, " out of range (", n_walls(),
          ")");
  for (int d = 0; d < 3; ++d) wall_point_h_(w, d) = p[d];
  walls_stale_ = true;
}

template <class ExecSpace>
const WallSet<typename ExecSpace::memory_space>& DemEngine<ExecSpace>::walls() const {
  upload_walls();
  return walls_;
}

template <class ExecSpace>
void DemEngine<ExecSpace>::move_walls() {
  bool moved = false;
  for (int w = 0; w < n_walls(); ++w)
    for (int d = 0; d < 3; ++d)
      if (wall_vel_h_(w, d) != 0.0) {
        wall_point_h_(w, d) += dt_ * wall_vel_h_(w, d);
        moved = true;
      }
  if (moved) walls_stale_ = true;
}

/// Upload the walls' points and velocities if the host copies changed since the last
/// upload (set_wall_velocity, set_wall_position, move_walls): one copy each per step
/// instead of one per setter call (each a synchronising copy on a GPU).
template <class ExecSpace>
void DemEngine<ExecSpace>::upload_walls() const {
  if (!walls_stale_) return;
  Kokkos::deep_copy(walls_.point, wall_point_h_);
  Kokkos::deep_copy(walls_.velocity, wall_vel_h_);
  walls_stale_ = false;
}

/// Largest distance a wall moved since the last list build [m].
template <class ExecSpace>
double DemEngine<ExecSpace>::max_wall_shift() const {
  double m = 0.0;
  for (int w = 0; w < n_walls(); ++w) {
    double s = 0.0;
    for (int d = 0; d < 3; ++d) {
      const double e = wall_point_h_(w, d) - wall_point_at_build_[size_t(w) * 3 + d];
      s += e * e;
    }
    m = std::max(m, std::sqrt(s));
  }
  return m;
}

}  // namespace dem
}  // namespace grainlab
