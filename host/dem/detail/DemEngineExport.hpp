/// \file DemEngineExport.hpp
/// \brief DemEngine members that copy the grains and contacts to the host and count the
///        contacting nodes. Included only by host/dem/DemEngine.cpp.
#pragma once

#include "host/dem/DemEngine.hpp"

namespace grainlab {
namespace dem {

template <class ExecSpace>
DemHostGrains DemEngine<ExecSpace>::grains_to_host() const {
  DemHostGrains h;
  auto cp = [&](const typename GrainState<memory_space>::Vec3View& v, std::vector<Vec3d>& out) {
    auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    out.resize(n_);
    for (int g = 0; g < n_; ++g) out[g] = {m(g, 0), m(g, 1), m(g, 2)};
  };
  cp(grains_.position, h.position);
  cp(grains_.velocity, h.velocity);
  cp(grains_.angular_velocity, h.angular_velocity);
  cp(grains_.force, h.force);
  cp(grains_.torque, h.torque);
  auto q = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grains_.orientation);
  h.orientation.resize(n_);
  for (int g = 0; g < n_; ++g) h.orientation[g] = {q(g, 0), q(g, 1), q(g, 2), q(g, 3)};
  auto ids = [&](const typename GrainState<memory_space>::IntView& v, std::vector<int>& out) {
    auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    out.assign(m.data(), m.data() + n_);
  };
  ids(grains_.morphology, h.morphology);
  ids(grains_.material, h.material);
  ids(grains_.specimen, h.specimen);
  auto fl = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grains_.flags);
  h.flags.assign(fl.data(), fl.data() + n_);
  return h;
}

template <class ExecSpace>
DemHostContacts DemEngine<ExecSpace>::contacts_to_host() const {
  DemHostContacts c;
  if (pairs_.count == 0) return c;
  auto first = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pairs_.first);
  auto second = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pairs_.second);
  auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pres_.node_count);
  auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pres_.force);
  auto pt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pres_.point);
  auto nr = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pres_.normal);
  auto el = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pres_.elastic_energy);
  auto sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pair_shift_);
  for (int p = 0; p < pairs_.count; ++p) {
    if (cnt(p) == 0) continue;
    c.first.push_back(first(p));
    c.second.push_back(second(p));
    c.node_count.push_back(cnt(p));
    c.force.push_back({f(p, 0), f(p, 1), f(p, 2)});
    c.point.push_back({pt(p, 0), pt(p, 1), pt(p, 2)});
    c.normal.push_back({nr(p, 0), nr(p, 1), nr(p, 2)});
    c.elastic_energy.push_back(el(p));
    c.shift.push_back({sh(p, 0), sh(p, 1), sh(p, 2)});
  }
  return c;
}

template <class ExecSpace>
int64_t DemEngine<ExecSpace>::contact_node_count() const {
  auto pc = pres_.node_count;
  auto wc = wres_.node_count;
  int64_t a = 0, b = 0;
  if (pairs_.count > 0)
    Kokkos::parallel_reduce(
        "grainlab::DemEngine::count_pair_nodes", Kokkos::RangePolicy<ExecSpace>(0, pairs_.count),
        KOKKOS_LAMBDA(const int p, int64_t& s) { s += pc(p); }, a);
  if (wpairs_.count > 0)
    Kokkos::parallel_reduce(
        "grainlab::DemEngine::count_wall_nodes", Kokkos::RangePolicy<ExecSpace>(0, wpairs_.count),
        KOKKOS_LAMBDA(const int p, int64_t& s) { s += wc(p); }, b);
  return a + b;
}

}  // namespace dem
}  // namespace grainlab
