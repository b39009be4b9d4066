#include "host/morphology/DistanceTransform.hpp"

#include <cmath>
#include <limits>

#include "host/common/Error.hpp"

namespace grainlab {
namespace morphology {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Scratch arrays of one 1D lower-envelope pass (one set per thread).
struct EnvelopeScratch {
  std::vector<double> f;         // input squared distances along the line
  std::vector<int64_t> feature;  // input nearest-feature indices along the line
  std::vector<int> vertex;       // parabola vertices of the lower envelope
  std::vector<double> boundary;  // envelope breakpoints (physical coordinate)
  std::vector<double> d;         // output squared distances
  std::vector<int64_t> out_feature;
  void resize(int n) {
    f.resize(n);
    feature.resize(n);
    vertex.resize(n);
    boundary.resize(n + 1);
    d.resize(n);
    out_feature.resize(n);
  }
};

/// Felzenszwalb-Huttenlocher: d(q) = min_p (h(q-p))^2 + f(p), O(n), sites with f = inf skipped.
void lower_envelope_1d(int n, double h, EnvelopeScratch& s) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (s.f[q] == kInfinity) continue;
    const double pq = h * q;
    if (k < 0) {
      k = 0;
      s.vertex[0] = q;
      s.boundary[0] = -kInfinity;
      s.boundary[1] = kInfinity;
      continue;
    }
    double inter = 0;
    while (true) {
      const int v = s.vertex[k];
      const double pv = h * v;
      inter = ((s.f[q] + pq * pq) - (s.f[v] + pv * pv)) / (2.0 * (pq - pv));
      if (inter > s.boundary[k] || k == 0) break;
      --k;
    }
    ++k;
    s.vertex[k] = q;
    s.boundary[k] = inter;
    s.boundary[k + 1] = kInfinity;
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) {
      s.d[q] = kInfinity;
      s.out_feature[q] = -1;
    }
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    const double pq = h * q;
    while (s.boundary[k + 1] < pq) ++k;
    const int v = s.vertex[k];
    const double dx = h * (q - v);
    s.d[q] = dx * dx + s.f[v];
    s.out_feature[q] = s.feature[v];
  }
}

/// First pass on binary input (f is 0 at features, inf elsewhere): the nearest feature
/// on the line by a forward and a backward sweep, no parabolas needed.
void nearest_feature_1d(int n, double h, EnvelopeScratch& s) {
  int last = -1;
  for (int q = 0; q < n; ++q) {
    if (s.f[q] == 0.0) last = q;
    s.vertex[q] = last;
  }
  int next = -1;
  for (int q = n - 1; q >= 0; --q) {
    if (s.f[q] == 0.0) next = q;
    int p = s.vertex[q];
    if (next >= 0 && (p < 0 || next - q < q - p)) p = next;
    if (p < 0) {
      s.d[q] = kInfinity;
      s.out_feature[q] = -1;
    } else {
      const double dx = h * (q - p);
      s.d[q] = dx * dx;
      s.out_feature[q] = s.feature[p];
    }
  }
}

/// One pass along `axis` over every line of the grid, in place.
void transform_axis(int axis, const std::array<int, 3>& dims, double h, bool binary_input,
                    std::vector<double>& d2, std::vector<int64_t>& feature) {
  const int64_t stride[3] = {1, dims[0], int64_t(dims[0]) * dims[1]};
  const int n = dims[axis];
  // Consecutive lines are neighbours along the fastest remaining axis, so the strided
  // gathers of the y and z passes reuse the cache lines of the previous line.
  const int a1 = axis == 0 ? 1 : 0, a2 = axis == 2 ? 1 : 2;
  const int64_t lines = int64_t(dims[a1]) * dims[a2];
#pragma omp parallel
  {
    EnvelopeScratch s;
    s.resize(n);
#pragma omp for schedule(static)
    for (int64_t line = 0; line < lines; ++line) {
      const int64_t u = line % dims[a1], w = line / dims[a1];
      const int64_t start = u * stride[a1] + w * stride[a2];
      for (int q = 0; q < n; ++q) {
        s.f[q] = d2[start + q * stride[axis]];
        s.feature[q] = feature[start + q * stride[axis]];
      }
      if (binary_input)
        nearest_feature_1d(n, h, s);
      else
        lower_envelope_1d(n, h, s);
      for (int q = 0; q < n; ++q) {
        d2[start + q * stride[axis]] = s.d[q];
        feature[start + q * stride[axis]] = s.out_feature[q];
      }
    }
  }
}

}  // namespace

