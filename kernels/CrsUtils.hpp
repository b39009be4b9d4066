/// \file CrsUtils.hpp
/// \brief Deterministic compressed-row building blocks: exclusive scan, per-row sort,
///        transpose of a key array into rows.
#pragma once

#include <cstdint>

#include "kernels/KokkosCompat.hpp"

namespace grainlab {

/// \brief Turn counts[0..n) into offsets[0..n] in place (counts must have n+1 entries,
///        the last one ignored) and return the total.
template <class ExecSpace, class View>
int32_t exclusive_scan_in_place(const View& counts, int n) {
  View c = counts;
  int32_t total = 0;
  Kokkos::parallel_scan(
      "grainlab::Crs::exclusive_scan", Kokkos::RangePolicy<ExecSpace>(0, n + 1),
      KOKKOS_LAMBDA(const int i, int32_t& partial, const bool final) {
        const int32_t v = i < n ? c(i) : 0;
        if (final) c(i) = partial;
        partial += v;
      },
      total);
  return total;
}

/// \brief Sort values[offset(r) .. offset(r+1)) ascending for every row r (insertion
///        sort: rows are short). Makes atomically filled rows deterministic.
template <class ExecSpace, class OffsetView, class ValueView>
void sort_rows(const OffsetView& offset, const ValueView& values, int n_rows) {
  OffsetView off = offset;
  ValueView val = values;
  Kokkos::parallel_for(
      "grainlab::Crs::sort_rows", Kokkos::RangePolicy<ExecSpace>(0, n_rows), KOKKOS_LAMBDA(const int r) {
        const int b = off(r), e = off(r + 1);
        for (int k = b + 1; k < e; ++k) {
          const auto v = val(k);
          int m = k - 1;
          while (m >= b && val(m) > v) {
            val(m + 1) = val(m);
            --m;
          }
          val(m + 1) = v;
        }
      });
}

/// \brief Rows of a key array: offset(k) .. offset(k+1) index the entries e with
///        key(e) == k, listed ascending in `entries`. Keys outside [0, n_keys) are skipped.
template <class ExecSpace, class MemorySpace>
void transpose_keys(const Kokkos::View<int32_t*, MemorySpace>& key, int n_entries, int n_keys,
                    Kokkos::View<int32_t*, MemorySpace>& offset, Kokkos::View<int32_t*, MemorySpace>& entries) {
  offset = Kokkos::View<int32_t*, MemorySpace>("grainlab::Crs::offset", n_keys + 1);
  auto off = offset;
  auto k = key;
  Kokkos::parallel_for(
      "grainlab::Crs::count_keys", Kokkos::RangePolicy<ExecSpace>(0, n_entries), KOKKOS_LAMBDA(const int e) {
        const int kk = k(e);
        if (kk >= 0 && kk < n_keys) Kokkos::atomic_increment(&off(kk));
      });
  const int32_t total = exclusive_scan_in_place<ExecSpace>(off, n_keys);
  entries = Kokkos::View<int32_t*, MemorySpace>("grainlab::Crs::entries", total);
  auto ent = entries;
  Kokkos::View<int32_t*, MemorySpace> cursor("grainlab::Crs::cursor", n_keys);
  Kokkos::parallel_for(
      "grainlab::Crs::fill_keys", Kokkos::RangePolicy<ExecSpace>(0, n_entries), KOKKOS_LAMBDA(const int e) {
        const int kk = k(e);
        if (kk >= 0 && kk < n_keys) ent(off(kk) + Kokkos::atomic_fetch_add(&cursor(kk), 1)) = e;
      });
  sort_rows<ExecSpace>(off, ent, n_keys);
}

}  // namespace grainlab
