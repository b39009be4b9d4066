/// \file host_VoxelImport.cpp
/// \brief Level set imaging: exact EDT against brute force, the half-voxel signed
///        distance convention, label-volume files (raw and HDF5), and import of a
///        voxelized, rotated analytic ellipsoid (volume, principal axes, position).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>

#include "host/common/Error.hpp"
#include "host/io/Hdf5.hpp"
#include "host/morphology/DistanceTransform.hpp"
#include "host/morphology/GridInterp.hpp"
#include "host/morphology/LabelVolume.hpp"
#include "host/morphology/MorphologyLibrary.hpp"
#include "host/morphology/VoxelImport.hpp"
#include "kernels/LevelSetInterp.hpp"

using namespace grainlab;

namespace {

std::string tmp_path(const std::string& name) {
  return ::testing::TempDir() + "grainlab_voxel_" + std::to_string(::getpid()) + "_" + name;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no grainlab::Error thrown)";
}

#define EXPECT_MESSAGE_HAS(msg, needle)                       \
  EXPECT_NE(std::string(msg).find(needle), std::string::npos) \
      << "message lacks '" << (needle) << "': " << (msg)

}  // namespace

// ------------------------------------------------------------------ distance transform

TEST(DistanceTransform, matches_brute_force_on_anisotropic_voxels) {
  const std::array<int, 3> dims = {11, 7, 6};
  const Vec3d h = {1.0e-5, 1.7e-5, 0.6e-5};
  std::mt19937 rng(7);
  std::bernoulli_distribution feature(0.04);
  const int64_t n = int64_t(dims[0]) * dims[1] * dims[2];
  std::vector<uint8_t> mask(static_cast<size_t>(n));
  for (auto& m : mask) m = feature(rng) ? 1 : 0;
  mask[5] = 1;  // at least one feature
  const morphology::DistanceTransformResult r = morphology::euclidean_distance_transform(mask, dims, h);
  auto coords = [&](int64_t v) {
    return Vec3d{h[0] * double(v % dims[0]), h[1] * double((v / dims[0]) % dims[1]),
                 h[2] * double(v / (dims[0] * dims[1]))};
  };
  auto d2 = [&](int64_t a, int64_t b) {
    const Vec3d pa = coords(a), pb = coords(b);
    return (pa[0] - pb[0]) * (pa[0] - pb[0]) + (pa[1] - pb[1]) * (pa[1] - pb[1]) +
           (pa[2] - pb[2]) * (pa[2] - pb[2]);
  };
  for (int64_t v = 0; v < n; ++v) {
    double best = std::numeric_limits<double>::infinity();
    for (int64_t f = 0; f < n; ++f)
      if (mask[size_t(f)]) best = std::min(best, d2(v, f));
    // Exact algorithm: only rounding of sums of squares differs from brute force.
    EXPECT_NEAR(r.squared_distance[size_t(v)], best, 1e-12 * best + 1e-30) << "voxel " << v;
    ASSERT_GE(r.nearest_feature[size_t(v)], 0);
    EXPECT_TRUE(mask[size_t(r.nearest_feature[size_t(v)])]);
    EXPECT_NEAR(d2(v, r.nearest_feature[size_t(v)]), best, 1e-12 * best + 1e-30) << "voxel " << v;
  }
  // No feature at all: infinite distance, no nearest feature.
  const morphology::DistanceTransformResult none =
      morphology::euclidean_distance_transform(std::vector<uint8_t>(size_t(n), 0), dims, h);
  EXPECT_TRUE(std::isinf(none.squared_distance[17]));
  EXPECT_EQ(none.nearest_feature[17], -1);
}

