/// \file DemEngineStateIo.hpp
/// \brief DemEngine members that save and restore the complete state (DemEngineState):
///        the visitors pairing each device array with its host vector, the history
///        copies, the restoring constructor and save_state(). Included only by
///        host/dem/DemEngine.cpp.
#pragma once

#include <algorithm>
#include <string>
#include <type_traits>

#include "host/dem/DemEngine.hpp"
#include "host/dem/DemFailureDiagnosis.hpp"
#include "host/dem/MorphologyUpload.hpp"
#include "host/dem/ViewTransfer.hpp"

namespace grainlab {
namespace dem {
namespace detail {

/// \brief Pair each GrainState view with its DemGrainArrays vector: f(name, view, vector).
template <class Views, class Arrays, class F>
void visit_grain_arrays(Views& v, Arrays& a, const F& f) {
  f("position", v.position, a.position);
  f("orientation", v.orientation, a.orientation);
  f("velocity", v.velocity, a.velocity);
  f("angular_velocity", v.angular_velocity, a.angular_velocity);
  f("force", v.force, a.force);
  f("torque", v.torque, a.torque);
  f("position_at_build", v.position_at_build, a.position_at_build);
  f("morphology", v.morphology, a.morphology);
  f("material", v.material, a.material);
  f("specimen", v.specimen, a.specimen);
  f("flags", v.flags, a.flags);
  f("work_body", v.work_body, a.work_body);
  f("work_boundary", v.work_boundary, a.work_boundary);
  f("dissipated_friction", v.dissipated_friction, a.dissipated_friction);
  f("dissipated_contact_damping", v.dissipated_contact_damping, a.dissipated_contact_damping);
  f("dissipated_global_damping", v.dissipated_global_damping, a.dissipated_global_damping);
}

/// \brief The same for a PairList and its DemPairListArrays.
template <class Views, class Arrays, class F>
void visit_pair_list(Views& v, Arrays& a, const F& f) {
  f("pair_first", v.first, a.first);
  f("pair_second", v.second, a.second);
  f("pair_nodes_from_second", v.nodes_from_second, a.nodes_from_second);
  f("pair_row_offset", v.row_offset, a.row_offset);
  f("pair_col_offset", v.col_offset, a.col_offset);
  f("pair_col_pair", v.col_pair, a.col_pair);
  f("pair_order", v.order, a.order);
  f("pair_image", v.image, a.image);
}

/// \brief The same for a WallPairList and its DemWallPairListArrays.
template <class Views, class Arrays, class F>
void visit_wall_pair_list(Views& v, Arrays& a, const F& f) {
  f("wall_pair_wall", v.wall, a.wall);
  f("wall_pair_grain", v.grain, a.grain);
  f("wall_pair_wall_offset", v.wall_offset, a.wall_offset);
  f("wall_pair_grain_offset", v.grain_offset, a.grain_offset);
  f("wall_pair_grain_pair", v.grain_pair, a.grain_pair);
}

/// \brief The same for PairResults and DemPairResultArrays.
template <class Views, class Arrays, class F>
void visit_results(Views& v, Arrays& a, const F& f) {
  f("result_force", v.force, a.force);
  f("result_torque_first", v.torque_first, a.torque_first);
  f("result_torque_second", v.torque_second, a.torque_second);
  f("result_point", v.point, a.point);
  f("result_normal", v.normal, a.normal);
  f("result_moment_first", v.moment_first, a.moment_first);
  f("result_node_count", v.node_count, a.node_count);
  f("result_elastic_energy", v.elastic_energy, a.elastic_energy);
  f("result_friction_increment", v.friction_increment, a.friction_increment);
  f("result_damping_increment", v.damping_increment, a.damping_increment);
  f("result_max_penetration", v.max_penetration, a.max_penetration);
  f("result_boundary_power", v.boundary_power, a.boundary_power);
}

/// \brief A ContactHistory uploaded from its host arrays with up(name, view, vector).
template <class MemorySpace, class F>
ContactHistory<MemorySpace> history_from(const DemHistoryArrays& a, const F& up) {
  ContactHistory<MemorySpace> h;
  up("history_offset", h.offset, a.offset);
  up("history_count", h.count, a.count);
  up("history_node", h.node, a.node);
  up("history_shear", h.shear, a.shear);
  h.pairs = static_cast<int>(a.count.size());
  h.slots = a.offset.back();
  return h;
}

/// \brief Host copy of a history; unused slots (past min(count, capacity)) get node -1
///        and zero shear so that saved states do not carry uninitialised memory.
template <class MemorySpace>
void history_to(const ContactHistory<MemorySpace>& h, DemHistoryArrays& a) {
  a.offset = view_to_vector(h.offset);
  a.count = view_to_vector(h.count);
  a.node = view_to_vector(h.node);
  a.shear = view_to_vector(h.shear);
  for (size_t p = 0; p < a.count.size(); ++p) {
    const int64_t used = std::min<int64_t>(a.count[p], a.offset[p + 1] - a.offset[p]);
    for (int64_t k = a.offset[p] + used; k < a.offset[p + 1]; ++k) {
      a.node[size_t(k)] = -1;
      for (int d = 0; d < 3; ++d) a.shear[size_t(k) * 3 + d] = 0.0;
    }
  }
}

}  // namespace detail

template <class ExecSpace>
DemEngine<ExecSpace>::DemEngine(const std::vector<morphology::LevelSetGrain>& morphologies, const DemEngineState& st)
    : setup_(st.setup) {
  using namespace detail;
  validate_dem_setup(setup_, morphologies);
  validate_dem_state(st, "DemEngine restore");
  validate_dem_failure_config(setup_.config);
  morph_ = upload_morphologies<memory_space>(morphologies);
  n_ = static_cast<int>(setup_.grains.size());
  n_mat_ = static_cast<int>(setup_.materials.size());
  dt_ = st.dt;
  skin_ = st.skin;
  symmetric_ = setup_.config.symmetric_contacts;
  interp_ = setup_.config.interpolation;
  profile_ = setup_.config.profile;
  upload_state(morphologies);  // static per-grain data (mass, inertia, radius, laws) from setup
  upload_walls_and_specimens();
  upload_cells_from_setup();
  restore_cells(st);
  const auto up = [](const char* name, auto& view, const auto& data) {
    view = vector_to_view<std::decay_t<decltype(view)>>(std::string("grainlab::DemEngine::") + name, data);
  };
  visit_grain_arrays(grains_, st.grains, up);
  visit_pair_list(pairs_, st.pairs, up);
  pairs_.count = static_cast<int>(st.pairs.first.size());
  pair_shift_ = typename GrainState<memory_space>::Vec3View("grainlab::DemEngine::pair_shift", pairs_.count);
  visit_wall_pair_list(wpairs_, st.wall_pairs, up);
  wpairs_.count = static_cast<int>(st.wall_pairs.wall.size());
  hist_ = history_from<memory_space>(st.pair_history, up);
  whist_ = history_from<memory_space>(st.wall_history, up);
  hist_next_ = ContactHistory<memory_space>(hist_.offset);
  whist_next_ = ContactHistory<memory_space>(whist_.offset);
  visit_results(pres_, st.pair_results, up);
  visit_results(wres_, st.wall_results, up);
  copy_vector_into("state/walls/point", st.wall_point, walls_.point);
  copy_vector_into("state/walls/velocity", st.wall_velocity, walls_.velocity);
  Kokkos::deep_copy(wall_point_h_, walls_.point);
  Kokkos::deep_copy(wall_vel_h_, walls_.velocity);
  wall_point_at_build_ = st.wall_point_at_build;
  initial_balance_ = st.initial_balance;
  initial_scale_ = st.initial_scale;
  initial_power_ = st.initial_power;
  rebuilds_ = st.rebuilds;
  time_ = st.time;
  steps_ = st.steps;
  update_pair_shifts();  // shifts and cell power of the saved forces (deterministic, as saved)
}

template <class ExecSpace>
DemEngineState DemEngine<ExecSpace>::save_state() const {
  using namespace detail;
  DemEngineState st;
  st.setup = setup_;
  const auto down = [](const char*, const auto& view, auto& data) { data = view_to_vector(view); };
  visit_grain_arrays(grains_, st.grains, down);
  visit_pair_list(pairs_, st.pairs, down);
  visit_wall_pair_list(wpairs_, st.wall_pairs, down);
  history_to(hist_, st.pair_history);
  history_to(whist_, st.wall_history);
  visit_results(pres_, st.pair_results, down);
  visit_results(wres_, st.wall_results, down);
  upload_walls();
  st.wall_point = view_to_vector(walls_.point);
  st.wall_velocity = view_to_vector(walls_.velocity);
  st.wall_point_at_build = wall_point_at_build_;
  st.initial_balance = initial_balance_;
  st.initial_scale = initial_scale_;
  st.initial_power = initial_power_;
  save_cells(st);
  st.rebuilds = rebuilds_;
  st.steps = steps_;
  st.time = time_;
  st.dt = dt_;
  st.skin = skin_;
  return st;
}

}  // namespace dem
}  // namespace grainlab
