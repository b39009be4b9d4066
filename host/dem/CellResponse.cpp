/// \file CellResponse.cpp
/// \brief cell_response (host/dem/CellResponse.hpp), compiled once per enabled backend.
#include "host/dem/CellResponse.hpp"

#include "kernels/CellResponse.hpp"
#include "kernels/RegionReduction.hpp"

namespace grainlab {
namespace dem {

namespace {

template <class ExecSpace, bool WithStiffness>
std::vector<double> response_sums(const DemEngine<ExecSpace>& e) {
  using Space = typename ExecSpace::memory_space;
  using Pass = CellResponsePass<Space, WithStiffness>;
  CellResponseInputs<Space> in;
  in.position = e.grains().position;
  in.mass = e.grains().mass;
  in.flags = e.grains().flags;
  in.material = e.grains().material;
  in.specimen = e.grains().specimen;
  in.pairs = e.pairs();
  in.results = e.pair_results();
  in.shift = e.pair_shift();
  in.periodic = static_cast<int>(in.shift.extent(0)) >= in.pairs.count ? 1 : 0;
  in.laws = e.law_table();
  in.n_materials = static_cast<int>(e.setup().materials.size());
  std::vector<double> out;
  RegionReduction<ExecSpace>::run(
      WithStiffness ? "grainlab::CellResponse::stiffness" : "grainlab::CellResponse::stress",
      RegionReductionMethod::automatic, e.n_pairs(), e.n_specimens(),
      [&](const int r0, const int rn) {
        Pass p;
        p.region_begin = r0;
        p.region_count = rn;
        p.value_count = rn * Pass::kFields;
        p.in = in;
        return p;
      },
      out);
  return out;
}

}  // namespace

template <class ExecSpace>
std::vector<CellResponse> cell_response(const DemEngine<ExecSpace>& engine, bool with_stiffness) {
  using F = CellResponseFields;
  const int ns = engine.n_specimens();
  const std::vector<double> sums =
      with_stiffness ? response_sums<ExecSpace, true>(engine) : response_sums<ExecSpace, false>(engine);
  const int K = with_stiffness ? F::kAll : F::kStressOnly;
  std::vector<CellResponse> out(ns);
  for (int s = 0; s < ns; ++s) {
    const double V = engine.cell_volume(s);
    if (!(V > 0.0)) continue;
    const double* a = sums.data() + size_t(s) * K;
    CellResponse& r = out[s];
    for (int q = 0; q < 9; ++q) r.stress[q] = a[F::kStress + q] / V;
    r.stiffness.contacts = static_cast<int>(a[F::kContacts] + 0.5);
    if (!with_stiffness) continue;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          for (int m = 0; m < 3; ++m) {
            const int f = 6 * F::sym(i, k) + F::sym(j, m);
            r.stiffness.modulus[27 * i + 9 * j + 3 * k + m] = a[F::kModulus + f] / V;
            r.stiffness.viscosity[27 * i + 9 * j + 3 * k + m] = a[F::kViscosity + f] / V;
          }
  }
  return out;
}

#define GRAINLAB_CELL_RESPONSE_INSTANTIATE(Space) \
  template std::vector<CellResponse> cell_response<Space>(const DemEngine<Space>&, bool);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_CELL_RESPONSE_INSTANTIATE)
#undef GRAINLAB_CELL_RESPONSE_INSTANTIATE

}  // namespace dem
}  // namespace grainlab
