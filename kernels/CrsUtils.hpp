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
///
/// Few keys (long rows, e.g. pairs grouped by morphology): a stable counting sort over a
/// fixed number of chunks (independent of the thread count). Many keys (short rows,
/// e.g. grains per cell): counts and fill with atomics, then each row sorted.
template <class ExecSpace, class MemorySpace>
void transpose_keys(const Kokkos::View<int32_t*, MemorySpace>& key, int n_entries, int n_keys,
                    Kokkos::View<int32_t*, MemorySpace>& offset,
                    Kokkos::View<int32_t*, MemorySpace>& entries) {
  offset = Kokkos::View<int32_t*, MemorySpace>("grainlab::Crs::offset", n_keys + 1);
  auto off = offset;
  auto k = key;
  constexpr int chunks = 64;
  if (int64_t(n_keys) * chunks <= (int64_t(1) << 20)) {
    const int len = (n_entries + chunks - 1) / chunks;
    Kokkos::View<int32_t**, Kokkos::LayoutRight, MemorySpace> base("grainlab::Crs::chunk_base", chunks,
                                                                   n_keys);
    Kokkos::parallel_for(
        "grainlab::Crs::chunk_count", Kokkos::RangePolicy<ExecSpace>(0, chunks), KOKKOS_LAMBDA(const int c) {
          const int e1 = (c + 1) * len < n_entries ? (c + 1) * len : n_entries;
          for (int e = c * len; e < e1; ++e) {
            const int kk = k(e);
            if (kk >= 0 && kk < n_keys) ++base(c, kk);
          }
        });
    Kokkos::parallel_for(
        "grainlab::Crs::key_totals", Kokkos::RangePolicy<ExecSpace>(0, n_keys), KOKKOS_LAMBDA(const int kk) {
          int32_t t = 0;
          for (int c = 0; c < chunks; ++c) {
            const int32_t v = base(c, kk);
            base(c, kk) = t;
            t += v;
          }
          off(kk) = t;
        });
    const int32_t total = exclusive_scan_in_place<ExecSpace>(off, n_keys);
    entries = Kokkos::View<int32_t*, MemorySpace>("grainlab::Crs::entries", total);
    auto ent = entries;
    Kokkos::parallel_for(
        "grainlab::Crs::chunk_fill", Kokkos::RangePolicy<ExecSpace>(0, chunks), KOKKOS_LAMBDA(const int c) {
          const int e1 = (c + 1) * len < n_entries ? (c + 1) * len : n_entries;
          for (int e = c * len; e < e1; ++e) {
            const int kk = k(e);
            if (kk >= 0 && kk < n_keys) ent(off(kk) + base(c, kk)++) = e;
          }
        });
    return;
  }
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
