/// \file host_Io.cpp
/// \brief Atomic writes, the HDF5 layer (round trip, schema refusal, corrupt files),
///        the PNG encoder and the mesh renderer.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "host/common/Error.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/io/Hdf5.hpp"
#include "host/io/Png.hpp"
#include "host/viz/MeshRender.hpp"

using namespace grainlab;

namespace {
std::string tmp_path(const std::string& name) {
  return ::testing::TempDir() + "grainlab_io_" + std::to_string(::getpid()) + "_" + name;
}
std::string slurp(const std::string& p) {
  std::ifstream is(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(is), {});
}
}  // namespace

TEST(AtomicFile, uncommitted_write_leaves_previous_file_intact) {
  const std::string p = tmp_path("atomic.txt");
  io::write_text_file_atomic(p, "first");
  {
    io::AtomicFile f(p);
    std::ofstream(f.temp_path()) << "partial second version";
    // no commit: simulates a crash/exception during the write
  }
  EXPECT_EQ(slurp(p), "first");
  std::ifstream leftover(p + ".tmp-" + std::to_string(::getpid()));
  EXPECT_FALSE(leftover.good()) << "temporary file must be removed";
  io::write_text_file_atomic(p, "second");
  EXPECT_EQ(slurp(p), "second");
  std::remove(p.c_str());
}

TEST(Hdf5, round_trip_is_exact_and_schema_is_checked) {
  const std::string p = tmp_path("rt.h5");
  std::vector<double> d = {1.0, -2.5, 3.141592653589793, 1e-300};
  std::vector<float> f(10000);
  for (size_t i = 0; i < f.size(); ++i) f[i] = 0.001f * static_cast<float>(i) - 3.0f;  // chunked+deflate path
  std::vector<int32_t> ids = {7, 8, 9, -1, 0, 5};
  {
    auto root = io::h5::create_file(p);
    io::h5::write_schema(root, "grainlab.test", 3);
    auto g = root.create_group("grp");
    g.write("d", d);
    g.write("f", f, {100, 100});
    g.write("ids", ids, {2, 3});
    g.write_attr("name", std::string("hello"));
    g.write_attr("pi", 3.25);
  }
  auto root = io::h5::open_file(p);
  EXPECT_NO_THROW(io::h5::check_schema(root, "grainlab.test", 3));
  EXPECT_THROW(io::h5::check_schema(root, "grainlab.test", 4), Error);
  EXPECT_THROW(io::h5::check_schema(root, "grainlab.other", 3), Error);
  auto g = root.open_group("grp");
  std::vector<hsize_t> dims;
  EXPECT_EQ(g.read<double>("d"), d);
  EXPECT_EQ(g.read<float>("f", &dims), f);
  EXPECT_EQ(dims, (std::vector<hsize_t>{100, 100}));
  EXPECT_EQ(g.read<int32_t>("ids", &dims), ids);
  EXPECT_EQ(g.read_attr_string("name"), "hello");
  EXPECT_EQ(g.read_attr_double("pi"), 3.25);
  try {
    g.read<double>("missing");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/grp/missing"), std::string::npos) << e.what();
  }
  std::remove(p.c_str());
}

TEST(Hdf5, truncated_and_foreign_files_are_refused_with_their_name) {
  const std::string p = tmp_path("trunc.h5");
  {
    auto root = io::h5::create_file(p);
    io::h5::write_schema(root, "grainlab.test", 1);
    root.write("big", std::vector<double>(50000, 1.0));
  }
  std::string bytes = slurp(p);
  io::write_text_file_atomic(p, bytes.substr(0, bytes.size() / 3));
  try {
    auto root = io::h5::open_file(p);
    root.read<double>("big");
    FAIL() << "expected an error for a truncated file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
  io::write_text_file_atomic(p, "this is not HDF5");
  EXPECT_THROW(io::h5::open_file(p), Error);
  EXPECT_THROW(io::h5::open_file(p + ".does-not-exist"), Error);
  std::remove(p.c_str());
}

namespace {
/// Run `write` in a forked child whose file size limit is `limit` bytes (SIGXFSZ ignored,
/// so write() fails with EFBIG as on a full disk). The child exits 4 when `write` throws
/// grainlab::IoError (its message goes to stderr), 0 when it returns, 5 on another
/// exception; a crash (also in the exit handlers) shows as a signal. Returns the wait status.
template <class F>
int in_limited_child(rlim_t limit, F&& write) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit rl{limit, limit};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    int code = 0;
    try {
      write();
    } catch (const IoError& e) {
      std::fprintf(stderr, "child: %s\n", e.what());
      code = 4;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "child: unexpected %s\n", e.what());
      code = 5;
    }
    std::exit(code);  // runs the exit handlers (HDF5's must not crash on the failed file)
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

void write_big_h5(const std::string& path, size_t values) {
  io::AtomicFile file(path);
  io::h5::Location root = io::h5::create_file(file.temp_path());
  io::h5::write_schema(root, "grainlab.test", 1);
  std::vector<double> v(values);
  for (size_t i = 0; i < values; ++i) v[i] = std::sin(double(i));  // incompressible
  root.write("big", v);
  root.close();
  file.commit();
}
}  // namespace

