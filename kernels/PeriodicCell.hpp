/// \file PeriodicCell.hpp
/// \brief Deformable periodic cell of one specimen (POD, device-copyable): cell matrix
///        h (columns = cell vectors), its inverse, the velocity gradient L (h_dot = L h),
///        the origin; fractional coordinates, minimum-image shifts and the wrap of a
///        grain back into the cell. Plus the per-pair kernel that turns the integer
///        image shifts of the candidate pairs into world-frame shifts h n and sums the
///        power of the cell on each specimen, sum_pairs f . (L h n).
#pragma once

#include <cmath>
#include <vector>

#include "kernels/ContactLists.hpp"
#include "kernels/GrainState.hpp"
#include "kernels/Vec3.hpp"

namespace grainlab {

/// \brief Cell of a specimen: the set {origin + h s : s in [0,1)^3}, deforming with
///        h_dot = L h. `periodic == 0`: a wall-bounded specimen (all other fields unused).
///        The affine velocity field of the cell is v_aff(x) = L (x - origin).
struct PeriodicCell {
  double h[3][3];      ///< cell matrix, column k = cell vector a_k [m]
  double h_inv[3][3];  ///< inverse of h [1/m]
  double L[3][3];      ///< velocity gradient [1/s]
  double origin[3];    ///< [m]
  int periodic;        ///< 1: periodic in all three directions

