/// \file ContactLists.hpp
/// \brief Candidate contact lists (grain pairs and grain-wall pairs, CRS), their
///        per-node tangential history, and the per-pair results of a force evaluation.
#pragma once

#include <cstdint>

#include "kernels/KokkosCompat.hpp"

namespace grainlab {

/// \brief Verlet candidate grain pairs (first < second, same specimen), sorted by
///        (first, second). Rows: pairs with first == g are [row_offset(g), row_offset(g+1)).
///        Columns: the ids of pairs with second == g are col_pair[col_offset(g) ..
///        col_offset(g+1)), ascending.
template <class MemorySpace>
struct PairList {
  Kokkos::View<int32_t*, MemorySpace> first;
  Kokkos::View<int32_t*, MemorySpace> second;
  /// \brief 1 when `second` supplies the surface nodes (it has the smaller volume), 0 when `first` does.
  Kokkos::View<uint8_t*, MemorySpace> nodes_from_second;
  Kokkos::View<int32_t*, MemorySpace> row_offset;  ///< size n_grains + 1
  Kokkos::View<int32_t*, MemorySpace> col_offset;  ///< size n_grains + 1
  Kokkos::View<int32_t*, MemorySpace> col_pair;    ///< size count
  /// \brief Processing order of the narrow phase: pair ids grouped by the morphology
  ///        that supplies the level set, so consecutive pairs probe the same grid (cache
  ///        reuse). Results do not depend on it (every pair is computed independently).
  Kokkos::View<int32_t*, MemorySpace> order;
  /// \brief Set by BroadPhase::build_pairs to the first specimen holding a non-finite grain
  ///        position (the list is then not built); -1 otherwise.
  int nonfinite_specimen = -1;
  /// \brief Periodic image of the second grain (count x 3 integers n): the pair is
  ///        (first, second + h n) with h the specimen's cell matrix (kernels/PeriodicCell.hpp).
  ///        All zero in wall-bounded specimens. Fixed between rebuilds (grains are wrapped
  ///        into the cell only when the lists are rebuilt).
  Kokkos::View<int32_t* [3], Kokkos::LayoutRight, MemorySpace> image;
  int count = 0;
};

/// \brief Candidate grain-wall pairs sorted by (wall, grain); wall w's pairs are
///        [wall_offset(w), wall_offset(w+1)); grain g's pair ids are
///        grain_pair[grain_offset(g) .. grain_offset(g+1)), ascending.
template <class MemorySpace>
struct WallPairList {
  Kokkos::View<int32_t*, MemorySpace> wall;
  Kokkos::View<int32_t*, MemorySpace> grain;
  Kokkos::View<int32_t*, MemorySpace> wall_offset;   ///< size n_walls + 1
  Kokkos::View<int32_t*, MemorySpace> grain_offset;  ///< size n_grains + 1
  Kokkos::View<int32_t*, MemorySpace> grain_pair;    ///< size count
  int count = 0;
};

/// \brief Tangential history of the contacting nodes of each candidate pair: pair p owns
///        slots [offset(p), offset(p+1)) (its capacity; 0 for frictionless pairs); slot s
///        holds a node id (inside the node grain's morphology; in symmetric mode ids >=
///        n_nodes(first) are the second grain's nodes) and its accumulated tangential
///        displacement (world frame). count(p) is the number of slots pair p asked for;
///        count > capacity means overflow (the step is redone with wider slots).
template <class MemorySpace>
struct ContactHistory {
  Kokkos::View<int64_t*, MemorySpace> offset;  ///< size n_pairs + 1
  Kokkos::View<int32_t*, MemorySpace> count;
  Kokkos::View<int32_t*, MemorySpace> node;
  Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace> shear;
  int pairs = 0;
  int64_t slots = 0;

