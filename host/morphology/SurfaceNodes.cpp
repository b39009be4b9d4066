/// \file SurfaceNodes.cpp
/// \brief Surface-node placement: stratified candidates, farthest-point sampling,
///        Newton projection.
#include "host/morphology/SurfaceNodes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "host/common/Error.hpp"
#include "host/morphology/GridInterp.hpp"
#include "host/morphology/Random.hpp"
#include "host/morphology/VecMath.hpp"

namespace grainlab {
namespace morphology {

int max_surface_nodes(double area, double spacing) {
  const double n = 4.0 * area / (spacing * spacing);
  return n >= 2e9 ? 2000000000 : int(n);
}

double project_onto_grid_surface(const GridGeometry& grid, const std::vector<float>& phi, Vec3d& x) {
  const LevelSetHeader header = make_level_set_header(grid, 0);
  const double h = grid.spacing;
  double best = std::numeric_limits<double>::infinity();
  Vec3d best_x = x;
  for (int it = 0; it < 20; ++it) {
    LevelSetSample s;
    if (!LevelSetInterp::probe(phi.data(), header, x[0], x[1], x[2], std::numeric_limits<double>::infinity(),
                               s))
      break;
    if (std::fabs(s.value) < best) best = std::fabs(s.value), best_x = x;
    if (std::fabs(s.value) < 1e-7 * h) break;
    const double g2 = s.grad[0] * s.grad[0] + s.grad[1] * s.grad[1] + s.grad[2] * s.grad[2];
    if (!(g2 > 0)) break;
    double step = s.value / g2;
    const double len = std::fabs(step) * std::sqrt(g2);
    if (len > 0.5 * h) step *= 0.5 * h / len;  // trust region: half a cell
    x = {x[0] - step * s.grad[0], x[1] - step * s.grad[1], x[2] - step * s.grad[2]};
  }
  x = best_x;
  return best;
}

namespace {

/// Newton projection onto the zero set of an analytic function with central-difference
/// gradients; returns |f| at the result.
double project_onto_function(const std::function<double(const Vec3d&)>& f, double h, Vec3d& x) {
  const double dx = 1e-4 * h;
  double best = std::numeric_limits<double>::infinity();
  Vec3d best_x = x;
  for (int it = 0; it < 30; ++it) {
    const double v = f(x);
    if (std::fabs(v) < best) best = std::fabs(v), best_x = x;
    if (std::fabs(v) < 1e-9 * h) break;
    Vec3d g;
    for (int a = 0; a < 3; ++a) {
      Vec3d xp = x, xm = x;
      xp[a] += dx;
      xm[a] -= dx;
      g[a] = (f(xp) - f(xm)) / (2 * dx);
    }
    const double g2 = vec::norm2(g);
    if (!(g2 > 0)) break;
    double step = v / g2;
    const double len = std::fabs(step) * std::sqrt(g2);
    if (len > 0.5 * h) step *= 0.5 * h / len;
    x = vec::axpy(x, -step, g);
  }
  x = best_x;
  return best;
}

}  // namespace

std::vector<Vec3d> place_surface_nodes(const TriangleMesh& mesh, const GridGeometry& grid,
                                       const std::vector<float>& phi, double surface_area, int count,
                                       uint64_t seed, const std::function<double(const Vec3d&)>* surface_fn,
                                       const std::string& name) {
  const double h = grid.spacing;
  require(count >= 1, name, ": the surface node count must be positive, got ", count);
  const int most = max_surface_nodes(surface_area, h);
  require(count <= most, name, ": ", count, " surface nodes requested but the grid resolves at most ", most,
          " (surface area ", surface_area / (h * h), " h^2 at h = ", h,
          " m; the nodes would be closer than h/2); raise cells_per_diameter or request fewer nodes");
  require(!mesh.triangles.empty(), name, ": the level set has no zero crossing to place nodes on");

  // Stratified, area-weighted candidates.
  std::vector<double> cumulative(mesh.triangles.size());
  double total = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3d& a = mesh.vertices[tri[0]];
    total +=
        0.5 * vec::norm(vec::cross(vec::sub(mesh.vertices[tri[1]], a), vec::sub(mesh.vertices[tri[2]], a)));
    cumulative[t] = total;
  }
  require(total > 0, name, ": the zero-set mesh has no area");
  const int m = std::max(10 * count, 2000);
  std::vector<Vec3d> cand(m);
  Rng rng(seed);
  size_t t = 0;
  for (int s = 0; s < m; ++s) {
    const double target = (s + rng.uniform()) * total / m;
    while (t + 1 < cumulative.size() && cumulative[t] < target) ++t;
    const auto& tri = mesh.triangles[t];
    const double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
    const Vec3d& a = mesh.vertices[tri[0]];
    const Vec3d& b = mesh.vertices[tri[1]];
    const Vec3d& c = mesh.vertices[tri[2]];
    for (int k = 0; k < 3; ++k) cand[s][k] = (1 - r1) * a[k] + r1 * (1 - r2) * b[k] + r1 * r2 * c[k];
  }

  // Farthest-point sampling.
  Vec3d centre{0, 0, 0};
  for (const auto& v : mesh.vertices) centre = vec::add(centre, v);
  centre = vec::scale(centre, 1.0 / mesh.vertices.size());
  int next = 0;
  double far = -1;
  for (int s = 0; s < m; ++s) {
    const double d2 = vec::norm2(vec::sub(cand[s], centre));
    if (d2 > far) far = d2, next = s;
  }
  std::vector<double> mind2(m, std::numeric_limits<double>::infinity());
  std::vector<Vec3d> nodes;
  nodes.reserve(count);
  for (int n = 0; n < count; ++n) {
    const Vec3d p = cand[next];
    nodes.push_back(p);
    double best = -1;
    int arg = 0;
    for (int s = 0; s < m; ++s) {
      const double dx = cand[s][0] - p[0], dy = cand[s][1] - p[1], dz = cand[s][2] - p[2];
      const double d2 = std::min(mind2[s], dx * dx + dy * dy + dz * dz);
      mind2[s] = d2;
      if (d2 > best) best = d2, arg = s;
    }
    next = arg;
  }

  // Projection onto the zero set.
  for (auto& x : nodes) {
    if (surface_fn) {
      const double residual = project_onto_function(*surface_fn, h, x);
      if (residual > 1e-3 * h) project_onto_grid_surface(grid, phi, x);
    } else {
      project_onto_grid_surface(grid, phi, x);
    }
  }
  return nodes;
}

}  // namespace morphology
}  // namespace grainlab
