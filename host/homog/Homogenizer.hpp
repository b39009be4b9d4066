/// \file Homogenizer.hpp
/// \brief Per-region homogenization of a running DemEngine: keeps the device buffers
///        (region map, rattler flags, per-grain stress moments) so that it is cheap to
///        call every step; region builders that read the engine; the wall box of a
///        specimen. Formulas: docs/homogenization.md. The definitions are compiled once
///        per enabled backend in Homogenizer.cpp (explicit instantiation, `extern
///        template` below).
#pragma once

#include <array>
#include <utility>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/dem/DemSetup.hpp"
#include "host/homog/BoundaryParticles.hpp"
#include "host/homog/MicroState.hpp"
#include "host/homog/Regions.hpp"
#include "kernels/Homogenization.hpp"
#include "kernels/HomogenizationKinematics.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace homog {

/// \brief Settings of a Homogenizer.
struct HomogenizerOptions {
  /// \brief A grain with fewer contacts than this with non-rattlers or walls is a rattler
  ///        (removed iteratively) for the mechanical coordination number.
  int rattler_min_contacts = 2;
  /// \brief Also compute the per-grain stress moments (Homogenizer::grain_stress()).
  bool grain_stress = false;
  /// \brief How the per-region sums are reduced (kernels/RegionReduction.hpp); host
  ///        backends always use the reproducible range reduction.
  RegionReductionMethod reduction = RegionReductionMethod::automatic;
};

/// \brief Homogenization of the regions of a DemEngine<ExecSpace> (see compute()).
template <class ExecSpace>
class Homogenizer {
 public:
  using memory_space = typename ExecSpace::memory_space;
  using Engine = dem::DemEngine<ExecSpace>;
  using GrainStressView = Kokkos::View<double* [9], Kokkos::LayoutRight, memory_space>;
  static_assert(Kokkos::SpaceAccessibility<ExecSpace, memory_space>::accessible,
                "grainlab::Homogenizer: execution space cannot access its memory space");

  /// \brief Upload the region map of `engine`'s setup (the friction is read from the
  ///        engine's contact-law table at every compute()).
  Homogenizer(const Engine& engine, const RegionSet& regions, const HomogenizerOptions& options = {});

  /// \brief Homogenized state of every region at the engine's last force evaluation.
  std::vector<MicroState> compute(const Engine& engine);

  /// \brief Take the grain positions and orientations of `reference` (an engine with the
  ///        same grains, e.g. this one now or one built from a checkpoint) as the reference
  ///        state of the kinematic strain and curvature (Eqs. 6.35-6.36), which compute()
  ///        then adds to every MicroState. Assigns the boundary particles and their area
  ///        vectors on the host (boundary_area_vectors: needs the regions' cells or
  ///        frames, which must be those of `reference`) and keeps the current region
  ///        volumes as the reference volumes V0. Periodic specimens: displacements are
  ///        unwrapped by the cell image that keeps each grain's fractional coordinates
  ///        nearest the reference ones (exact while a grain's non-affine displacement
  ///        stays below half a cell).
  void set_reference(const Engine& reference);

  /// \brief Whether set_reference() was called (compute() then fills the kinematics).
  bool has_reference() const { return reference_set_; }
  /// \brief Per grain its boundary area vector b = n A [m^2] of the reference (zero for
  ///        interior grains); empty before set_reference().
  const std::vector<Vec3d>& boundary_areas() const { return boundary_area_; }

  /// \brief Change the volume and centroid of region r (e.g. the current wall box of a
  ///        deforming specimen) without rebuilding the region map.
  void set_region_geometry(int r, double volume, const Vec3d& centroid);

