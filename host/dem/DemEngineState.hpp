/// \file DemEngineState.hpp
/// \brief Complete host copy of a DemEngine (checkpoint / restart / clone): every device
///        array needed to continue a run bit for bit, as flat row-major vectors, plus the
///        setup, the clock and the list and energy bookkeeping.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/dem/DemTypes.hpp"

namespace grainlab {
namespace dem {

/// \brief Per-grain arrays (n rows; 3 or 4 columns where noted), GrainState order.
struct DemGrainArrays {
  std::vector<double> position, orientation, velocity, angular_velocity;  ///< n x 3 (orientation n x 4)
  std::vector<double> force, torque;                                      ///< last evaluation, n x 3
  std::vector<double> position_at_build;                                  ///< n x 3
  std::vector<int32_t> morphology, material, specimen;
  std::vector<uint32_t> flags;
  std::vector<double> work_body, work_boundary, dissipated_friction, dissipated_contact_damping,
      dissipated_global_damping;  ///< cumulative tallies [J]
};

/// \brief A grain-pair candidate list (PairList) in CRS form.
struct DemPairListArrays {
  std::vector<int32_t> first, second, row_offset, col_offset, col_pair, order;
  std::vector<int32_t> image;  ///< periodic image n of the second grain, pairs x 3 (zero: none)
  std::vector<uint8_t> nodes_from_second;
};

/// \brief A grain-wall candidate list (WallPairList).
struct DemWallPairListArrays {
  std::vector<int32_t> wall, grain, wall_offset, grain_offset, grain_pair;
};

/// \brief Tangential history (ContactHistory) of one list. Slots past count(p) of a
///        pair hold node -1 and zero shear (they are never read).
struct DemHistoryArrays {
  std::vector<int64_t> offset;  ///< n_pairs + 1
  std::vector<int32_t> count, node;
  std::vector<double> shear;  ///< slots x 3
};

/// \brief PairResults of the last force evaluation of one list.
struct DemPairResultArrays {
  std::vector<double> force, torque_first, torque_second, point,
      normal;  ///< pairs x 3 (torque_second: grain pairs)
  std::vector<double> moment_first;  ///< pairs x 6 (PairResults::moment_first)
  std::vector<int32_t> node_count;
  std::vector<double> elastic_energy, friction_increment, damping_increment, max_penetration;
  std::vector<double> boundary_power;  ///< wall pairs only
};

/// \brief Everything DemEngine needs to continue a run bit for bit (see
///        DemEngine::save_state and the DemEngine(morphologies, state) constructor). The
///        morphology library is kept apart (checkpoints embed it).
struct DemEngineState {
  DemSetup setup;  ///< the setup the run started from (materials, walls, specimens, config)
  DemGrainArrays grains;
  DemPairListArrays pairs;
  DemHistoryArrays pair_history;
  DemPairResultArrays pair_results;
  DemWallPairListArrays wall_pairs;
  DemHistoryArrays wall_history;
  DemPairResultArrays wall_results;
  std::vector<double> wall_point, wall_velocity, wall_point_at_build;  ///< n_walls x 3
  std::vector<double> initial_balance, initial_scale, initial_power;   ///< per specimen
  /// \brief Periodic cells, per specimen: current h, L and h at the last list build
  ///        (row-major 3x3 blocks, specimens x 9), cumulative work of the cell [J].
  std::vector<double> cell_h, cell_velocity_gradient, cell_h_at_build, cell_work;
  int rebuilds = 0;
  int64_t steps = 0;
  double time = 0, dt = 0, skin = 0;

