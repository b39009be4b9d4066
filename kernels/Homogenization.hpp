/// \file Homogenization.hpp
/// \brief Per-region reductions of the contact network of a DEM state (thesis 2.3.3,
///        Eqs. 2.25-2.27 and 2.37; 4.5.2, Eqs. 4.22-4.28): Love-Weber stress in its
///        per-grain form, coarse-grained couple stress, free energy, frictional
///        dissipation, fabric and force anisotropy sums, coordination, strong/weak split;
///        the rattler sweep and the per-grain stress moment. Runtime-size array
///        reductions (value_type = double[], R regions x K fields) over fixed RangePolicies:
///        bitwise reproducible on Serial/OpenMP for a fixed thread count, no atomics.
///        Periodic specimens: the second grain of a pair is the image x_b + h n (pair
///        shift), so its side uses x_c - h n - x_b (Eq. 2.38).
///        Formulas and conventions: docs/homogenization.md.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "kernels/ContactLaw.hpp"
#include "kernels/ContactLists.hpp"
#include "kernels/GrainState.hpp"
#include "kernels/HomogContact.hpp"
#include "kernels/KokkosCompat.hpp"
#include "kernels/RegionReduction.hpp"
#include "kernels/Vec3.hpp"

namespace grainlab {

/// \brief Device inputs of the homogenization kernels (shallow view handles, taken from
///        the engine at every call because list rebuilds reallocate them).
template <class MemorySpace>
struct HomogInputs {
  using Vec3View = Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace>;
  using IntView = Kokkos::View<int32_t*, MemorySpace>;
  using ScalarView = Kokkos::View<double*, MemorySpace>;
  Vec3View position;               ///< grain centroids [m]
  IntView morphology;              ///< grain -> morphology
  IntView material;                ///< grain -> material
  ScalarView morphology_volume;    ///< per morphology [m^3]
  ScalarView dissipated_friction;  ///< per grain, cumulative [J]
  PairList<MemorySpace> pairs;
  PairResults<MemorySpace> pair_results;
  WallPairList<MemorySpace> wall_pairs;
  PairResults<MemorySpace> wall_results;
  IntView wall_material;  ///< per wall
  /// \brief The engine's contact-law table (DemEngine::law_table(), always current: a
  ///        friction change is seen at once), index material_a * n_materials + material_b.
  Kokkos::View<const HookeanCoulomb::Params*, MemorySpace> laws;
  int n_materials = 0;
  IntView region;                              ///< per grain region id, -1: none
  Vec3View region_centroid;                    ///< per region [m]
  Kokkos::View<uint8_t*, MemorySpace> active;  ///< per grain: 1 not a rattler
  IntView active_contacts;                     ///< per grain: grain-grain contacts with non-rattlers
  /// \brief Per candidate pair the world-frame periodic shift h n of the second grain
  ///        (DemEngine::pair_shift(); zero in wall-bounded specimens) [m]. The second
  ///        grain's image is at x_b + shift, so its side of the contact sees the contact
  ///        point at x_c - shift. Used only when `periodic` is set.
  Vec3View pair_shift;
  int periodic = 0;  ///< 1: some specimen is periodic (pair_shift valid)
  int n_grains = 0;

