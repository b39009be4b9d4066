/// \file SurfaceExport.hpp
/// \brief Write triangle surfaces (grain shapes) as Wavefront OBJ or legacy VTK
///        polydata with a per-triangle "grain_id" field, for ParaView/Blender.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "host/common/Vec3d.hpp"


namespace grainlab {
namespace io {

/// \brief One closed surface in world coordinates, tagged with an id.
struct SurfacePatch {
  std::vector<Vec3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  int id = 0;
};

/// \brief Write all patches to one file; format is "obj" or "vtk". Atomic (temp + rename).
void write_surfaces(const std::string& path, const std::string& format,
                    const std::vector<SurfacePatch>& patches);

}  // namespace io
}  // namespace grainlab
