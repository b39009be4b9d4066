/// \file BruteForceKnn.hpp
/// \brief Exhaustive k-nearest search as a Kokkos kernel (any backend, GPU included):
///        the exact reference of the search module. Distances are accumulated in
///        double; ties go to the lower data index, so results are deterministic.
#pragma once

#include <cstdint>

#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace search {

/// \brief One query row per work item: scan all points, keep the k best sorted in the
///        query's rows of ids/best (insertion sort; k is small next to n).
template <class PointsView, class IdsView, class DistView, class BestView>
struct BruteForceKnnKernel {
  PointsView points;   // (n, d)
  PointsView queries;  // (nq, d)
  IdsView ids;         // (nq, k), -1 where fewer than k points exist
  DistView sqd;        // (nq, k) squared distances (float)
  BestView best;       // (nq, k) squared distances (double) while scanning
  int64_t n;
  int d;
  int k;

  KOKKOS_INLINE_FUNCTION void operator()(const int64_t q) const {
    int count = 0;
    // The k-th best distance so far, kept in a register (the scan reads it once per point).
    double worst = 0.0;
    for (int64_t i = 0; i < n; ++i) {
      double s = 0.0;
      for (int j = 0; j < d; ++j) {
        const double t = static_cast<double>(queries(q, j)) - static_cast<double>(points(i, j));
        s += t * t;
      }
      if (count < k || s < worst) {
        int pos = count < k ? count++ : k - 1;
        while (pos > 0 && best(q, pos - 1) > s) {
          best(q, pos) = best(q, pos - 1);
          ids(q, pos) = ids(q, pos - 1);
          --pos;
        }
        best(q, pos) = s;
        ids(q, pos) = i;
        if (count == k) worst = best(q, k - 1);
      }
    }
    for (int j = 0; j < k; ++j) {
      if (j >= count) ids(q, j) = -1;
      sqd(q, j) = j < count ? static_cast<float>(best(q, j)) : 0.0f;
    }
  }
};

/// \brief Owner of the data points on MemSpace and launcher of the brute-force kernel.
template <class ExecSpace, class MemSpace = typename ExecSpace::memory_space>
class BruteForceKnn {
  static_assert(Kokkos::SpaceAccessibility<ExecSpace, MemSpace>::accessible,
                "BruteForceKnn: MemSpace must be accessible from ExecSpace");

 public:
  using points_type = Kokkos::View<float**, Kokkos::LayoutRight, MemSpace>;
  using ids_type = Kokkos::View<int64_t**, Kokkos::LayoutRight, MemSpace>;
  using dist_type = Kokkos::View<float**, Kokkos::LayoutRight, MemSpace>;

  BruteForceKnn() = default;
  /// \brief Use `points` (n x d) as the data set (shallow copy of the view).
  explicit BruteForceKnn(points_type points) : points_(points) {}

  /// \brief The data points.
  const points_type& points() const { return points_; }
  /// \brief Number of data points.
  int64_t size() const { return static_cast<int64_t>(points_.extent(0)); }

  /// \brief k nearest data points of each query row (queries: nq x d; ids, sqd: nq x k).
  void query(const points_type& queries, int k, const ids_type& ids, const dist_type& sqd) const {
    const int64_t nq = static_cast<int64_t>(queries.extent(0));
    Kokkos::View<double**, Kokkos::LayoutRight, MemSpace> best("grainlab::search::BruteForceKnn::best", nq,
                                                               k);
    using Kernel = BruteForceKnnKernel<points_type, ids_type, dist_type, decltype(best)>;
    const Kernel kernel{points_, queries, ids, sqd, best, size(), static_cast<int>(points_.extent(1)), k};
    Kokkos::parallel_for("grainlab::search::BruteForceKnn::query", Kokkos::RangePolicy<ExecSpace>(0, nq),
                         kernel);
    Kokkos::fence();
  }

 private:
  points_type points_;
};

}  // namespace search
}  // namespace grainlab
