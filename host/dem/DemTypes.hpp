/// \file DemTypes.hpp
/// \brief Host-side description of a DEM run: materials, grains, walls, specimens,
///        engine settings, and the energy report.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "host/morphology/LevelSetGrain.hpp"
#include "kernels/GrainPairForces.hpp"

namespace grainlab {
namespace dem {

/// \brief A grain (or wall) material. Contact parameters of a pair of materials follow
///        the mixing rules of dem_pair_law() unless set explicitly in DemSetup::pair_laws.
struct DemMaterial {
  std::string name;
  double density = 2650.0;   ///< [kg/m^3] (unused for wall materials)
  double kn = 3.0e4;         ///< normal stiffness per surface node [N/m]
  double kt = 2.7e4;         ///< tangential stiffness per surface node [N/m]
  double mu = 0.4;           ///< Coulomb friction coefficient
  double restitution = 1.0;  ///< coefficient of restitution in (0, 1] of the normal dashpot
  bool friction = true;      ///< false: frictionless contacts for this material
};

/// \brief Explicit contact parameters of one material pair (overrides the mixing rules).
struct DemPairLaw {
  int material_a = 0, material_b = 0;
  double kn = 0, kt = 0, mu = 0, restitution = 1.0;
};

/// \brief Initial state of one grain.
struct DemGrain {
  Vec3d position{0, 0, 0};                        ///< centroid [m]
  std::array<double, 4> orientation{1, 0, 0, 0};  ///< unit quaternion (w, x, y, z), body -> world
  Vec3d velocity{0, 0, 0};                        ///< [m/s]
  Vec3d angular_velocity{0, 0, 0};                ///< world frame [rad/s]
  int morphology = 0;
  int material = 0;
  int specimen = 0;
  uint32_t flags = 0;  ///< GrainFlags (kGrainFixed: prescribed motion)
};

/// \brief An infinite plane through `point` with unit `normal` pointing into the
///        specimen, moving with `velocity`.
struct DemWall {
  int specimen = 0;
  Vec3d point{0, 0, 0};
  Vec3d normal{0, 0, 1};
  Vec3d velocity{0, 0, 0};
  int material = 0;  ///< frictionless wall: a material with friction = false
};

/// \brief A 3x3 matrix, row-major (m[3 * row + column]).
using Mat3d = std::array<double, 9>;

/// \brief Per-specimen loads and boundary type.
///
/// A periodic specimen (docs/dem.md, "Periodic cell") fills the cell
/// {cell_origin + h s : s in [0,1)^3}, h = `cell` (columns = the three cell vectors),
/// periodic in all three directions: it has no walls, and every cell width must stay
/// >= 2 (2 r_max + skin). The cell deforms with h_dot = L h, L = `velocity_gradient`
/// (changed between steps by DemEngine::set_cell_velocity_gradient). Grain velocities
/// are absolute (fluctuation + L (x - cell_origin)); the setup's velocities are taken
/// as given.
struct DemSpecimen {
  Vec3d gravity{0, 0, 0};     ///< [m/s^2]
  double global_damping = 0;  ///< background damping rate gamma [1/s] on velocity and angular momentum
  bool periodic = false;      ///< periodic cell instead of walls
  Mat3d cell{1, 0, 0, 0, 1, 0, 0, 0, 1};               ///< cell matrix h [m], columns = cell vectors
  Vec3d cell_origin{0, 0, 0};                          ///< [m]
  Mat3d velocity_gradient{0, 0, 0, 0, 0, 0, 0, 0, 0};  ///< L [1/s]
};

/// \brief Engine settings.
struct DemConfig {
  double dt = 0;                    ///< time step [s]; 0: dt_safety * sqrt(m_min / k_max)
  double dt_safety = 0.1;           ///< safety factor of the automatic time step
  double skin = 0;                  ///< Verlet skin [m]; 0: 0.1 x the smallest bounding radius
  bool symmetric_contacts = false;  ///< both grains supply nodes, forces halved (validation mode)
  /// \brief Level-set interpolation at the nodes: Cubic (C1 tricubic near the surface:
  ///        conservative and accurate normals; default), Trilinear (conservative, cheaper,
  ///        first-order normals) or TrilinearSmoothGradient (accurate normals, not
  ///        conservative). See kernels/GrainPairForces.hpp.
  ContactInterpolation interpolation = ContactInterpolation::Cubic;
  int history_slots = 8;  ///< minimum tangential-history slots of a frictional pair (grows on demand)
  bool profile = false;   ///< fence and time each phase of step() (DemEngine::phase_times)
  /// \brief Failure check (DemEngine::check_failure) every this many steps; 0: never.
  int check_interval = 1;
  /// \brief Runaway bound: a grain whose |v| dt or |omega| dt r exceeds this fraction of
  ///        its bounding radius r in one step stops the run.
  double max_step_fraction = 0.25;
  /// \brief Overlap bound: a node penetration deeper than this fraction of the smaller
  ///        bounding radius of the pair stops the run.
  double max_penetration_fraction = 0.5;
  /// \brief Periodic grains are wrapped into their cells at the steps whose count is a
  ///        multiple of this (>= 1); other list rebuilds do not wrap. A wrap rounds
  ///        positions, so wrapping at fixed steps (not at the rebuilds a batch shares)
  ///        keeps every specimen of a batch bit for bit on its path alone.
  int wrap_interval = 1000;
};

/// \brief Wall-clock seconds spent in each phase of DemEngine::step() (config.profile).
struct DemPhaseTimes {
  double integrate_first = 0;   ///< half kick, drift, rotation
  double rebuild = 0;           ///< broad phase and history carry-over
  double grain_pairs = 0;       ///< narrow phase + contact law, grain pairs
  double walls = 0;             ///< wall contacts
  double integrate_second = 0;  ///< gather + half kick
};

/// \brief Everything a DemEngine is built from. Grains must be listed specimen by
///        specimen (non-decreasing specimen id); walls likewise.
struct DemSetup {
  std::vector<DemMaterial> materials;
  std::vector<DemPairLaw> pair_laws;
  std::vector<DemGrain> grains;
  std::vector<DemWall> walls;
  std::vector<DemSpecimen> specimens{DemSpecimen{}};
  DemConfig config;
};

/// \brief Energies of one specimen [J] and the balance residual.
///
/// balance = kinetic + elastic + friction + contact_damping + global_damping
///           - work_body - work_boundary; residual = balance - initial balance.
struct DemEnergyReport {
  double kinetic_translational = 0, kinetic_rotational = 0;
  double elastic = 0;   ///< stored in contacts, Eq. 4.25 (1/2 k_n delta^2 + |f_t|^2 / (2 k_t) per node)
  double friction = 0;  ///< cumulative, Eq. 4.24
  double contact_damping = 0;    ///< cumulative
  double global_damping = 0;     ///< cumulative
  double work_body = 0;          ///< cumulative work of gravity
  double work_boundary = 0;      ///< cumulative work of walls, fixed grains and the periodic cell
  double residual = 0;           ///< balance - balance at t = 0
  double relative_residual = 0;  ///< |residual| / (sum of the magnitudes of all terms)
  /// \brief kinetic_translational + kinetic_rotational.
  double kinetic() const { return kinetic_translational + kinetic_rotational; }
  /// \brief The balance sum (constant in exact arithmetic).
  double balance() const {
    return kinetic() + elastic + friction + contact_damping + global_damping - work_body - work_boundary;
  }
};

}  // namespace dem
}  // namespace grainlab