DistanceTransformResult euclidean_distance_transform(const std::vector<uint8_t>& is_feature,
                                                     const std::array<int, 3>& dims,
                                                     const Vec3d& voxel_size) {
  for (int a = 0; a < 3; ++a) {
    require(dims[a] > 0, "distance transform: dimension ", a, " is ", dims[a], "; must be positive");
    require(voxel_size[a] > 0 && std::isfinite(voxel_size[a]), "distance transform: voxel size along axis ",
            a, " is ", voxel_size[a], "; must be positive and finite");
  }
  const int64_t n = int64_t(dims[0]) * dims[1] * dims[2];
  require(int64_t(is_feature.size()) == n, "distance transform: mask has ", is_feature.size(),
          " voxels, dims give ", n);
  DistanceTransformResult r;
  r.squared_distance.resize(n);
  r.nearest_feature.resize(n);
  for (int64_t v = 0; v < n; ++v) {
    r.squared_distance[v] = is_feature[v] ? 0.0 : kInfinity;
    r.nearest_feature[v] = is_feature[v] ? v : -1;
  }
  for (int axis = 0; axis < 3; ++axis)
    transform_axis(axis, dims, voxel_size[axis], axis == 0, r.squared_distance, r.nearest_feature);
  return r;
}

std::vector<double> signed_distance_of_mask(const std::vector<uint8_t>& inside,
                                            const std::array<int, 3>& dims, const Vec3d& voxel_size) {
  int64_t count = 0;
  for (uint8_t m : inside) count += m ? 1 : 0;
  require(count > 0, "signed distance of a voxel mask: the mask has no inside voxel");
  require(count < int64_t(inside.size()), "signed distance of a voxel mask: all ", inside.size(),
          " voxels are inside, so the solid has no surface in the array (pad it with outside voxels)");
  std::vector<uint8_t> outside(inside.size());
  for (size_t v = 0; v < inside.size(); ++v) outside[v] = inside[v] ? 0 : 1;
  const DistanceTransformResult to_inside = euclidean_distance_transform(inside, dims, voxel_size);
  const DistanceTransformResult to_outside = euclidean_distance_transform(outside, dims, voxel_size);

  const int64_t nx = dims[0], nxy = int64_t(dims[0]) * dims[1];
  std::vector<double> phi(inside.size());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        const int64_t v = i + nx * j + nxy * k;
        const bool in = inside[size_t(v)] != 0;
        const int64_t c = in ? to_outside.nearest_feature[size_t(v)] : to_inside.nearest_feature[size_t(v)];
        const int64_t ck = c / nxy, cj = (c - ck * nxy) / nx, ci = c - ck * nxy - cj * nx;
        const int64_t offset[3] = {i - ci, j - cj, k - ck};
        double sum = 0;
        for (int a = 0; a < 3; ++a) {
          // Distance from this voxel's centre to the near face of voxel c's box along axis a.
          const double gap = (std::abs(double(offset[a])) - 0.5) * voxel_size[a];
          if (gap > 0) sum += gap * gap;
        }
        const double dist = std::sqrt(sum);
        phi[size_t(v)] = in ? -dist : dist;
      }
  return phi;
}

}  // namespace morphology
}  // namespace grainlab