TEST(DistanceTransform, signed_distance_puts_the_zero_set_on_voxel_faces) {
  // A 4x3x5 block of inside voxels in a 12x9x10 array, anisotropic voxels (every
  // expected value below is exact in binary arithmetic).
  const std::array<int, 3> dims = {12, 9, 10};
  const Vec3d h = {1.0, 2.0, 0.5};
  std::vector<uint8_t> inside(size_t(dims[0] * dims[1] * dims[2]), 0);
  auto idx = [&](int i, int j, int k) { return size_t(i + dims[0] * (j + dims[1] * k)); };
  for (int k = 2; k < 7; ++k)
    for (int j = 3; j < 6; ++j)
      for (int i = 4; i < 8; ++i) inside[idx(i, j, k)] = 1;
  const std::vector<double> phi = morphology::signed_distance_of_mask(inside, dims, h);
  // Face neighbours across each axis hold -h/2 and +h/2: the trilinear zero set lies
  // on the voxel faces.
  EXPECT_EQ(phi[idx(4, 4, 4)], -0.5);   // inside, nearest outside voxel across x
  EXPECT_EQ(phi[idx(5, 4, 2)], -0.25);  // inside, nearest outside voxel across z
  EXPECT_EQ(phi[idx(3, 4, 4)], 0.5);    // outside across x
  EXPECT_EQ(phi[idx(5, 2, 4)], 1.0);    // outside across y
  EXPECT_EQ(phi[idx(5, 4, 1)], 0.25);   // outside across z
  // Along an axis the distance grows by one voxel per voxel: (m - 1/2) h.
  EXPECT_EQ(phi[idx(0, 4, 4)], 3.5);
  EXPECT_EQ(phi[idx(11, 4, 3)], 3.5);
  // Off a corner: distance from the voxel centre to the corner of the block's box.
  EXPECT_DOUBLE_EQ(phi[idx(9, 7, 8)], std::sqrt(1.5 * 1.5 + 3.0 * 3.0 + 0.75 * 0.75));
  // No surface: a clear error.
  EXPECT_THROW(morphology::signed_distance_of_mask(std::vector<uint8_t>(inside.size(), 1), dims, h), Error);
  EXPECT_THROW(morphology::signed_distance_of_mask(std::vector<uint8_t>(inside.size(), 0), dims, h), Error);
}

// ------------------------------------------------------------------ label volume files

namespace {
morphology::LabelVolume small_volume(uint32_t top_label) {
  morphology::LabelVolume v;
  v.dims = {5, 4, 3};
  v.voxel_size = {1.25e-5, 1.0 / 3.0 * 1e-5, 2e-5};  // 1/3 checks full-precision header numbers
  v.origin = {-1e-4, 0.1 / 7.0, 3e-3};
  v.labels.resize(size_t(v.size()));
  for (size_t i = 0; i < v.labels.size(); ++i)
    v.labels[i] = uint32_t((i * 2654435761u) % (uint64_t(top_label) + 1));
  v.labels[7] = top_label;
  return v;
}
void expect_same_volume(const morphology::LabelVolume& a, const morphology::LabelVolume& b) {
  EXPECT_EQ(a.dims, b.dims);
  EXPECT_EQ(std::memcmp(a.voxel_size.data(), b.voxel_size.data(), sizeof(Vec3d)), 0);
  EXPECT_EQ(std::memcmp(a.origin.data(), b.origin.data(), sizeof(Vec3d)), 0);
  EXPECT_EQ(a.labels, b.labels);
}
std::string slurp(const std::string& p) {
  std::ifstream is(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(is), {});
}
void spit(const std::string& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }
}  // namespace

TEST(LabelVolume, raw_and_hdf5_round_trips_are_exact) {
  const std::string raw = tmp_path("labels.raw"), h5 = tmp_path("labels.h5");
  for (int bytes : {1, 2, 4}) {
    SCOPED_TRACE(bytes);
    const uint32_t top = bytes == 1 ? 255u : bytes == 2 ? 65535u : 4000000000u;
    const morphology::LabelVolume v = small_volume(top);
    morphology::write_label_volume_raw(raw, v, bytes);
    expect_same_volume(morphology::read_label_volume(raw), v);
    // Header size + exactly one little-endian value of `bytes` bytes per voxel.
    const std::string file = slurp(raw);
    const size_t header = file.find("end\n") + 4;
    EXPECT_EQ(file.size() - header, size_t(v.size()) * size_t(bytes));
    EXPECT_EQ(static_cast<unsigned char>(file[header + 7 * size_t(bytes)]), top & 0xffu);
    morphology::write_label_volume_h5(h5, v);
    expect_same_volume(morphology::read_label_volume(h5), v);
  }
  EXPECT_MESSAGE_HAS(error_of([&] { morphology::write_label_volume_raw(raw, small_volume(256), 1); }), "label 256");
  std::remove(raw.c_str());
  std::remove(h5.c_str());
}

