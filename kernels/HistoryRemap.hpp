/// \file HistoryRemap.hpp
/// \brief Layout of the tangential-history slots and their carry-over across a rebuild
///        of the candidate lists: a pair present in both lists keeps its slots, a new pair
///        starts empty. Both lists are sorted, so each new pair finds its old index by
///        binary search. Capacities are chosen per pair by a functor (e.g. 0 for
///        frictionless material pairs, otherwise max(minimum, 2 x carried count)).
#pragma once

#include "kernels/ContactLists.hpp"

namespace grainlab {

/// \brief History layouts and remapping on ExecSpace.
template <class ExecSpace>
struct HistoryRemap {
  using memory_space = typename ExecSpace::memory_space;
  static_assert(Kokkos::SpaceAccessibility<ExecSpace, memory_space>::accessible,
                "grainlab::HistoryRemap: execution space cannot access its memory space");
  using OffsetView = Kokkos::View<int64_t*, memory_space>;
  using IntView = Kokkos::View<int32_t*, memory_space>;

  /// \brief Index of `key` in sorted values[b, e), or -1.
  template <class View>
  KOKKOS_INLINE_FUNCTION static int find_sorted(const View& values, int b, int e, int key) {
    int lo = b, hi = e - 1;
    while (lo <= hi) {
      const int mid = (lo + hi) / 2;
      const int v = values(mid);
      if (v == key) return mid;
      if (v < key)
        lo = mid + 1;
      else
        hi = mid - 1;
    }
    return -1;
  }

  /// \brief Offsets (exclusive scan) of the capacities cap(p), p < n.
  template <class Capacity>
  static OffsetView layout(int n, const Capacity& cap) {
    OffsetView off("grainlab::ContactHistory::offset", n + 1);
    if (n == 0) return off;
    Kokkos::parallel_scan(
        "grainlab::HistoryRemap::layout", Kokkos::RangePolicy<ExecSpace>(0, n + 1),
        KOKKOS_LAMBDA(const int p, int64_t& partial, const bool final) {
          const int64_t c = p < n ? cap(p) : 0;
          if (final) off(p) = partial;
          partial += c;
        });
    return off;
  }

  /// \brief History for `new_list` carried over from `old_hist` (indexed like
  ///        `old_list`); capacity(p, carried) gives the slots of new pair p.
  template <class Capacity>
  static ContactHistory<memory_space> grain_pairs(const PairList<memory_space>& old_list,
                                                  const ContactHistory<memory_space>& old_hist,
                                                  const PairList<memory_space>& new_list,
                                                  const Capacity& capacity) {
    const IntView old_index =
        match_rows("grainlab::HistoryRemap::grain_pairs", new_list.count, new_list.first, new_list.second,
                   old_list.count, old_list.row_offset, old_list.second);
    return carry(new_list.count, old_hist, old_index, capacity);
  }

  /// \brief History for the new wall pairs carried over from the old ones.
  template <class Capacity>
  static ContactHistory<memory_space> wall_pairs(const WallPairList<memory_space>& old_list,
                                                 const ContactHistory<memory_space>& old_hist,
                                                 const WallPairList<memory_space>& new_list,
                                                 const Capacity& capacity) {
    const IntView old_index =
        match_rows("grainlab::HistoryRemap::wall_pairs", new_list.count, new_list.wall, new_list.grain,
                   old_list.count, old_list.wall_offset, old_list.grain);
    return carry(new_list.count, old_hist, old_index, capacity);
  }

  /// \brief For each new pair p = (row(p), col(p)), the index of the same pair in an old
  ///        CRS list (old row r holds the ascending columns old_col[old_offset(r) ..
  ///        old_offset(r+1))), or -1 when the old list does not have it.
  static IntView match_rows(const char* label, const int n_new, const IntView& row, const IntView& col,
                            const int n_old, const IntView& old_offset, const IntView& old_col) {
    IntView old_index("grainlab::HistoryRemap::old_index", n_new);
    if (n_new > 0 && n_old > 0) {
      Kokkos::parallel_for(
          label, Kokkos::RangePolicy<ExecSpace>(0, n_new), KOKKOS_LAMBDA(const int p) {
            const int r = row(p);
            old_index(p) = find_sorted(old_col, old_offset(r), old_offset(r + 1), col(p));
          });
    } else {
      Kokkos::deep_copy(old_index, -1);
    }
    return old_index;
  }

  /// \brief The same pairs with per-pair capacities max(old, 2 x asked) where a pair
  ///        overflowed (asked = counts of a failed evaluation); slots copied.
  static ContactHistory<memory_space> widen(const ContactHistory<memory_space>& h,
                                            const Kokkos::View<int32_t*, memory_space>& asked) {
    auto hoff = h.offset;
    auto a = asked;
    auto off = layout(
        h.size(), KOKKOS_LAMBDA(const int p) {
          const int c = static_cast<int>(hoff(p + 1) - hoff(p));
          return a(p) > c ? 2 * a(p) : c;
        });
    ContactHistory<memory_space> out(off);
    copy_slots(
        "grainlab::HistoryRemap::widen", h, out, KOKKOS_LAMBDA(const int p) { return p; });
    return out;
  }

  // Building blocks below are public: CUDA extended lambdas cannot live in private
  // member functions.

  /// \brief History of n pairs whose old index is old_index(p) (-1: new pair).
  template <class Capacity>
  static ContactHistory<memory_space> carry(int n, const ContactHistory<memory_space>& from,
                                            const IntView& old_index, const Capacity& capacity) {
    auto fc = from.count;
    auto foff = from.offset;
    auto oi = old_index;
    auto off = layout(
        n, KOKKOS_LAMBDA(const int p) {
          const int q = oi(p);
          int c = 0;
          if (q >= 0) {
            const int cap = static_cast<int>(foff(q + 1) - foff(q));
            c = fc(q) < cap ? fc(q) : cap;
          }
          return capacity(p, c);
        });
    ContactHistory<memory_space> out(off);
    copy_slots(
        "grainlab::HistoryRemap::carry", from, out, KOKKOS_LAMBDA(const int p) { return oi(p); });
    return out;
  }

  /// \brief Copy the slots of pair old_index(p) of `from` into pair p of `to`.
  template <class OldIndex>
  static void copy_slots(const char* label, const ContactHistory<memory_space>& from,
                         const ContactHistory<memory_space>& to, const OldIndex& old_index) {
    const int n = to.size();
    if (n == 0) return;
    auto fc = from.count;
    auto foff = from.offset;
    auto fn = from.node;
    auto fs = from.shear;
    auto tc = to.count;
    auto toff = to.offset;
    auto tn = to.node;
    auto ts = to.shear;
    Kokkos::parallel_for(
        label, Kokkos::RangePolicy<ExecSpace>(0, n), KOKKOS_LAMBDA(const int p) {
          const int q = old_index(p);
          if (q < 0) {
            tc(p) = 0;
            return;
          }
          const int fcap = static_cast<int>(foff(q + 1) - foff(q)),
                    tcap = static_cast<int>(toff(p + 1) - toff(p));
          int c = fc(q) < fcap ? fc(q) : fcap;
          c = c < tcap ? c : tcap;
          tc(p) = c;
          for (int s = 0; s < c; ++s) {
            const int64_t src = foff(q) + s, dst = toff(p) + s;
            tn(dst) = fn(src);
            for (int d = 0; d < 3; ++d) ts(dst, d) = fs(src, d);
          }
        });
  }
};

}  // namespace grainlab
