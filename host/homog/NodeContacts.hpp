/// \file NodeContacts.hpp
/// \brief Per-node contact records of a DEM state (kernels/HomogenizationNodes.hpp) on the
///        host, per pair aggregated alongside, optionally restricted to a region, and their
///        HDF5 file (`grainlab sample --contacts`, layout in docs/homogenization.md "Per-node
///        contacts").
#pragma once

#include <string>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/dem/DemSetup.hpp"
#include "kernels/HomogenizationNodes.hpp"

namespace grainlab {
namespace homog {

/// \brief Host copy of the per-node records (vectors on the pair's first grain) and of the
///        pairs they belong to.
struct HostNodeContacts {
  // Per node.
  std::vector<int> pair;                 ///< index into the per-pair arrays below
  std::vector<int> node;                 ///< node id (see NodeContactRecords::node)
  std::vector<int> node_first;           ///< 1: the node is on the first grain
  std::vector<double> point;             ///< n x 3 [m]
  std::vector<double> normal;            ///< n x 3, unit, on first
  std::vector<double> force;             ///< n x 3, elastic + frictional, on first [N]
  std::vector<double> normal_force;      ///< [N]
  std::vector<double> tangential_force;  ///< n x 3 [N]
  std::vector<int> sliding;              ///< 1: at the Coulomb cap
  std::vector<double> mobilized;         ///< |f_t| / (mu f_n)
  // Per pair (grain pairs in contact that have records).
  std::vector<int> first, second;      ///< grain ids
  std::vector<int64_t> node_offset;    ///< pair k owns nodes [node_offset[k], node_offset[k+1])
  std::vector<double> pair_force;      ///< P x 3: the engine's aggregated force on first [N]
  std::vector<double> damping_force;   ///< P x 3: pair_force - sum of its nodes' forces (viscous part) [N]
  std::vector<int> engine_node_count;  ///< P: the engine's contacting-node count of the pair
  /// \brief Number of node records.
  size_t size() const { return normal_force.size(); }
};

/// \brief Per-node contact records of the grain pairs in contact at `engine`'s last force
///        evaluation; with `grain_region` and `region` >= 0 only pairs with at least one
///        grain in that region.
template <class ExecSpace>
HostNodeContacts node_contacts(const dem::DemEngine<ExecSpace>& engine,
                               const std::vector<int>* grain_region = nullptr, int region = -1);

/// \brief Write `c` to `path` (temp file + rename): group /node_contacts (per node) and
///        /pairs (per pair), attributes format, schema_version 1, step, time.
void write_node_contacts(const std::string& path, const HostNodeContacts& c, int64_t step, double time);

// ---------------------------------------------------------------------------------------

namespace detail {

template <class ExecSpace, ContactInterpolation Interp>
void node_contact_passes(const dem::DemEngine<ExecSpace>& e,
                         NodeContactRecords<typename ExecSpace::memory_space>& out) {
  using Mem = typename ExecSpace::memory_space;
  using Law = typename dem::DemEngine<ExecSpace>::Law;
  const auto table = dem::dem_law_table(e.setup());
  Kokkos::View<typename Law::Params*, Mem> law("grainlab::NodeContacts::law", table.size());
  auto lh = Kokkos::create_mirror_view(law);
  for (size_t k = 0; k < table.size(); ++k) lh(k) = table[k];
  Kokkos::deep_copy(law, lh);
  const int np = e.n_pairs();
  bool periodic = false;
  for (int s = 0; s < e.n_specimens(); ++s) periodic = periodic || e.cell(s).periodic;
  HomogNodeContacts<Mem, Law, Interp> k{e.grains(),
                                        e.morphology(),
                                        e.pairs(),
                                        e.pair_history(),
                                        e.pair_results(),
                                        law,
                                        static_cast<int>(e.setup().materials.size()),
                                        e.setup().config.symmetric_contacts,
                                        e.pair_shift(),
                                        periodic && static_cast<int>(e.pair_shift().extent(0)) >= np,
                                        Kokkos::View<int32_t*, Mem>("grainlab::NodeContacts::counts", np),
                                        Kokkos::View<int64_t*, Mem>("grainlab::NodeContacts::offset", np + 1),
                                        {},
                                        false};
  if (np == 0) return;
  Kokkos::parallel_for("grainlab::Homogenization::node_contacts_count", Kokkos::RangePolicy<ExecSpace>(0, np),
                       k);
  const auto counts = k.counts;
  const auto offset = k.offset;
  int64_t total = 0;
  Kokkos::parallel_scan("grainlab::Homogenization::node_contacts_offsets",
                        Kokkos::RangePolicy<ExecSpace>(0, np), NodeContactOffsets<Mem>{counts, offset},
                        total);
  Kokkos::deep_copy(Kokkos::subview(offset, np), total);
  out.count = static_cast<int>(total);
  out.pair = decltype(out.pair)("grainlab::NodeContacts::pair", total);
  out.node = decltype(out.node)("grainlab::NodeContacts::node", total);
  out.node_first = decltype(out.node_first)("grainlab::NodeContacts::node_first", total);
  out.point = decltype(out.point)("grainlab::NodeContacts::point", total);
  out.normal = decltype(out.normal)("grainlab::NodeContacts::normal", total);
  out.force = decltype(out.force)("grainlab::NodeContacts::force", total);
  out.normal_force = decltype(out.normal_force)("grainlab::NodeContacts::normal_force", total);
  out.tangential_force = decltype(out.tangential_force)("grainlab::NodeContacts::tangential_force", total);
  out.sliding = decltype(out.sliding)("grainlab::NodeContacts::sliding", total);
  out.mobilized = decltype(out.mobilized)("grainlab::NodeContacts::mobilized", total);
  k.out = out;
  k.fill = true;
  Kokkos::parallel_for("grainlab::Homogenization::node_contacts_fill", Kokkos::RangePolicy<ExecSpace>(0, np),
                       k);
}

template <class T, class V>
std::vector<T> to_host_vector(const V& v) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  std::vector<T> out(h.size());
  for (size_t k = 0; k < h.size(); ++k) out[k] = static_cast<T>(h.data()[k]);
  return out;
}

}  // namespace detail

template <class ExecSpace>
HostNodeContacts node_contacts(const dem::DemEngine<ExecSpace>& engine, const std::vector<int>* grain_region,
                               int region) {
  NodeContactRecords<typename ExecSpace::memory_space> rec;
  switch (engine.setup().config.interpolation) {
    case ContactInterpolation::Trilinear:
      detail::node_contact_passes<ExecSpace, ContactInterpolation::Trilinear>(engine, rec);
      break;
    case ContactInterpolation::TrilinearSmoothGradient:
      detail::node_contact_passes<ExecSpace, ContactInterpolation::TrilinearSmoothGradient>(engine, rec);
      break;
    default:
      detail::node_contact_passes<ExecSpace, ContactInterpolation::Cubic>(engine, rec);
  }
  HostNodeContacts c;
  if (rec.count == 0) {
    c.node_offset = {0};
    return c;
  }
  const auto pair = detail::to_host_vector<int>(rec.pair);
  const auto node = detail::to_host_vector<int>(rec.node);
  const auto first_flag = detail::to_host_vector<int>(rec.node_first);
  const auto point = detail::to_host_vector<double>(rec.point);
  const auto normal = detail::to_host_vector<double>(rec.normal);
  const auto force = detail::to_host_vector<double>(rec.force);
  const auto fn = detail::to_host_vector<double>(rec.normal_force);
  const auto ft = detail::to_host_vector<double>(rec.tangential_force);
  const auto sliding = detail::to_host_vector<int>(rec.sliding);
  const auto mob = detail::to_host_vector<double>(rec.mobilized);
  const auto pfirst = detail::to_host_vector<int>(engine.pairs().first);
  const auto psecond = detail::to_host_vector<int>(engine.pairs().second);
  const auto pforce = detail::to_host_vector<double>(engine.pair_results().force);
  const auto pcount = detail::to_host_vector<int>(engine.pair_results().node_count);
  c.node_offset = {0};
  for (size_t k = 0; k < pair.size();) {
    const int p = pair[k];
    size_t e = k;
    while (e < pair.size() && pair[e] == p) ++e;
    const bool keep = !grain_region || region < 0 || (*grain_region)[pfirst[p]] == region ||
                      (*grain_region)[psecond[p]] == region;
    if (keep) {
      const int idx = static_cast<int>(c.first.size());
      double sum[3] = {0, 0, 0};
      for (size_t n = k; n < e; ++n) {
        c.pair.push_back(idx);
        c.node.push_back(node[n]);
        c.node_first.push_back(first_flag[n]);
        c.normal_force.push_back(fn[n]);
        c.sliding.push_back(sliding[n]);
        c.mobilized.push_back(mob[n]);
        for (int d = 0; d < 3; ++d) {
          c.point.push_back(point[3 * n + d]);
          c.normal.push_back(normal[3 * n + d]);
          c.force.push_back(force[3 * n + d]);
          c.tangential_force.push_back(ft[3 * n + d]);
          sum[d] += force[3 * n + d];
        }
      }
      c.first.push_back(pfirst[p]);
      c.second.push_back(psecond[p]);
      c.engine_node_count.push_back(pcount[p]);
      for (int d = 0; d < 3; ++d) {
        c.pair_force.push_back(pforce[3 * size_t(p) + d]);
        c.damping_force.push_back(pforce[3 * size_t(p) + d] - sum[d]);
      }
      c.node_offset.push_back(static_cast<int64_t>(c.size()));
    }
    k = e;
  }
  return c;
}

}  // namespace homog
}  // namespace grainlab