  ContactHistory() = default;
  /// \brief Zero counts and uninitialised slots for the layout `off` (offset(n) read back).
  explicit ContactHistory(const Kokkos::View<int64_t*, MemorySpace>& off)
      : offset(off), pairs(static_cast<int>(off.extent(0)) - 1) {
    int64_t total = 0;
    if (pairs > 0) Kokkos::deep_copy(total, Kokkos::subview(off, pairs));
    slots = total;
    count = Kokkos::View<int32_t*, MemorySpace>("grainlab::ContactHistory::count", pairs > 0 ? pairs : 0);
    node = Kokkos::View<int32_t*, MemorySpace>(
        Kokkos::ViewAllocateWithoutInitializing("grainlab::ContactHistory::node"), total);
    shear = Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace>(
        Kokkos::ViewAllocateWithoutInitializing("grainlab::ContactHistory::shear"), total);
  }
  /// \brief An empty history for no pairs.
  static ContactHistory empty() {
    Kokkos::View<int64_t*, MemorySpace> off("grainlab::ContactHistory::offset", 1);
    return ContactHistory(off);
  }
  /// \brief Slots owned by pair p.
  KOKKOS_INLINE_FUNCTION int capacity(int p) const { return static_cast<int>(offset(p + 1) - offset(p)); }
  /// \brief Number of pairs.
  int size() const { return pairs; }
  /// \brief Device bytes held.
  size_t bytes() const {
    return sizeof(int64_t) * (pairs + 1) + sizeof(int32_t) * pairs +
           size_t(slots) * (sizeof(int32_t) + 3 * sizeof(double));
  }
};

/// \brief Per-pair results of one force evaluation (grain pairs or wall pairs).
///        Forces and torques act on `first` (grain pairs) or on the grain (wall pairs);
///        the second grain of a grain pair gets -force and torque_second.
template <class MemorySpace>
struct PairResults {
  using Vec3View = Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace>;
  using ScalarView = Kokkos::View<double*, MemorySpace>;
  Vec3View force;          ///< on first / on the grain [N]
  Vec3View torque_first;   ///< about first's centroid [N m]
  Vec3View torque_second;  ///< about second's centroid (grain pairs only) [N m]
  Vec3View point;          ///< mean contact point (world) [m]; undefined when node_count == 0
  Vec3View normal;         ///< unit mean normal acting on first (from second / wall towards first)
  /// \brief Symmetric part of the first moment sum_k sym(f_k (x) (x_k - x_first)) of the
  ///        node forces on first about its centroid (xx, yy, zz, yz, xz, xy; damping
  ///        included, as in force) [N m]; the antisymmetric part follows from torque_first.
  Kokkos::View<double* [6], Kokkos::LayoutRight, MemorySpace> moment_first;
  Kokkos::View<int32_t*, MemorySpace> node_count;  ///< contacting nodes
  ScalarView elastic_energy;                       ///< stored in the pair's springs [J]
  ScalarView friction_increment;                   ///< slip dissipation during the last step [J]
  ScalarView damping_increment;                    ///< viscous dissipation during the last step [J]
  ScalarView boundary_power;   ///< wall pairs: power of the wall on the grain, force . wall velocity [W]
  ScalarView max_penetration;  ///< largest penetration depth of any contacting node [m] (0: no contact)

  PairResults() = default;
  /// \brief Allocate for n pairs (wall pairs also get boundary_power).
  PairResults(int n, bool wall_pairs)
      : force("grainlab::PairResults::force", n),
        torque_first("grainlab::PairResults::torque_first", n),
        torque_second("grainlab::PairResults::torque_second", wall_pairs ? 0 : n),
        point("grainlab::PairResults::point", n),
        normal("grainlab::PairResults::normal", n),
        moment_first("grainlab::PairResults::moment_first", n),
        node_count("grainlab::PairResults::node_count", n),
        elastic_energy("grainlab::PairResults::elastic_energy", n),
        friction_increment("grainlab::PairResults::friction_increment", n),
        damping_increment("grainlab::PairResults::damping_increment", n),
        boundary_power("grainlab::PairResults::boundary_power", wall_pairs ? n : 0),
        max_penetration("grainlab::PairResults::max_penetration", n) {}
  /// \brief Device bytes per pair.
  static constexpr size_t bytes_per_pair(bool wall_pairs) {
    return sizeof(double) * (5 * 3 + 6 + 4 + (wall_pairs ? 1 : 0)) + sizeof(int32_t) -
           (wall_pairs ? 3 * sizeof(double) : 0);
  }
};

/// \brief Infinite planar walls on the device, sorted by specimen. A wall is the plane
///        through `point` with unit `normal` pointing into the specimen; a node with
///        (x - point) . normal < 0 is in contact.
template <class MemorySpace>
struct WallSet {
  using Vec3View = Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace>;
  Vec3View point;     ///< [m]
  Vec3View normal;    ///< unit
  Vec3View velocity;  ///< [m/s]
  Kokkos::View<int32_t*, MemorySpace> specimen;
  Kokkos::View<int32_t*, MemorySpace> material;
  /// \brief Number of walls.
  int size() const { return static_cast<int>(point.extent(0)); }
};

}  // namespace grainlab
