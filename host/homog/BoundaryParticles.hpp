/// \file BoundaryParticles.hpp
/// \brief Boundary particles of regions and their outward area vectors b = n A for the
///        boundary-particle kinematics of thesis Eqs. 6.35-6.36 (host, once per reference
///        state): every face of a region's cell (a box) is sampled on a grid, each sample
///        goes to the nearest grain of the region, and the raw area vectors are corrected
///        by the smallest area-weighted affine field that makes the discrete divergence
///        theorem exact: sum_p b^p = 0 and sum_p (X^p - c) (x) b^p = V I. Then a
///        displacement field u = H X gives (1/V) sum u (x) b = H exactly.
///        Conventions: docs/homogenization.md ("Kinematic strain and curvature").
#pragma once

#include <vector>

#include "host/homog/Regions.hpp"

namespace grainlab {
namespace homog {

/// \brief Per grain the outward boundary area vector b = n A [m^2] of its region (zero for
///        interior grains and grains of no region), from `positions` (the reference
///        centroids), `regions.cells` or `regions.frames` (one of them required; the
///        frames when both are set) and `regions.volume` (the V of the identity). A region
///        with a frame (a parallelepiped, e.g. a sheared periodic cell) is built in its
///        fractional coordinates s = h^-1 (X - origin) as the unit cube, whose area vectors
///        b' map back by b = V h^-T b' (the identities carry over exactly). Each face of a cell is split into
///        a grid of samples of spacing about half the mean grain spacing (V / N)^(1/3) of the region (at most
///        64 x 64 per face). Throws naming the region when its cells and frames are missing or its boundary
///        grains do not span three dimensions (fewer than 4 non-coplanar ones).
std::vector<Vec3d> boundary_area_vectors(const RegionSet& regions, const std::vector<Vec3d>& positions);

}  // namespace homog
}  // namespace grainlab