  /// \brief h s.
  KOKKOS_INLINE_FUNCTION Vec3 cell_times(double s0, double s1, double s2) const {
    return {h[0][0] * s0 + h[0][1] * s1 + h[0][2] * s2, h[1][0] * s0 + h[1][1] * s1 + h[1][2] * s2,
            h[2][0] * s0 + h[2][1] * s1 + h[2][2] * s2};
  }
  /// \brief L v.
  KOKKOS_INLINE_FUNCTION Vec3 gradient_times(const Vec3& v) const {
    return {L[0][0] * v.x + L[0][1] * v.y + L[0][2] * v.z, L[1][0] * v.x + L[1][1] * v.y + L[1][2] * v.z,
            L[2][0] * v.x + L[2][1] * v.y + L[2][2] * v.z};
  }
  /// \brief Fractional coordinates s = h^-1 (x - origin).
  KOKKOS_INLINE_FUNCTION Vec3 fractional(const Vec3& x) const {
    const double d0 = x.x - origin[0], d1 = x.y - origin[1], d2 = x.z - origin[2];
    return {h_inv[0][0] * d0 + h_inv[0][1] * d1 + h_inv[0][2] * d2,
            h_inv[1][0] * d0 + h_inv[1][1] * d1 + h_inv[1][2] * d2,
            h_inv[2][0] * d0 + h_inv[2][1] * d1 + h_inv[2][2] * d2};
  }
  /// \brief World-frame shift h n of an integer image n [m].
  KOKKOS_INLINE_FUNCTION Vec3 shift(int n0, int n1, int n2) const {
    return cell_times(double(n0), double(n1), double(n2));
  }
  /// \brief Image n (|n_k| <= 1 for grains in the cell) that puts b's image x_b + h n
  ///        nearest to a in fractional coordinates: n = -round(s_b - s_a). When some image
  ///        lies within half the smallest cell width of a it is this one (and unique).
  KOKKOS_INLINE_FUNCTION void minimum_image(const Vec3& xa, const Vec3& xb, int n[3]) const {
    const Vec3 sa = fractional(xa), sb = fractional(xb);
    n[0] = -static_cast<int>(kmath::floor(sb.x - sa.x + 0.5));
    n[1] = -static_cast<int>(kmath::floor(sb.y - sa.y + 0.5));
    n[2] = -static_cast<int>(kmath::floor(sb.z - sa.z + 0.5));
  }
};

/// \brief Host helpers of a PeriodicCell (set h and its inverse, advance, widths).
struct PeriodicCellOps {
  /// \brief A cell from a row-major h, L and an origin (inverse computed here).
  static PeriodicCell make(bool periodic, const double* h_row_major, const double* L_row_major,
                           const double* origin) {
    PeriodicCell c{};
    c.periodic = periodic ? 1 : 0;
    for (int r = 0; r < 3; ++r) {
      c.origin[r] = origin[r];
      for (int k = 0; k < 3; ++k) {
        c.h[r][k] = h_row_major[3 * r + k];
        c.L[r][k] = L_row_major[3 * r + k];
      }
    }
    invert(c);
    return c;
  }
  /// \brief det h (the cell volume) [m^3].
  static double det(const PeriodicCell& c) {
    const auto& h = c.h;
    return h[0][0] * (h[1][1] * h[2][2] - h[1][2] * h[2][1]) -
           h[0][1] * (h[1][0] * h[2][2] - h[1][2] * h[2][0]) +
           h[0][2] * (h[1][0] * h[2][1] - h[1][1] * h[2][0]);
  }
  /// \brief Recompute h_inv from h (cofactors / det).
  static void invert(PeriodicCell& c) {
    const auto& h = c.h;
    const double d = det(c);
    const double inv = d != 0.0 ? 1.0 / d : 0.0;
    c.h_inv[0][0] = (h[1][1] * h[2][2] - h[1][2] * h[2][1]) * inv;
    c.h_inv[0][1] = (h[0][2] * h[2][1] - h[0][1] * h[2][2]) * inv;
    c.h_inv[0][2] = (h[0][1] * h[1][2] - h[0][2] * h[1][1]) * inv;
    c.h_inv[1][0] = (h[1][2] * h[2][0] - h[1][0] * h[2][2]) * inv;
    c.h_inv[1][1] = (h[0][0] * h[2][2] - h[0][2] * h[2][0]) * inv;
    c.h_inv[1][2] = (h[0][2] * h[1][0] - h[0][0] * h[1][2]) * inv;
    c.h_inv[2][0] = (h[1][0] * h[2][1] - h[1][1] * h[2][0]) * inv;
    c.h_inv[2][1] = (h[0][1] * h[2][0] - h[0][0] * h[2][1]) * inv;
    c.h_inv[2][2] = (h[0][0] * h[1][1] - h[0][1] * h[1][0]) * inv;
  }
  /// \brief One step of the cell: h += dt L h (explicit, the same first-order update as
  ///        the drift x += dt v of a grain moving with the affine velocity L (x - origin),
  ///        so such a grain keeps its fractional coordinates up to round-off).
  static void advance(PeriodicCell& c, double dt) {
    double nh[3][3];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k)
        nh[r][k] = c.h[r][k] + dt * (c.L[r][0] * c.h[0][k] + c.L[r][1] * c.h[1][k] + c.L[r][2] * c.h[2][k]);
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) c.h[r][k] = nh[r][k];
    invert(c);
  }
  /// \brief Distance between the opposite faces spanned by the other two cell vectors,
  ///        for each of the three directions [m]: det h / |a_l x a_m|.
  static void widths(const PeriodicCell& c, double w[3]) {
    const double V = det(c);
    for (int k = 0; k < 3; ++k) {
      const int l = (k + 1) % 3, m = (k + 2) % 3;
      const double ax = c.h[0][l], ay = c.h[1][l], az = c.h[2][l];
      const double bx = c.h[0][m], by = c.h[1][m], bz = c.h[2][m];
      const double cx = ay * bz - az * by, cy = az * bx - ax * bz, cz = ax * by - ay * bx;
      w[k] = V / std::sqrt(cx * cx + cy * cy + cz * cz);
    }
  }
  /// \brief Whether any cell of `cells` is periodic.
  static bool any(const std::vector<PeriodicCell>& cells) {
    for (const PeriodicCell& c : cells)
      if (c.periodic) return true;
    return false;
  }
};

