/// \file DemHostCopies.hpp
/// \brief Host copies of a DemEngine's grains and contacts (DemEngine::grains_to_host,
///        DemEngine::contacts_to_host), for tests, output and host-side measures.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "host/dem/DemTypes.hpp"

namespace grainlab {
namespace dem {

/// \brief Host copy of the grain state (for tests, output and checkpoints).
struct DemHostGrains {
  std::vector<Vec3d> position, velocity, angular_velocity, force, torque;
  std::vector<std::array<double, 4>> orientation;
  std::vector<int> morphology, material, specimen;
  std::vector<uint32_t> flags;
};

/// \brief Host copy of the candidate grain pairs that are in contact.
struct DemHostContacts {
  std::vector<int> first, second, node_count;
  std::vector<Vec3d> force;   ///< on first [N]
  std::vector<Vec3d> point;   ///< mean contact point [m]
  std::vector<Vec3d> normal;  ///< unit, acting on first
  std::vector<double> elastic_energy;
  /// \brief World-frame periodic shift h n of the second grain [m] (zero in wall-bounded
  ///        specimens): the branch vector is x_second + shift - x_first.
  std::vector<Vec3d> shift;
};

}  // namespace dem
}  // namespace grainlab
