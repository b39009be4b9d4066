#include "host/fem/StructuredMesh.hpp"

#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace fem {
namespace {

/// Quads (or two triangles each) of a structured (ni+1) x (nj+1) node grid, node id(i,j).
template <class Id>
void add_grid_cells(Mesh& m, int ni, int nj, bool triangles, Id id) {
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      const int64_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (triangles) {
        m.add_element(ElementType::Tri3, {a, b, c});
        m.add_element(ElementType::Tri3, {a, c, d});
      } else {
        m.add_element(ElementType::Quad4, {a, b, c, d});
      }
    }
}

double signed_tet_volume(const Mesh& m, const std::vector<int64_t>& t) {
  double e[3][3];
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) e[k][c] = m.x(t[static_cast<size_t>(k) + 1], c) - m.x(t[0], c);
  return (e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
          e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
          e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0])) /
         6.0;
}

}  // namespace

Mesh rectangle_mesh(double lx, double ly, int nx, int ny, bool triangles, double x0, double y0) {
  require(lx > 0 && ly > 0, "rectangle mesh: side lengths must be positive, got ", lx, " x ", ly);
  require(nx >= 1 && ny >= 1, "rectangle mesh: cell counts must be >= 1, got ", nx, " x ", ny);
  Mesh m;
  m.dim = 2;
  auto id = [nx](int i, int j) { return static_cast<int64_t>(j) * (nx + 1) + i; };
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      m.coords.push_back(x0 + lx * i / nx);
      m.coords.push_back(y0 + ly * j / ny);
    }
  add_grid_cells(m, nx, ny, triangles, id);
  for (int i = 0; i < nx; ++i) {
    m.boundaries["ymin"].facets.push_back({id(i, 0), id(i + 1, 0)});
    m.boundaries["ymax"].facets.push_back({id(i + 1, ny), id(i, ny)});
  }
  for (int j = 0; j < ny; ++j) {
    m.boundaries["xmin"].facets.push_back({id(0, j + 1), id(0, j)});
    m.boundaries["xmax"].facets.push_back({id(nx, j), id(nx, j + 1)});
  }
  return m;
}

Mesh box_mesh(double lx, double ly, double lz, int nx, int ny, int nz, bool tetrahedra) {
  require(lx > 0 && ly > 0 && lz > 0, "box mesh: side lengths must be positive");
  require(nx >= 1 && ny >= 1 && nz >= 1, "box mesh: cell counts must be >= 1");
  Mesh m;
  m.dim = 3;
  auto id = [nx, ny](int i, int j, int k) { return (static_cast<int64_t>(k) * (ny + 1) + j) * (nx + 1) + i; };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        m.coords.push_back(lx * i / nx);
        m.coords.push_back(ly * j / ny);
        m.coords.push_back(lz * k / nz);
      }
  // Kuhn subdivision: the 6 monotone paths from corner (0,0,0) to (1,1,1) of each cell.
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (!tetrahedra) {
          m.add_element(ElementType::Hex8,
                        {id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
                         id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)});
          continue;
        }
        for (const auto& p : perms) {
          int c[3] = {0, 0, 0};
          std::vector<int64_t> t{id(i, j, k)};
          for (int s = 0; s < 3; ++s) {
            c[p[s]] = 1;
            t.push_back(id(i + c[0], j + c[1], k + c[2]));
          }
          if (signed_tet_volume(m, t) < 0) std::swap(t[1], t[2]);
          m.add_element(ElementType::Tet4, t);
        }
      }
  // Boundary faces as quads (hexes) or two triangles per quad (tets; diagonal from the
  // lowest-index corner, matching the Kuhn faces).
  auto add_face = [&](const std::string& name, int64_t a, int64_t b, int64_t c, int64_t d) {
    auto& f = m.boundaries[name].facets;
    if (!tetrahedra) {
      f.push_back({a, b, c, d});
    } else {
      f.push_back({a, b, c});
      f.push_back({a, c, d});
    }
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      add_face("xmin", id(0, j, k), id(0, j, k + 1), id(0, j + 1, k + 1), id(0, j + 1, k));
      add_face("xmax", id(nx, j, k), id(nx, j + 1, k), id(nx, j + 1, k + 1), id(nx, j, k + 1));
    }
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      add_face("ymin", id(i, 0, k), id(i + 1, 0, k), id(i + 1, 0, k + 1), id(i, 0, k + 1));
      add_face("ymax", id(i, ny, k), id(i, ny, k + 1), id(i + 1, ny, k + 1), id(i + 1, ny, k));
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      add_face("zmin", id(i, j, 0), id(i, j + 1, 0), id(i + 1, j + 1, 0), id(i + 1, j, 0));
      add_face("zmax", id(i, j, nz), id(i + 1, j, nz), id(i + 1, j + 1, nz), id(i, j + 1, nz));
    }
  return m;
}

