/// \file SurfaceMesh.cpp
/// \brief Marching tetrahedra with vertex sharing through two rolling z-slabs of
///        edge-to-vertex tables.
#include "host/morphology/SurfaceMesh.hpp"

#include <algorithm>

#include "host/common/Error.hpp"
#include "host/morphology/VecMath.hpp"

namespace grainlab {
namespace morphology {
namespace {

// Cube corner c has offset (c&1, (c>>1)&1, (c>>2)&1). The six Freudenthal tetrahedra
// walk 0 -> e_a -> e_a + e_b -> 7 for each permutation (a, b, c) of the axes; every edge
// joins corners whose bit masks are nested, so it is "lower corner + direction mask".
constexpr int kTets[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                             {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};

class MarchingTets {
 public:
  MarchingTets(const GridGeometry& g, const std::vector<float>& phi) : g_(g), phi_(phi) {
    const size_t slab = size_t(g.dims[0]) * g.dims[1] * 7;
    lower_.assign(slab, -1);
    upper_.assign(slab, -1);
  }

  TriangleMesh run() {
    const int nx = g_.dims[0], ny = g_.dims[1], nz = g_.dims[2];
    for (int k = 0; k + 1 < nz; ++k) {
      for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i) cell(i, j, k);
      lower_.swap(upper_);
      std::fill(upper_.begin(), upper_.end(), -1);
    }
    return std::move(mesh_);
  }

 private:
  void cell(int i, int j, int k) {
    double v[8];
    int inside = 0;
    for (int c = 0; c < 8; ++c) {
      v[c] = phi_[g_.index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))];
      inside += v[c] < 0;
    }
    if (inside == 0 || inside == 8) return;
    ci_ = i, cj_ = j, ck_ = k;
    for (const auto& t : kTets) tet(t, v);
  }

  Vec3d corner_point(int c) const {
    return g_.point(ci_ + (c & 1), cj_ + ((c >> 1) & 1), ck_ + ((c >> 2) & 1));
  }

  int edge_vertex(int a, int b, const double* v) {
    if (a > b) std::swap(a, b);  // masks are nested: a is the lower corner
    const int dir = b & ~a;
    const int li = ci_ + (a & 1), lj = cj_ + ((a >> 1) & 1), lk = ck_ + ((a >> 2) & 1);
    std::vector<int>& slab = lk == ck_ ? lower_ : upper_;
    int& slot = slab[(size_t(li) + size_t(g_.dims[0]) * lj) * 7 + (dir - 1)];
    if (slot < 0) {
      const double t = v[a] / (v[a] - v[b]);
      const Vec3d pa = corner_point(a), pb = corner_point(b);
      slot = int(mesh_.vertices.size());
      mesh_.vertices.push_back(vec::axpy(pa, t, vec::sub(pb, pa)));
    }
    return slot;
  }

  /// Sign of det(b - a, c - a, d - a) for cube corners given by their bit masks
  /// (exact integer arithmetic, so orientation never depends on round-off).
  static int corner_orientation(int a, int b, int c, int d) {
    auto off = [](int m, int axis) { return (m >> axis) & 1; };
    int u[3], v[3], w[3];
    for (int k = 0; k < 3; ++k) {
      u[k] = off(b, k) - off(a, k);
      v[k] = off(c, k) - off(a, k);
      w[k] = off(d, k) - off(a, k);
    }
    const int det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                    u[2] * (v[0] * w[1] - v[1] * w[0]);
    return det > 0 ? 1 : -1;
  }

  /// Triangles oriented so that their normals point from phi < 0 to phi >= 0. With one
  /// corner p on its own side and q0, q1, q2 on the other, the triangle on edges
  /// (p, q_i) has the orientation of det(q0 - p, q1 - p, q2 - p) seen from p; with two
  /// and two, the quad (i0o0, i0o1, i1o1, i1o0) is outward iff det(i1 - i0, o0 - i0,
  /// o1 - i0) > 0. Both follow from the exact corner positions.
  void tet(const int (&t)[4], const double* v) {
    int in[4], out[4], ni = 0, no = 0;
    for (int m = 0; m < 4; ++m) {
      if (v[t[m]] < 0)
        in[ni++] = t[m];
      else
        out[no++] = t[m];
    }
    if (ni == 0 || no == 0) return;
    if (ni == 1 || ni == 3) {
      const int p = ni == 1 ? in[0] : out[0];
      const int* q = ni == 1 ? out : in;
      int a = edge_vertex(p, q[0], v), b = edge_vertex(p, q[1], v), c = edge_vertex(p, q[2], v);
      // Normal away from p when the lone corner is inside, towards it when outside.
      const int sign = corner_orientation(p, q[0], q[1], q[2]) * (ni == 1 ? 1 : -1);
      if (sign < 0) std::swap(b, c);
      mesh_.triangles.push_back({a, b, c});
    } else {
      const int a = edge_vertex(in[0], out[0], v), b = edge_vertex(in[0], out[1], v),
                c = edge_vertex(in[1], out[1], v), d = edge_vertex(in[1], out[0], v);
      if (corner_orientation(in[0], in[1], out[0], out[1]) > 0) {
        mesh_.triangles.push_back({a, b, c});
        mesh_.triangles.push_back({a, c, d});
      } else {
        mesh_.triangles.push_back({a, c, b});
        mesh_.triangles.push_back({a, d, c});
      }
    }
  }

  const GridGeometry& g_;
  const std::vector<float>& phi_;
  std::vector<int> lower_, upper_;
  int ci_ = 0, cj_ = 0, ck_ = 0;
  TriangleMesh mesh_;
};

}  // namespace

TriangleMesh extract_surface(const GridGeometry& grid, const std::vector<float>& phi) {
  require(int64_t(phi.size()) == grid.size() && grid.size() > 0, "extract_surface: ", phi.size(),
          " level-set values for a grid of ", grid.size(), " points");
  return MarchingTets(grid, phi).run();
}

TriangleMesh extract_surface(const LevelSetGrain& grain) { return extract_surface(grain.grid, grain.phi); }

double mesh_volume(const TriangleMesh& mesh) {
  if (mesh.vertices.empty()) return 0.0;
  const Vec3d ref = mesh.vertices[0];
  double v = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3d a = vec::sub(mesh.vertices[t[0]], ref), b = vec::sub(mesh.vertices[t[1]], ref),
                c = vec::sub(mesh.vertices[t[2]], ref);
    v += vec::dot(a, vec::cross(b, c));
  }
  return v / 6.0;
}

}  // namespace morphology
}  // namespace grainlab
