/// \file GrainBuilder.cpp
/// \brief Sampling, principal-frame resampling, nodes and descriptors; the analytic
///        generators.
#include "host/morphology/GrainBuilder.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "host/common/Error.hpp"
#include "host/morphology/Descriptors.hpp"
#include "host/morphology/MassProperties.hpp"
#include "host/morphology/ShapeSdf.hpp"
#include "host/morphology/SurfaceMesh.hpp"
#include "host/morphology/SurfaceNodes.hpp"
#include "host/morphology/VecMath.hpp"

namespace grainlab {
namespace morphology {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int64_t kMaxGridPoints = int64_t(1) << 28;  // 1 GiB of floats

/// Grid covering [lo, hi] (centred on it) with `margin` extra cells on every side.
GridGeometry box_grid(const Vec3d& lo, const Vec3d& hi, double h, int margin, const std::string& name) {
  GridGeometry g;
  g.spacing = h;
  for (int a = 0; a < 3; ++a) {
    const double span = hi[a] - lo[a];
    const double cells_d = std::ceil(span / h - 1e-9);
    require(cells_d < 1e6, name, ": grid would need ", cells_d, " cells along axis ", a,
            "; lower cells_per_diameter");
    const int cells = std::max(1, int(cells_d));
    const double extra = cells * h - span;
    g.origin[a] = lo[a] - 0.5 * extra - margin * h;
    g.dims[a] = cells + 1 + 2 * margin;
  }
  require(g.size() <= kMaxGridPoints, name, ": the level-set grid would have ", g.size(), " points (",
          g.dims[0], "x", g.dims[1], "x", g.dims[2], "), more than the limit ", kMaxGridPoints,
          "; lower cells_per_diameter");
  return g;
}

std::vector<float> sample(const GridGeometry& g, const SignedDistanceFn& f) {
  std::vector<float> phi(g.size());
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) phi[g.index(i, j, k)] = static_cast<float>(f(g.point(i, j, k)));
  return phi;
}

void require_inside_box(const GridGeometry& g, const std::vector<float>& phi, const std::string& name,
                        const char* what) {
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        if (!(i == 0 || j == 0 || k == 0 || i == g.dims[0] - 1 || j == g.dims[1] - 1 || k == g.dims[2] - 1))
          continue;
        const float v = phi[g.index(i, j, k)];
        require(std::isfinite(v), name, ": the signed-distance function is not finite at ", what, " point (",
                i, ",", j, ",", k, ")");
        require(v > 0, name, ": the shape extends beyond its ", what, " bounding box (phi = ", v,
                " <= 0 on the grid boundary); enlarge the bounding box");
      }
}

/// Bounding box in the frame x_b = R^T (x - c) of the grid points near or inside the
/// surface (phi < h), widened by h.
void body_box(const GridGeometry& g, const std::vector<float>& phi, const Vec3d& c,
              const std::array<double, 9>& r, Vec3d& lo, Vec3d& hi) {
  const double h = g.spacing;
  lo = {1e300, 1e300, 1e300};
  hi = {-1e300, -1e300, -1e300};
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        if (phi[g.index(i, j, k)] >= h) continue;
        const Vec3d xb = vec::mul_transpose(r, vec::sub(g.point(i, j, k), c));
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], xb[a]);
          hi[a] = std::max(hi[a], xb[a]);
        }
      }
  for (int a = 0; a < 3; ++a) lo[a] -= h, hi[a] += h;
}

std::array<double, 9> matmul(const std::array<double, 9>& a, const std::array<double, 9>& b) {
  std::array<double, 9> c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return c;
}

/// Whether a grid frame can serve as the principal frame: its inertia tensor equals
/// diag(sorted principal moments) to 0.1% of the largest moment. This tolerates any
/// rotation inside a (nearly) degenerate eigenspace and rejects unsorted axes.
bool is_principal(const std::array<double, 9>& inertia, const PrincipalAxes& pa) {
  const double tol = 1e-3 * std::fabs(pa.moments[2]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::fabs(inertia[3 * i + j] - (i == j ? pa.moments[i] : 0.0)) > tol) return false;
  return true;
}

}  // namespace