  /// \brief Shift h n of pair p (zero unless periodic) [m].
  KOKKOS_INLINE_FUNCTION Vec3 shift(const int p) const {
    return periodic ? Vec3{pair_shift(p, 0), pair_shift(p, 1), pair_shift(p, 2)} : Vec3{0.0, 0.0, 0.0};
  }
};

/// \brief Pre-pass over the grain pairs: contacts, sum of f_n and sum of n (x) n per region
///        (half of each contact to each grain's region), for the mean normal force and
///        the contact anisotropy needed by the main pass.
template <class MemorySpace>
struct HomogPrePass : homog::RegionArrayReduction {
  static constexpr int kFields = homog::kPreFields;
  HomogInputs<MemorySpace> in;
  KOKKOS_INLINE_FUNCTION int regions_of(const int p, int* rg) const {
    if (in.pair_results.node_count(p) <= 0) return 0;
    return distinct_regions(in.region(in.pairs.first(p)), in.region(in.pairs.second(p)), rg);
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int p, double* acc) const { contribute(p, acc, -1); }
  KOKKOS_INLINE_FUNCTION void contribute(const int p, double* acc, const int only) const {
    if (in.pair_results.node_count(p) <= 0) return;
    const Vec3 f{in.pair_results.force(p, 0), in.pair_results.force(p, 1), in.pair_results.force(p, 2)};
    const Vec3 n{in.pair_results.normal(p, 0), in.pair_results.normal(p, 1), in.pair_results.normal(p, 2)};
    const double fn = dot(f, n);
    const int side[2] = {in.region(in.pairs.first(p)), in.region(in.pairs.second(p))};
    for (int s = 0; s < 2; ++s) {
      double* a = slot(acc, side[s], only, kFields);
      if (!a) continue;
      a[homog::kPreContacts] += 0.5;
      a[homog::kPreNormalForce] += 0.5 * fn;
      homog::HomogAccumulate::sym6(a + homog::kPreFabric, n, n, 0.5);
    }
  }
};

/// \brief Main pass, one fused range: [0, n_grains) grains, then the grain pairs, then
///        the wall pairs. `reference` holds per region (chunk-local index) the mean normal
///        force and the contact anisotropy a^n (7 values: <f_n>, a^n in xx..xy order).
template <class MemorySpace>
struct HomogMainPass : homog::RegionArrayReduction {
  static constexpr int kFields = homog::kMainFields;
  HomogInputs<MemorySpace> in;
  Kokkos::View<double**, Kokkos::LayoutRight, MemorySpace> reference;

  KOKKOS_INLINE_FUNCTION Vec3 centroid(const int g) const {
    return Vec3{in.position(g, 0), in.position(g, 1), in.position(g, 2)};
  }
  KOKKOS_INLINE_FUNCTION Vec3 region_centre(const int region) const {
    return Vec3{in.region_centroid(region, 0), in.region_centroid(region, 1), in.region_centroid(region, 2)};
  }

  /// \brief Stress, couple-stress and strong-stress terms of one grain side of a contact
  ///        on grain g (region r global): its force f, its first moment w (sum f_k (x)
  ///        (x_k - x_g) over the contact's nodes, row-major) and torque t about x_g, and its
  ///        mean contact point xc (the arm of the body-form couple stress, which cancels
  ///        between the two sides of a contact within the region).
  ///        `boundary`: the contact crosses the region boundary (Eq. 6.34 term).
  KOKKOS_INLINE_FUNCTION void grain_side(double* a, const int g, const int r, const Vec3& f, const double* w,
                                         const Vec3& t, const Vec3& xc, const bool strong,
                                         const bool boundary) const {
    const Vec3 xg = centroid(g), c = region_centre(r);
    for (int k = 0; k < 9; ++k) a[homog::kStress + k] += w[k];
    if (strong)
      for (int k = 0; k < 9; ++k) a[homog::kStrongStress + k] += w[k];
    // The side's moment about c, sum (x_k - c) x f_k = (x_g - c) x f + t: exact for any
    // number of contacting nodes.
    homog::HomogAccumulate::outer9(a + homog::kCouple, cross(xg - c, f) + t, xc - xg, 1.0);
    if (boundary) homog::HomogAccumulate::outer9(a + homog::kBoundaryCouple, t, xg - c, 1.0);
  }

  /// \brief The distinct regions item adds to (rg: global ids); returns their count.
  KOKKOS_INLINE_FUNCTION int regions_of(const int item, int* rg) const {
    const int np = in.pairs.count;
    if (item < in.n_grains) return distinct_regions(in.region(item), -1, rg);
    if (item < in.n_grains + np) {
      const int p = item - in.n_grains;
      if (in.pair_results.node_count(p) <= 0) return 0;
      return distinct_regions(in.region(in.pairs.first(p)), in.region(in.pairs.second(p)), rg);
    }
    const int p = item - in.n_grains - np;
    if (in.wall_results.node_count(p) <= 0) return 0;
    return distinct_regions(in.region(in.wall_pairs.grain(p)), -1, rg);
  }

