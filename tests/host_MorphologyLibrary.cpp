/// \file host_MorphologyLibrary.cpp
/// \brief Morphology library file: bitwise round trip of every array and property,
///        and clear refusals (naming file, key and morphology) of truncated, tampered
///        and wrong-version files.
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
#include "host/morphology/MorphologyLibrary.hpp"

using namespace grainlab;

namespace {

std::string tmp_path(const std::string& name) {
  return ::testing::TempDir() + "grainlab_morph_" + std::to_string(::getpid()) + "_" + name;
}

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

/// A hand-made grain: phi of an ellipsoid-like field on a grid with values that use
/// all mantissa bits, random nodes; properties with awkward (non-round) doubles.
morphology::LevelSetGrain make_grain(std::mt19937_64& rng, std::array<int, 3> dims, const std::string& kind,
                         const std::string& parameters, int nodes) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  morphology::LevelSetGrain g;
  g.kind = kind;
  g.parameters = parameters;
  g.grid.dims = dims;
  g.grid.spacing = 1.0e-5 * (1.0 + 0.1 * u(rng));
  g.grid.origin = {-0.5 * dims[0] * g.grid.spacing, -0.5 * dims[1] * g.grid.spacing + 1e-9 * u(rng),
                   -0.5 * dims[2] * g.grid.spacing};
  g.phi.resize(size_t(g.grid.size()));
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        const Vec3d p = g.grid.point(i, j, k);
        g.phi[size_t(g.grid.index(i, j, k))] = static_cast<float>(
            std::sqrt(p[0] * p[0] + 2 * p[1] * p[1] + 3 * p[2] * p[2]) - 3e-5 + 1e-8 * u(rng));
      }
  for (int n = 0; n < nodes; ++n) g.nodes.push_back({3e-5 * u(rng), 2e-5 * u(rng), 1e-5 * u(rng)});
  g.volume = 4.0 / 3.0 * M_PI * 3e-5 * 2e-5 * 1e-5 * (1 + 1e-3 * u(rng));
  g.principal_inertia = {1e-21 * (1 + u(rng) * 0.1), 2e-21 * (1 + u(rng) * 0.1), 3e-21 * (1 + u(rng) * 0.1)};
  g.bounding_radius = 3e-5 * (1 + 1e-3 * std::abs(u(rng)));
  g.descriptors.equivalent_diameter = 3.63e-5 + 1e-9 * u(rng);
  g.descriptors.surface_area = 5.5e-9 + 1e-12 * u(rng);
  g.descriptors.sphericity = 0.8 + 0.01 * u(rng);
  g.descriptors.elongation = 2.0 / 3.0;
  g.descriptors.flatness = 0.5 + 1e-13;
  g.descriptors.convexity = 1.0 - 1e-16;
  g.descriptors.extents = {6e-5, 4e-5 + 1e-12, 2e-5};
  return g;
}

morphology::MorphologyLibrary make_library() {
  std::mt19937_64 rng(12345);
  morphology::MorphologyLibrary lib;
  // The first grid exceeds 4096 values, so the chunked + deflate write path is covered.
  lib.grains.push_back(make_grain(rng, {20, 18, 16}, "ellipsoid", R"({"a":3e-05,"b":2e-05,"c":1e-05})", 500));
  lib.grains.push_back(
      make_grain(rng, {5, 4, 3}, "voxel", R"({"label":17,"note":"caf\u00e9 \"quoted\""})", 7));
  lib.grains.push_back(make_grain(rng, {2, 2, 2}, "sand", "", 0));  // no nodes, empty parameters
  morphology::SpecimenGrains s;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int g = 0; g < 5; ++g) {
    s.positions.push_back({u(rng), u(rng) * 1e-3, 1e3 + u(rng)});
    std::array<double, 4> q = {u(rng), u(rng), u(rng), u(rng)};
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& c : q) c /= n;
    s.quaternions.push_back(q);
    s.morphology_ids.push_back(g % 2);  // two morphologies shared by five grains
    s.labels.push_back(1000 + 7 * g);
  }
  lib.specimen = s;
  lib.provenance = "host_MorphologyLibrary test\nline two";
  return lib;
}

/// Run f on the file opened read-write (to tamper with it).
template <class F>
void tamper(const std::string& path, F&& f) {
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(id, 0);
  io::h5::Location root(io::h5::Handle(id), path, "/");
  f(root);
}

