#include "host/morphology/VoxelImport.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <exception>
#include <nlohmann/json.hpp>
#include <set>
#include <unordered_map>

#include "host/common/Error.hpp"
#include "host/morphology/DistanceTransform.hpp"

namespace grainlab {
namespace morphology {
namespace {

/// Background voxels kept around a label's bounding box: one layer carries the surface
/// (+h/2 across each face), the second keeps the interpolant positive beyond it.
constexpr int kCropPadding = 2;

struct LabelStats {
  int64_t count = 0;
  std::array<int, 3> lo{INT_MAX, INT_MAX, INT_MAX};  ///< first voxel of the bounding box
  std::array<int, 3> hi{-1, -1, -1};                 ///< last voxel of the bounding box
};

std::unordered_map<uint32_t, LabelStats> scan_labels(const LabelVolume& v) {
  std::unordered_map<uint32_t, LabelStats> stats;
  uint32_t last_label = 0;
  LabelStats* last = nullptr;
  for (int k = 0; k < v.dims[2]; ++k)
    for (int j = 0; j < v.dims[1]; ++j)
      for (int i = 0; i < v.dims[0]; ++i) {
        const uint32_t l = v.labels[size_t(v.index(i, j, k))];
        if (l == 0) continue;
        if (!last || l != last_label) {
          last = &stats[l];
          last_label = l;
        }
        ++last->count;
        const int c[3] = {i, j, k};
        for (int a = 0; a < 3; ++a) {
          last->lo[a] = std::min(last->lo[a], c[a]);
          last->hi[a] = std::max(last->hi[a], c[a]);
        }
      }
  return stats;
}

/// Signed distance of one label sampled at the centres of a cropped voxel block, and its
/// trilinear interpolant in image coordinates (outside the block: the value at the
/// nearest block point plus the distance to it, an upper bound on the distance).
struct VoxelDistanceField {
  std::array<int, 3> dims{0, 0, 0};
  Vec3d voxel_size{0, 0, 0};
  Vec3d first_centre{0, 0, 0};  ///< image position of the block's voxel (0,0,0) centre [m]
  std::vector<double> phi;