BuiltGrain build_grain_with_diameter(const SignedDistanceFn& sdf, const Vec3d& bbox_min,
                                     const Vec3d& bbox_max, const BuildOptions& opt, const std::string& kind,
                                     const std::string& parameters_json, const std::string& name,
                                     double equivalent_diameter) {
  require(bool(sdf), name, ": no signed-distance function given");
  require(std::isfinite(opt.cells_per_diameter) && opt.cells_per_diameter >= 4, name,
          ": cells_per_diameter must be at least 4, got ", opt.cells_per_diameter);
  require(opt.nodes >= 1, name, ": the surface node count must be positive, got ", opt.nodes);
  require(opt.margin_cells >= 2, name, ": margin_cells must be at least 2, got ", opt.margin_cells);
  for (int a = 0; a < 3; ++a)
    require(std::isfinite(bbox_min[a]) && std::isfinite(bbox_max[a]) && bbox_max[a] > bbox_min[a], name,
            ": empty or invalid bounding box along axis ", a, ": [", bbox_min[a], ", ", bbox_max[a], "]");

  double d_eq = equivalent_diameter;
  if (!(d_eq > 0)) {
    const double longest =
        std::max(bbox_max[0] - bbox_min[0], std::max(bbox_max[1] - bbox_min[1], bbox_max[2] - bbox_min[2]));
    const GridGeometry coarse = box_grid(bbox_min, bbox_max, longest / 24.0, 2, name);
    const std::vector<float> phi0 = sample(coarse, sdf);
    require_inside_box(coarse, phi0, name, "given");
    d_eq = std::cbrt(6.0 * compute_mass_properties(coarse, phi0, name).volume / kPi);
  }
  const double h = d_eq / opt.cells_per_diameter;

  // 1. Shape frame.
  const GridGeometry shape_grid = box_grid(bbox_min, bbox_max, h, opt.margin_cells, name);
  const std::vector<float> shape_phi = sample(shape_grid, sdf);
  require_inside_box(shape_grid, shape_phi, name, "given");
  const MassProperties shape_mp = compute_mass_properties(shape_grid, shape_phi, name);
  // 2. Principal frame. The shape-frame grid is kept when it is already principal
  //    (is_principal) and tight; otherwise the function is resampled in the frame of
  //    the measured axes, at most twice.
  PrincipalFrame frame;
  GridGeometry grid = shape_grid;
  std::vector<float> phi = shape_phi;
  MassProperties mp = shape_mp;
  for (int pass = 0; pass < 3; ++pass) {
    const PrincipalAxes residual = principal_axes(mp.inertia);
    bool keep = is_principal(mp.inertia, residual);
    if (keep && pass == 0) {
      Vec3d lo, hi;
      body_box(shape_grid, shape_phi, mp.centroid, frame.rotation, lo, hi);
      const GridGeometry tight = box_grid(lo, hi, h, opt.margin_cells, name);
      for (int a = 0; a < 3; ++a) keep = keep && shape_grid.dims[a] <= tight.dims[a] + 2;
    }
    if (keep || pass == 2) break;
    frame.centroid = vec::add(frame.centroid, vec::mul(frame.rotation, mp.centroid));
    frame.rotation = matmul(frame.rotation, residual.rotation);
    Vec3d lo, hi;
    body_box(shape_grid, shape_phi, frame.centroid, frame.rotation, lo, hi);
    grid = box_grid(lo, hi, h, opt.margin_cells, name);
    const PrincipalFrame f = frame;
    phi = sample(grid,
                 [&sdf, f](const Vec3d& x) { return sdf(vec::add(f.centroid, vec::mul(f.rotation, x))); });
    require_inside_box(grid, phi, name, "principal-frame");
    mp = compute_mass_properties(grid, phi, name);
  }
  // Put the centroid exactly at the body origin by shifting the grid.
  for (int a = 0; a < 3; ++a) grid.origin[a] -= mp.centroid[a];
  frame.centroid = vec::add(frame.centroid, vec::mul(frame.rotation, mp.centroid));

  BuiltGrain out;
  out.frame = frame;
  LevelSetGrain& g = out.grain;
  g.grid = grid;
  g.volume = mp.volume;
  g.principal_inertia = principal_axes(mp.inertia).moments;
  const TriangleMesh mesh = extract_surface(grid, phi);
  const SignedDistanceFn body_sdf = [&sdf, frame](const Vec3d& x) {
    return sdf(vec::add(frame.centroid, vec::mul(frame.rotation, x)));
  };
  g.nodes = place_surface_nodes(mesh, grid, phi, mp.surface_area, opt.nodes, opt.seed, &body_sdf, name);
  double rmax = 0;
  for (const auto& v : mesh.vertices) rmax = std::max(rmax, vec::norm(v));
  for (const auto& v : g.nodes) rmax = std::max(rmax, vec::norm(v));
  g.bounding_radius = rmax;
  g.descriptors = compute_descriptors(mp.volume, mp.surface_area, mesh);
  g.phi = std::move(phi);
  g.kind = kind;
  g.parameters = parameters_json;
  return out;
}