/// Expect read_morphology_library(path) to throw grainlab::Error whose message
/// contains every one of \p needles.
void expect_read_error(const std::string& path, const std::vector<std::string>& needles) {
  try {
    morphology::read_morphology_library(path);
    ADD_FAILURE() << "expected grainlab::Error reading " << path;
  } catch (const Error& e) {
    for (const std::string& n : needles)
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos)
          << "message lacks '" << n << "': " << e.what();
  }
}

}  // namespace

TEST(MorphologyLibrary, round_trip_is_bitwise_exact) {
  const std::string p = tmp_path("rt.h5");
  const morphology::MorphologyLibrary lib = make_library();
  morphology::write_morphology_library(p, lib);
  const morphology::MorphologyLibrary back = morphology::read_morphology_library(p);
  EXPECT_EQ(back.provenance, lib.provenance);
  ASSERT_EQ(back.grains.size(), lib.grains.size());
  for (size_t m = 0; m < lib.grains.size(); ++m) {
    SCOPED_TRACE(m);
    const morphology::LevelSetGrain &a = lib.grains[m], &b = back.grains[m];
    EXPECT_EQ(b.kind, a.kind);
    EXPECT_EQ(b.parameters, a.parameters);
    EXPECT_TRUE(same_bits(b.grid.origin, a.grid.origin));
    EXPECT_TRUE(same_bits(b.grid.spacing, a.grid.spacing));
    EXPECT_EQ(b.grid.dims, a.grid.dims);
    EXPECT_TRUE(same_bits(b.phi, a.phi));
    EXPECT_TRUE(same_bits(b.nodes, a.nodes));
    EXPECT_TRUE(same_bits(b.volume, a.volume));
    EXPECT_TRUE(same_bits(b.principal_inertia, a.principal_inertia));
    EXPECT_TRUE(same_bits(b.bounding_radius, a.bounding_radius));
    const morphology::ShapeDescriptors &da = a.descriptors, &db = b.descriptors;
    EXPECT_TRUE(same_bits(db.equivalent_diameter, da.equivalent_diameter));
    EXPECT_TRUE(same_bits(db.surface_area, da.surface_area));
    EXPECT_TRUE(same_bits(db.sphericity, da.sphericity));
    EXPECT_TRUE(same_bits(db.elongation, da.elongation));
    EXPECT_TRUE(same_bits(db.flatness, da.flatness));
    EXPECT_TRUE(same_bits(db.convexity, da.convexity));
    EXPECT_TRUE(same_bits(db.extents, da.extents));
  }
  ASSERT_TRUE(back.specimen.has_value());
  EXPECT_TRUE(same_bits(back.specimen->positions, lib.specimen->positions));
  EXPECT_TRUE(same_bits(back.specimen->quaternions, lib.specimen->quaternions));
  EXPECT_EQ(back.specimen->morphology_ids, lib.specimen->morphology_ids);
  EXPECT_EQ(back.specimen->labels, lib.specimen->labels);

  // Without a specimen (and without labels in one) the optional parts stay absent.
  morphology::MorphologyLibrary bare = lib;
  bare.specimen.reset();
  morphology::write_morphology_library(p, bare);
  EXPECT_FALSE(morphology::read_morphology_library(p).specimen.has_value());
  morphology::MorphologyLibrary unlabelled = lib;
  unlabelled.specimen->labels.clear();
  morphology::write_morphology_library(p, unlabelled);
  EXPECT_TRUE(morphology::read_morphology_library(p).specimen->labels.empty());
  std::remove(p.c_str());
}

TEST(MorphologyLibrary, truncated_file_is_refused_with_its_name) {
  const std::string p = tmp_path("full.h5"), t = tmp_path("truncated.h5");
  morphology::write_morphology_library(p, make_library());
  std::ifstream is(p, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(is)), {});
  ASSERT_GT(bytes.size(), 1000u);
  for (size_t keep : {bytes.size() / 2, bytes.size() - 1, size_t(100)}) {
    SCOPED_TRACE(keep);
    std::ofstream(t, std::ios::binary).write(bytes.data(), std::streamsize(keep));
    expect_read_error(t, {t});
  }
  std::remove(p.c_str());
  std::remove(t.c_str());
}

