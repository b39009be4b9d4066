/// \file HomogContact.hpp
/// \brief Per-contact micromechanical measures for homogenization (POD helpers): tensor
///        accumulation into flat per-region field arrays, the normal/tangential split of a
///        contact force and the fabric weight of the second-order force fits
///        (docs/homogenization.md).
#pragma once

#include "kernels/KokkosCompat.hpp"
#include "kernels/Vec3.hpp"

namespace grainlab {
namespace homog {

/// \brief Offsets of the per-region fields of the pre-pass (grain pairs in contact):
///        contact count, sum of normal forces, sum of n (x) n (6, symmetric order
///        xx, yy, zz, yz, xz, xy). Every contact adds half to each grain's region.
enum PreField : int { kPreContacts = 0, kPreNormalForce = 1, kPreFabric = 2, kPreFields = 8 };

/// \brief Offsets of the per-region fields of the main pass (grains, grain pairs, wall
///        pairs fused in one range). Tensors: 9 = row-major full tensor, 6 = symmetric
///        (xx, yy, zz, yz, xz, xy), unscaled sums (divided by the volume on the host).
enum MainField : int {
  kGrains = 0,              ///< grains of the region
  kSolidVolume = 1,         ///< sum of grain volumes [m^3]
  kFrictionCumulative = 2,  ///< sum of the grains' cumulative frictional dissipation [J]
  kNonRattlers = 3,         ///< grains that are not rattlers
  kNonRattlerContacts = 4,  ///< sum over non-rattlers of their contacts with non-rattlers
  kStress = 5,              ///< 9: sum over grain sides and their nodes of f_i (x_k - x_g)_j [N m]
  kCouple = 14,             ///< 9: sum over grain sides of (sum_k (x_k - c) x f_k)_i (x_c - x_g)_j [N m^2]
  kStrongStress = 23,       ///< 9: the kStress terms of contacts with f_n > <f_n>
  kContacts = 32,           ///< grain-grain contacts (half per side)
  kWallContacts = 33,       ///< grain-wall contacts
  kElastic = 34,            ///< stored contact energy [J] (half per side)
  kFrictionIncrement = 35,  ///< frictional dissipation of the last step [J]
  kSliding = 36,            ///< grain-grain contacts that slipped in the last step
  kMobilized = 37,          ///< sum |f_t| / (mu f_n) over frictional grain-grain contacts
  kMobilizedCount = 38,     ///< number of contacts in kMobilized
  kStrong = 39,             ///< grain-grain contacts with f_n > <f_n>
  kChiNormal = 40,          ///< 6: sum w f_n n (x) n (Guo & Zhao 2013 estimator)
  kChiTangential = 46,      ///< 6: sum w sym(f_t (x) n)
  /// \brief 9: boundary-form couple stress sums (Eq. 6.34): over grain sides whose other
  ///        side is outside the region (another region, none, or a wall), of the contact
  ///        moment about the grain's centroid, t_i (x_g - c)_j, t = sum_k (x_k - x_g) x f_k
  ///        (the pair's torque) [N m^2]
  kBoundaryCouple = 52,
  kMainFields = 61
};

/// \brief Smallest value of 1 + n . a^n n used in the fabric weight w = 1 / (1 + n . a^n n):
///        the second-order density goes negative for extreme fabrics, where the weight
///        would blow up; the floor keeps the estimator finite there.
constexpr double kFabricWeightFloor = 0.1;

/// \brief Flat per-region accumulation helpers (device and host).
struct HomogAccumulate {
  /// \brief dst[0..9) += w a (x) b, row-major (dst[3 i + j] += w a_i b_j).
  KOKKOS_INLINE_FUNCTION static void outer9(double* dst, const Vec3& a, const Vec3& b, const double w) {
    const double av[3] = {a.x, a.y, a.z}, bv[3] = {b.x, b.y, b.z};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) dst[3 * i + j] += w * av[i] * bv[j];
  }
  /// \brief dst[0..6) += w sym(a (x) b) in the order xx, yy, zz, yz, xz, xy.
  KOKKOS_INLINE_FUNCTION static void sym6(double* dst, const Vec3& a, const Vec3& b, const double w) {
    dst[0] += w * a.x * b.x;
    dst[1] += w * a.y * b.y;
    dst[2] += w * a.z * b.z;
    dst[3] += w * 0.5 * (a.y * b.z + a.z * b.y);
    dst[4] += w * 0.5 * (a.x * b.z + a.z * b.x);
    dst[5] += w * 0.5 * (a.x * b.y + a.y * b.x);
  }
  /// \brief n . A n for a symmetric A in the order xx, yy, zz, yz, xz, xy.
  KOKKOS_INLINE_FUNCTION static double quadratic(const double* A, const Vec3& n) {
    return A[0] * n.x * n.x + A[1] * n.y * n.y + A[2] * n.z * n.z +
           2.0 * (A[3] * n.y * n.z + A[4] * n.x * n.z + A[5] * n.x * n.y);
  }
  /// \brief Fabric weight 1 / max(1 + n . a n, kFabricWeightFloor).
  KOKKOS_INLINE_FUNCTION static double fabric_weight(const double* a, const Vec3& n) {
    const double d = 1.0 + quadratic(a, n), floor = kFabricWeightFloor;  // copy: no ODR-use on devices
    return 1.0 / (d > floor ? d : floor);
  }
};

/// \brief The full first moment w = sum_k f_k (x) (x_k - x_first) (row-major) of pair p of
///        `results` (a PairResults) on its first grain (or the grain of a wall pair), from
///        its symmetric part moment_first and its antisymmetric part, -1/2 eps . torque_first
///        (w_ij - w_ji = -eps_ijk t_k).
template <class Results>
KOKKOS_INLINE_FUNCTION void pair_first_moment(const Results& results, const int p, double* w) {
  const double tx = results.torque_first(p, 0), ty = results.torque_first(p, 1), tz = results.torque_first(p, 2);
  const double s[6] = {results.moment_first(p, 0), results.moment_first(p, 1), results.moment_first(p, 2),
                       results.moment_first(p, 3), results.moment_first(p, 4), results.moment_first(p, 5)};
  w[0] = s[0];
  w[4] = s[1];
  w[8] = s[2];
  w[5] = s[3] - 0.5 * tx;  // yz
  w[7] = s[3] + 0.5 * tx;  // zy
  w[2] = s[4] + 0.5 * ty;  // xz
  w[6] = s[4] - 0.5 * ty;  // zx
  w[1] = s[5] - 0.5 * tz;  // xy
  w[3] = s[5] + 0.5 * tz;  // yx
}

/// \brief The first moment of the second grain's side of a pair, w_b = f (x) l - w_a
///        (f on the first grain, w_a its side's first moment, l = x_second + h n - x_first):
///        its arms are the first side's less l, and its forces -f_k.
KOKKOS_INLINE_FUNCTION void second_side_moment(const Vec3& f, const Vec3& l, const double* wa, double* wb) {
  const double fv[3] = {f.x, f.y, f.z}, lv[3] = {l.x, l.y, l.z};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) wb[3 * i + j] = fv[i] * lv[j] - wa[3 * i + j];
}

