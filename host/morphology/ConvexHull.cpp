/// \file ConvexHull.cpp
/// \brief Quickhull (Barber, Dobkin & Huhdanpaa 1996) with face adjacency and
///        per-face outside sets.
#include "host/morphology/ConvexHull.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "host/common/Error.hpp"
#include "host/morphology/VecMath.hpp"

namespace grainlab {
namespace morphology {
namespace {

struct Face {
  int v[3];
  int adj[3];  ///< adj[k] shares the edge v[k] -> v[(k+1)%3]
  Vec3d n;     ///< unit outward normal
  double d;    ///< plane offset: n.x = d on the face
  std::vector<int> outside;
  int farthest = -1;
  double farthest_distance = 0.0;
  int visit = -1;
  bool alive = true;
};

class Quickhull {
 public:
  Quickhull(const std::vector<Vec3d>& points, double eps, const char* what)
      : p_(points), eps_(eps), what_(what), start_of_(points.size(), -1), start_stamp_(points.size(), -1) {}

  ConvexHull run() {
    faces_.reserve(8 * p_.size() + 16);
    build_simplex();
    std::vector<int> work;
    for (int f = 0; f < int(faces_.size()); ++f)
      if (!faces_[f].outside.empty()) work.push_back(f);
    int iteration = 0;
    while (!work.empty()) {
      const int f = work.back();
      work.pop_back();
      if (!faces_[f].alive || faces_[f].outside.empty()) continue;
      add_point(f, iteration++, work);
    }
    return collect();
  }

 private:
  double distance(const Face& f, int i) const { return vec::dot(f.n, p_[i]) - f.d; }

  int make_face(int a, int b, int c) {
    Face f;
    f.v[0] = a;
    f.v[1] = b;
    f.v[2] = c;
    f.adj[0] = f.adj[1] = f.adj[2] = -1;
    const Vec3d nn = vec::cross(vec::sub(p_[b], p_[a]), vec::sub(p_[c], p_[a]));
    const double len = vec::norm(nn);
    f.n = len > 0 ? vec::scale(nn, 1.0 / len) : Vec3d{0, 0, 0};
    f.d = vec::dot(f.n, vec::scale(vec::add(vec::add(p_[a], p_[b]), p_[c]), 1.0 / 3.0));
    faces_.push_back(std::move(f));
    return int(faces_.size()) - 1;
  }

  void assign(int point, int face) {
    Face& f = faces_[face];
    const double dist = distance(f, point);
    f.outside.push_back(point);
    if (dist > f.farthest_distance) {
      f.farthest_distance = dist;
      f.farthest = point;
    }
  }

  void build_simplex() {
    const int n = int(p_.size());
    require(n >= 4, what_, ": needs at least 4 points, got ", n);
    // Two most distant among the axis-extreme points.
    int ext[6] = {0, 0, 0, 0, 0, 0};
    for (int i = 1; i < n; ++i)
      for (int a = 0; a < 3; ++a) {
        if (p_[i][a] < p_[ext[2 * a]][a]) ext[2 * a] = i;
        if (p_[i][a] > p_[ext[2 * a + 1]][a]) ext[2 * a + 1] = i;
      }
    int i0 = ext[0], i1 = ext[1];
    double best = -1;
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b) {
        const double dd = vec::norm2(vec::sub(p_[ext[a]], p_[ext[b]]));
        if (dd > best) best = dd, i0 = ext[a], i1 = ext[b];
      }
    require(std::sqrt(best) > eps_, what_, ": all points coincide");
    // Farthest from the line i0-i1.
    const Vec3d dir = vec::scale(vec::sub(p_[i1], p_[i0]), 1.0 / std::sqrt(best));
    int i2 = -1;
    best = -1;
    for (int i = 0; i < n; ++i) {
      const Vec3d r = vec::sub(p_[i], p_[i0]);
      const double dd = vec::norm2(vec::sub(r, vec::scale(dir, vec::dot(r, dir))));
      if (dd > best) best = dd, i2 = i;
    }
    require(std::sqrt(best) > eps_, what_, ": points are collinear");
    // Farthest from the plane i0-i1-i2.
    Vec3d nrm = vec::cross(vec::sub(p_[i1], p_[i0]), vec::sub(p_[i2], p_[i0]));
    nrm = vec::scale(nrm, 1.0 / vec::norm(nrm));
    int i3 = -1;
    best = -1;
    for (int i = 0; i < n; ++i) {
      const double dd = std::fabs(vec::dot(nrm, vec::sub(p_[i], p_[i0])));
      if (dd > best) best = dd, i3 = i;
    }
    require(best > eps_, what_, ": points are coplanar");

    interior_ = vec::scale(vec::add(vec::add(p_[i0], p_[i1]), vec::add(p_[i2], p_[i3])), 0.25);
    const int tet[4][3] = {{i0, i1, i2}, {i0, i3, i1}, {i0, i2, i3}, {i1, i3, i2}};
    for (const auto& t : tet) {
      const int f = make_face(t[0], t[1], t[2]);
      if (vec::dot(faces_[f].n, interior_) - faces_[f].d > 0) {  // flip to point outward
        faces_.pop_back();
        make_face(t[0], t[2], t[1]);
      }
    }
    // Adjacency of the four faces by matching reversed edges.
    for (int f = 0; f < 4; ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = faces_[f].v[k], b = faces_[f].v[(k + 1) % 3];
        for (int g = 0; g < 4; ++g)
          for (int m = 0; m < 3; ++m)
            if (faces_[g].v[m] == b && faces_[g].v[(m + 1) % 3] == a) faces_[f].adj[k] = g;
      }
    for (int i = 0; i < n; ++i) {
      if (i == i0 || i == i1 || i == i2 || i == i3) continue;
      for (int f = 0; f < 4; ++f)
        if (distance(faces_[f], i) > eps_) {
          assign(i, f);
          break;
        }
    }
  }