  KOKKOS_INLINE_FUNCTION void operator()(const int item, double* acc) const { contribute(item, acc, -1); }

  KOKKOS_INLINE_FUNCTION void contribute(const int item, double* acc, const int only) const {
    const int np = in.pairs.count;
    if (item < in.n_grains) {
      const int g = item;
      double* a = slot(acc, in.region(g), only, kFields);
      if (!a) return;
      a[homog::kGrains] += 1.0;
      a[homog::kSolidVolume] += in.morphology_volume(in.morphology(g));
      a[homog::kFrictionCumulative] += in.dissipated_friction(g);
      if (in.active(g)) {
        a[homog::kNonRattlers] += 1.0;
        a[homog::kNonRattlerContacts] += in.active_contacts(g);
      }
      return;
    }
    if (item < in.n_grains + np) {
      const int p = item - in.n_grains;
      if (in.pair_results.node_count(p) <= 0) return;
      const auto& pr = in.pair_results;
      const Vec3 f{pr.force(p, 0), pr.force(p, 1), pr.force(p, 2)};
      const Vec3 n{pr.normal(p, 0), pr.normal(p, 1), pr.normal(p, 2)};
      const Vec3 xc{pr.point(p, 0), pr.point(p, 1), pr.point(p, 2)};
      const homog::ContactForceSplit split(f, n);
      const int ga = in.pairs.first(p), gb = in.pairs.second(p);
      // First moments of the two sides: w_a from the pair's sums, w_b = f (x) l - w_a
      // (l = x_b + h n - x_a), so that the sides sum to f (x) l (Eq. 2.27).
      double wa[9], wb[9];
      homog::pair_first_moment(pr, p, wa);
      homog::second_side_moment(f, centroid(gb) + in.shift(p) - centroid(ga), wa, wb);
      const Vec3 ta{pr.torque_first(p, 0), pr.torque_first(p, 1), pr.torque_first(p, 2)};
      const Vec3 tb{pr.torque_second(p, 0), pr.torque_second(p, 1), pr.torque_second(p, 2)};
      const double mu = in.laws(in.material(ga) * in.n_materials + in.material(gb)).mu;
      const double ft = norm(split.ft);
      const int grain[2] = {ga, gb};
      for (int s = 0; s < 2; ++s) {
        const int rg = in.region(grain[s]);
        double* a = slot(acc, rg, only, kFields);
        if (!a) continue;
        const double* ref = &reference(local(rg), 0);
        const bool strong = split.fn > ref[0];
        // The second grain's side sees the contact point relative to its image x_b + h n:
        // x_c - h n - x_b (Eq. 2.38), so the two sides sum to f (x) (x_b + h n - x_a).
        grain_side(a, grain[s], rg, s == 0 ? f : -f, s == 0 ? wa : wb, s == 0 ? ta : tb,
                   s == 0 ? xc : xc - in.shift(p), strong, in.region(grain[1 - s]) != rg);
        a[homog::kContacts] += 0.5;
        a[homog::kElastic] += 0.5 * pr.elastic_energy(p);
        a[homog::kFrictionIncrement] += 0.5 * pr.friction_increment(p);
        if (pr.friction_increment(p) > 0.0) a[homog::kSliding] += 0.5;
        if (mu > 0.0 && split.fn > 0.0) {
          a[homog::kMobilized] += 0.5 * ft / (mu * split.fn);
          a[homog::kMobilizedCount] += 0.5;
        }
        if (strong) a[homog::kStrong] += 0.5;
        // Same for both sides: n and f_t both flip sign for the second grain.
        const double w = homog::HomogAccumulate::fabric_weight(ref + 1, n);
        homog::HomogAccumulate::sym6(a + homog::kChiNormal, n, n, 0.5 * w * split.fn);
        homog::HomogAccumulate::sym6(a + homog::kChiTangential, split.ft, n, 0.5 * w);
      }
      return;
    }
    const int p = item - in.n_grains - np;
    const auto& wr = in.wall_results;
    if (wr.node_count(p) <= 0) return;
    const int g = in.wall_pairs.grain(p), rg = in.region(g);
    double* a = slot(acc, rg, only, kFields);
    if (!a) return;
    const Vec3 f{wr.force(p, 0), wr.force(p, 1), wr.force(p, 2)};
    const Vec3 n{wr.normal(p, 0), wr.normal(p, 1), wr.normal(p, 2)};
    const Vec3 xc{wr.point(p, 0), wr.point(p, 1), wr.point(p, 2)};
    double w[9];
    homog::pair_first_moment(wr, p, w);
    const Vec3 t{wr.torque_first(p, 0), wr.torque_first(p, 1), wr.torque_first(p, 2)};
    grain_side(a, g, rg, f, w, t, xc, dot(f, n) > reference(local(rg), 0), true);
    a[homog::kWallContacts] += 1.0;
    a[homog::kElastic] += wr.elastic_energy(p);
    a[homog::kFrictionIncrement] += wr.friction_increment(p);
  }
};

/// \brief One Jacobi sweep of the rattler removal: a grain stays active when it has at
///        least `min_contacts` contacts with active grains or walls (grain-grain contacts
///        with active grains are also stored, for the mechanical coordination number).
///        Reduces the number of grains that changed state.
template <class MemorySpace>
struct HomogRattlerSweep {
  HomogInputs<MemorySpace> in;
  Kokkos::View<uint8_t*, MemorySpace> next;
  int min_contacts;
  KOKKOS_INLINE_FUNCTION void operator()(const int g, int& changed) const {
    const auto& pl = in.pairs;
    const auto& cnt = in.pair_results.node_count;
    int gg = 0, walls = 0;
    if (in.active(g)) {
      for (int p = pl.row_offset(g); p < pl.row_offset(g + 1); ++p)
        if (cnt(p) > 0 && in.active(pl.second(p))) ++gg;
      for (int c = pl.col_offset(g); c < pl.col_offset(g + 1); ++c) {
        const int p = pl.col_pair(c);
        if (cnt(p) > 0 && in.active(pl.first(p))) ++gg;
      }
      const auto& wl = in.wall_pairs;
      for (int k = wl.grain_offset(g); k < wl.grain_offset(g + 1); ++k)
        if (in.wall_results.node_count(wl.grain_pair(k)) > 0) ++walls;
    }
    const uint8_t on = (in.active(g) && gg + walls >= min_contacts) ? 1 : 0;
    next(g) = on;
    in.active_contacts(g) = on ? gg : 0;
    if (on != in.active(g)) ++changed;
  }
};

/// \brief Per-grain stress moment W_g = sum over the contacts c of g and their nodes k of
///        f_k (x) (x_k - x_g) (row-major, [N m]; the grain's average stress is W_g / V_g,
///        Eq. 2.26): from the pairs' first moments (PairResults::moment_first and the
///        torques), exact for any number of contacting nodes; gathered in the fixed CRS
///        order: row pairs, column pairs, wall pairs.
template <class MemorySpace>
struct HomogGrainStress {
  HomogInputs<MemorySpace> in;
  Kokkos::View<double* [9], Kokkos::LayoutRight, MemorySpace> out;
  KOKKOS_INLINE_FUNCTION void operator()(const int g) const {
    double w[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, m[9], mb[9];
    const auto& pl = in.pairs;
    const auto& pr = in.pair_results;
    for (int p = pl.row_offset(g); p < pl.row_offset(g + 1); ++p) {
      if (pr.node_count(p) <= 0) continue;
      homog::pair_first_moment(pr, p, m);
      for (int k = 0; k < 9; ++k) w[k] += m[k];
    }
    for (int c = pl.col_offset(g); c < pl.col_offset(g + 1); ++c) {
      const int p = pl.col_pair(c);
      if (pr.node_count(p) <= 0) continue;
      // g is the second grain (l = x_g + h n - x_first).
      homog::pair_first_moment(pr, p, m);
      const int a = pl.first(p);
      const Vec3 xg{in.position(g, 0), in.position(g, 1), in.position(g, 2)};
      const Vec3 xa{in.position(a, 0), in.position(a, 1), in.position(a, 2)};
      homog::second_side_moment(Vec3{pr.force(p, 0), pr.force(p, 1), pr.force(p, 2)}, xg + in.shift(p) - xa, m, mb);
      for (int k = 0; k < 9; ++k) w[k] += mb[k];
    }
    const auto& wl = in.wall_pairs;
    for (int k = wl.grain_offset(g); k < wl.grain_offset(g + 1); ++k) {
      const int p = wl.grain_pair(k);
      if (in.wall_results.node_count(p) <= 0) continue;
      homog::pair_first_moment(in.wall_results, p, m);
      for (int q = 0; q < 9; ++q) w[q] += m[q];
    }
    for (int k = 0; k < 9; ++k) out(g, k) = w[k];
  }
};

/// \brief Launch code of the homogenization kernels on ExecSpace.
template <class ExecSpace>
struct Homogenization {
  using memory_space = typename ExecSpace::memory_space;
  static_assert(Kokkos::SpaceAccessibility<ExecSpace, memory_space>::accessible,
                "grainlab::Homogenization: execution space cannot access its memory space");

