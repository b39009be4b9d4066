/// \file MeshRender.hpp
/// \brief Software z-buffer rendering of triangle meshes to a PNG-ready image, so
///        that grain shapes can be looked at without a GUI (docs, demo output).
#pragma once

#include <array>
#include <vector>

#include "host/common/Vec3d.hpp"
#include "host/io/Png.hpp"

namespace grainlab {
namespace viz {

/// \brief A mesh already placed in the world frame, with its colour.
struct RenderMesh {
  std::vector<Vec3d> vertices;
  std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise seen from outside
  std::array<uint8_t, 3> color{200, 170, 120};
};

/// \brief Perspective camera looking from eye at target.
struct Camera {
  Vec3d eye{0, -5, 2};
  Vec3d target{0, 0, 0};
  Vec3d up{0, 0, 1};
  double fov_deg = 30;
};

/// \brief Rasterise the meshes with a z-buffer; Lambert shading from a key light
///        near the camera plus ambient; 2x2 supersampling for smooth edges.
io::RgbImage render_meshes(const std::vector<RenderMesh>& meshes, const Camera& camera, int width, int height);

/// \brief A camera that frames all given meshes, viewed from direction `view_dir` (world).
Camera frame_meshes(const std::vector<RenderMesh>& meshes, const Vec3d& view_dir);

}  // namespace viz
}  // namespace grainlab