/// \brief Base of the per-region runtime-size array reductions (value_type = double[],
///        value_count = regions of this launch x fields): the chunk of regions
///        [region_begin, region_begin + region_count) and Kokkos' init/join.
struct RegionArrayReduction {
  using value_type = double[];
  int region_begin, region_count;
  int value_count;

  KOKKOS_INLINE_FUNCTION void init(double* v) const {
    for (int k = 0; k < value_count; ++k) v[k] = 0.0;
  }
  KOKKOS_INLINE_FUNCTION void join(volatile double* dst, const volatile double* src) const {
    for (int k = 0; k < value_count; ++k) dst[k] += src[k];
  }
  /// \brief Chunk-local index of a global region id, -1 when none or outside the chunk.
  KOKKOS_INLINE_FUNCTION int local(const int region) const {
    const int r = region - region_begin;
    return (region < 0 || r < 0 || r >= region_count) ? -1 : r;
  }
  /// \brief Where the K fields of global region `region` lie in `acc`, nullptr when the
  ///        region is not summed: only < 0: acc holds the chunk's regions (R x K);
  ///        only >= 0: acc holds region `only` alone (K values, RegionReduction's
  ///        team-scratch way).
  KOKKOS_INLINE_FUNCTION double* slot(double* acc, const int region, const int only, const int fields) const {
    if (only >= 0) return region == only ? acc : nullptr;
    const int r = local(region);
    return r < 0 ? nullptr : acc + r * fields;
  }
  /// \brief Stores the distinct regions a, b (skipping -1) in rg; returns their count.
  KOKKOS_INLINE_FUNCTION static int distinct_regions(const int a, const int b, int* rg) {
    int n = 0;
    if (a >= 0) rg[n++] = a;
    if (b >= 0 && b != a) rg[n++] = b;
    return n;
  }
};

/// \brief Normal/tangential split of a contact force f with unit normal n (acting on the
///        same body): f_n = f . n (compression positive: n points into that body), f_t =
///        f - f_n n.
struct ContactForceSplit {
  double fn;
  Vec3 ft;
  KOKKOS_INLINE_FUNCTION ContactForceSplit(const Vec3& f, const Vec3& n)
      : fn(dot(f, n)), ft(f - dot(f, n) * n) {}
};

}  // namespace homog
}  // namespace grainlab