  /// \brief Pre-pass sums (R x kPreFields, region-major) into `out` (host, resized).
  static void pre_pass(const HomogInputs<memory_space>& in, const int n_regions, std::vector<double>& out,
                       const RegionReductionMethod method = RegionReductionMethod::automatic) {
    RegionReduction<ExecSpace>::run(
        "grainlab::Homogenization::pre_pass", method, in.pairs.count, n_regions,
        [&](const int r0, const int rn) {
          return HomogPrePass<memory_space>{{r0, rn, rn * homog::kPreFields}, in};
        },
        out);
  }

  /// \brief Main-pass sums (R x kMainFields, region-major) into `out` (host, resized);
  ///        `reference` (device, R x 7): per region <f_n> and a^n.
  static void main_pass(const HomogInputs<memory_space>& in,
                        const Kokkos::View<double**, Kokkos::LayoutRight, memory_space>& reference,
                        const int n_regions, std::vector<double>& out,
                        const RegionReductionMethod method = RegionReductionMethod::automatic) {
    RegionReduction<ExecSpace>::run(
        "grainlab::Homogenization::main_pass", method, in.n_grains + in.pairs.count + in.wall_pairs.count,
        n_regions,
        [&](const int r0, const int rn) {
          auto ref = Kokkos::subview(reference, Kokkos::make_pair(r0, r0 + rn), Kokkos::ALL());
          return HomogMainPass<memory_space>{{r0, rn, rn * homog::kMainFields}, in, ref};
        },
        out);
  }