TEST(LabelVolume, bad_files_are_refused_naming_file_and_key) {
  const std::string raw = tmp_path("bad.raw");
  morphology::write_label_volume_raw(raw, small_volume(1000), 2);
  const std::string good = slurp(raw);
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    s.replace(s.find(from), from.size(), to);
    spit(raw, s);
    return error_of([&] { morphology::read_label_volume(raw); });
  };
  // Truncated data: names the expected and present byte counts.
  spit(raw, good.substr(0, good.size() - 3));
  std::string msg = error_of([&] { morphology::read_label_volume(raw); });
  EXPECT_MESSAGE_HAS(msg, raw);
  EXPECT_MESSAGE_HAS(msg, "truncated");
  EXPECT_MESSAGE_HAS(msg, "120 bytes");
  EXPECT_MESSAGE_HAS(with("GRAINLAB-LABELS 1", "GRAINLAB-LABELS 2"), "header version 2");
  // Issue #24: the version token is parsed whole and range-checked before any narrowing
  // ("1e300" and "1.0" were read as version 1; 2^32 + 1 must never wrap to 1).
  msg = with("GRAINLAB-LABELS 1", "GRAINLAB-LABELS 4294967297");
  EXPECT_MESSAGE_HAS(msg, raw);
  EXPECT_MESSAGE_HAS(msg, "header version 4294967297");
  EXPECT_MESSAGE_HAS(with("GRAINLAB-LABELS 1", "GRAINLAB-LABELS 18446744073709551617"),
                     "header version = 18446744073709551617 is out of range");
  EXPECT_MESSAGE_HAS(with("GRAINLAB-LABELS 1", "GRAINLAB-LABELS 1e300"),
                     "header version = '1e300' is not an integer");
  EXPECT_MESSAGE_HAS(with("GRAINLAB-LABELS 1", "GRAINLAB-LABELS 1.0"),
                     "header version = '1.0' is not an integer");
  EXPECT_MESSAGE_HAS(with("GRAINLAB-LABELS 1", "GRAINLAB-LABELS 1 2"), "extra text '2'");
  EXPECT_MESSAGE_HAS(with("dims 5 4 3", "dims 5 4294967297 3"), "dims along y = 4294967297 is out of range");
  EXPECT_MESSAGE_HAS(with("dims 5 4 3", "dims 5 4 3.5"), "dims along z = '3.5' is not an integer");
  EXPECT_MESSAGE_HAS(with("GRAINLAB-LABELS", "GRAINLAB-LABELZ"), "neither");
  EXPECT_MESSAGE_HAS(with("dtype uint16", "dtype int16"), "'dtype'");
  EXPECT_MESSAGE_HAS(with("endian little", "endian big"), "'endian'");
  EXPECT_MESSAGE_HAS(with("origin ", "orgin "), "'orgin'");
  EXPECT_MESSAGE_HAS(with("dims 5 4 3", "dims 5 4 -3"), "dims along z");
  EXPECT_MESSAGE_HAS(with("dims 5 4 3", "dims 5 4"), "'dims'");
  EXPECT_MESSAGE_HAS(with("dims 5 4 3", "dims 5 4 2"), "bytes after the label data");
  // HDF5: schema and dataset keys.
  const std::string h5 = tmp_path("bad.h5");
  morphology::write_label_volume_h5(h5, small_volume(1000));
  {
    const hid_t id = H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(id, 0);
    io::h5::Location root(io::h5::Handle(id), h5, "/");
    H5Ldelete(root.id(), "voxel_size", H5P_DEFAULT);
  }
  msg = error_of([&] { morphology::read_label_volume(h5); });
  EXPECT_MESSAGE_HAS(msg, h5 + ":/voxel_size");
  std::remove(raw.c_str());
  std::remove(h5.c_str());
}

