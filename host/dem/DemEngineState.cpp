/// \file DemEngineState.cpp
/// \brief Consistency checks of a DemEngineState and specimen cloning.
#include "host/dem/DemEngineState.hpp"

#include <algorithm>
#include <limits>

#include "host/common/Error.hpp"
#include "host/dem/DemLimits.hpp"

namespace grainlab {
namespace dem {
namespace {

void check_size(const std::string& what, const char* key, size_t have, size_t want) {
  require(have == want, what, ": '", key, "' has ", have, " values, expected ", want);
}

void check_offsets(const std::string& what, const char* key, const std::vector<int32_t>& off, size_t rows,
                   size_t total) {
  check_size(what, key, off.size(), rows + 1);
  require(off.front() == 0 && size_t(off.back()) == total, what, ": '", key, "' must run from 0 to ", total);
  for (size_t k = 0; k < rows; ++k) require(off[k] <= off[k + 1], what, ": '", key, "' decreases at ", k);
}

void check_ids(const std::string& what, const char* key, const std::vector<int32_t>& ids, int bound) {
  for (size_t k = 0; k < ids.size(); ++k)
    require(ids[k] >= 0 && ids[k] < bound, what, ": '", key, "'[", k, "] = ", ids[k], " is out of range [0, ",
            bound, ")");
}

void check_history(const std::string& what, const char* group, const DemHistoryArrays& h, size_t pairs) {
  const std::string g = std::string(group);
  check_size(what, (g + "/offset").c_str(), h.offset.size(), pairs + 1);
  check_size(what, (g + "/count").c_str(), h.count.size(), pairs);
  require(h.offset.front() == 0, what, ": '", g, "/offset' must start at 0");
  for (size_t p = 0; p < pairs; ++p)
    require(h.offset[p] <= h.offset[p + 1], what, ": '", g, "/offset' decreases at ", p);
  check_size(what, (g + "/node").c_str(), h.node.size(), size_t(h.offset.back()));
  check_size(what, (g + "/shear").c_str(), h.shear.size(), 3 * size_t(h.offset.back()));
}

void check_results(const std::string& what, const char* group, const DemPairResultArrays& r, size_t pairs,
                   bool wall_pairs) {
  const std::string g(group);
  auto s = [&](const char* key, size_t have, size_t want) {
    check_size(what, (g + "/" + key).c_str(), have, want);
  };
  s("force", r.force.size(), 3 * pairs);
  s("torque_first", r.torque_first.size(), 3 * pairs);
  s("torque_second", r.torque_second.size(), wall_pairs ? 0 : 3 * pairs);
  s("point", r.point.size(), 3 * pairs);
  s("normal", r.normal.size(), 3 * pairs);
  s("moment_first", r.moment_first.size(), 6 * pairs);
  s("node_count", r.node_count.size(), pairs);
  s("elastic_energy", r.elastic_energy.size(), pairs);
  s("friction_increment", r.friction_increment.size(), pairs);
  s("damping_increment", r.damping_increment.size(), pairs);
  s("max_penetration", r.max_penetration.size(), pairs);
  s("boundary_power", r.boundary_power.size(), wall_pairs ? pairs : 0);
}

/// Append rows [r0, r1) of `src` (cols values per row) to `dst`.
template <class T>
void append_rows(std::vector<T>& dst, const std::vector<T>& src, size_t r0, size_t r1, size_t cols) {
  dst.insert(dst.end(), src.begin() + r0 * cols, src.begin() + r1 * cols);
}

/// Rows [r0, r1) of every per-row array of a results block.
void append_results(DemPairResultArrays& d, const DemPairResultArrays& s, size_t r0, size_t r1,
                    bool wall_pairs) {
  append_rows(d.force, s.force, r0, r1, 3);
  append_rows(d.torque_first, s.torque_first, r0, r1, 3);
  if (!wall_pairs) append_rows(d.torque_second, s.torque_second, r0, r1, 3);
  append_rows(d.point, s.point, r0, r1, 3);
  append_rows(d.normal, s.normal, r0, r1, 3);
  append_rows(d.moment_first, s.moment_first, r0, r1, 6);
  append_rows(d.node_count, s.node_count, r0, r1, 1);
  append_rows(d.elastic_energy, s.elastic_energy, r0, r1, 1);
  append_rows(d.friction_increment, s.friction_increment, r0, r1, 1);
  append_rows(d.damping_increment, s.damping_increment, r0, r1, 1);
  append_rows(d.max_penetration, s.max_penetration, r0, r1, 1);
  if (wall_pairs) append_rows(d.boundary_power, s.boundary_power, r0, r1, 1);
}

/// History slots of pairs [p0, p1) appended after the slots already in d.
void append_history(DemHistoryArrays& d, const DemHistoryArrays& s, size_t p0, size_t p1) {
  if (d.offset.empty()) d.offset.push_back(0);
  for (size_t p = p0; p < p1; ++p) {
    d.offset.push_back(d.offset.back() + (s.offset[p + 1] - s.offset[p]));
    d.count.push_back(s.count[p]);
  }
  append_rows(d.node, s.node, size_t(s.offset[p0]), size_t(s.offset[p1]), 1);
  append_rows(d.shear, s.shear, size_t(s.offset[p0]), size_t(s.offset[p1]), 3);
}

/// CRS of `keys` (each in [0, rows)): offsets (rows + 1) and the item ids of each row ascending.
void transpose(const std::vector<int32_t>& keys, size_t rows, std::vector<int32_t>& offset,
               std::vector<int32_t>& items) {
  offset.assign(rows + 1, 0);
  for (int32_t k : keys) ++offset[size_t(k) + 1];
  for (size_t r = 0; r < rows; ++r) offset[r + 1] += offset[r];
  items.assign(keys.size(), 0);
  std::vector<int32_t> next(offset.begin(), offset.end() - 1);
  for (size_t i = 0; i < keys.size(); ++i) items[size_t(next[size_t(keys[i])]++)] = int32_t(i);
}

}  // namespace

void validate_dem_state(const DemEngineState& s, const std::string& what) {
  const size_t n = s.grains.morphology.size();
  const size_t nw = s.setup.walls.size(), ns = s.setup.specimens.size();
  check_size(what, "setup/grains", s.setup.grains.size(), n);
  for_each_dem_state_array(s, [&](const char* group, const char* name, const auto& v, size_t cols) {
    const std::string g(group);
    const std::string key = g + "/" + name;
    if (g == "state/grains") check_size(what, key.c_str(), v.size(), n * cols);
    if (g == "state/walls") check_size(what, key.c_str(), v.size(), nw * cols);
    if (g == "state/specimens") check_size(what, key.c_str(), v.size(), ns * cols);
  });
  check_ids(what, "state/grains/specimen", s.grains.specimen, int(ns));
  for (size_t g = 0; g < n; ++g) {
    const DemGrain& sg = s.setup.grains[g];
    require(sg.morphology == s.grains.morphology[g] && sg.material == s.grains.material[g] &&
                sg.specimen == s.grains.specimen[g] && sg.flags == s.grains.flags[g],
            what, ": grain ", g, ": morphology/material/specimen/flags differ between setup and state");
  }
  const DemPairListArrays& pl = s.pairs;
  const size_t np = pl.first.size();
  check_size(what, "lists/pairs/second", pl.second.size(), np);
  check_size(what, "lists/pairs/nodes_from_second", pl.nodes_from_second.size(), np);
  check_size(what, "lists/pairs/col_pair", pl.col_pair.size(), np);
  check_size(what, "lists/pairs/order", pl.order.size(), np);
  check_size(what, "lists/pairs/image", pl.image.size(), 3 * np);
  check_offsets(what, "lists/pairs/row_offset", pl.row_offset, n, np);
  check_offsets(what, "lists/pairs/col_offset", pl.col_offset, n, np);
  check_ids(what, "lists/pairs/first", pl.first, int(n));
  check_ids(what, "lists/pairs/second", pl.second, int(n));
  check_ids(what, "lists/pairs/col_pair", pl.col_pair, int(np));
  check_ids(what, "lists/pairs/order", pl.order, int(np));
  const DemWallPairListArrays& wl = s.wall_pairs;
  const size_t nwp = wl.wall.size();
  check_size(what, "lists/wall_pairs/grain", wl.grain.size(), nwp);
  check_size(what, "lists/wall_pairs/grain_pair", wl.grain_pair.size(), nwp);
  check_offsets(what, "lists/wall_pairs/wall_offset", wl.wall_offset, nw, nwp);
  check_offsets(what, "lists/wall_pairs/grain_offset", wl.grain_offset, n, nwp);
  check_ids(what, "lists/wall_pairs/wall", wl.wall, int(nw));
  check_ids(what, "lists/wall_pairs/grain", wl.grain, int(n));
  check_ids(what, "lists/wall_pairs/grain_pair", wl.grain_pair, int(nwp));
  check_history(what, "history/pairs", s.pair_history, np);
  check_history(what, "history/wall_pairs", s.wall_history, nwp);
  check_results(what, "state/pair_results", s.pair_results, np, false);
  check_results(what, "state/wall_results", s.wall_results, nwp, true);
  require(s.dt > 0.0 && s.skin >= 0.0 && s.steps >= 0 && s.rebuilds >= 1, what,
          ": clock/list bookkeeping invalid (dt=", s.dt, ", skin=", s.skin, ", steps=", s.steps,
          ", rebuilds=", s.rebuilds, ")");
}

DemEngineState clone_specimen(const DemEngineState& s, int specimen, int copies) {
  validate_dem_state(s, "clone_specimen");
  const int ns = static_cast<int>(s.setup.specimens.size());
  require(specimen >= 0 && specimen < ns, "clone_specimen: specimen ", specimen, " out of range (", ns, ")");
  require(copies >= 1, "clone_specimen: copies must be >= 1, got ", copies);
  // Grain and wall ranges of the specimen (both are sorted by specimen).
  const auto& sp = s.grains.specimen;
  const int g0 = int(std::lower_bound(sp.begin(), sp.end(), specimen) - sp.begin());
  const int g1 = int(std::upper_bound(sp.begin(), sp.end(), specimen) - sp.begin());
  // The batch's size before anything is copied: grains in an int, memory on this machine.
  const double total = double(g1 - g0) * double(copies);
  require(total <= double(std::numeric_limits<int>::max()), "clone_specimen: copies = ", copies, " x ",
          g1 - g0, " grains = ", total, " grains is out of range [1, ", std::numeric_limits<int>::max(), "]");
  require_dem_memory(total, s.setup.config.history_slots,
                     cat("clone_specimen: copies = ", copies, " x ", g1 - g0));
  int w0 = 0, w1 = 0;
  {
    const auto& ws = s.setup.walls;
    while (w0 < int(ws.size()) && ws[w0].specimen < specimen) ++w0;
    w1 = w0;
    while (w1 < int(ws.size()) && ws[w1].specimen == specimen) ++w1;
  }
  const int ng = g1 - g0, nw = w1 - w0;
  const int p0 = s.pairs.row_offset[g0], p1 = s.pairs.row_offset[g1];
  const int q0 = s.wall_pairs.wall_offset[w0], q1 = s.wall_pairs.wall_offset[w1];

  DemEngineState c;
  c.setup.materials = s.setup.materials;
  c.setup.pair_laws = s.setup.pair_laws;
  c.setup.config = s.setup.config;
  c.setup.specimens.assign(copies, s.setup.specimens[specimen]);
  c.rebuilds = s.rebuilds;
  c.steps = s.steps;
  c.time = s.time;
  c.dt = s.dt;
  c.skin = s.skin;
  for (int k = 0; k < copies; ++k) {
    const int gshift = k * ng - g0, wshift = k * nw - w0, pshift = k * (p1 - p0) - p0;
    for (int g = g0; g < g1; ++g) {
      DemGrain dg = s.setup.grains[g];
      dg.specimen = k;
      c.setup.grains.push_back(dg);
    }
    for (int w = w0; w < w1; ++w) {
      DemWall dw = s.setup.walls[w];
      dw.specimen = k;
      c.setup.walls.push_back(dw);
    }
    // Grain arrays.
    DemGrainArrays& dg = c.grains;
    const DemGrainArrays& sg = s.grains;
    append_rows(dg.position, sg.position, g0, g1, 3);
    append_rows(dg.orientation, sg.orientation, g0, g1, 4);
    append_rows(dg.velocity, sg.velocity, g0, g1, 3);
    append_rows(dg.angular_velocity, sg.angular_velocity, g0, g1, 3);
    append_rows(dg.force, sg.force, g0, g1, 3);
    append_rows(dg.torque, sg.torque, g0, g1, 3);
    append_rows(dg.position_at_build, sg.position_at_build, g0, g1, 3);
    append_rows(dg.morphology, sg.morphology, g0, g1, 1);
    append_rows(dg.material, sg.material, g0, g1, 1);
    dg.specimen.insert(dg.specimen.end(), size_t(ng), k);
    append_rows(dg.flags, sg.flags, g0, g1, 1);
    append_rows(dg.work_body, sg.work_body, g0, g1, 1);
    append_rows(dg.work_boundary, sg.work_boundary, g0, g1, 1);
    append_rows(dg.dissipated_friction, sg.dissipated_friction, g0, g1, 1);
    append_rows(dg.dissipated_contact_damping, sg.dissipated_contact_damping, g0, g1, 1);
    append_rows(dg.dissipated_global_damping, sg.dissipated_global_damping, g0, g1, 1);
    // Walls and specimen bookkeeping.
    append_rows(c.wall_point, s.wall_point, w0, w1, 3);
    append_rows(c.wall_velocity, s.wall_velocity, w0, w1, 3);
    append_rows(c.wall_point_at_build, s.wall_point_at_build, w0, w1, 3);
    c.initial_balance.push_back(s.initial_balance[specimen]);
    c.initial_scale.push_back(s.initial_scale[specimen]);
    c.initial_power.push_back(s.initial_power[specimen]);
    append_rows(c.cell_h, s.cell_h, specimen, specimen + 1, 9);
    append_rows(c.cell_velocity_gradient, s.cell_velocity_gradient, specimen, specimen + 1, 9);
    append_rows(c.cell_h_at_build, s.cell_h_at_build, specimen, specimen + 1, 9);
    append_rows(c.cell_work, s.cell_work, specimen, specimen + 1, 1);
    // Grain pairs [p0, p1): first/second shifted; processing order kept within the copy.
    for (int p = p0; p < p1; ++p) {
      c.pairs.first.push_back(s.pairs.first[p] + gshift);
      c.pairs.second.push_back(s.pairs.second[p] + gshift);
      c.pairs.nodes_from_second.push_back(s.pairs.nodes_from_second[p]);
      for (int d = 0; d < 3; ++d) c.pairs.image.push_back(s.pairs.image[3 * size_t(p) + d]);
    }
    for (int p : s.pairs.order)
      if (p >= p0 && p < p1) c.pairs.order.push_back(p + pshift);
    append_history(c.pair_history, s.pair_history, p0, p1);
    append_results(c.pair_results, s.pair_results, p0, p1, false);
    // Wall pairs [q0, q1).
    for (int q = q0; q < q1; ++q) {
      c.wall_pairs.wall.push_back(s.wall_pairs.wall[q] + wshift);
      c.wall_pairs.grain.push_back(s.wall_pairs.grain[q] + gshift);
    }
    append_history(c.wall_history, s.wall_history, q0, q1);
    append_results(c.wall_results, s.wall_results, q0, q1, true);
  }
  if (c.pair_history.offset.empty()) c.pair_history.offset.push_back(0);
  if (c.wall_history.offset.empty()) c.wall_history.offset.push_back(0);
  const size_t n = size_t(ng) * copies, nwt = size_t(nw) * copies;
  std::vector<int32_t> unused;
  transpose(c.pairs.first, n, c.pairs.row_offset, unused);
  transpose(c.pairs.second, n, c.pairs.col_offset, c.pairs.col_pair);
  transpose(c.wall_pairs.wall, nwt, c.wall_pairs.wall_offset, unused);
  transpose(c.wall_pairs.grain, n, c.wall_pairs.grain_offset, c.wall_pairs.grain_pair);
  validate_dem_state(c, "clone_specimen result");
  return c;
}

}  // namespace dem
}  // namespace grainlab
