/// \file GrainState.hpp
/// \brief Structure-of-arrays state of every grain of a batch of specimens.
#pragma once

#include <cstdint>
#include <string>

#include "kernels/KokkosCompat.hpp"

namespace grainlab {

/// \brief Bits of GrainState::flags.
enum GrainFlags : uint32_t {
  kGrainFixed = 1u,  ///< kinematics prescribed: moves with its velocity and angular velocity, forces ignored
  /// \brief Frozen with its specimen (DemEngine::set_specimen_frozen): not integrated, its
  ///        pairs not evaluated (no contacts, history dropped): a finished specimen of a
  ///        batch costs almost nothing until the batch ends.
  kGrainFrozen = 2u,
};

/// \brief Per-grain state on the device (SoA). Positions, velocities and accumulators
///        are double. Grains of one specimen are contiguous (specimen ids non-decreasing).
///
/// Quaternions are (w, x, y, z), x_world = position + R(q) x_body, with the body frame
/// the principal frame of the grain's morphology. `force`/`torque` hold the sum of
/// contact (grain and wall) forces of the last force evaluation, without body forces.
/// The energy accumulators are cumulative since the start of the run.
template <class MemorySpace>
struct GrainState {
  using memory_space = MemorySpace;
  using Vec3View = Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace>;
  using Vec4View = Kokkos::View<double* [4], Kokkos::LayoutRight, MemorySpace>;
  using ScalarView = Kokkos::View<double*, MemorySpace>;
  using IntView = Kokkos::View<int32_t*, MemorySpace>;
  using FlagView = Kokkos::View<uint32_t*, MemorySpace>;

  Vec3View position;           ///< centroid [m]
  Vec4View orientation;        ///< unit quaternion (w, x, y, z)
  Vec3View velocity;           ///< [m/s]
  Vec3View angular_velocity;   ///< world frame [rad/s]
  Vec3View force;              ///< contact + wall force [N]
  Vec3View torque;             ///< contact + wall torque about the centroid, world frame [N m]
  IntView morphology;          ///< index into the morphology library
  IntView material;            ///< index into the material table
  IntView specimen;            ///< which specimen of the batch
  FlagView flags;              ///< GrainFlags bits
  ScalarView mass;             ///< [kg] (density x volume, derived)
  Vec3View inertia;            ///< principal moments [kg m^2] (derived)
  Vec3View position_at_build;  ///< position when the candidate-pair list was last built [m]
  // Cumulative energy tallies of this grain [J].
  ScalarView work_body;                   ///< work of body forces (gravity)
  ScalarView work_boundary;               ///< work done on the grain by walls and fixed grains
  ScalarView dissipated_friction;         ///< share of frictional (Coulomb slip) dissipation
  ScalarView dissipated_contact_damping;  ///< share of viscous contact damping dissipation
  ScalarView dissipated_global_damping;   ///< background (global) damping dissipation

  GrainState() = default;
  /// \brief Allocate (zero-initialised) arrays for n grains.
  explicit GrainState(int n) { allocate(n); }

  /// \brief Allocate (zero-initialised) arrays for n grains.
  void allocate(int n) {
    position = Vec3View("grainlab::GrainState::position", n);
    orientation = Vec4View("grainlab::GrainState::orientation", n);
    velocity = Vec3View("grainlab::GrainState::velocity", n);
    angular_velocity = Vec3View("grainlab::GrainState::angular_velocity", n);
    force = Vec3View("grainlab::GrainState::force", n);
    torque = Vec3View("grainlab::GrainState::torque", n);
    morphology = IntView("grainlab::GrainState::morphology", n);
    material = IntView("grainlab::GrainState::material", n);
    specimen = IntView("grainlab::GrainState::specimen", n);
    flags = FlagView("grainlab::GrainState::flags", n);
    mass = ScalarView("grainlab::GrainState::mass", n);
    inertia = Vec3View("grainlab::GrainState::inertia", n);
    position_at_build = Vec3View("grainlab::GrainState::position_at_build", n);
    work_body = ScalarView("grainlab::GrainState::work_body", n);
    work_boundary = ScalarView("grainlab::GrainState::work_boundary", n);
    dissipated_friction = ScalarView("grainlab::GrainState::dissipated_friction", n);
    dissipated_contact_damping = ScalarView("grainlab::GrainState::dissipated_contact_damping", n);
    dissipated_global_damping = ScalarView("grainlab::GrainState::dissipated_global_damping", n);
  }

  /// \brief Number of grains.
  int size() const { return static_cast<int>(position.extent(0)); }

  /// \brief Device bytes per grain held by these arrays.
  static constexpr size_t bytes_per_grain() {
    return sizeof(double) * (3 * 7 + 4 + 6) + sizeof(int32_t) * 3 + sizeof(uint32_t);
  }
};

}  // namespace grainlab