  /// \brief Iterated rattler removal (Jacobi sweeps until no grain changes): on return
  ///        in.active(g) = 1 for grains with at least min_contacts contacts with active
  ///        grains or walls, in.active_contacts(g) their grain-grain contacts with active
  ///        grains. `scratch` has n_grains entries. Returns the number of sweeps.
  static int rattlers(const HomogInputs<memory_space>& in,
                      const Kokkos::View<uint8_t*, memory_space>& scratch, const int min_contacts) {
    Kokkos::deep_copy(in.active, uint8_t(1));
    if (in.n_grains == 0) return 0;
    HomogInputs<memory_space> cur = in;
    auto next = scratch;
    int sweeps = 0;
    for (;;) {
      int changed = 0;
      HomogRattlerSweep<memory_space> k{cur, next, min_contacts};
      Kokkos::parallel_reduce("grainlab::Homogenization::rattler_sweep",
                              Kokkos::RangePolicy<ExecSpace>(0, in.n_grains), k, changed);
      ++sweeps;
      std::swap(cur.active, next);
      if (changed == 0) break;
    }
    if (cur.active.data() != in.active.data()) Kokkos::deep_copy(in.active, cur.active);
    return sweeps;
  }

  /// \brief Per-grain stress moments W_g into `out` (n_grains x 9).
  static void grain_stress(const HomogInputs<memory_space>& in,
                           const Kokkos::View<double* [9], Kokkos::LayoutRight, memory_space>& out) {
    if (in.n_grains == 0) return;
    Kokkos::parallel_for("grainlab::Homogenization::grain_stress",
                         Kokkos::RangePolicy<ExecSpace>(0, in.n_grains),
                         HomogGrainStress<memory_space>{in, out});
  }
};

}  // namespace grainlab