  /// \brief Number of grains.
  int n_grains() const { return static_cast<int>(grains.morphology.size()); }
};

/// \brief Call f(group, name, vector, columns) for every array of the state, in a fixed
///        order (checkpoint I/O walks this table; State may be const).
template <class State, class F>
void for_each_dem_state_array(State& s, F&& f) {
  auto grains = [&](auto& g) {
    f("state/grains", "position", g.position, 3);
    f("state/grains", "orientation", g.orientation, 4);
    f("state/grains", "velocity", g.velocity, 3);
    f("state/grains", "angular_velocity", g.angular_velocity, 3);
    f("state/grains", "force", g.force, 3);
    f("state/grains", "torque", g.torque, 3);
    f("state/grains", "position_at_build", g.position_at_build, 3);
    f("state/grains", "morphology", g.morphology, 1);
    f("state/grains", "material", g.material, 1);
    f("state/grains", "specimen", g.specimen, 1);
    f("state/grains", "flags", g.flags, 1);
    f("state/grains", "work_body", g.work_body, 1);
    f("state/grains", "work_boundary", g.work_boundary, 1);
    f("state/grains", "dissipated_friction", g.dissipated_friction, 1);
    f("state/grains", "dissipated_contact_damping", g.dissipated_contact_damping, 1);
    f("state/grains", "dissipated_global_damping", g.dissipated_global_damping, 1);
  };
  auto results = [&](const char* group, auto& r) {
    f(group, "force", r.force, 3);
    f(group, "torque_first", r.torque_first, 3);
    f(group, "torque_second", r.torque_second, 3);
    f(group, "point", r.point, 3);
    f(group, "normal", r.normal, 3);
    f(group, "moment_first", r.moment_first, 6);
    f(group, "node_count", r.node_count, 1);
    f(group, "elastic_energy", r.elastic_energy, 1);
    f(group, "friction_increment", r.friction_increment, 1);
    f(group, "damping_increment", r.damping_increment, 1);
    f(group, "max_penetration", r.max_penetration, 1);
    f(group, "boundary_power", r.boundary_power, 1);
  };
  auto history = [&](const char* group, auto& h) {
    f(group, "offset", h.offset, 1);
    f(group, "count", h.count, 1);
    f(group, "node", h.node, 1);
    f(group, "shear", h.shear, 3);
  };
  grains(s.grains);
  results("state/pair_results", s.pair_results);
  results("state/wall_results", s.wall_results);
  f("state/walls", "point", s.wall_point, 3);
  f("state/walls", "velocity", s.wall_velocity, 3);
  f("state/walls", "point_at_build", s.wall_point_at_build, 3);
  f("state/specimens", "initial_balance", s.initial_balance, 1);
  f("state/specimens", "initial_scale", s.initial_scale, 1);
  f("state/specimens", "initial_power", s.initial_power, 1);
  f("state/specimens", "cell", s.cell_h, 9);
  f("state/specimens", "cell_velocity_gradient", s.cell_velocity_gradient, 9);
  f("state/specimens", "cell_at_build", s.cell_h_at_build, 9);
  f("state/specimens", "cell_work", s.cell_work, 1);
  f("lists/pairs", "first", s.pairs.first, 1);
  f("lists/pairs", "second", s.pairs.second, 1);
  f("lists/pairs", "nodes_from_second", s.pairs.nodes_from_second, 1);
  f("lists/pairs", "row_offset", s.pairs.row_offset, 1);
  f("lists/pairs", "col_offset", s.pairs.col_offset, 1);
  f("lists/pairs", "col_pair", s.pairs.col_pair, 1);
  f("lists/pairs", "order", s.pairs.order, 1);
  f("lists/pairs", "image", s.pairs.image, 3);
  f("lists/wall_pairs", "wall", s.wall_pairs.wall, 1);
  f("lists/wall_pairs", "grain", s.wall_pairs.grain, 1);
  f("lists/wall_pairs", "wall_offset", s.wall_pairs.wall_offset, 1);
  f("lists/wall_pairs", "grain_offset", s.wall_pairs.grain_offset, 1);
  f("lists/wall_pairs", "grain_pair", s.wall_pairs.grain_pair, 1);
  history("history/pairs", s.pair_history);
  history("history/wall_pairs", s.wall_history);
}

/// \brief Throw grainlab::Error naming `what` and the array when the state's arrays are
///        inconsistent (lengths against the grain, pair, wall and specimen counts, CRS
///        offsets, ids out of range).
void validate_dem_state(const DemEngineState& s, const std::string& what);

/// \brief A batch of `copies` identical specimens, each a copy of specimen `specimen` of
///        `s` (grains, walls, specimen entry, lists, histories, results, tallies; pair
///        indices shifted, CRS offsets rebuilt). Stepping the batch advances every copy
///        bit for bit like the single specimen.
DemEngineState clone_specimen(const DemEngineState& s, int specimen, int copies);

}  // namespace dem
}  // namespace grainlab