// ------------------------------------------------------------------ voxel import

namespace {

using Mat3 = std::array<double, 9>;  // row-major

Mat3 axis_angle(Vec3d axis, double angle) {
  const double n = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  for (double& c : axis) c /= n;
  const double s = std::sin(angle), c = std::cos(angle), t = 1 - c;
  const double x = axis[0], y = axis[1], z = axis[2];
  return {t * x * x + c,     t * x * y - s * z, t * x * z + s * y,  //
          t * x * y + s * z, t * y * y + c,     t * y * z - s * x,  //
          t * x * z - s * y, t * y * z + s * x, t * z * z + c};
}
Vec3d column(const Mat3& m, int j) { return {m[size_t(j)], m[size_t(3 + j)], m[size_t(6 + j)]}; }
Vec3d mul(const Mat3& m, const Vec3d& v) {
  return {m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
          m[6] * v[0] + m[7] * v[1] + m[8] * v[2]};
}
Vec3d mul_transposed(const Mat3& m, const Vec3d& v) {
  return {m[0] * v[0] + m[3] * v[1] + m[6] * v[2], m[1] * v[0] + m[4] * v[1] + m[7] * v[2],
          m[2] * v[0] + m[5] * v[1] + m[8] * v[2]};
}
double dot(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/// Analytic ellipsoid (semi-axes along the columns of `rotation`) placed in an image.
struct Ellipsoid {
  Vec3d centre;     // [m]
  Vec3d semi_axes;  // [m]
  Mat3 rotation;
  bool contains(const Vec3d& x) const {
    const Vec3d y = mul_transposed(rotation, {x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]});
    double s = 0;
    for (int a = 0; a < 3; ++a) s += (y[a] / semi_axes[a]) * (y[a] / semi_axes[a]);
    return s <= 1.0;
  }
  Vec3d surface_point(double theta, double phi) const {
    const Vec3d y = {semi_axes[0] * std::sin(theta) * std::cos(phi),
                     semi_axes[1] * std::sin(theta) * std::sin(phi), semi_axes[2] * std::cos(theta)};
    const Vec3d x = mul(rotation, y);
    return {centre[0] + x[0], centre[1] + x[1], centre[2] + x[2]};
  }
};

/// Voxelize: a voxel gets `label` when its centre is inside the ellipsoid.
void paint(morphology::LabelVolume& v, const Ellipsoid& e, uint32_t label) {
  for (int k = 0; k < v.dims[2]; ++k)
    for (int j = 0; j < v.dims[1]; ++j)
      for (int i = 0; i < v.dims[0]; ++i) {
        const Vec3d c = {v.origin[0] + (i + 0.5) * v.voxel_size[0], v.origin[1] + (j + 0.5) * v.voxel_size[1],
                         v.origin[2] + (k + 0.5) * v.voxel_size[2]};
        if (e.contains(c)) v.labels[size_t(v.index(i, j, k))] = label;
      }
}

/// Label 1: a rotated ellipsoid with semi-axes of 14, 9 and 6 (isotropic) voxels; label 2:
/// a sphere of radius 5 voxels; label 7: three stray voxels (segmentation noise).
struct Scene {
  morphology::LabelVolume volume;
  Ellipsoid ellipsoid, sphere;
};
Scene make_scene(const Vec3d& voxel_size) {
  Scene s;
  const double h = 1e-5;
  s.volume.voxel_size = voxel_size;
  s.volume.origin = {1e-3, -2e-3, 5e-4};
  for (int a = 0; a < 3; ++a) s.volume.dims[a] = int(std::ceil((a == 0 ? 64 : 48) * h / voxel_size[a]));
  s.volume.labels.assign(size_t(s.volume.size()), 0);
  const Vec3d& o = s.volume.origin;
  s.ellipsoid = {{o[0] + 20.3 * h, o[1] + 24.6 * h, o[2] + 23.8 * h},
                 {14 * h, 9 * h, 6 * h},
                 axis_angle({1.0, 2.0, 3.0}, 0.7)};
  s.sphere = {
      {o[0] + 52.4 * h, o[1] + 10.2 * h, o[2] + 12.7 * h}, {5 * h, 5 * h, 5 * h}, axis_angle({0, 0, 1}, 0)};
  paint(s.volume, s.ellipsoid, 1);
  paint(s.volume, s.sphere, 2);
  for (int i = 0; i < 3; ++i) s.volume.labels[size_t(s.volume.index(s.volume.dims[0] - 2 - i, 1, 1))] = 7;
  return s;
}

/// Rotation matrix of a unit quaternion (w, x, y, z).
Mat3 rotation_of(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

double interpolate(const morphology::LevelSetGrain& g, const Vec3d& x_body) {
  LevelSetSample sample{};
  const bool inside_grid =
      LevelSetInterp::probe(g.phi.data(), morphology::make_level_set_header(g.grid), x_body[0], x_body[1], x_body[2],
                            std::numeric_limits<double>::infinity(), sample);
  return inside_grid ? sample.value : std::numeric_limits<double>::infinity();
}

/// Checks of an imported ellipsoid against the analytic one; `h` is the largest voxel edge.
void check_ellipsoid(const morphology::LevelSetGrain& g, const Vec3d& position, const std::array<double, 4>& q,
                     const Ellipsoid& e, double h) {
  const Mat3 R = rotation_of(q);
  const double exact_volume = 4.0 / 3.0 * M_PI * e.semi_axes[0] * e.semi_axes[1] * e.semi_axes[2];
  // Acceptance: volume within 2% (voxelization at 12-28 voxels per axis plus resampling).
  EXPECT_NEAR(g.volume / exact_volume, 1.0, 0.02);
  // Acceptance: principal axes within 2 degrees. Body x/y/z are the long/middle/short
  // axes, i.e. the columns of R are the ellipsoid's a/b/c directions (up to sign).
  for (int a = 0; a < 3; ++a) {
    const double cosine = std::abs(dot(column(R, a), column(e.rotation, a)));
    EXPECT_GE(cosine, std::cos(2.0 * M_PI / 180.0))
        << "axis " << a << " off by " << std::acos(std::min(1.0, cosine)) * 180 / M_PI << " deg";
  }
  // Position: the voxel set's centroid is the ellipsoid centre up to voxelization noise,
  // which averages out over ~3000 boundary voxels: a tenth of a voxel is generous.
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(position[a], e.centre[a], 0.1 * h) << "axis " << a;
  // The zero set follows the analytic surface: a voxelized surface departs from the
  // smooth one by at most half a voxel diagonal locally (0.87 h), and by much less on
  // average.
  double sum2 = 0, worst = 0;
  int count = 0;
  for (int it = 1; it < 12; ++it)
    for (int ip = 0; ip < 24; ++ip) {
      const Vec3d x_image = e.surface_point(M_PI * it / 12.0, 2 * M_PI * ip / 24.0);
      const Vec3d x_body =
          mul_transposed(R, {x_image[0] - position[0], x_image[1] - position[1], x_image[2] - position[2]});
      const double phi = interpolate(g, x_body);
      worst = std::max(worst, std::abs(phi));
      sum2 += phi * phi;
      ++count;
    }
  EXPECT_LT(worst, 0.87 * h);
  EXPECT_LT(std::sqrt(sum2 / count), 0.3 * h);
}

}  // namespace

TEST(VoxelImport, rotated_ellipsoid_recovers_volume_axes_and_position) {
  const Scene s = make_scene({1e-5, 1e-5, 1e-5});
  morphology::VoxelImportOptions opt;
  opt.build.cells_per_diameter = 30;
  opt.build.nodes = 300;
  opt.only_labels = {1, 2};
  opt.source = "synthetic ellipsoid + sphere";
  const morphology::MorphologyLibrary lib = morphology::import_label_volume(s.volume, opt);
  ASSERT_EQ(lib.grains.size(), 2u);
  ASSERT_TRUE(lib.specimen.has_value());
  EXPECT_EQ(lib.specimen->labels, (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(lib.specimen->morphology_ids, (std::vector<int32_t>{0, 1}));
  EXPECT_EQ(lib.grains[0].kind, "voxel");
  check_ellipsoid(lib.grains[0], lib.specimen->positions[0], lib.specimen->quaternions[0], s.ellipsoid, 1e-5);
  // The sphere (radius 5 voxels): position, and volume equal to the voxel count's volume
  // (the zero set lies on the voxel faces) within 3%: at 5 voxels per radius the
  // trilinear interpolant rounds the staircase's edges and corners.
  int64_t sphere_voxels = 0;
  for (uint32_t l : s.volume.labels) sphere_voxels += l == 2;
  EXPECT_NEAR(lib.grains[1].volume / (double(sphere_voxels) * 1e-15), 1.0, 0.03);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(lib.specimen->positions[1][a], s.sphere.centre[a], 0.1e-5);
  // The imported library is a valid file: write and read back.
  const std::string p = tmp_path("imported.h5");
  morphology::write_morphology_library(p, lib);
  const morphology::MorphologyLibrary back = morphology::read_morphology_library(p);
  EXPECT_EQ(back.grains[0].phi, lib.grains[0].phi);
  EXPECT_EQ(back.specimen->labels, lib.specimen->labels);
  std::remove(p.c_str());
  // Each label is imported independently (the parallel loop is over labels): label 2
  // alone gives the same grain bit for bit.
  opt.only_labels = {2};
  const morphology::MorphologyLibrary alone = morphology::import_label_volume(s.volume, opt);
  EXPECT_EQ(alone.grains[0].phi, lib.grains[1].phi);
  EXPECT_EQ(alone.grains[0].nodes, lib.grains[1].nodes);
  EXPECT_EQ(alone.specimen->positions[0], lib.specimen->positions[1]);
}

TEST(VoxelImport, anisotropic_voxels_and_requested_spacing) {
  const Scene s = make_scene({1.3e-5, 0.9e-5, 1.1e-5});
  morphology::VoxelImportOptions opt;
  opt.build.nodes = 200;
  opt.spacing = 0.8e-5;
  opt.only_labels = {1};
  const morphology::MorphologyLibrary lib = morphology::import_label_volume(s.volume, opt);
  ASSERT_EQ(lib.grains.size(), 1u);
  EXPECT_NEAR(lib.grains[0].grid.spacing, opt.spacing, 1e-12 * opt.spacing);
  check_ellipsoid(lib.grains[0], lib.specimen->positions[0], lib.specimen->quaternions[0], s.ellipsoid,
                  1.3e-5);
}

TEST(VoxelImport, empty_or_tiny_labels_are_errors_naming_the_label) {
  const Scene s = make_scene({1e-5, 1e-5, 1e-5});
  morphology::VoxelImportOptions opt;
  // Importing every label hits the three stray voxels of label 7.
  std::string msg = error_of([&] { morphology::import_label_volume(s.volume, opt); });
  EXPECT_MESSAGE_HAS(msg, "label 7");
  EXPECT_MESSAGE_HAS(msg, "only 3 voxels");
  opt.only_labels = {1, 5};
  msg = error_of([&] { morphology::import_label_volume(s.volume, opt); });
  EXPECT_MESSAGE_HAS(msg, "label 5");
  EXPECT_MESSAGE_HAS(msg, "no voxels");
  opt.only_labels = {0};
  EXPECT_MESSAGE_HAS(error_of([&] { morphology::import_label_volume(s.volume, opt); }), "label 0 is background");
  opt.only_labels = {2, 2};
  EXPECT_MESSAGE_HAS(error_of([&] { morphology::import_label_volume(s.volume, opt); }), "label 2 is requested twice");
  morphology::LabelVolume empty = s.volume;
  std::fill(empty.labels.begin(), empty.labels.end(), 0u);
  opt.only_labels.clear();
  EXPECT_MESSAGE_HAS(error_of([&] { morphology::import_label_volume(empty, opt); }), "no non-zero label");
}

TEST(VoxelImport, quaternion_from_rotation_inverts_the_rotation_matrix) {
  for (double angle : {0.0, 0.3, 1.7, 3.1, M_PI}) {
    for (const Vec3d& axis : {Vec3d{1, 0, 0}, Vec3d{0, 1, 0}, Vec3d{0, 0, 1}, Vec3d{-1, 2, 0.5}}) {
      const Mat3 R = axis_angle(axis, angle);
      const std::array<double, 4> q = morphology::quaternion_from_rotation(R);
      const Mat3 Rq = rotation_of(q);
      EXPECT_GE(q[0], 0.0);
      for (int i = 0; i < 9; ++i) EXPECT_NEAR(Rq[size_t(i)], R[size_t(i)], 1e-14) << angle;
    }
  }
  EXPECT_THROW(morphology::quaternion_from_rotation({1, 0, 0, 0, 1, 0, 0, 0, -1}), Error);  // a reflection
}

namespace {
/// A 16^3 volume of 1 um voxels: label 3 a cube of 4^3 voxels well inside it, then what
/// `edit` adds.
morphology::LabelVolume blob_volume(const std::function<void(morphology::LabelVolume&)>& edit) {
  morphology::LabelVolume v;
  v.dims = {16, 16, 16};
  v.voxel_size = {1e-6, 1e-6, 1e-6};
  v.origin = {0, 0, 0};
  v.labels.assign(size_t(v.size()), 0);
  auto box = [&](uint32_t l, int x0, int y0, int z0, int n) {
    for (int k = z0; k < z0 + n; ++k)
      for (int j = y0; j < y0 + n; ++j)
        for (int i = x0; i < x0 + n; ++i) v.labels[size_t(v.index(i, j, k))] = l;
  };
  box(3, 5, 5, 5, 4);
  edit(v);
  (void)box;
  return v;
}
}  // namespace

// Issue #24 item 9: a label of two disconnected blobs is not one grain; a grain cut by the
// image border is imported with a warning naming it.
TEST(VoxelImport, disconnected_label_is_refused_and_border_labels_warned) {
  morphology::VoxelImportOptions opt;
  opt.min_voxels = 8;
  opt.build.cells_per_diameter = 8;
  opt.build.nodes = 50;
  const morphology::LabelVolume two = blob_volume([](morphology::LabelVolume& v) {
    for (int k = 11; k < 13; ++k)
      for (int j = 11; j < 13; ++j)
        for (int i = 11; i < 13; ++i) v.labels[size_t(v.index(i, j, k))] = 3;  // a second blob of 8
  });
  const std::string msg = error_of([&] { morphology::import_label_volume(two, opt); });
  EXPECT_MESSAGE_HAS(msg, "label 3");
  EXPECT_MESSAGE_HAS(msg, "2 disconnected parts");
  EXPECT_MESSAGE_HAS(msg, "64, 8 voxels");
  // Diagonal neighbours (26-connectivity) are one part: imported.
  const morphology::LabelVolume diagonal =
      blob_volume([](morphology::LabelVolume& v) { v.labels[size_t(v.index(9, 9, 9))] = 3; });
  std::vector<std::string> warnings;
  EXPECT_EQ(morphology::import_label_volume(diagonal, opt, &warnings).grains.size(), 1u);
  EXPECT_TRUE(warnings.empty());
  // A grain at the -x and +z faces of the image: a warning naming the label and the faces.
  const morphology::LabelVolume cut = blob_volume([](morphology::LabelVolume& v) {
    for (int k = 12; k < 16; ++k)
      for (int j = 2; j < 6; ++j)
        for (int i = 0; i < 4; ++i) v.labels[size_t(v.index(i, j, k))] = 9;
  });
  EXPECT_EQ(morphology::import_label_volume(cut, opt, &warnings).grains.size(), 2u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_MESSAGE_HAS(warnings[0], "label 9 touches the image border (-x, +z)");
}
