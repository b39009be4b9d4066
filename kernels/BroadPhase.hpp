/// \file BroadPhase.hpp
/// \brief Verlet candidate lists from bounding spheres: device spatial binning per
///        specimen, grain pairs within r_i + r_j + skin and grain-wall pairs within
///        r_i + skin. Cost linear in the number of grains; every list is sorted, so
///        the result does not depend on thread scheduling.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "kernels/ContactLists.hpp"
#include "kernels/CrsUtils.hpp"
#include "kernels/PeriodicCell.hpp"

namespace grainlab {

/// \brief Calls emit(j) for every candidate partner j > i of grain i in the 27 cells
///        around i's cell (same specimen, |x_i - x_j| < r_i + r_j + skin). In a periodic
///        specimen (`any_periodic` and cells(s).periodic) the cells are bins of the
///        fractional coordinates, the neighbourhood wraps around (each neighbouring bin
///        visited once, also when a direction has fewer than 3 bins) and the distance is
///        that of the minimum image x_j + h n.
template <class MemorySpace>
struct CandidateVisitor {
  Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace> pos;
  Kokkos::View<double*, MemorySpace> rad;
  Kokkos::View<int32_t*, MemorySpace> grain_spec;
  Kokkos::View<int32_t*, MemorySpace> cell_of;
  Kokkos::View<int32_t* [4], Kokkos::LayoutRight, MemorySpace>
      dims;  ///< per specimen: nx, ny, nz, first cell
  Kokkos::View<int32_t*, MemorySpace> cell_offset;
  Kokkos::View<int32_t*, MemorySpace> cell_grain;
  double skin;
  Kokkos::View<PeriodicCell*, MemorySpace> cells;  ///< per specimen (read only when any_periodic)
  bool any_periodic;

  template <class Emit>
  KOKKOS_INLINE_FUNCTION void operator()(const int i, const Emit& emit) const {
    const int s = grain_spec(i);
    if (any_periodic && cells(s).periodic) {
      periodic(i, s, emit);
      return;
    }
    const int c = cell_of(i) - dims(s, 3);
    const int cx = c % dims(s, 0), cy = (c / dims(s, 0)) % dims(s, 1), cz = c / (dims(s, 0) * dims(s, 1));
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx, y = cy + dy, z = cz + dz;
          if (x < 0 || y < 0 || z < 0 || x >= dims(s, 0) || y >= dims(s, 1) || z >= dims(s, 2)) continue;
          const int cc = dims(s, 3) + x + dims(s, 0) * (y + dims(s, 1) * z);
          for (int m = cell_offset(cc); m < cell_offset(cc + 1); ++m) {
            const int j = cell_grain(m);
            if (j <= i) continue;
            const double ex = pos(i, 0) - pos(j, 0), ey = pos(i, 1) - pos(j, 1), ez = pos(i, 2) - pos(j, 2);
            const double reach = rad(i) + rad(j) + skin;
            if (ex * ex + ey * ey + ez * ez < reach * reach) emit(j);
          }
        }
  }

  /// \brief Neighbour offsets of a direction with `nd` bins: {0} (1 bin), {0, 1} (2 bins:
  ///        -1 and +1 are the same bin), else {-1, 0, 1}.
  KOKKOS_INLINE_FUNCTION static int offset_begin(int nd) { return nd >= 3 ? -1 : 0; }
  KOKKOS_INLINE_FUNCTION static int offset_end(int nd) { return nd >= 2 ? 1 : 0; }

  template <class Emit>
  KOKKOS_INLINE_FUNCTION void periodic(const int i, const int s, const Emit& emit) const {
    const PeriodicCell& cl = cells(s);
    const int nx = dims(s, 0), ny = dims(s, 1), nz = dims(s, 2);
    const int c = cell_of(i) - dims(s, 3);
    const int cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
    const Vec3 xi{pos(i, 0), pos(i, 1), pos(i, 2)};
    for (int dz = offset_begin(nz); dz <= offset_end(nz); ++dz)
      for (int dy = offset_begin(ny); dy <= offset_end(ny); ++dy)
        for (int dx = offset_begin(nx); dx <= offset_end(nx); ++dx) {
          const int x = (cx + dx + nx) % nx, y = (cy + dy + ny) % ny, z = (cz + dz + nz) % nz;
          const int cc = dims(s, 3) + x + nx * (y + ny * z);
          for (int m = cell_offset(cc); m < cell_offset(cc + 1); ++m) {
            const int j = cell_grain(m);
            if (j <= i) continue;
            const Vec3 xj{pos(j, 0), pos(j, 1), pos(j, 2)};
            int n[3];
            cl.minimum_image(xi, xj, n);
            const Vec3 e = xj + cl.shift(n[0], n[1], n[2]) - xi;
            const double reach = rad(i) + rad(j) + skin;
            if (norm2(e) < reach * reach) emit(j);
          }
        }
  }
};