TEST(AtomicFile, failed_hdf5_write_leaves_previous_file_and_exits_cleanly) {
  const std::string p = tmp_path("limited.h5");
  write_big_h5(p, 100);
  const std::string before = slurp(p);
  // The dataset (800 kB) exceeds the 64 kB limit: the write or the close fails.
  const int status = in_limited_child(64 * 1024, [&] { write_big_h5(p, 100000); });
  ASSERT_TRUE(WIFEXITED(status)) << "child ended by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 4);
  EXPECT_EQ(slurp(p), before) << "the previous file must be byte-identical";
  EXPECT_FALSE(std::filesystem::exists(p + ".tmp-" + std::to_string(::getpid())));
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(p).parent_path()))
    EXPECT_EQ(entry.path().string().find(p + ".tmp-"), std::string::npos) << entry.path();
  // Text files through write_text_file_atomic: the same.
  const std::string t = tmp_path("limited.txt");
  io::write_text_file_atomic(t, "good");
  const int text_status =
      in_limited_child(4096, [&] { io::write_text_file_atomic(t, std::string(100000, 'x')); });
  ASSERT_TRUE(WIFEXITED(text_status));
  EXPECT_EQ(WEXITSTATUS(text_status), 4);
  EXPECT_EQ(slurp(t), "good");
  // Within the limit the same child writes and exits 0.
  EXPECT_EQ(in_limited_child(64 * 1024 * 1024, [&] { write_big_h5(p, 1000); }), 0);
  std::remove(p.c_str());
  std::remove(t.c_str());
}

TEST(Hdf5, datasets_carry_a_checksum_and_a_flipped_byte_is_refused) {
  const std::string p = tmp_path("checksum.h5");
  {
    auto root = io::h5::create_file(p);
    io::h5::write_schema(root, "grainlab.test", 1);
    root.write("small", std::vector<int32_t>{1, 2, 3});
    root.write("values", std::vector<double>(64, 1234.5678));
    root.write("empty", std::vector<double>{});
    root.close();
  }
  {
    auto root = io::h5::open_file(p);
    for (const char* name : {"small", "values"}) {
      const hid_t ds = H5Dopen2(root.id(), name, H5P_DEFAULT);
      const hid_t dcpl = H5Dget_create_plist(ds);
      unsigned flags = 0;
      size_t nelmts = 0;
      unsigned config = 0;
      EXPECT_GE(H5Pget_filter_by_id2(dcpl, H5Z_FILTER_FLETCHER32, &flags, &nelmts, nullptr, 0, nullptr, &config),
                0)
          << name << " has no Fletcher32 filter";
      H5Pclose(dcpl);
      H5Dclose(ds);
    }
    EXPECT_TRUE(root.read<double>("empty").empty());
  }
  // Flip one byte of the stored values (found by their bit pattern).
  std::string bytes = slurp(p);
  const double marker = 1234.5678;
  const std::string pattern(reinterpret_cast<const char*>(&marker), sizeof marker);
  const size_t at = bytes.find(pattern);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 3] = static_cast<char>(bytes[at + 3] ^ 0x01);
  {
    std::ofstream os(p, std::ios::binary | std::ios::trunc);
    os << bytes;
  }
  try {
    io::h5::open_file(p).read<double>("values");
    FAIL() << "a flipped byte must be detected";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p + ":/values"), std::string::npos) << msg;
    EXPECT_NE(msg.find("checksum"), std::string::npos) << msg;
  }
  std::remove(p.c_str());
}

TEST(Png, encodes_a_valid_image) {
  io::RgbImage img(5, 3, 10, 20, 30);
  img.set(4, 2, 255, 0, 128);
  const std::vector<uint8_t> png = io::encode_png(img);
  ASSERT_GT(png.size(), 8u + 25u);
  EXPECT_EQ(std::vector<uint8_t>(png.begin(), png.begin() + 8),
            (std::vector<uint8_t>{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}));
  // IHDR: width 5, height 3, 8-bit RGB.
  EXPECT_EQ(png[16 + 3], 5);
  EXPECT_EQ(png[20 + 3], 3);
  EXPECT_EQ(png[24], 8);
  EXPECT_EQ(png[25], 2);
  // Decompress IDAT and compare with the filter-0 scanlines.
  const size_t idat = 8 + 25;
  const uint32_t len = (png[idat] << 24) | (png[idat + 1] << 16) | (png[idat + 2] << 8) | png[idat + 3];
  ASSERT_EQ(std::string(png.begin() + idat + 4, png.begin() + idat + 8), "IDAT");
  std::vector<uint8_t> raw(3 * (3 * 5 + 1));
  uLongf rawlen = raw.size();
  ASSERT_EQ(uncompress(raw.data(), &rawlen, png.data() + idat + 8, len), Z_OK);
  ASSERT_EQ(rawlen, raw.size());
  EXPECT_EQ(raw[0], 0);
  EXPECT_EQ(raw[1], 10);
  EXPECT_EQ(raw[2 * 16 + 1 + 3 * 4], 255);
  EXPECT_EQ(raw[2 * 16 + 1 + 3 * 4 + 2], 128);
}

TEST(MeshRender, square_facing_the_camera_covers_the_centre_only) {
  // A unit square at the origin in the x-z plane, camera on -y looking at it.
  viz::RenderMesh m;
  m.vertices = {{-0.5, 0, -0.5}, {0.5, 0, -0.5}, {0.5, 0, 0.5}, {-0.5, 0, 0.5}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.color = {200, 0, 0};
  viz::Camera cam;
  cam.eye = {0, -4, 0};
  cam.target = {0, 0, 0};
  cam.fov_deg = 30;  // half-height at distance 4: 4 tan 15deg = 1.07 > 0.5
  const io::RgbImage img = viz::render_meshes({m}, cam, 64, 64);
  const uint8_t* centre = &img.rgb[3 * (32 * 64 + 32)];
  EXPECT_GT(centre[0], 100);
  EXPECT_EQ(centre[1], 0);
  const uint8_t* corner = &img.rgb[0];
  EXPECT_GT(corner[1], 200) << "corner must show the background";
}