TEST(MorphologyLibrary, wrong_format_or_schema_version_is_refused) {
  const std::string p = tmp_path("version.h5");
  morphology::write_morphology_library(p, make_library());
  tamper(p, [](const io::h5::Location& root) { root.write_attr("schema_version", int64_t(2)); });
  expect_read_error(p, {p, "schema version 2", "version 1"});
  tamper(p, [](const io::h5::Location& root) {
    root.write_attr("schema_version", int64_t(1));
    root.write_attr("format", std::string("grainlab.checkpoint"));
  });
  expect_read_error(p, {p, "grainlab.checkpoint", morphology::kMorphologyFormat});
  std::remove(p.c_str());
}

TEST(MorphologyLibrary, tampered_datasets_are_refused_naming_the_key) {
  const std::string p = tmp_path("tamper.h5");
  const morphology::MorphologyLibrary lib = make_library();
  auto rewrite = [&](auto&& edit, const std::vector<std::string>& needles) {
    morphology::write_morphology_library(p, lib);
    tamper(p, edit);
    expect_read_error(p, needles);
  };
  // A missing dataset.
  rewrite([](const io::h5::Location& r) { H5Ldelete(r.id(), "/morphologies/volume", H5P_DEFAULT); },
          {p, "/morphologies/volume"});
  rewrite([](const io::h5::Location& r) { H5Ldelete(r.id(), "/morphologies/descriptors/extents", H5P_DEFAULT); },
          {p, "/morphologies/descriptors/extents"});
  // A wrong shape.
  rewrite(
      [](const io::h5::Location& r) {
        H5Ldelete(r.id(), "/morphologies/grid_origin", H5P_DEFAULT);
        r.open_group("morphologies").write("grid_origin", std::vector<double>(6, 0.0), {3, 2});
      },
      {p, "/morphologies/grid_origin", "[3, 2]"});
  // Offsets that do not match the concatenated array or the grid dims.
  rewrite(
      [](const io::h5::Location& r) {
        H5Ldelete(r.id(), "/morphologies/grid_offsets", H5P_DEFAULT);
        r.open_group("morphologies").write("grid_offsets", std::vector<int64_t>{0, 5760, 5700, 5828});
      },
      {p, "/morphologies/grid_offsets", "decreases at morphology 1"});
  rewrite(
      [](const io::h5::Location& r) {
        H5Ldelete(r.id(), "/morphologies/grid_offsets", H5P_DEFAULT);
        r.open_group("morphologies").write("grid_offsets", std::vector<int64_t>{0, 5761, 5820, 5828});
      },
      {p, "/morphologies/grid_offsets", "morphology 0", "5761"});
  rewrite(
      [](const io::h5::Location& r) {
        H5Ldelete(r.id(), "/morphologies/node_offsets", H5P_DEFAULT);
        r.open_group("morphologies").write("node_offsets", std::vector<int64_t>{0, 500, 507, 508});
      },
      {p, "/morphologies/node_offsets", "ends at 508"});
  // NaN in phi of morphology 1.
  rewrite(
      [&](const io::h5::Location& r) {
        std::vector<float> phi = r.open_group("morphologies").read<float>("phi");
        phi[20 * 18 * 16 + 7] = std::numeric_limits<float>::quiet_NaN();
        H5Ldelete(r.id(), "/morphologies/phi", H5P_DEFAULT);
        r.open_group("morphologies").write("phi", phi);
      },
      {p, "morphology 1 (kind 'voxel')", "phi[7]", "nan"});
  // Specimen referencing a morphology that does not exist.
  rewrite(
      [](const io::h5::Location& r) {
        H5Ldelete(r.id(), "/specimen/morphology_ids", H5P_DEFAULT);
        r.open_group("specimen").write("morphology_ids", std::vector<int32_t>{0, 1, 3, 0, 1});
      },
      {p, "specimen grain 2", "morphology_ids = 3"});
  std::remove(p.c_str());
}

TEST(MorphologyLibrary, invalid_library_is_not_written) {
  const std::string p = tmp_path("invalid.h5");
  morphology::write_morphology_library(p, make_library());
  morphology::MorphologyLibrary bad = make_library();
  bad.grains[2].phi[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(morphology::write_morphology_library(p, bad), Error);
  bad = make_library();
  bad.specimen->quaternions[4] = {1.0, 0.1, 0.0, 0.0};
  try {
    morphology::write_morphology_library(p, bad);
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("specimen grain 4"), std::string::npos) << e.what();
  }
  bad = make_library();
  bad.grains[0].phi.pop_back();
  EXPECT_THROW(morphology::write_morphology_library(p, bad), Error);
  // The previous, valid file is untouched.
  EXPECT_EQ(morphology::read_morphology_library(p).grains.size(), 3u);
  std::remove(p.c_str());
}