  double operator()(const Vec3d& x) const {
    int cell[3];
    double t[3], outside2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double f = (x[a] - first_centre[a]) / voxel_size[a];
      const double clamped = std::min(std::max(f, 0.0), double(dims[a] - 1));
      const double out = (f - clamped) * voxel_size[a];
      outside2 += out * out;
      cell[a] = std::min(static_cast<int>(clamped), dims[a] - 2);
      t[a] = clamped - cell[a];
    }
    const int64_t sx = 1, sy = dims[0], sz = int64_t(dims[0]) * dims[1];
    const int64_t b = cell[0] + sy * cell[1] + sz * cell[2];
    auto lerp = [](double p, double q, double s) { return p + s * (q - p); };
    const double c00 = lerp(phi[b], phi[b + sx], t[0]), c10 = lerp(phi[b + sy], phi[b + sx + sy], t[0]);
    const double c01 = lerp(phi[b + sz], phi[b + sx + sz], t[0]);
    const double c11 = lerp(phi[b + sy + sz], phi[b + sx + sy + sz], t[0]);
    const double value = lerp(lerp(c00, c10, t[1]), lerp(c01, c11, t[1]), t[2]);
    return value + std::sqrt(outside2);
  }
};

VoxelDistanceField label_distance_field(const LabelVolume& v, uint32_t label, const LabelStats& s) {
  VoxelDistanceField f;
  std::array<int, 3> lo;
  for (int a = 0; a < 3; ++a) {
    lo[a] = s.lo[a] - kCropPadding;
    f.dims[a] = s.hi[a] - s.lo[a] + 1 + 2 * kCropPadding;
    f.voxel_size[a] = v.voxel_size[a];
    f.first_centre[a] = v.origin[a] + (lo[a] + 0.5) * v.voxel_size[a];
  }
  // Voxels beyond the image count as background: a grain cut by the image border is
  // closed along the border.
  std::vector<uint8_t> mask(size_t(f.dims[0]) * f.dims[1] * f.dims[2], 0);
  for (int k = std::max(lo[2], 0); k < std::min(lo[2] + f.dims[2], v.dims[2]); ++k)
    for (int j = std::max(lo[1], 0); j < std::min(lo[1] + f.dims[1], v.dims[1]); ++j)
      for (int i = std::max(lo[0], 0); i < std::min(lo[0] + f.dims[0], v.dims[0]); ++i)
        if (v.labels[size_t(v.index(i, j, k))] == label)
          mask[size_t(i - lo[0]) +
               size_t(f.dims[0]) * (size_t(j - lo[1]) + size_t(f.dims[1]) * size_t(k - lo[2]))] = 1;
  f.phi = signed_distance_of_mask(mask, f.dims, f.voxel_size);
  return f;
}

/// Voxel counts of the 26-connected components of one label (largest first), by a
/// breadth-first flood fill over its bounding box.
std::vector<int64_t> label_components(const LabelVolume& v, uint32_t label, const LabelStats& s) {
  const int nx = s.hi[0] - s.lo[0] + 1, ny = s.hi[1] - s.lo[1] + 1, nz = s.hi[2] - s.lo[2] + 1;
  const auto local = [&](int i, int j, int k) {
    return size_t(i) + size_t(nx) * (size_t(j) + size_t(ny) * size_t(k));
  };
  std::vector<uint8_t> state(size_t(nx) * size_t(ny) * size_t(nz), 0);  // 1: label, 2: visited
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (v.labels[size_t(v.index(i + s.lo[0], j + s.lo[1], k + s.lo[2]))] == label)
          state[local(i, j, k)] = 1;
  std::vector<int64_t> sizes;
  std::vector<std::array<int, 3>> stack;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (state[local(i, j, k)] != 1) continue;
        int64_t count = 0;
        state[local(i, j, k)] = 2;
        stack.push_back({i, j, k});
        while (!stack.empty()) {
          const std::array<int, 3> c = stack.back();
          stack.pop_back();
          ++count;
          for (int dk = -1; dk <= 1; ++dk)
            for (int dj = -1; dj <= 1; ++dj)
              for (int di = -1; di <= 1; ++di) {
                const int a = c[0] + di, b = c[1] + dj, e = c[2] + dk;
                if (a < 0 || b < 0 || e < 0 || a >= nx || b >= ny || e >= nz) continue;
                uint8_t& st = state[local(a, b, e)];
                if (st != 1) continue;
                st = 2;
                stack.push_back({a, b, e});
              }
        }
        sizes.push_back(count);
      }
  std::sort(sizes.rbegin(), sizes.rend());
  return sizes;
}

BuiltGrain import_label(const LabelVolume& v, uint32_t label, const LabelStats& s,
                        const VoxelImportOptions& opt) {
  const std::vector<int64_t> parts = label_components(v, label, s);
  if (parts.size() > 1) {
    std::string sizes;
    for (size_t p = 0; p < parts.size() && p < 5; ++p) sizes += (p ? ", " : "") + std::to_string(parts[p]);
    throw Error(
        cat("is made of ", parts.size(), " disconnected parts (26-connected components of ", sizes,
            parts.size() > 5 ? ", ..." : "",
            " voxels), not one grain; split it in the segmentation or leave it out with only_labels"));
  }
  const VoxelDistanceField field = label_distance_field(v, label, s);
  Vec3d box_min, box_max;
  for (int a = 0; a < 3; ++a) {
    box_min[a] = v.origin[a] + s.lo[a] * v.voxel_size[a];
    box_max[a] = v.origin[a] + (s.hi[a] + 1) * v.voxel_size[a];
  }
  const double voxel_volume = v.voxel_size[0] * v.voxel_size[1] * v.voxel_size[2] * double(s.count);
  // The grid spacing is d_eq / cells_per_diameter, with d_eq of the voxel count's volume
  // (the volume of the interpolated solid, whose zero set lies on the voxel faces).
  const double equivalent_diameter = std::cbrt(6.0 * voxel_volume / M_PI);
  BuildOptions build = opt.build;
  if (opt.spacing > 0) build.cells_per_diameter = equivalent_diameter / opt.spacing;
  nlohmann::json params = {{"label", label},
                           {"voxels", s.count},
                           {"voxel_volume", voxel_volume},
                           {"voxel_size", v.voxel_size},
                           {"image_origin", v.origin},
                           {"bounding_box_voxels", {s.lo, s.hi}},
                           {"source", opt.source}};
  if (opt.spacing > 0) params["spacing"] = opt.spacing;
  const SignedDistanceFn sdf = [&field](const Vec3d& x) { return field(x); };
  return build_grain_with_diameter(sdf, box_min, box_max, build, "voxel", params.dump(), cat("label ", label),
                                   equivalent_diameter);
}

}  // namespace