BuiltGrain build_grain(const SignedDistanceFn& sdf, const Vec3d& bbox_min, const Vec3d& bbox_max,
                       const BuildOptions& opt, const std::string& kind, const std::string& parameters_json,
                       const std::string& name) {
  return build_grain_with_diameter(sdf, bbox_min, bbox_max, opt, kind, parameters_json, name, 0.0);
}

LevelSetGrain make_sphere(double radius, const BuildOptions& opt) {
  const std::string name = cat("sphere (radius ", radius, " m)");
  require(radius > 0 && std::isfinite(radius), name, ": the radius must be positive");
  const nlohmann::json params{{"radius", radius}};
  return build_grain_with_diameter([radius](const Vec3d& x) { return sphere_sdf(x, radius); },
                                   {-radius, -radius, -radius}, {radius, radius, radius}, opt, "sphere",
                                   params.dump(), name, 2 * radius)
      .grain;
}

LevelSetGrain make_ellipsoid(double a, double b, double c, const BuildOptions& opt) {
  const std::string name = cat("ellipsoid (", a, ", ", b, ", ", c, " m)");
  require(a > 0 && b > 0 && c > 0 && std::isfinite(a * b * c), name, ": the semi-axes must be positive");
  const nlohmann::json params{{"a", a}, {"b", b}, {"c", c}};
  return build_grain_with_diameter([a, b, c](const Vec3d& x) { return ellipsoid_sdf(x, a, b, c); },
                                   {-a, -b, -c}, {a, b, c}, opt, "ellipsoid", params.dump(), name,
                                   2 * std::cbrt(a * b * c))
      .grain;
}

LevelSetGrain make_superellipsoid(double a, double b, double c, double e1, double e2,
                                  const BuildOptions& opt) {
  const std::string name = cat("superellipsoid (", a, ", ", b, ", ", c, " m; e1 ", e1, ", e2 ", e2, ")");
  require(a > 0 && b > 0 && c > 0 && std::isfinite(a * b * c), name, ": the semi-axes must be positive");
  require(e1 >= 0.1 && e1 <= 2.0 && e2 >= 0.1 && e2 <= 2.0, name, ": the exponents must lie in [0.1, 2]");
  // V = 2 a b c e1 e2 B(e1/2 + 1, e1) B(e2/2, e2/2) (Jaklic, Leonardis & Solina 2000).
  auto beta = [](double x, double y) {
    return std::exp(std::lgamma(x) + std::lgamma(y) - std::lgamma(x + y));
  };
  const double volume = 2 * a * b * c * e1 * e2 * beta(0.5 * e1 + 1, e1) * beta(0.5 * e2, 0.5 * e2);
  const nlohmann::json params{{"a", a}, {"b", b}, {"c", c}, {"e1", e1}, {"e2", e2}};
  return build_grain_with_diameter([=](const Vec3d& x) { return superellipsoid_sdf(x, a, b, c, e1, e2); },
                                   {-a, -b, -c}, {a, b, c}, opt, "superellipsoid", params.dump(), name,
                                   std::cbrt(6 * volume / kPi))
      .grain;
}

LevelSetGrain make_convex_polyhedron(const std::vector<Vec3d>& points, const BuildOptions& opt) {
  const std::string name = cat("convex polyhedron (", points.size(), " points)");
  const ConvexPolyhedronSdf poly(points, name.c_str());
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : points) pts.push_back({p[0], p[1], p[2]});
  const nlohmann::json params{{"points", pts}};
  Vec3d lo = poly.bbox_min(), hi = poly.bbox_max();
  return build_grain_with_diameter([&poly](const Vec3d& x) { return poly(x); }, lo, hi, opt, "polyhedron",
                                   params.dump(), name, std::cbrt(6 * poly.hull().volume / kPi))
      .grain;
}

}  // namespace morphology
}  // namespace grainlab