/// \brief Builds candidate lists on ExecSpace.
template <class ExecSpace>
class BroadPhase {
 public:
  using execution_space = ExecSpace;
  using memory_space = typename ExecSpace::memory_space;
  static_assert(Kokkos::SpaceAccessibility<ExecSpace, memory_space>::accessible,
                "grainlab::BroadPhase: execution space cannot access its memory space");
  using Vec3View = Kokkos::View<double* [3], Kokkos::LayoutRight, memory_space>;
  using IntView = Kokkos::View<int32_t*, memory_space>;
  using ScalarView = Kokkos::View<double*, memory_space>;

  /// \brief Grain pairs (i < j, same specimen) with |x_i - x_j| < r_i + r_j + skin.
  /// \param specimen_offset host array: specimen s owns grains [offset[s], offset[s+1])
  /// \param volume per-grain volume; the grain with the smaller volume supplies the
  ///        nodes (ties: the first grain)
  /// \param morphology per-grain morphology id (groups the processing order), n_morph ids
  /// \param cells, cells_host per-specimen cells (device and host copies; empty host
  ///        vector: no periodic specimen). In a periodic specimen a grain is binned by its
  ///        fractional coordinates modulo 1 (so a grain a little outside the cell is found
  ///        as its image, see PeriodicKernels::wrap) and every
  ///        cell width must be >= 2 (2 r_max + skin) (checked by the caller); pairs are
  ///        minimum images and PairList::image holds their shifts.
  static PairList<memory_space> build_pairs(
      const Vec3View& position, const ScalarView& radius, const ScalarView& volume, const IntView& morphology,
      int n_morph, const std::vector<int>& specimen_offset, double skin,
      const Kokkos::View<PeriodicCell*, memory_space>& cells = Kokkos::View<PeriodicCell*, memory_space>(),
      const std::vector<PeriodicCell>& cells_host = {}) {
    const bool any_periodic = PeriodicCellOps::any(cells_host);
    const int n = static_cast<int>(position.extent(0));
    const int ns = static_cast<int>(specimen_offset.size()) - 1;
    PairList<memory_space> out;
    out.row_offset = IntView("grainlab::BroadPhase::row_offset", n + 1);
    if (n == 0 || ns <= 0) {
      out.first = IntView("grainlab::BroadPhase::first", 0);
      out.second = IntView("grainlab::BroadPhase::second", 0);
      out.nodes_from_second =
          Kokkos::View<uint8_t*, memory_space>("grainlab::BroadPhase::nodes_from_second", 0);
      out.col_offset = IntView("grainlab::BroadPhase::col_offset", n + 1);
      out.col_pair = IntView("grainlab::BroadPhase::col_pair", 0);
      out.order = IntView("grainlab::BroadPhase::order", 0);
      out.image = decltype(out.image)("grainlab::BroadPhase::image", 0);
      return out;
    }
    // --- per-specimen cell grids -----------------------------------------------------
    double r_max = 0.0;
    Kokkos::parallel_reduce(
        "grainlab::BroadPhase::max_radius", Kokkos::RangePolicy<ExecSpace>(0, n),
        KOKKOS_LAMBDA(const int i, double& m) { m = radius(i) > m ? radius(i) : m; },
        Kokkos::Max<double>(r_max));
    const double cell_min = 2.0 * r_max + skin;
    Kokkos::View<double* [6], Kokkos::LayoutRight, memory_space> box("grainlab::BroadPhase::box", ns);
    Kokkos::View<int32_t*, memory_space> spec_off("grainlab::BroadPhase::specimen_offset", ns + 1);
    {
      auto h = Kokkos::create_mirror_view(spec_off);
      for (int s = 0; s <= ns; ++s) h(s) = specimen_offset[s];
      Kokkos::deep_copy(spec_off, h);
    }
    auto pos = position;
    Kokkos::parallel_for(
        "grainlab::BroadPhase::specimen_box", Kokkos::TeamPolicy<ExecSpace>(ns, Kokkos::AUTO),
        KOKKOS_LAMBDA(const typename Kokkos::TeamPolicy<ExecSpace>::member_type& team) {
          const int s = team.league_rank();
          const int b = spec_off(s), e = spec_off(s + 1);
          for (int d = 0; d < 3; ++d) {
            double lo = 0.0, hi = 0.0;
            Kokkos::parallel_reduce(
                Kokkos::TeamThreadRange(team, b, e),
                [&](const int i, double& m) { m = pos(i, d) < m ? pos(i, d) : m; }, Kokkos::Min<double>(lo));
            Kokkos::parallel_reduce(
                Kokkos::TeamThreadRange(team, b, e),
                [&](const int i, double& m) { m = pos(i, d) > m ? pos(i, d) : m; }, Kokkos::Max<double>(hi));
            Kokkos::single(Kokkos::PerTeam(team), [&]() {
              box(s, d) = lo;
              box(s, 3 + d) = hi;
            });
          }
        });
    auto hbox = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), box);
    for (int s = 0; s < ns; ++s)
      for (int k = 0; k < 6; ++k)
        if (specimen_offset[s + 1] > specimen_offset[s] && !std::isfinite(hbox(s, k))) {
          out.nonfinite_specimen = s;  // the caller reports it
          return out;
        }
    // Cell size >= 2 r_max + skin so that the 27 neighbouring cells hold every candidate;
    // enlarged where a sparse specimen would otherwise need more cells than ~4 per grain.
    Kokkos::View<double* [4], Kokkos::LayoutRight, memory_space> grid("grainlab::BroadPhase::grid", ns);
    Kokkos::View<int32_t* [4], Kokkos::LayoutRight, memory_space> dims("grainlab::BroadPhase::dims", ns);
    auto hgrid = Kokkos::create_mirror_view(grid);
    auto hdims = Kokkos::create_mirror_view(dims);
    int64_t n_cells = 0;
    for (int s = 0; s < ns; ++s) {
      const int ng = specimen_offset[s + 1] - specimen_offset[s];
      const bool per = any_periodic && cells_host[s].periodic;
      double width[3] = {0.0, 0.0, 0.0};
      if (per) PeriodicCellOps::widths(cells_host[s], width);
      double cell = cell_min;
      int d[3] = {1, 1, 1};
      for (int iter = 0; iter < 64; ++iter) {
        int64_t prod = 1;
        for (int k = 0; k < 3; ++k) {
          const double len = per ? width[k] : (ng > 0 ? hbox(s, 3 + k) - hbox(s, k) : 0.0);
          d[k] = std::max(1, static_cast<int>(std::min(1.0e6, std::floor(len / cell))));
          prod *= d[k];
        }
        if (prod <= 4 * int64_t(ng) + 64) break;
        cell *= 1.25;
      }
      for (int k = 0; k < 3; ++k) hgrid(s, k) = ng > 0 ? hbox(s, k) : 0.0;
      hgrid(s, 3) = cell;
      for (int k = 0; k < 3; ++k) hdims(s, k) = d[k];
      hdims(s, 3) = static_cast<int32_t>(n_cells);
      n_cells += int64_t(d[0]) * d[1] * d[2];
    }
    Kokkos::deep_copy(grid, hgrid);
    Kokkos::deep_copy(dims, hdims);
    const int nc = static_cast<int>(n_cells);

    // --- bin grains (counting sort, rows sorted for determinism) ------------------------
    IntView cell_of("grainlab::BroadPhase::cell_of", n);
    IntView grain_spec("grainlab::BroadPhase::grain_specimen", n);
    Kokkos::parallel_for(
        "grainlab::BroadPhase::grain_specimen", Kokkos::TeamPolicy<ExecSpace>(ns, Kokkos::AUTO),
        KOKKOS_LAMBDA(const typename Kokkos::TeamPolicy<ExecSpace>::member_type& team) {
          const int s = team.league_rank();
          Kokkos::parallel_for(Kokkos::TeamThreadRange(team, spec_off(s), spec_off(s + 1)),
                               [&](const int i) { grain_spec(i) = s; });
        });
    const auto cl = cells;
    Kokkos::parallel_for(
        "grainlab::BroadPhase::cell_of", Kokkos::RangePolicy<ExecSpace>(0, n), KOKKOS_LAMBDA(const int i) {
          const int s = grain_spec(i);
          int c[3];
          if (any_periodic && cl(s).periodic) {
            const Vec3 f = cl(s).fractional(Vec3{pos(i, 0), pos(i, 1), pos(i, 2)});
            const double fv[3] = {f.x, f.y, f.z};
            // Bins of the fractional coordinates modulo 1: a grain a little outside the
            // cell (grains are wrapped at fixed steps, not at every build) is binned as
            // its image.
            for (int k = 0; k < 3; ++k) {
              const double b = kmath::floor(fv[k] * dims(s, k));
              const int d = dims(s, k);
              const int ck = b > -1.0e9 && b < 1.0e9 ? static_cast<int>(b) % d : 0;
              c[k] = ck < 0 ? ck + d : ck;
            }
            cell_of(i) = dims(s, 3) + c[0] + dims(s, 0) * (c[1] + dims(s, 1) * c[2]);
            return;
          }
          for (int k = 0; k < 3; ++k) {
            int ck = static_cast<int>(kmath::floor((pos(i, k) - grid(s, k)) / grid(s, 3)));
            c[k] = ck < 0 ? 0 : (ck >= dims(s, k) ? dims(s, k) - 1 : ck);
          }
          cell_of(i) = dims(s, 3) + c[0] + dims(s, 0) * (c[1] + dims(s, 1) * c[2]);
        });
    IntView cell_offset, cell_grain;
    transpose_keys<ExecSpace>(cell_of, n, nc, cell_offset, cell_grain);

    // --- candidate pairs: count, scan, fill, sort rows ----------------------------------
    auto rad = radius;
    auto row = out.row_offset;
    const CandidateVisitor<memory_space> visit{pos,         rad,        grain_spec, cell_of, dims,
                                               cell_offset, cell_grain, skin,       cells,   any_periodic};
    Kokkos::parallel_for(
        "grainlab::BroadPhase::count_pairs", Kokkos::RangePolicy<ExecSpace>(0, n),
        KOKKOS_LAMBDA(const int i) {
          int cnt = 0;
          visit(i, [&](int) { ++cnt; });
          row(i) = cnt;
        });
    const int np = exclusive_scan_in_place<ExecSpace>(row, n);
    out.count = np;
    out.first = IntView("grainlab::BroadPhase::first", np);
    out.second = IntView("grainlab::BroadPhase::second", np);
    out.nodes_from_second =
        Kokkos::View<uint8_t*, memory_space>("grainlab::BroadPhase::nodes_from_second", np);
    auto first = out.first;
    auto second = out.second;
    auto flip = out.nodes_from_second;
    Kokkos::parallel_for(
        "grainlab::BroadPhase::fill_pairs", Kokkos::RangePolicy<ExecSpace>(0, n), KOKKOS_LAMBDA(const int i) {
          int k = row(i);
          visit(i, [&](int j) {
            first(k) = i;
            second(k) = j;
            ++k;
          });
        });
    sort_rows<ExecSpace>(row, second, n);
    auto vol = volume;
    Kokkos::parallel_for(
        "grainlab::BroadPhase::node_side", Kokkos::RangePolicy<ExecSpace>(0, np),
        KOKKOS_LAMBDA(const int p) { flip(p) = vol(second(p)) < vol(first(p)) ? 1 : 0; });
    out.image = decltype(out.image)("grainlab::BroadPhase::image", np);
    if (any_periodic) {
      auto img = out.image;
      Kokkos::parallel_for(
          "grainlab::BroadPhase::image", Kokkos::RangePolicy<ExecSpace>(0, np), KOKKOS_LAMBDA(const int p) {
            const int i = first(p), j = second(p);
            const PeriodicCell& c = cl(grain_spec(i));
            if (!c.periodic) return;
            int m[3];
            c.minimum_image(Vec3{pos(i, 0), pos(i, 1), pos(i, 2)}, Vec3{pos(j, 0), pos(j, 1), pos(j, 2)}, m);
            for (int d = 0; d < 3; ++d) img(p, d) = m[d];
          });
    }
    transpose_keys<ExecSpace>(second, np, n, out.col_offset, out.col_pair);
    IntView ls_morph("grainlab::BroadPhase::level_set_morphology", np), order_offset;
    auto mor = morphology;
    Kokkos::parallel_for(
        "grainlab::BroadPhase::level_set_morphology", Kokkos::RangePolicy<ExecSpace>(0, np),
        KOKKOS_LAMBDA(const int p) { ls_morph(p) = mor(flip(p) ? first(p) : second(p)); });
    transpose_keys<ExecSpace>(ls_morph, np, n_morph, order_offset, out.order);
    return out;
  }

  /// \brief Grain-wall pairs: grains of the wall's specimen whose centre is less than
  ///        r_i + skin on the inner side of the plane (or anywhere behind it).
  /// \param wall_specimen_host specimen of each wall (host copy of walls.specimen)
  static WallPairList<memory_space> build_wall_pairs(const Vec3View& position, const ScalarView& radius,
                                                     const WallSet<memory_space>& walls,
                                                     const std::vector<int>& wall_specimen_host,
                                                     const std::vector<int>& specimen_offset, double skin) {
    const int n = static_cast<int>(position.extent(0));
    const int nw = walls.size();
    WallPairList<memory_space> out;
    out.wall_offset = IntView("grainlab::BroadPhase::wall_offset", nw + 1);
    // Flattened (wall, grain of its specimen) index space, scanned in (wall, grain) order.
    std::vector<int64_t> flat(nw + 1, 0);
    for (int w = 0; w < nw; ++w) {
      const int s = wall_specimen_host[w];
      flat[w + 1] = flat[w] + (specimen_offset[s + 1] - specimen_offset[s]);
    }
    Kokkos::View<int64_t*, memory_space> flat_d("grainlab::BroadPhase::wall_flat", nw + 1);
    IntView wall_first_grain("grainlab::BroadPhase::wall_first_grain", nw + 1);
    {
      auto hf = Kokkos::create_mirror_view(flat_d);
      auto hg = Kokkos::create_mirror_view(wall_first_grain);
      for (int w = 0; w <= nw; ++w) {
        hf(w) = flat[w];
        hg(w) = w < nw ? specimen_offset[wall_specimen_host[w]] : 0;
      }
      Kokkos::deep_copy(flat_d, hf);
      Kokkos::deep_copy(wall_first_grain, hg);
    }
    const int64_t n_flat = flat[nw];
    auto pos = position;
    auto rad = radius;
    auto wp = walls.point;
    auto wn = walls.normal;
    auto locate = KOKKOS_LAMBDA(const int64_t k, int& w, int& g) {
      int lo = 0, hi = nw - 1;  // last wall with flat(w) <= k
      while (lo < hi) {
        const int mid = (lo + hi + 1) / 2;
        if (flat_d(mid) <= k)
          lo = mid;
        else
          hi = mid - 1;
      }
      w = lo;
      g = wall_first_grain(w) + static_cast<int>(k - flat_d(w));
    };
    auto near = KOKKOS_LAMBDA(const int w, const int g) {
      const double d = (pos(g, 0) - wp(w, 0)) * wn(w, 0) + (pos(g, 1) - wp(w, 1)) * wn(w, 1) +
                       (pos(g, 2) - wp(w, 2)) * wn(w, 2);
      return d < rad(g) + skin;
    };
    int32_t np = 0;
    if (n_flat > 0) {
      Kokkos::parallel_reduce(
          "grainlab::BroadPhase::count_wall_pairs",
          Kokkos::RangePolicy<ExecSpace, Kokkos::IndexType<int64_t>>(0, n_flat),
          KOKKOS_LAMBDA(const int64_t k, int32_t& c) {
            int w, g;
            locate(k, w, g);
            if (near(w, g)) ++c;
          },
          np);
    }
    out.count = np;
    out.wall = IntView("grainlab::BroadPhase::wall", np);
    out.grain = IntView("grainlab::BroadPhase::grain", np);
    auto ow = out.wall;
    auto og = out.grain;
    if (n_flat > 0) {
      Kokkos::parallel_scan(
          "grainlab::BroadPhase::fill_wall_pairs",
          Kokkos::RangePolicy<ExecSpace, Kokkos::IndexType<int64_t>>(0, n_flat),
          KOKKOS_LAMBDA(const int64_t k, int32_t& partial, const bool final) {
            int w, g;
            locate(k, w, g);
            const bool hit = near(w, g);
            if (final && hit) {
              ow(partial) = w;
              og(partial) = g;
            }
            if (hit) ++partial;
          });
    }
    IntView identity;  // the list is already sorted by wall: only the offsets are needed
    transpose_keys<ExecSpace>(ow, np, nw, out.wall_offset, identity);
    transpose_keys<ExecSpace>(og, np, n, out.grain_offset, out.grain_pair);
    return out;
  }
};

}  // namespace grainlab
