/// \file GrainOverlap.hpp
/// \brief Whether two placed level-set grains overlap, by the contact criterion of
///        LS-DEM: a surface node of one inside the other (phi < 0), tested both ways.
///        Random insertion (host/lab/Preparation.cpp, host/lab/PeriodicLab.cpp) uses it
///        where the bounding spheres overlap, so elongated grains can be placed closer
///        than their bounding spheres allow.
#pragma once

#include <array>

#include "host/common/Vec3d.hpp"
#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace morphology {

/// \brief Whether grain `a` at orientation `qa` and grain `b` at orientation `qb`
///        (unit quaternions w, x, y, z, body to world), their centres `b_minus_a` apart
///        (x_b - x_a, e.g. a minimum image), overlap: a node of either lies inside the
///        other's trilinear level set. False at once when the bounding spheres are apart.
bool level_sets_overlap(const LevelSetGrain& a, const std::array<double, 4>& qa, const LevelSetGrain& b,
                        const std::array<double, 4>& qb, const Vec3d& b_minus_a);

/// \brief Whether `g` fills its bounding sphere (volume >= 97% of it): a sphere, for which
///        the bounding-sphere test is the overlap test.
bool fills_bounding_sphere(const LevelSetGrain& g);

}  // namespace morphology
}  // namespace grainlab