Mesh plate_with_hole_mesh(const PlateWithHoleSpec& s) {
  const double L = s.half_width, a = s.radius;
  require(L > 0 && a > 0 && a < L, "plate with a hole: need 0 < radius < half_width, got radius ", a,
          ", half_width ", L);
  require(s.n_arc >= 1 && s.n_radial >= 1, "plate with a hole: n_arc and n_radial must be >= 1");
  require(s.grading > 0 && std::isfinite(s.grading), "plate with a hole: grading must be positive");
  const int na = 2 * s.n_arc, nr = s.n_radial;
  const double pi = std::acos(-1.0);
  // Radial parameter with geometric grading: element sizes grow by q per layer, q^(nr-1) = grading.
  std::vector<double> g(static_cast<size_t>(nr) + 1, 0.0);
  const double q = nr > 1 ? std::pow(s.grading, 1.0 / (nr - 1)) : 1.0;
  double acc = 0, h = 1;
  for (int j = 1; j <= nr; ++j, h *= q) g[static_cast<size_t>(j)] = (acc += h);
  for (double& v : g) v /= acc;

  Mesh m;
  m.dim = 2;
  auto id = [na](int i, int j) { return static_cast<int64_t>(j) * (na + 1) + i; };
  for (int j = 0; j <= nr; ++j)
    for (int i = 0; i <= na; ++i) {
      const double th = 0.5 * pi * i / na;
      const double ix = a * std::cos(th), iy = a * std::sin(th);
      // Outer point: along x = L for the first half, along y = L for the second.
      const double ox = i <= s.n_arc ? L : L * (na - i) / s.n_arc;
      const double oy = i <= s.n_arc ? L * i / s.n_arc : L;
      const double t = g[static_cast<size_t>(j)];
      double px = ix + t * (ox - ix), py = iy + t * (oy - iy);
      if (i == na) px = 0;  // exact symmetry planes
      if (i == 0) py = 0;
      m.coords.push_back(px);
      m.coords.push_back(py);
    }
  // Cell (i, j) runs counter-clockwise: (i,j) -> (i,j+1) -> (i+1,j+1) -> (i+1,j) is
  // counter-clockwise because increasing i turns counter-clockwise around the hole.
  for (int j = 0; j < nr; ++j)
    for (int i = 0; i < na; ++i) {
      const int64_t p0 = id(i, j), p1 = id(i, j + 1), p2 = id(i + 1, j + 1), p3 = id(i + 1, j);
      if (s.triangles) {
        m.add_element(ElementType::Tri3, {p0, p1, p2});
        m.add_element(ElementType::Tri3, {p0, p2, p3});
      } else {
        m.add_element(ElementType::Quad4, {p0, p1, p2, p3});
      }
    }
  for (int i = 0; i < na; ++i) {
    m.boundaries["hole"].facets.push_back({id(i + 1, 0), id(i, 0)});
    if (i < s.n_arc)
      m.boundaries["xmax"].facets.push_back({id(i, nr), id(i + 1, nr)});
    else
      m.boundaries["ymax"].facets.push_back({id(i, nr), id(i + 1, nr)});
  }
  for (int j = 0; j < nr; ++j) {
    m.boundaries["ymin"].facets.push_back({id(0, j), id(0, j + 1)});
    m.boundaries["xmin"].facets.push_back({id(na, j + 1), id(na, j)});
  }
  return m;
}

}  // namespace fem
}  // namespace grainlab
