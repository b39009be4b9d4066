/// \file WallBox.hpp
/// \brief The six walls of a cubical specimen (identified by their inward normals
///        +-x, +-y, +-z) and the boundary measures taken from them: current lengths,
///        areas, wall stresses, boundary strain, void ratio.
#pragma once

#include <array>
#include <vector>

#include "host/dem/DemTypes.hpp"
#include "host/morphology/VecMath.hpp"

namespace grainlab {
namespace dem {

/// \brief Wall indices of one specimen's box: lo[a] has inward normal +e_a (the wall at
///        the low end of axis a), hi[a] has -e_a.
struct WallBox {
  int specimen = 0;
  std::array<int, 3> lo{-1, -1, -1}, hi{-1, -1, -1};
};

/// \brief Find the six box walls of `specimen` in `setup.walls` (normals within 1e-9 of
///        +-e_x, +-e_y, +-e_z, one each). Throws grainlab::Error naming the specimen when
///        it has not exactly one wall of each normal or other walls.
WallBox find_wall_box(const DemSetup& setup, int specimen);

/// \brief Boundary measures of a box at one instant.
struct BoxState {
  Vec3d length{0, 0, 0};       ///< wall-to-wall distances along x, y, z [m]
  Vec3d area{0, 0, 0};         ///< wall areas: product of the other two lengths [m^2]
  Vec3d wall_stress{0, 0, 0};  ///< sigma_ii, tension positive [Pa]
  Vec3d wall_force{0, 0, 0};   ///< mean compressive normal force of the two walls [N] (>= 0 in compression)
  double volume = 0;           ///< [m^3]
};

/// \brief Measures from the current wall points and the forces the grains exert on
///        the walls (DemEngine::wall_position, DemEngine::wall_forces):
///        L_a = (p_hi - p_lo) . e_a, A_a = L_b L_c, sigma_aa = (F_lo . n_lo + F_hi . n_hi) / (2 A_a)
///        (the normal components; grains pushing a wall give F . n < 0, i.e. compression).
BoxState measure_box(const WallBox& box, const std::vector<DemWall>& walls,
                     const std::vector<Vec3d>& wall_points, const std::vector<Vec3d>& wall_forces);

/// \brief Boundary strain eps_a = (L_a - L_ref,a) / L_ref,a (extension positive).
Vec3d boundary_strain(const Vec3d& length, const Vec3d& reference);

/// \brief Mean pressure p = -tr(sigma)/3 of principal stresses (compression positive).
double mean_pressure(const Vec3d& principal_stress);

/// \brief Deviator q = sqrt(3/2 s:s) of principal stresses.
double deviator_stress(const Vec3d& principal_stress);

/// \brief Void ratio: box volume / total grain volume - 1.
double void_ratio(double box_volume, double grain_volume);

}  // namespace dem
}  // namespace grainlab
