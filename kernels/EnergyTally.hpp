/// \file EnergyTally.hpp
/// \brief Per-specimen energy reductions (kinetic, stored elastic, cumulative
///        dissipation and work; thesis Eqs. 4.24-4.25) and per-wall reaction forces.
#pragma once

#include <vector>

#include "kernels/ContactLists.hpp"
#include "kernels/GrainState.hpp"
#include "kernels/Quaternion.hpp"

namespace grainlab {

/// \brief Energies of one specimen [J].
struct SpecimenEnergySums {
  double kinetic_translational;
  double kinetic_rotational;
  double elastic;          ///< stored in grain-grain and grain-wall contact springs (Eq. 4.25)
  double friction;         ///< cumulative Coulomb slip dissipation (Eq. 4.24)
  double contact_damping;  ///< cumulative viscous contact dissipation
  double global_damping;   ///< cumulative background damping dissipation
  double work_body;        ///< cumulative work of gravity
  double work_boundary;    ///< cumulative work of walls and fixed grains (right-point rule per step)
  double boundary_power;   ///< current power of walls and fixed grains on the specimen [W]

  KOKKOS_INLINE_FUNCTION SpecimenEnergySums()
      : kinetic_translational(0),
        kinetic_rotational(0),
        elastic(0),
        friction(0),
        contact_damping(0),
        global_damping(0),
        work_body(0),
        work_boundary(0),
        boundary_power(0) {}
  KOKKOS_INLINE_FUNCTION SpecimenEnergySums& operator+=(const SpecimenEnergySums& o) {
    add_into(*this, o);
    return *this;
  }
  /// Kokkos 3.4 reductions join through volatile references.
  KOKKOS_INLINE_FUNCTION void operator+=(const volatile SpecimenEnergySums& o) volatile {
    add_into(*this, o);
  }
  /// \brief a += o term by term (shared by the plain and the volatile join).
  template <class A, class B>
  KOKKOS_INLINE_FUNCTION static void add_into(A& a, const B& o) {
    a.kinetic_translational += o.kinetic_translational;
    a.kinetic_rotational += o.kinetic_rotational;
    a.elastic += o.elastic;
    a.friction += o.friction;
    a.contact_damping += o.contact_damping;
    a.global_damping += o.global_damping;
    a.work_body += o.work_body;
    a.work_boundary += o.work_boundary;
    a.boundary_power += o.boundary_power;
  }
};

}  // namespace grainlab

namespace Kokkos {
/// \brief Identity of the sum reduction over SpecimenEnergySums.
template <>
struct reduction_identity<grainlab::SpecimenEnergySums> {
  KOKKOS_FORCEINLINE_FUNCTION static grainlab::SpecimenEnergySums sum() {
    return grainlab::SpecimenEnergySums();
  }
};
}  // namespace Kokkos

namespace grainlab {

/// \brief Energy and wall-force reductions on ExecSpace.
template <class ExecSpace>
struct EnergyTally {
  using memory_space = typename ExecSpace::memory_space;
  static_assert(Kokkos::SpaceAccessibility<ExecSpace, memory_space>::accessible,
                "grainlab::EnergyTally: execution space cannot access its memory space");
  using member_type = typename Kokkos::TeamPolicy<ExecSpace>::member_type;

