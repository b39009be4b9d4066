/// \file RegionReduction.hpp
/// \brief Launch code of the per-region array reductions of the homogenization passes
///        (R regions x K fields, region-major). Two ways, chosen per execution space in
///        ForceAccumulationTraits.hpp (RegionReductionTraits):
///        - range: a Kokkos array reduction (value_type = double[R x K]) over a
///          RangePolicy of the items. Bitwise reproducible on Serial/OpenMP for a fixed
///          thread count (the only way on host backends). On CUDA, Kokkos 3.4 keeps one
///          R x K array per thread of a block in shared memory, so R x K is bounded
///          (RegionReductionTraits::range_values) and many regions take many launches,
///          each over all items.
///        - team_scratch (devices, many regions): one R x K block per team in shared
///          memory; each item's contribution to one region is summed in a thread-private
///          K-array and added to the block with shared-memory atomics; the teams' blocks
///          are summed in a fixed order by a second kernel. One pass over the items for up
///          to RegionReductionTraits::team_values / K regions. Not bitwise reproducible
///          (atomic order).
///        A pass functor derives from homog::RegionArrayReduction and provides
///        kFields, regions_of(item, int[2]) (the distinct global regions an item adds to)
///        and contribute(item, acc, only) (only < 0: every region of the chunk, acc has
///        R x K values; only >= 0: just region `only`, acc has K values).
#pragma once

#include <string>
#include <vector>

#include "kernels/ForceAccumulationTraits.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {

/// \brief Which reduction a RegionReduction launch uses.
enum class RegionReductionMethod {
  automatic,    ///< RegionReductionTraits' choice for the execution space and size
  range,        ///< array reduction over a RangePolicy (chunks of regions on devices)
  team_scratch  ///< shared-memory block per team (devices only; host backends use range)
};

/// \brief Per-region array reductions on ExecSpace (see the file comment).
template <class ExecSpace>
struct RegionReduction {
  using memory_space = typename ExecSpace::memory_space;
  using Traits = RegionReductionTraits<ExecSpace>;
  static_assert(Kokkos::SpaceAccessibility<ExecSpace, memory_space>::accessible,
                "grainlab::RegionReduction: execution space cannot access its memory space");

  /// \brief true when `method` resolves to the team-scratch way for n_regions x fields.
  static bool uses_team_scratch(const RegionReductionMethod method, const int n_regions, const int fields) {
    if (!Traits::has_team_scratch) return false;
    if (method == RegionReductionMethod::range) return false;
    if (method == RegionReductionMethod::team_scratch) return true;
    return n_regions * fields > Traits::range_values;
  }

  /// \brief Regions per launch of the chosen way.
  static int regions_per_launch(const bool team, const int fields) {
    const int values = team ? Traits::team_values : Traits::range_values;
    if (values <= 0) return 1 << 30;  // host: unbounded
    return values / fields > 0 ? values / fields : 1;
  }

  /// \brief Sums of the passes make_pass(r0, rn) (region chunk [r0, r0 + rn)) over the
  ///        items [0, items) into `out` (host, resized to n_regions x Pass::kFields).
  template <class MakePass>
  static void run(const std::string& label, const RegionReductionMethod method, const int items,
                  const int n_regions, const MakePass& make_pass, std::vector<double>& out) {
    using Pass = decltype(make_pass(0, 1));
    constexpr int K = Pass::kFields;
    out.assign(size_t(n_regions) * K, 0.0);
    if (items == 0 || n_regions == 0) return;
    const bool team = uses_team_scratch(method, n_regions, K);
    const int chunk = regions_per_launch(team, K);
    for (int r0 = 0; r0 < n_regions; r0 += chunk) {
      const int rn = n_regions - r0 < chunk ? n_regions - r0 : chunk;
      const Pass pass = make_pass(r0, rn);
      double* dst = out.data() + size_t(r0) * K;
      if (team)
        team_reduce(label, pass, items, rn * K, dst);
      else
        Kokkos::parallel_reduce(label, Kokkos::RangePolicy<ExecSpace>(0, items), pass, dst);
    }
  }

  /// \brief The team-scratch way for one chunk of `values` = rn x K doubles (public: nvcc
  ///        refuses extended lambdas in private member functions).
  template <class Pass>
  static void team_reduce(const std::string& label, const Pass& pass, const int items, const int values,
                          double* out) {
    constexpr int K = Pass::kFields;
    using Policy = Kokkos::TeamPolicy<ExecSpace>;
    int league = (items + Traits::items_per_team - 1) / Traits::items_per_team;
    if (league > Traits::max_league) league = Traits::max_league;
    if (league < 1) league = 1;
    const int per_team = (items + league - 1) / league;
    const size_t bytes = size_t(values) * sizeof(double);
    Kokkos::View<double**, Kokkos::LayoutRight, memory_space> partial(label + "::partial", league, values);
    Kokkos::parallel_for(
        label + "::teams", Policy(league, Traits::team_size).set_scratch_size(0, Kokkos::PerTeam(bytes)),
        KOKKOS_LAMBDA(const typename Policy::member_type& m) {
          double* block = static_cast<double*>(m.team_scratch(0).get_shmem(bytes));
          Kokkos::parallel_for(Kokkos::TeamThreadRange(m, values), [&](const int v) { block[v] = 0.0; });
          m.team_barrier();
          const int b = m.league_rank() * per_team;
          const int e = b + per_team < items ? b + per_team : items;
          Kokkos::parallel_for(Kokkos::TeamThreadRange(m, b, e), [&](const int item) {
            int rg[2];
            const int n = pass.regions_of(item, rg);
            for (int j = 0; j < n; ++j) {
              const int r = pass.local(rg[j]);
              if (r < 0) continue;
              double a[K];
              for (int f = 0; f < K; ++f) a[f] = 0.0;
              pass.contribute(item, a, rg[j]);
              for (int f = 0; f < K; ++f)
                if (a[f] != 0.0) Kokkos::atomic_add(&block[r * K + f], a[f]);
            }
          });
          m.team_barrier();
          Kokkos::parallel_for(Kokkos::TeamThreadRange(m, values),
                               [&](const int v) { partial(m.league_rank(), v) = block[v]; });
        });
    Kokkos::View<double*, memory_space> total(label + "::total", values);
    Kokkos::parallel_for(
        label + "::sum", Kokkos::RangePolicy<ExecSpace>(0, values), KOKKOS_LAMBDA(const int v) {
          double t = 0.0;
          for (int l = 0; l < league; ++l) t += partial(l, v);
          total(v) = t;
        });
    Kokkos::View<double*, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> host(out, values);
    Kokkos::deep_copy(host, total);
  }
};

}  // namespace grainlab
