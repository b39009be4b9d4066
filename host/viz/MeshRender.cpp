#include "host/viz/MeshRender.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "host/common/Error.hpp"

namespace grainlab {
namespace viz {
namespace {

Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3d normalized(const Vec3d& a) {
  const double n = std::sqrt(dot(a, a));
  return n > 0 ? Vec3d{a[0] / n, a[1] / n, a[2] / n} : Vec3d{0, 0, 0};
}

}  // namespace

Camera frame_meshes(const std::vector<RenderMesh>& meshes, const Vec3d& view_dir) {
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& m : meshes)
    for (const auto& v : m.vertices)
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], v[d]);
        hi[d] = std::max(hi[d], v[d]);
      }
  require(lo[0] <= hi[0], "frame_meshes: nothing to render");
  Camera c;
  c.target = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  double radius = 0;  // bounding sphere about the box centre
  for (const auto& m : meshes)
    for (const auto& v : m.vertices)
      radius = std::max(radius, std::sqrt(dot(sub(v, c.target), sub(v, c.target))));
  const double dist = radius / std::tan(0.5 * c.fov_deg * M_PI / 180.0) * 1.05;
  const Vec3d d = normalized(view_dir);
  c.eye = {c.target[0] - dist * d[0], c.target[1] - dist * d[1], c.target[2] - dist * d[2]};
  c.up = std::fabs(d[2]) > 0.95 ? Vec3d{0, 1, 0} : Vec3d{0, 0, 1};
  return c;
}

io::RgbImage render_meshes(const std::vector<RenderMesh>& meshes, const Camera& cam, int width, int height) {
  const int ss = 2;  // supersampling factor
  const int W = width * ss, H = height * ss;
  std::vector<float> depth(static_cast<size_t>(W) * H, std::numeric_limits<float>::infinity());
  std::vector<float> color(3 * static_cast<size_t>(W) * H);
  for (size_t i = 0; i < static_cast<size_t>(W) * H; ++i) {  // vertical background gradient
    const float t = static_cast<float>(i / W) / H;
    color[3 * i] = 245 - 25 * t;
    color[3 * i + 1] = 245 - 20 * t;
    color[3 * i + 2] = 250 - 10 * t;
  }
  const Vec3d fwd = normalized(sub(cam.target, cam.eye));
  const Vec3d right = normalized(cross(fwd, cam.up));
  const Vec3d up = cross(right, fwd);
  const double f = 0.5 * H / std::tan(0.5 * cam.fov_deg * M_PI / 180.0);
  const Vec3d light =
      normalized({-0.4 * right[0] + 0.6 * up[0] - fwd[0], -0.4 * right[1] + 0.6 * up[1] - fwd[1],
                  -0.4 * right[2] + 0.6 * up[2] - fwd[2]});
  for (const auto& m : meshes) {
    std::vector<std::array<double, 3>> p(m.vertices.size());  // screen x, y, depth
    for (size_t i = 0; i < m.vertices.size(); ++i) {
      const Vec3d r = sub(m.vertices[i], cam.eye);
      const double z = dot(r, fwd);
      p[i] = {0.5 * W + f * dot(r, right) / z, 0.5 * H - f * dot(r, up) / z, z};
    }
    for (const auto& t : m.triangles) {
      const Vec3d& a = m.vertices[t[0]];
      const Vec3d n = normalized(cross(sub(m.vertices[t[1]], a), sub(m.vertices[t[2]], a)));
      const double lambert = std::max(0.0, dot(n, light));
      const double facing = std::fabs(dot(n, fwd));
      const double shade = 0.25 + 0.65 * lambert + 0.15 * facing;
      const auto& A = p[t[0]];
      const auto& B = p[t[1]];
      const auto& C = p[t[2]];
      if (A[2] <= 0 || B[2] <= 0 || C[2] <= 0) continue;
      const double area = (B[0] - A[0]) * (C[1] - A[1]) - (B[1] - A[1]) * (C[0] - A[0]);
      if (std::fabs(area) < 1e-12) continue;
      const int x0 = std::max(0, static_cast<int>(std::floor(std::min({A[0], B[0], C[0]}))));
      const int x1 = std::min(W - 1, static_cast<int>(std::ceil(std::max({A[0], B[0], C[0]}))));
      const int y0 = std::max(0, static_cast<int>(std::floor(std::min({A[1], B[1], C[1]}))));
      const int y1 = std::min(H - 1, static_cast<int>(std::ceil(std::max({A[1], B[1], C[1]}))));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const double px = x + 0.5, py = y + 0.5;
          const double w0 = ((B[0] - px) * (C[1] - py) - (B[1] - py) * (C[0] - px)) / area;
          const double w1 = ((C[0] - px) * (A[1] - py) - (C[1] - py) * (A[0] - px)) / area;
          const double w2 = 1.0 - w0 - w1;
          if (w0 < 0 || w1 < 0 || w2 < 0) continue;
          const float z = static_cast<float>(w0 * A[2] + w1 * B[2] + w2 * C[2]);
          const size_t idx = static_cast<size_t>(y) * W + x;
          if (z >= depth[idx]) continue;
          depth[idx] = z;
          for (int c = 0; c < 3; ++c)
            color[3 * idx + c] = static_cast<float>(std::min(255.0, m.color[c] * shade));
        }
    }
  }
  io::RgbImage img(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) {
        float s = 0;
        for (int dy = 0; dy < ss; ++dy)
          for (int dx = 0; dx < ss; ++dx)
            s += color[3 * ((static_cast<size_t>(y) * ss + dy) * W + x * ss + dx) + c];
        img.rgb[3 * (static_cast<size_t>(y) * width + x) + c] = static_cast<uint8_t>(s / (ss * ss) + 0.5f);
      }
  return img;
}

}  // namespace viz
}  // namespace grainlab
