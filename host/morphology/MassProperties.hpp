/// \file MassProperties.hpp
/// \brief Volume, centroid, inertia tensor and surface area of the body phi < 0 of a
///        level-set grid, by smoothed-Heaviside integration with a curvature correction.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace morphology {

/// \brief Mass properties per unit density, in the grid's frame.
struct MassProperties {
  double volume = 0;                ///< [m^3]
  Vec3d centroid{0, 0, 0};          ///< [m]
  std::array<double, 9> inertia{};  ///< inertia tensor about the centroid, row-major [m^5]
  double surface_area = 0;          ///< area of the zero level set [m^2]
};

/// \brief Half-width of the smoothed Heaviside, in grid spacings (eps = 1.5 h).
constexpr double kHeavisideHalfWidthCells = 1.5;

/// \brief Integrate over the body phi < 0 of a grid (phi negative inside, a signed
///        distance near the zero set).
///
/// Each grid point weighs h^3 H_eps(d), with H_eps(d) = 1/2 (1 - d/eps - sin(pi d/eps)/pi)
/// for |d| < eps, eps = 1.5 h, and d a second-order local distance estimate
/// d = phi/|g| + phi^2 (n.Hn) / (2|g|^3) (g, H: central-difference gradient and Hessian of
/// phi, n = g/|g|). The O(eps^2) smoothing bias, M1 * integral over the surface of
/// div(f n) with M1 = (1/6 - 1/pi^2) eps^2, is subtracted using the level-set curvature
/// div n; the surface area uses the smoothed delta 1/(2 eps) (1 + cos(pi d/eps)).
/// See docs/morphology.md for the derivation and measured accuracy.
///
/// Throws grainlab::Error naming `name` when the body touches the grid boundary
/// (phi <= 0 on a boundary point) or the grid is empty or inconsistent.
MassProperties compute_mass_properties(const GridGeometry& grid, const std::vector<float>& phi,
                                       const std::string& name = "level set");

/// \brief Principal axes of a symmetric inertia tensor: `moments` ascending
///        (I_xx <= I_yy <= I_zz, x the long axis) and `rotation` (row-major) whose
///        columns are the axes, right-handed, each with its largest component positive
///        (for the first two; the third is their cross product).
struct PrincipalAxes {
  Vec3d moments{0, 0, 0};
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
};
PrincipalAxes principal_axes(const std::array<double, 9>& inertia);

}  // namespace morphology
}  // namespace grainlab
