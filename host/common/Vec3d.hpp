/// \file Vec3d.hpp
/// \brief The host-side 3-vector of double used across the host modules.
#pragma once

#include <array>

namespace grainlab {

/// \brief A host 3-vector (x, y, z) in double precision [m, N, ... as the field says].
using Vec3d = std::array<double, 3>;

}  // namespace grainlab