std::array<double, 4> quaternion_from_rotation(const std::array<double, 9>& r) {
  auto R = [&r](int i, int j) { return r[size_t(3 * i + j)]; };
  double err = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double dot = R(i, 0) * R(j, 0) + R(i, 1) * R(j, 1) + R(i, 2) * R(j, 2);
      err = std::max(err, std::abs(dot - (i == j ? 1.0 : 0.0)));
    }
  const double det = R(0, 0) * (R(1, 1) * R(2, 2) - R(1, 2) * R(2, 1)) -
                     R(0, 1) * (R(1, 0) * R(2, 2) - R(1, 2) * R(2, 0)) +
                     R(0, 2) * (R(1, 0) * R(2, 1) - R(1, 1) * R(2, 0));
  require(std::isfinite(err) && err <= 1e-6 && det > 0,
          "rotation matrix is not a proper rotation (|R R^T - I| = ", err, ", det = ", det, ")");
  std::array<double, 4> q;  // (w, x, y, z), Shepperd's method: divide by the largest component
  const double trace = R(0, 0) + R(1, 1) + R(2, 2);
  if (trace > 0) {
    const double s = 2.0 * std::sqrt(trace + 1.0);
    q = {0.25 * s, (R(2, 1) - R(1, 2)) / s, (R(0, 2) - R(2, 0)) / s, (R(1, 0) - R(0, 1)) / s};
  } else if (R(0, 0) > R(1, 1) && R(0, 0) > R(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + R(0, 0) - R(1, 1) - R(2, 2));
    q = {(R(2, 1) - R(1, 2)) / s, 0.25 * s, (R(0, 1) + R(1, 0)) / s, (R(0, 2) + R(2, 0)) / s};
  } else if (R(1, 1) > R(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + R(1, 1) - R(0, 0) - R(2, 2));
    q = {(R(0, 2) - R(2, 0)) / s, (R(0, 1) + R(1, 0)) / s, 0.25 * s, (R(1, 2) + R(2, 1)) / s};
  } else {
    const double s = 2.0 * std::sqrt(1.0 + R(2, 2) - R(0, 0) - R(1, 1));
    q = {(R(1, 0) - R(0, 1)) / s, (R(0, 2) + R(2, 0)) / s, (R(1, 2) + R(2, 1)) / s, 0.25 * s};
  }
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const double sign = q[0] < 0 ? -1.0 : 1.0;
  for (double& c : q) c *= sign / norm;
  return q;
}

MorphologyLibrary import_label_volume(const LabelVolume& volume, const VoxelImportOptions& options,
                                      std::vector<std::string>* warnings) {
  validate_label_volume(volume, "voxel import");
  require(options.min_voxels >= 1, "voxel import: min_voxels is ", options.min_voxels,
          "; must be at least 1");
  require(options.spacing >= 0 && std::isfinite(options.spacing), "voxel import: spacing is ",
          options.spacing, "; must be positive (or 0 for cells_per_diameter)");
  const std::unordered_map<uint32_t, LabelStats> stats = scan_labels(volume);

  std::vector<uint32_t> labels = options.only_labels;
  if (labels.empty()) {
    for (const auto& kv : stats) labels.push_back(kv.first);
    std::sort(labels.begin(), labels.end());
  }
  require(!labels.empty(), "voxel import: the volume has no non-zero label, so no grain");
  require(labels.size() <= size_t(INT32_MAX), "voxel import: ", labels.size(),
          " labels exceed int32 morphology ids");
  std::set<uint32_t> seen;
  std::vector<const LabelStats*> label_stats;
  for (uint32_t l : labels) {
    require(l != 0, "voxel import: label 0 is background and cannot be imported as a grain");
    require(seen.insert(l).second, "voxel import: label ", l, " is requested twice");
    const auto it = stats.find(l);
    require(it != stats.end(), "voxel import: label ", l, " has no voxels in the volume (empty label)");
    require(it->second.count >= options.min_voxels, "voxel import: label ", l, " has only ", it->second.count,
            " voxels; at least min_voxels = ", options.min_voxels,
            " are needed to make a grain (leave it out with only_labels, or merge it in the segmentation)");
    label_stats.push_back(&it->second);
    const LabelStats& st = it->second;
    std::string cut;
    for (int a = 0; a < 3; ++a) {
      if (st.lo[a] == 0) cut += cut.empty() ? cat("-", "xyz"[a]) : cat(", -", "xyz"[a]);
      if (st.hi[a] == volume.dims[a] - 1) cut += cut.empty() ? cat("+", "xyz"[a]) : cat(", +", "xyz"[a]);
    }
    if (!cut.empty() && warnings)
      warnings->push_back(cat("voxel import: label ", l, " touches the image border (", cut,
                              "): the grain is probably cut by it and is closed along the border"));
  }

  const int64_t n = int64_t(labels.size());
  std::vector<BuiltGrain> built(static_cast<size_t>(n));
  std::vector<std::exception_ptr> errors(static_cast<size_t>(n));
#pragma omp parallel for schedule(dynamic, 1)
  for (int64_t g = 0; g < n; ++g) {
    try {
      built[size_t(g)] = import_label(volume, labels[size_t(g)], *label_stats[size_t(g)], options);
    } catch (const Error& e) {
      errors[size_t(g)] =
          std::make_exception_ptr(Error(cat("voxel import, label ", labels[size_t(g)], ": ", e.what())));
    } catch (...) {
      errors[size_t(g)] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);

  MorphologyLibrary lib;
  SpecimenGrains specimen;
  for (int64_t g = 0; g < n; ++g) {
    BuiltGrain& b = built[size_t(g)];
    lib.grains.push_back(std::move(b.grain));
    specimen.positions.push_back(b.frame.centroid);
    specimen.quaternions.push_back(quaternion_from_rotation(b.frame.rotation));
    specimen.morphology_ids.push_back(int32_t(g));
    specimen.labels.push_back(int64_t(labels[size_t(g)]));
  }
  lib.specimen = std::move(specimen);
  lib.provenance =
      cat("grainlab voxel import of ", n, " labels", options.source.empty() ? "" : " from ", options.source);
  return lib;
}

}  // namespace morphology
}  // namespace grainlab