  /// \brief Per-grain stress moments W_g = sum_c f_c (x) (x_c - x_g), row-major [N m]
  ///        (grain stress = W_g / V_g), of the last compute() (options.grain_stress).
  const GrainStressView& grain_stress() const { return grain_stress_; }
  /// \brief 1 for grains that are not rattlers (last compute()).
  const Kokkos::View<uint8_t*, memory_space>& non_rattlers() const { return active_; }
  /// \brief Jacobi sweeps of the rattler removal in the last compute().
  int rattler_sweeps() const { return sweeps_; }
  /// \brief The region set.
  const RegionSet& regions() const { return regions_; }
  /// \brief Raw per-region sums of the last compute() (pre-pass: kPreFields per region,
  ///        main pass: kMainFields per region; kernels/HomogContact.hpp).
  const std::vector<double>& pre_sums() const { return pre_; }
  const std::vector<double>& main_sums() const { return main_; }

 private:
  HomogInputs<memory_space> inputs(const Engine& e) const;
  static bool any_periodic(const Engine& e);

  RegionSet regions_;
  HomogenizerOptions options_;
  Kokkos::View<int32_t*, memory_space> region_, active_contacts_;
  typename HomogInputs<memory_space>::Vec3View centroid_;
  int n_materials_ = 0;
  Kokkos::View<uint8_t*, memory_space> active_, scratch_;
  Kokkos::View<double**, Kokkos::LayoutRight, memory_space> reference_;
  typename Kokkos::View<double**, Kokkos::LayoutRight, memory_space>::HostMirror reference_h_;
  GrainStressView grain_stress_;
  std::vector<double> pre_, main_, kin_;
  int sweeps_ = 0;
  HomogKinematicInputs<memory_space> kin_in_;
  std::vector<Vec3d> boundary_area_;
  std::vector<double> reference_volume_;
  bool reference_set_ = false;
};

/// \brief One-shot homogenization (builds a Homogenizer; for repeated calls keep one).
template <class ExecSpace>
std::vector<MicroState> homogenize(const dem::DemEngine<ExecSpace>& engine, const RegionSet& regions,
                                   const HomogenizerOptions& options = {});

/// \brief Volume of every grain of `engine` [m^3] (its morphology's volume).
template <class ExecSpace>
std::vector<double> grain_volumes(const dem::DemEngine<ExecSpace>& engine);

/// \brief One region per specimen of `engine` (volumes[s] for specimen s).
template <class ExecSpace>
RegionSet regions_whole_specimens(const dem::DemEngine<ExecSpace>& engine, const std::vector<double>& volumes);

/// \brief One region per box, grains by their current centroid.
template <class ExecSpace>
RegionSet regions_from_boxes(const dem::DemEngine<ExecSpace>& engine, const std::vector<RegionBox>& boxes);

/// \brief One region per Gauss point, grains to their nearest point (current centroids).
template <class ExecSpace>
RegionSet regions_from_gauss_points(const dem::DemEngine<ExecSpace>& engine, const std::vector<Vec3d>& points,
                                    const std::vector<double>& weights);

/// \brief Volume det h [m^3] and centre origin + h (1/2, 1/2, 1/2) [m] of the current
///        periodic cell of `specimen` (for Homogenizer::set_region_geometry as the cell
///        deforms). Throws naming the specimen when it is not periodic.
template <class ExecSpace>
std::pair<double, Vec3d> periodic_cell_geometry(const dem::DemEngine<ExecSpace>& engine, int specimen);

/// \brief The current periodic cell of `specimen` as a RegionFrame (origin, h). Throws
///        naming the specimen when it is not periodic.
template <class ExecSpace>
RegionFrame periodic_cell_frame(const dem::DemEngine<ExecSpace>& engine, int specimen);

/// \brief One region per specimen for a batch of periodic specimens: region s = specimen
///        s, volume det h and centroid the cell centre (periodic_cell_geometry), frame the
///        current cell (periodic_cell_frame: the closed surface of the boundary-particle
///        kinematics, so build the set at the reference state). Throws naming the
///        specimen when one is not periodic.
template <class ExecSpace>
RegionSet regions_periodic_cells(const dem::DemEngine<ExecSpace>& engine);

