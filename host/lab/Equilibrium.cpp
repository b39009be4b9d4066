/// \file Equilibrium.cpp
/// \brief Equilibrium measures (host/lab/Equilibrium.hpp), compiled once per enabled backend.
#include "host/lab/Equilibrium.hpp"

#include <algorithm>
#include <limits>

#include "kernels/EquilibriumMeasures.hpp"
#include "kernels/Homogenization.hpp"
#include "kernels/RegionReduction.hpp"

namespace grainlab {
namespace lab {

template <class ExecSpace>
std::vector<EquilibriumState> specimen_equilibrium(const dem::DemEngine<ExecSpace>& engine, const int min_contacts) {
  using Space = typename ExecSpace::memory_space;
  using F = EquilibriumFields;
  const int n = engine.n_grains(), ns = engine.n_specimens();
  // The load-bearing skeleton: the homogenization's rattler sweep (only its contact inputs).
  HomogInputs<Space> in;
  in.pairs = engine.pairs();
  in.pair_results = engine.pair_results();
  in.wall_pairs = engine.wall_pairs();
  in.wall_results = engine.wall_pair_results();
  in.active = Kokkos::View<uint8_t*, Space>("grainlab::Equilibrium::active", n);
  in.active_contacts = Kokkos::View<int32_t*, Space>("grainlab::Equilibrium::active_contacts", n);
  in.n_grains = n;
  Homogenization<ExecSpace>::rattlers(in, Kokkos::View<uint8_t*, Space>("grainlab::Equilibrium::active_next", n),
                                      min_contacts);
  Kokkos::View<double* [3], Kokkos::LayoutRight, Space> gravity("grainlab::Equilibrium::gravity", ns);
  auto gh = Kokkos::create_mirror_view(gravity);
  for (int s = 0; s < ns; ++s)
    for (int d = 0; d < 3; ++d) gh(s, d) = engine.setup().specimens[s].gravity[d];
  Kokkos::deep_copy(gravity, gh);
  std::vector<double> sums;
  RegionReduction<ExecSpace>::run(
      "grainlab::Equilibrium::sums", RegionReductionMethod::automatic, n + engine.n_pairs(), ns,
      [&](const int r0, const int rn) {
        EquilibriumPass<Space> p;
        p.region_begin = r0;
        p.region_count = rn;
        p.value_count = rn * F::kCount;
        p.grains = engine.grains();
        p.pairs = engine.pairs();
        p.results = engine.pair_results();
        p.active = in.active;
        p.gravity = gravity;
        p.n_grains = n;
        return p;
      },
      sums);
  const std::vector<dem::DemEnergyReport> energy = engine.energies();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<EquilibriumState> out(ns);
  for (int s = 0; s < ns; ++s) {
    const double* a = sums.data() + size_t(s) * F::kCount;
    EquilibriumState& e = out[s];
    const double contacts = a[F::kContacts], fc = a[F::kContactForce];
    e.unbalanced_force_ratio = (contacts == 0.0 || fc == 0.0)
                                   ? inf
                                   : (a[F::kNetForce] / std::max(a[F::kFreeGrains], 1.0)) / (fc / contacts);
    const double elastic = energy[s].elastic;
    e.kinetic_energy_ratio = elastic > 0 ? a[F::kKineticActive] / elastic : inf;
    e.kinetic_energy_ratio_all = elastic > 0 ? energy[s].kinetic() / elastic : inf;
    e.rattler_fraction = a[F::kGrains] > 0 ? a[F::kRattlers] / a[F::kGrains] : 0.0;
  }
  return out;
}

#define GRAINLAB_LAB_EQUILIBRIUM_INSTANTIATE(Space) \
  template std::vector<EquilibriumState> specimen_equilibrium<Space>(const dem::DemEngine<Space>&, int);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_LAB_EQUILIBRIUM_INSTANTIATE)
#undef GRAINLAB_LAB_EQUILIBRIUM_INSTANTIATE

}  // namespace lab
}  // namespace grainlab
