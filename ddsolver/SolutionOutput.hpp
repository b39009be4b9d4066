/// \file SolutionOutput.hpp
/// \brief Output of data-driven solutions: ParaView files per load step (the mesh with
///        nodal displacement and element-averaged fields; the material points with
///        strain, stress, data assignment, local distance, dissipation), the
///        convergence history as CSV and PNG plots.
#pragma once

#include <string>
#include <vector>

#include "ddsolver/FixedPointSolver.hpp"
#include "host/fem/Mesh.hpp"

namespace grainlab {
namespace dd {

/// \brief Write "<dir>/mesh_<step>.vtu" and "<dir>/points_<step>.vtu"; returns the two
///        file names (relative to dir).
std::vector<std::string> write_step_fields(const std::string& dir, int step, const fem::Mesh& mesh,
                                           const fem::MaterialPoints& mp, const FixedPointSolver& solver);

/// \brief CSV: step, iteration, changed, global_distance, relative_distance, solve_ms, search_ms.
std::string convergence_csv(const std::vector<IterationRecord>& records);

/// \brief Relative global distance against the iteration (log scale), one line per load
///        step (at most 10 steps drawn: the first, the last and evenly spaced ones).
void write_convergence_plot(const std::string& path, const std::vector<IterationRecord>& records);

}  // namespace dd
}  // namespace grainlab