  /// \brief Energies of every specimen.
  /// \param specimen_offset specimen s owns grains [offset(s), offset(s+1))
  /// \param wall_specimen_offset specimen s owns walls [offset(s), offset(s+1))
  static std::vector<SpecimenEnergySums> specimens(
      const GrainState<memory_space>& s, const Kokkos::View<int32_t*, memory_space>& specimen_offset,
      const Kokkos::View<int32_t*, memory_space>& wall_specimen_offset, const PairList<memory_space>& pairs,
      const PairResults<memory_space>& pr, const WallPairList<memory_space>& wpairs,
      const PairResults<memory_space>& wr) {
    const int ns = static_cast<int>(specimen_offset.extent(0)) - 1;
    Kokkos::View<SpecimenEnergySums*, memory_space> out("grainlab::EnergyTally::out", ns);
    auto st = s;
    auto so = specimen_offset;
    auto wso = wall_specimen_offset;
    auto row = pairs.row_offset;
    auto pe = pr.elastic_energy;
    auto woff = wpairs.wall_offset;
    auto we = wr.elastic_energy;
    auto wp = wr.boundary_power;
    const bool have_pairs = pairs.count > 0, have_walls = wpairs.count > 0;
    Kokkos::parallel_for(
        "grainlab::EnergyTally::specimens", Kokkos::TeamPolicy<ExecSpace>(ns, Kokkos::AUTO),
        KOKKOS_LAMBDA(const member_type& team) {
          const int sp = team.league_rank();
          SpecimenEnergySums e;
          Kokkos::parallel_reduce(
              Kokkos::TeamThreadRange(team, so(sp), so(sp + 1)),
              [&](const int g, SpecimenEnergySums& acc) {
                const double m = st.mass(g);
                acc.kinetic_translational +=
                    0.5 * m *
                    (st.velocity(g, 0) * st.velocity(g, 0) + st.velocity(g, 1) * st.velocity(g, 1) +
                     st.velocity(g, 2) * st.velocity(g, 2));
                const Quat q{st.orientation(g, 0), st.orientation(g, 1), st.orientation(g, 2),
                             st.orientation(g, 3)};
                const Vec3 wb = rotate_inverse(
                    q, Vec3{st.angular_velocity(g, 0), st.angular_velocity(g, 1), st.angular_velocity(g, 2)});
                acc.kinetic_rotational +=
                    0.5 * (st.inertia(g, 0) * wb.x * wb.x + st.inertia(g, 1) * wb.y * wb.y +
                           st.inertia(g, 2) * wb.z * wb.z);
                acc.friction += st.dissipated_friction(g);
                acc.contact_damping += st.dissipated_contact_damping(g);
                acc.global_damping += st.dissipated_global_damping(g);
                acc.work_body += st.work_body(g);
                acc.work_boundary += st.work_boundary(g);
                if (st.flags(g) & kGrainFixed)
                  acc.boundary_power -=
                      st.force(g, 0) * st.velocity(g, 0) + st.force(g, 1) * st.velocity(g, 1) +
                      st.force(g, 2) * st.velocity(g, 2) + st.torque(g, 0) * st.angular_velocity(g, 0) +
                      st.torque(g, 1) * st.angular_velocity(g, 1) +
                      st.torque(g, 2) * st.angular_velocity(g, 2);
              },
              e);
          double el = 0.0;
          if (have_pairs)
            Kokkos::parallel_reduce(
                Kokkos::TeamThreadRange(team, row(so(sp)), row(so(sp + 1))),
                [&](const int p, double& acc) { acc += pe(p); }, el);
          double wel = 0.0, wpw = 0.0;
          if (have_walls) {
            Kokkos::parallel_reduce(
                Kokkos::TeamThreadRange(team, woff(wso(sp)), woff(wso(sp + 1))),
                [&](const int p, double& acc) { acc += we(p); }, wel);
            Kokkos::parallel_reduce(
                Kokkos::TeamThreadRange(team, woff(wso(sp)), woff(wso(sp + 1))),
                [&](const int p, double& acc) { acc += wp(p); }, wpw);
          }
          Kokkos::single(Kokkos::PerTeam(team), [&]() {
            e.elastic = el + wel;
            e.boundary_power += wpw;
            out(sp) = e;
          });
        });
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
    std::vector<SpecimenEnergySums> v(ns);
    for (int k = 0; k < ns; ++k) v[k] = h(k);
    return v;
  }

  /// \brief What the grains exert on one wall at the last evaluation.
  struct WallLoad {
    Vec3 force{0.0, 0.0, 0.0};  ///< force of the grains on the wall [N]
    int nodes = 0;              ///< contacting surface nodes
    int grains = 0;             ///< grains with at least one contacting node
  };

  /// \brief Device scratch of wall_loads() (n_walls x 5), kept by the caller so that a
  ///        call every step allocates nothing.
  using WallLoadScratch = Kokkos::View<double* [5], Kokkos::LayoutRight, memory_space>;

  /// \brief Per wall, summed over its pairs in CRS (wall) order: force on the wall,
  ///        contacting nodes and contacting grains (one kernel, one copy to the host).
  ///        `scratch` is (re)allocated only when its extent differs from n_walls.
  static std::vector<WallLoad> wall_loads(int n_walls, const WallPairList<memory_space>& wpairs,
                                          const PairResults<memory_space>& wr, WallLoadScratch& scratch) {
    std::vector<WallLoad> v(n_walls);
    if (n_walls == 0 || wpairs.count == 0) return v;
    if (scratch.extent(0) != size_t(n_walls))
      scratch = WallLoadScratch(
          Kokkos::view_alloc(Kokkos::WithoutInitializing, "grainlab::EnergyTally::wall_load"), n_walls);
    auto out = scratch;
    auto woff = wpairs.wall_offset;
    auto wf = wr.force;
    auto wn = wr.node_count;
    Kokkos::parallel_for(
        "grainlab::EnergyTally::wall_loads", Kokkos::RangePolicy<ExecSpace>(0, n_walls),
        KOKKOS_LAMBDA(const int w) {
          double f[5] = {0.0, 0.0, 0.0, 0.0, 0.0};
          for (int p = woff(w); p < woff(w + 1); ++p) {
            for (int d = 0; d < 3; ++d) f[d] -= wf(p, d);
            f[3] += wn(p);
            f[4] += wn(p) > 0 ? 1.0 : 0.0;
          }
          for (int d = 0; d < 5; ++d) out(w, d) = f[d];
        });
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
    for (int w = 0; w < n_walls; ++w)
      v[w] = WallLoad{Vec3{h(w, 0), h(w, 1), h(w, 2)}, static_cast<int>(h(w, 3)), static_cast<int>(h(w, 4))};
    return v;
  }
};

}  // namespace grainlab