  struct HorizonEdge {
    int a, b, neighbour;
  };

  void add_point(int start, int stamp, std::vector<int>& work) {
    const int eye = faces_[start].farthest;
    // Visible faces (depth-first over adjacency) and the horizon.
    visible_.clear();
    horizon_.clear();
    stack_.clear();
    stack_.push_back(start);
    faces_[start].visit = stamp;
    while (!stack_.empty()) {
      const int f = stack_.back();
      stack_.pop_back();
      visible_.push_back(f);
      for (int k = 0; k < 3; ++k) {
        const int g = faces_[f].adj[k];
        if (faces_[g].visit == stamp) continue;
        if (distance(faces_[g], eye) > eps_) {
          faces_[g].visit = stamp;
          stack_.push_back(g);
        }
      }
    }
    for (int f : visible_)
      for (int k = 0; k < 3; ++k) {
        const int g = faces_[f].adj[k];
        if (faces_[g].visit != stamp) horizon_.push_back({faces_[f].v[k], faces_[f].v[(k + 1) % 3], g});
      }
    // The horizon must be a simple cycle; a degenerate one means the eye is within
    // tolerance of the hull: drop it.
    bool simple = true;
    for (const auto& e : horizon_) {
      if (start_stamp_[e.a] == stamp) simple = false;
      start_stamp_[e.a] = stamp;
    }
    if (!simple) {
      auto& out = faces_[start].outside;
      out.erase(std::remove(out.begin(), out.end(), eye), out.end());
      refresh_farthest(start);
      if (!out.empty()) work.push_back(start);
      return;
    }
    // Orphaned points, then retire the visible faces.
    orphans_.clear();
    for (int f : visible_) {
      for (int i : faces_[f].outside)
        if (i != eye) orphans_.push_back(i);
      faces_[f].outside.clear();
      faces_[f].outside.shrink_to_fit();
      faces_[f].alive = false;
    }
    // Cone of new faces from the horizon to the eye.
    const int first_new = int(faces_.size());
    for (const auto& e : horizon_) {
      const int nf = make_face(e.a, e.b, eye);
      faces_[nf].adj[0] = e.neighbour;
      Face& g = faces_[e.neighbour];
      for (int m = 0; m < 3; ++m)
        if (g.v[m] == e.b && g.v[(m + 1) % 3] == e.a) g.adj[m] = nf;
      start_of_[e.a] = nf;
    }
    const int last_new = int(faces_.size());
    for (int nf = first_new; nf < last_new; ++nf) {
      Face& f = faces_[nf];
      f.adj[1] = start_of_[f.v[1]];           // edge b -> eye is shared with the face starting at b
      faces_[start_of_[f.v[1]]].adj[2] = nf;  // whose edge eye -> b is this one
    }
    for (int i : orphans_)
      for (int nf = first_new; nf < last_new; ++nf)
        if (distance(faces_[nf], i) > eps_) {
          assign(i, nf);
          break;
        }
    for (int nf = first_new; nf < last_new; ++nf)
      if (!faces_[nf].outside.empty()) work.push_back(nf);
  }

  void refresh_farthest(int f) {
    Face& face = faces_[f];
    face.farthest = -1;
    face.farthest_distance = 0;
    for (int i : face.outside) {
      const double dd = distance(face, i);
      if (dd > face.farthest_distance) face.farthest_distance = dd, face.farthest = i;
    }
    if (face.farthest < 0) face.outside.clear();
  }

  ConvexHull collect() const {
    ConvexHull hull;
    std::vector<int> remap(p_.size(), -1);
    for (const Face& f : faces_) {
      if (!f.alive) continue;
      std::array<int, 3> t;
      for (int k = 0; k < 3; ++k) {
        int& r = remap[f.v[k]];
        if (r < 0) {
          r = int(hull.vertices.size());
          hull.vertices.push_back(p_[f.v[k]]);
        }
        t[k] = r;
      }
      hull.triangles.push_back(t);
      const Vec3d a = vec::sub(p_[f.v[0]], interior_), b = vec::sub(p_[f.v[1]], interior_),
                  c = vec::sub(p_[f.v[2]], interior_);
      hull.volume += vec::dot(a, vec::cross(b, c)) / 6.0;
    }
    return hull;
  }

  const std::vector<Vec3d>& p_;
  double eps_;
  const char* what_;
  Vec3d interior_{0, 0, 0};
  std::vector<Face> faces_;
  std::vector<int> start_of_, start_stamp_;
  std::vector<int> visible_, stack_, orphans_;
  std::vector<HorizonEdge> horizon_;
};

}  // namespace

ConvexHull convex_hull(const std::vector<Vec3d>& points, const char* what, double relative_tolerance) {
  require(points.size() >= 4, what, ": needs at least 4 points, got ", points.size());
  Vec3d lo = points[0], hi = points[0];
  for (const auto& p : points)
    for (int a = 0; a < 3; ++a) {
      require(std::isfinite(p[a]), what, ": non-finite point coordinate");
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  const double diagonal = vec::distance(lo, hi);
  const double eps = std::max(relative_tolerance * diagonal, std::numeric_limits<double>::min());
  return Quickhull(points, eps, what).run();
}

}  // namespace morphology
}  // namespace grainlab
