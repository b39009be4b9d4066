/// \file SolutionOutput.hpp
/// \brief Output of data-driven solutions: ParaView files per load step (the mesh with
///        nodal displacement and element-averaged fields; the material points with
///        strain, stress, data assignment, local distance, dissipation), the
///        convergence history as CSV and PNG plots.
#pragma once

#include <string>
#include <vector>

#include "ddsolver/cauchy/FixedPointSolver.hpp"
#include "host/fem/Mesh.hpp"
#include "host/fem/VtkWriter.hpp"

namespace grainlab {
namespace dd {

/// \brief Weighted element averages of per-material-point values (`components` per point,
///        points of element element[e] with weights weight[e]) over `elements` elements.
fem::VtkField element_average_field(const std::string& name, int components,
                                    const std::vector<double>& values, const std::vector<int64_t>& element,
                                    const std::vector<double>& weight, int64_t elements);

/// \brief A 3-component nodal field for ParaView: values count per node taken from
///        dofs[node * stride + offset ...] and placed from component `first` on (zeros elsewhere).
fem::VtkField nodal_vector_field(const std::string& name, const Eigen::VectorXd& dofs, int64_t nodes,
                                 int stride, int offset, int count, int first = 0);

/// \brief Mesh and material-point file names of a load step: mesh_<step>.vtu, points_<step>.vtu.
std::vector<std::string> step_file_names(int step);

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
