/// \file VtkWriter.hpp
/// \brief ParaView output: VTK XML unstructured grids (.vtu, ASCII) of a mesh with
///        nodal and element fields, point clouds (material points), and .pvd collections
///        over load steps. Every file is written atomically.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "host/fem/Mesh.hpp"

namespace grainlab {
namespace fem {

/// \brief A named field with `components` values per entity (node, element or point).
struct VtkField {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

/// \brief Write the mesh with point (per node) and cell (per element) fields.
void write_vtu_mesh(const std::string& path, const Mesh& mesh, const std::vector<VtkField>& point_data,
                    const std::vector<VtkField>& cell_data);

/// \brief Write points (3 coordinates each) as vertex cells with per-point fields.
void write_vtu_points(const std::string& path, const std::vector<double>& xyz,
                      const std::vector<VtkField>& point_data);

/// \brief Write a ParaView collection: (time, file relative to the .pvd) per entry; entries
///        with the same time but different `part` are shown together.
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries,
               const std::vector<int>& parts = {});

}  // namespace fem
}  // namespace grainlab