/// \brief The n[0] x n[1] x n[2] sub-cells of the current periodic cell of specimen 0 as
///        RegionFrames, region r = i + n[0] (j + n[1] k): origin o + h (i/n0, j/n1, k/n2),
///        edges the cell's edges over n (parallelepipeds for a sheared cell). Throws when
///        specimen 0 is not periodic or a count is below 1.
template <class ExecSpace>
std::vector<RegionFrame> periodic_sub_cell_frames(const dem::DemEngine<ExecSpace>& engine,
                                                  const std::array<int, 3>& n);

/// \brief Volume det h_r and centre origin_r + h_r (1/2, 1/2, 1/2) of a region frame.
std::pair<double, Vec3d> frame_geometry(const RegionFrame& f);

/// \brief Sub-cell regions of the single periodic specimen 0 (periodic_sub_cell_frames):
///        each grain goes to the sub-cell of its fractional coordinates h^-1 (x - o), clamped
///        to the cell (the engine wraps grains into the cell at list rebuilds, so a grain
///        may stand a skin's width outside; it stays with the nearest sub-cell, not with an
///        image). Volumes, centroids and frames from the current cell: build the set at the
///        reference state, and update the geometry as the cell deforms
///        (Homogenizer::set_region_geometry with frame_geometry of the current frames).
///        The regions are Lagrangian: a grain keeps its region. 1 x 1 x 1 is the cell.
template <class ExecSpace>
RegionSet regions_periodic_sub_cells(const dem::DemEngine<ExecSpace>& engine, const std::array<int, 3>& n);

/// \brief Current box of the six axis-aligned walls of `specimen`: lo[d] the plane of its
///        wall with normal +e_d, hi[d] that with normal -e_d (the walls found by
///        find_wall_box, which throws naming the specimen when they are not a box).
template <class ExecSpace>
RegionBox specimen_wall_box(const dem::DemEngine<ExecSpace>& engine, int specimen);

/// \brief Prefix (`template` or `extern template`) applied to the class and to each free
///        function above for one execution space: Homogenizer.cpp instantiates them for
///        every enabled backend, the `extern template` below makes every other
///        translation unit use those.
#define GRAINLAB_HOMOGENIZER_TEMPLATES(Prefix, Space)                                                     \
  Prefix class Homogenizer<Space>;                                                                        \
  Prefix std::vector<MicroState> homogenize<Space>(const dem::DemEngine<Space>&, const RegionSet&,             \
                                                   const HomogenizerOptions&);                            \
  Prefix std::vector<double> grain_volumes<Space>(const dem::DemEngine<Space>&);                               \
  Prefix RegionSet regions_whole_specimens<Space>(const dem::DemEngine<Space>&, const std::vector<double>&);   \
  Prefix RegionSet regions_from_boxes<Space>(const dem::DemEngine<Space>&, const std::vector<RegionBox>&);     \
  Prefix RegionSet regions_from_gauss_points<Space>(const dem::DemEngine<Space>&, const std::vector<Vec3d>&,   \
                                                    const std::vector<double>&);                          \
  Prefix std::pair<double, Vec3d> periodic_cell_geometry<Space>(const dem::DemEngine<Space>&, int);            \
  Prefix RegionFrame periodic_cell_frame<Space>(const dem::DemEngine<Space>&, int);                            \
  Prefix RegionSet regions_periodic_cells<Space>(const dem::DemEngine<Space>&);                                \
  Prefix std::vector<RegionFrame> periodic_sub_cell_frames<Space>(const dem::DemEngine<Space>&,                \
                                                                  const std::array<int, 3>&);             \
  Prefix RegionSet regions_periodic_sub_cells<Space>(const dem::DemEngine<Space>&, const std::array<int, 3>&); \
  Prefix RegionBox specimen_wall_box<Space>(const dem::DemEngine<Space>&, int);
#define GRAINLAB_HOMOGENIZER_EXTERN(Space) GRAINLAB_HOMOGENIZER_TEMPLATES(extern template, Space)
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_HOMOGENIZER_EXTERN)
#undef GRAINLAB_HOMOGENIZER_EXTERN

}  // namespace homog
}  // namespace grainlab
