/// \file BoxControl.hpp
/// \brief The wall boxes of a running engine: their measures from one wall-load reduction
///        and the wall velocities of given strain rates. Shared by the wall-box lab
///        (LabSession), the batches of boxes (PathBatch) and the benchmarks.
#pragma once

#include <vector>

#include "host/dem/WallBox.hpp"

namespace grainlab {
namespace lab {

/// \brief Measures of every box of `boxes` (dem::measure_box) from the current wall points
///        of `engine` and `loads`, the loads of every wall of its last evaluation
///        (DemEngine::wall_loads()).
template <class Engine, class WallLoads>
std::vector<dem::BoxState> measure_boxes(const Engine& engine, const std::vector<dem::WallBox>& boxes,
                                         const WallLoads& loads) {
  std::vector<Vec3d> points(engine.n_walls()), forces(loads.size());
  for (int w = 0; w < engine.n_walls(); ++w) points[w] = engine.wall_position(w);
  for (size_t w = 0; w < loads.size(); ++w) forces[w] = {loads[w].force.x, loads[w].force.y, loads[w].force.z};
  std::vector<dem::BoxState> out;
  for (const dem::WallBox& b : boxes) out.push_back(dem::measure_box(b, engine.setup().walls, points, forces));
  return out;
}

/// \brief Per axis of `box`, the mean of its two walls' contacting nodes and grains in
///        `loads` (the servo's stiffness and damping estimate, ServoInput).
template <class WallLoads>
void box_wall_contacts(const dem::WallBox& box, const WallLoads& loads, Vec3d& nodes, Vec3d& grains) {
  for (int a = 0; a < 3; ++a) {
    nodes[a] = 0.5 * (double(loads[box.lo[a]].nodes) + double(loads[box.hi[a]].nodes));
    grains[a] = 0.5 * (double(loads[box.lo[a]].grains) + double(loads[box.hi[a]].grains));
  }
}

/// \brief Move the two walls of each axis a of `box` symmetrically at 0.5 rate[a] length[a]
///        (rate: strain rate of the axis, extension positive [1/s]; length [m]).
template <class Engine>
void set_box_wall_rates(Engine& engine, const dem::WallBox& box, const Vec3d& rate, const Vec3d& length) {
  for (int a = 0; a < 3; ++a) {
    const double v = 0.5 * rate[a] * length[a];
    Vec3d lo{0, 0, 0}, hi{0, 0, 0};
    lo[a] = -v;
    hi[a] = v;
    engine.set_wall_velocity(box.lo[a], lo);
    engine.set_wall_velocity(box.hi[a], hi);
  }
}

}  // namespace lab
}  // namespace grainlab
