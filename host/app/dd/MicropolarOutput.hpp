/// \file MicropolarOutput.hpp
/// \brief ParaView files of a micropolar data-driven solution per load step: the mesh with
///        nodal displacement and microrotation and element-averaged strain, curvature,
///        stress, couple stress (non-symmetric, as 3x3 tensors) and local distance; the
///        material points with the same tensors, the data-point id, the local distance and
///        the weight.
#pragma once

#include <string>
#include <vector>

#include "ddsolver/micropolar/MicropolarSolver.hpp"
#include "host/fem/Mesh.hpp"
#include "host/fem/MicropolarPoints.hpp"

namespace grainlab {
namespace dd {

/// \brief Write "<dir>/mesh_<step>.vtu" and "<dir>/points_<step>.vtu"; returns the two
///        file names (relative to dir).
std::vector<std::string> write_micropolar_step_fields(const std::string& dir, int step, const fem::Mesh& mesh,
                                                      const fem::MaterialPoints& mp,
                                                      const MicropolarSolver& solver);

}  // namespace dd
}  // namespace grainlab