/// \brief Periodic-cell kernels on ExecSpace.
template <class ExecSpace>
struct PeriodicKernels {
  using memory_space = typename ExecSpace::memory_space;
  static_assert(Kokkos::SpaceAccessibility<ExecSpace, memory_space>::accessible,
                "grainlab::PeriodicKernels: execution space cannot access its memory space");
  using member_type = typename Kokkos::TeamPolicy<ExecSpace>::member_type;
  using Vec3View = Kokkos::View<double* [3], Kokkos::LayoutRight, memory_space>;
  using CellView = Kokkos::View<PeriodicCell*, memory_space>;

  /// \brief World-frame shifts h n of every candidate pair (written to `shift`, zero in
  ///        wall-bounded specimens) and, per specimen, the power of the cell on the
  ///        grains, sum over its pairs of force_on_first . (L h n) [W] (the image of the
  ///        second grain moves with the extra velocity L h n). Deterministic: one team per
  ///        specimen, its pairs [row(first grain of s), row(first grain of s+1)).
  ///        `power_scratch` (one value per specimen) is kept by the caller and reallocated
  ///        only when the specimen count changes, so a call every step allocates nothing.
  static std::vector<double> shifts_and_power(const CellView& cells,
                                              const Kokkos::View<int32_t*, memory_space>& specimen_offset,
                                              const PairList<memory_space>& pairs,
                                              const PairResults<memory_space>& results, const Vec3View& shift,
                                              Kokkos::View<double*, memory_space>& power_scratch) {
    const int ns = static_cast<int>(specimen_offset.extent(0)) - 1;
    std::vector<double> out(ns > 0 ? ns : 0, 0.0);
    if (ns <= 0 || pairs.count == 0) return out;
    if (power_scratch.extent(0) != size_t(ns))
      power_scratch = Kokkos::View<double*, memory_space>(
          Kokkos::view_alloc(Kokkos::WithoutInitializing, "grainlab::PeriodicCell::power"), ns);
    auto power = power_scratch;
    auto so = specimen_offset;
    auto row = pairs.row_offset;
    auto img = pairs.image;
    auto f = results.force;
    auto cl = cells;
    auto sh = shift;
    Kokkos::parallel_for(
        "grainlab::PeriodicCell::shifts_and_power", Kokkos::TeamPolicy<ExecSpace>(ns, Kokkos::AUTO),
        KOKKOS_LAMBDA(const member_type& team) {
          const int s = team.league_rank();
          const PeriodicCell c = cl(s);
          double pw = 0.0;
          Kokkos::parallel_reduce(
              Kokkos::TeamThreadRange(team, row(so(s)), row(so(s + 1))),
              [&](const int p, double& acc) {
                Vec3 d{0.0, 0.0, 0.0};
                if (c.periodic) {
                  d = c.shift(img(p, 0), img(p, 1), img(p, 2));
                  const Vec3 u = c.gradient_times(d);
                  acc += f(p, 0) * u.x + f(p, 1) * u.y + f(p, 2) * u.z;
                }
                sh(p, 0) = d.x;
                sh(p, 1) = d.y;
                sh(p, 2) = d.z;
              },
              pw);
          Kokkos::single(Kokkos::PerTeam(team), [&]() { power(s) = pw; });
        });
    auto hp = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), power);
    for (int s = 0; s < ns; ++s) out[s] = hp(s);
    return out;
  }

  /// \brief Wrap the grains of periodic specimens back into their cells: n = floor(s),
  ///        x -= h n, v -= L h n (the image moves with the affine velocity of its offset);
  ///        frozen grains (kGrainFrozen) are left where they are.
  static void wrap(const CellView& cells, const Vec3View& position, const Vec3View& velocity,
                   const Kokkos::View<int32_t*, memory_space>& grain_specimen,
                   const Kokkos::View<uint32_t*, memory_space>& grain_flags) {
    const int n = static_cast<int>(position.extent(0));
    if (n == 0) return;
    auto cl = cells;
    auto x = position;
    auto v = velocity;
    auto sp = grain_specimen;
    auto fl = grain_flags;
    Kokkos::parallel_for(
        "grainlab::PeriodicCell::wrap", Kokkos::RangePolicy<ExecSpace>(0, n), KOKKOS_LAMBDA(const int g) {
          const PeriodicCell& c = cl(sp(g));
          if (!c.periodic || (fl(g) & kGrainFrozen)) return;
          const Vec3 s = c.fractional(Vec3{x(g, 0), x(g, 1), x(g, 2)});
          const int m0 = static_cast<int>(kmath::floor(s.x)), m1 = static_cast<int>(kmath::floor(s.y)),
                    m2 = static_cast<int>(kmath::floor(s.z));
          if (m0 == 0 && m1 == 0 && m2 == 0) return;
          const Vec3 d = c.shift(m0, m1, m2);
          const Vec3 u = c.gradient_times(d);
          x(g, 0) -= d.x;
          x(g, 1) -= d.y;
          x(g, 2) -= d.z;
          v(g, 0) -= u.x;
          v(g, 1) -= u.y;
          v(g, 2) -= u.z;
        });
  }

  /// \brief For every specimen s whose `change(s)` is periodic with a non-zero L slot
  ///        (carrying the change dL of its velocity gradient; origin that of the cell):
  ///        v += dL (x - origin) for its free grains [specimen_offset(s),
  ///        specimen_offset(s+1)) (the change of the affine field when L changes by dL).
  ///        Returns per specimen the change of their translational kinetic energy [J]
  ///        (work done by the cell on the specimen). One team per specimen, its grains
  ///        summed in order by the team: deterministic. `work_scratch` as in
  ///        shifts_and_power.
  static std::vector<double> add_affine_velocity(const CellView& change,
                                                 const Kokkos::View<int32_t*, memory_space>& specimen_offset,
                                                 const Vec3View& position, const Vec3View& velocity,
                                                 const Kokkos::View<double*, memory_space>& mass,
                                                 const Kokkos::View<uint32_t*, memory_space>& flags,
                                                 uint32_t fixed_flag,
                                                 Kokkos::View<double*, memory_space>& work_scratch) {
    const int ns = static_cast<int>(specimen_offset.extent(0)) - 1;
    std::vector<double> out(ns > 0 ? ns : 0, 0.0);
    if (ns <= 0) return out;
    if (work_scratch.extent(0) != size_t(ns))
      work_scratch = Kokkos::View<double*, memory_space>(
          Kokkos::view_alloc(Kokkos::WithoutInitializing, "grainlab::PeriodicCell::affine_work"), ns);
    auto work = work_scratch;
    auto so = specimen_offset;
    auto cl = change;
    auto x = position;
    auto v = velocity;
    auto m = mass;
    auto fl = flags;
    Kokkos::parallel_for(
        "grainlab::PeriodicCell::add_affine_velocity", Kokkos::TeamPolicy<ExecSpace>(ns, Kokkos::AUTO),
        KOKKOS_LAMBDA(const member_type& team) {
          const int s = team.league_rank();
          const PeriodicCell d = cl(s);
          bool zero = true;
          for (int r = 0; r < 3; ++r)
            for (int k = 0; k < 3; ++k) zero = zero && d.L[r][k] == 0.0;
          double dk = 0.0;
          if (d.periodic && !zero)
            Kokkos::parallel_reduce(
                Kokkos::TeamThreadRange(team, so(s), so(s + 1)),
                [&](const int g, double& acc) {
                  if (fl(g) & fixed_flag) return;
                  const Vec3 u = d.gradient_times(
                      Vec3{x(g, 0) - d.origin[0], x(g, 1) - d.origin[1], x(g, 2) - d.origin[2]});
                  const Vec3 v0{v(g, 0), v(g, 1), v(g, 2)};
                  const Vec3 v1 = v0 + u;
                  acc += 0.5 * m(g) * (norm2(v1) - norm2(v0));
                  v(g, 0) = v1.x;
                  v(g, 1) = v1.y;
                  v(g, 2) = v1.z;
                },
                dk);
          Kokkos::single(Kokkos::PerTeam(team), [&]() { work(s) = dk; });
        });
    auto hw = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), work);
    for (int s = 0; s < ns; ++s) out[s] = hw(s);
    return out;
  }
};

}  // namespace grainlab
