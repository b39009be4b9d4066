/// \file FailureScan.hpp
/// \brief One fused reduction over grains, grain pairs and wall pairs that detects a
///        blown-up DEM state: non-finite kinematics, runaway motion per step, and node
///        penetrations beyond a fraction of the grains' bounding radii. Returns the
///        worst offenders' indices (max-loc; ties go to the smaller index, so the result
///        is deterministic on every backend).
#pragma once

#include <climits>

#include "kernels/ContactLists.hpp"
#include "kernels/GrainState.hpp"

namespace grainlab {

/// \brief Result of a FailureScan: the first grain with a non-finite state, the largest
///        motion per step relative to the bounding radius, the largest penetration
///        relative to the pair's smaller bounding radius, with where they occur.
struct FailureScanValue {
  int nonfinite_grain;   ///< smallest index of a grain with a non-finite value; INT_MAX: none
  double step_ratio;     ///< max over grains of max(|v| dt, |omega| r dt) / r
  int step_grain;        ///< where step_ratio occurs (-1: none)
  double overlap_ratio;  ///< max over pairs of max penetration / smaller bounding radius
  int overlap_item;      ///< where: grain pair p, or n_pairs + wall pair q (-1: none)

  KOKKOS_INLINE_FUNCTION FailureScanValue()
      : nonfinite_grain(INT_MAX), step_ratio(0.0), step_grain(-1), overlap_ratio(0.0), overlap_item(-1) {}

  /// \brief Combine (min of the non-finite index, max-loc of the two ratios).
  template <class A, class B>
  KOKKOS_INLINE_FUNCTION static void join_into(A& a, const B& b) {
    if (b.nonfinite_grain < a.nonfinite_grain) a.nonfinite_grain = b.nonfinite_grain;
    if (b.step_ratio > a.step_ratio || (b.step_ratio == a.step_ratio && b.step_grain >= 0 &&
                                        (a.step_grain < 0 || b.step_grain < a.step_grain))) {
      a.step_ratio = b.step_ratio;
      a.step_grain = b.step_grain;
    }
    if (b.overlap_ratio > a.overlap_ratio || (b.overlap_ratio == a.overlap_ratio && b.overlap_item >= 0 &&
                                              (a.overlap_item < 0 || b.overlap_item < a.overlap_item))) {
      a.overlap_ratio = b.overlap_ratio;
      a.overlap_item = b.overlap_item;
    }
  }
  KOKKOS_INLINE_FUNCTION FailureScanValue& operator+=(const FailureScanValue& o) {
    join_into(*this, o);
    return *this;
  }
  KOKKOS_INLINE_FUNCTION void operator+=(const volatile FailureScanValue& o) volatile { join_into(*this, o); }
};

}  // namespace grainlab

namespace Kokkos {
/// \brief Identity of the FailureScanValue join (nothing found).
template <>
struct reduction_identity<grainlab::FailureScanValue> {
  KOKKOS_FORCEINLINE_FUNCTION static grainlab::FailureScanValue sum() { return grainlab::FailureScanValue(); }
};
}  // namespace Kokkos

namespace grainlab {

/// \brief Whether a is finite (a - a is NaN for NaN and for +-infinity); portable to
///        every backend without a math-library call.
KOKKOS_INLINE_FUNCTION bool finite_value(double a) { return a - a == 0.0; }

/// \brief Test of one grain: non-finite kinematics and motion per step / radius.
KOKKOS_INLINE_FUNCTION void scan_grain(int g, const double x[3], const double q[4], const double v[3],
                                       const double w[3], double radius, double dt, FailureScanValue& acc) {
  double v2 = 0.0, w2 = 0.0;
  bool ok = finite_value(q[3]);
  for (int d = 0; d < 3; ++d) {
    ok = ok && finite_value(x[d]) && finite_value(v[d]) && finite_value(w[d]) && finite_value(q[d]);
    v2 += v[d] * v[d];
    w2 += w[d] * w[d];
  }
  if (!ok) {
    if (g < acc.nonfinite_grain) acc.nonfinite_grain = g;
    return;
  }
  const double tr = kmath::sqrt(v2) * dt / radius, rot = kmath::sqrt(w2) * dt;
  const double r = tr > rot ? tr : rot;
  if (r > acc.step_ratio || (r == acc.step_ratio && (acc.step_grain < 0 || g < acc.step_grain))) {
    acc.step_ratio = r;
    acc.step_grain = g;
  }
}

/// \brief The fused failure reduction on ExecSpace.
template <class ExecSpace>
struct FailureScan {
  using memory_space = typename ExecSpace::memory_space;
  static_assert(Kokkos::SpaceAccessibility<ExecSpace, memory_space>::accessible,
                "grainlab::FailureScan: execution space cannot access its memory space");

  GrainState<memory_space> grains;
  Kokkos::View<double*, memory_space> radius;  ///< bounding radius per grain [m]
  PairList<memory_space> pairs;
  PairResults<memory_space> pair_results;
  WallPairList<memory_space> wall_pairs;
  PairResults<memory_space> wall_results;
  double dt;
  int n_grains, n_pairs, n_wall_pairs;

  /// \brief Scan everything once.
  FailureScanValue run() const {
    FailureScanValue out;
    const int total = n_grains + n_pairs + n_wall_pairs;
    if (total == 0) return out;
    Kokkos::parallel_reduce("grainlab::FailureScan::scan", Kokkos::RangePolicy<ExecSpace>(0, total), *this,
                            out);
    return out;
  }

  /// \brief Grain i, pair or wall pair i - n_grains (frozen grains are not scanned: a
  ///        stopped specimen, DemEngine::quarantine_specimen, is not a failure again).
  KOKKOS_INLINE_FUNCTION void operator()(const int i, FailureScanValue& acc) const {
    if (i < n_grains) {
      if (grains.flags(i) & kGrainFrozen) return;
      const double x[3] = {grains.position(i, 0), grains.position(i, 1), grains.position(i, 2)};
      const double q[4] = {grains.orientation(i, 0), grains.orientation(i, 1), grains.orientation(i, 2),
                           grains.orientation(i, 3)};
      const double v[3] = {grains.velocity(i, 0), grains.velocity(i, 1), grains.velocity(i, 2)};
      const double w[3] = {grains.angular_velocity(i, 0), grains.angular_velocity(i, 1),
                           grains.angular_velocity(i, 2)};
      scan_grain(i, x, q, v, w, radius(i), dt, acc);
      return;
    }
    double depth, r;
    if (i < n_grains + n_pairs) {
      const int p = i - n_grains;
      if (grains.flags(pairs.first(p)) & kGrainFrozen) return;
      depth = pair_results.max_penetration(p);
      const double ra = radius(pairs.first(p)), rb = radius(pairs.second(p));
      r = ra < rb ? ra : rb;
    } else {
      const int q = i - n_grains - n_pairs;
      if (grains.flags(wall_pairs.grain(q)) & kGrainFrozen) return;
      depth = wall_results.max_penetration(q);
      r = radius(wall_pairs.grain(q));
    }
    const double ratio = depth / r;
    const int item = i - n_grains;
    if (ratio > acc.overlap_ratio ||
        (ratio == acc.overlap_ratio && ratio > 0.0 && (acc.overlap_item < 0 || item < acc.overlap_item))) {
      acc.overlap_ratio = ratio;
      acc.overlap_item = item;
    }
  }
};

}  // namespace grainlab
