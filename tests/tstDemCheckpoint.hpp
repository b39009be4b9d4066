/// \file tstDemCheckpoint.hpp
/// \brief DEM checkpoint / restart / clone: a run restarted from a mid-run checkpoint
///        (written to HDF5 and read back) continues bit for bit like the uninterrupted
///        run; checkpoints of another schema version, with a missing group or a wrong
///        shape, an impossible state (NaN, a grain outside the walls, a non-unit
///        quaternion) or a flipped bit (checksum) are refused naming the file and the key; a cloned specimen batch steps
///        every copy bit for bit like the single specimen.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>

#include "host/dem/DemCheckpoint.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/io/Hdf5.hpp"
#include "support/DemPackingSupport.hpp"
#include "support/ScratchDir.hpp"

namespace {

using namespace grainlab;

/// Per-process scratch file (removed at exit: test::process_scratch_dir).
std::string scratch(const std::string& name) {
  return (test::process_scratch_dir("grainlab_ckpt_" + std::string(TEST_EXECSPACE::name())) / name).string();
}

/// Whether runs on this backend are bitwise reproducible (see test::bitwise_backend).
constexpr bool kBitwise = test::bitwise_backend<TEST_EXECSPACE>();
using test::expect_close_to_rounding;

/// The packing with a small skin (lists rebuilt every few steps) and the top wall
/// moving down (wall-driven rebuilds and boundary work).
dem::DemSetup restart_setup() {
  dem::DemSetup s = test::dense_frictional_packing(21);
  s.config.skin = 1e-6;
  return s;
}

TEST(TEST_CATEGORY, dem_restart_from_checkpoint_continues_bitwise) {
  const std::vector<morphology::LevelSetGrain> morph = {test::packing_ellipsoid()};
  const int N = 60;
  dem::DemEngine<TEST_EXECSPACE> a(morph, restart_setup());
  a.set_wall_velocity(5, {0.0, 0.0, -0.2});
  a.run(N);
  const dem::DemEngineState mid = a.save_state();
  const std::string path = scratch("restart.h5");
  dem::write_dem_checkpoint(path, mid, morph);
  const dem::DemCheckpoint ck = dem::read_dem_checkpoint(path);
  ASSERT_EQ(ck.morphologies.size(), 1u);
  // The file round trip is lossless, array by array.
  EXPECT_EQ(test::first_state_difference(mid, ck.state), "");
  dem::DemEngine<TEST_EXECSPACE> b(ck.morphologies, ck.state);
  EXPECT_EQ(test::first_state_difference(mid, b.save_state()), "") << "restore must not alter any array";
  a.run(N);
  b.run(N);
  ASSERT_GT(a.rebuilds(), mid.rebuilds + 5) << "the test needs list rebuilds after the checkpoint";
  ASSERT_GT(a.energies()[0].friction, 0.0) << "the test needs sliding frictional contacts";
  const dem::DemEngineState ea = a.save_state(), eb = b.save_state();
  EXPECT_GT(ea.pair_history.node.size(), 0u);
  if (kBitwise) {
    // Bitwise: positions, orientations, velocities, forces, tallies, lists, histories,
    // results, walls, clock (fixed backend and thread count).
    EXPECT_EQ(test::first_state_difference(ea, eb), "");
    const auto ra = a.energies()[0], rb = b.energies()[0];
    EXPECT_EQ(ra.balance(), rb.balance());
    EXPECT_EQ(ra.residual, rb.residual);
    const auto wa = a.wall_forces(), wb = b.wall_forces();
    for (size_t w = 0; w < wa.size(); ++w)
      for (int d = 0; d < 3; ++d) EXPECT_EQ(wa[w][d], wb[w][d]);
  } else {
    expect_close_to_rounding(ea, eb);
  }
  std::remove(path.c_str());
}

/// Open a checkpoint for writing with the raw HDF5 API (tests tamper with it).
io::h5::Location open_rw(const std::string& path) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  EXPECT_GE(f, 0);
  return io::h5::Location(io::h5::Handle(f), path, "/");
}

std::string read_error(const std::string& path) {
  try {
    dem::read_dem_checkpoint(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(TEST_CATEGORY, dem_checkpoint_of_other_schema_version_or_damaged_is_refused) {
  const std::vector<morphology::LevelSetGrain> morph = {test::packing_ellipsoid()};
  dem::DemEngine<TEST_EXECSPACE> e(morph, restart_setup());
  e.run(5);
  const dem::DemEngineState st = e.save_state();
  const std::string path = scratch("version.h5");
  // Another schema version.
  dem::write_dem_checkpoint(path, st, morph);
  {
    const io::h5::Location root = open_rw(path);
    ASSERT_GE(H5Adelete(root.id(), "schema_version"), 0);
    root.write_attr("schema_version", int64_t(dem::kDemCheckpointSchemaVersion + 1));
  }
  std::string msg = read_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("version"), std::string::npos) << msg;
  // A missing group.
  dem::write_dem_checkpoint(path, st, morph);
  {
    const io::h5::Location root = open_rw(path);
    ASSERT_GE(H5Ldelete(root.id(), "history", H5P_DEFAULT), 0);
  }
  msg = read_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("history"), std::string::npos) << msg;
  // A dataset of the wrong shape.
  dem::write_dem_checkpoint(path, st, morph);
  {
    const io::h5::Location root = open_rw(path);
    const io::h5::Location g = root.open_group("state").open_group("grains");
    ASSERT_GE(H5Ldelete(g.id(), "velocity", H5P_DEFAULT), 0);
    g.write("velocity", std::vector<double>(2 * size_t(st.n_grains()), 0.0), {hsize_t(st.n_grains()), 2});
  }
  msg = read_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("state/grains/velocity"), std::string::npos) << msg;
  // A list whose CRS offsets do not match the pairs (consistency, not just shape).
  dem::write_dem_checkpoint(path, st, morph);
  {
    const io::h5::Location root = open_rw(path);
    const io::h5::Location g = root.open_group("lists").open_group("pairs");
    std::vector<int32_t> row = g.read<int32_t>("row_offset");
    row.back() += 1;
    ASSERT_GE(H5Ldelete(g.id(), "row_offset", H5P_DEFAULT), 0);
    g.write("row_offset", row);
  }
  msg = read_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("lists/pairs/row_offset"), std::string::npos) << msg;
  std::remove(path.c_str());
}

/// Replace dataset `group/name` of the checkpoint at `path` by `values` (same shape), as an
/// external tool that writes no state digest would: the digest attribute is removed, so the
/// read checks the state itself (a file edited with its digest kept is refused as corrupt).
void rewrite(const std::string& path, const std::string& group, const std::string& name,
             const std::vector<double>& values) {
  const io::h5::Location root = open_rw(path);
  {
    const io::h5::Location st = root.open_group("state");
    if (st.has_attr("state_digest")) {
      ASSERT_GE(H5Adelete(st.id(), "state_digest"), 0);
    }
  }
  io::h5::Location g = root.open_group(group.substr(0, group.find('/')));
  if (group.find('/') != std::string::npos) g = g.open_group(group.substr(group.find('/') + 1));
  const std::vector<hsize_t> dims = g.shape(name);
  ASSERT_GE(H5Ldelete(g.id(), name.c_str(), H5P_DEFAULT), 0);
  g.write(name, values, dims);
}

TEST(TEST_CATEGORY, dem_checkpoint_of_schema_2_is_read_with_moments_from_contact_points) {
  // A schema-2 file has no pair first moments: they are filled from the mean contact points
  // (exact for a one-node contact), and the next force evaluation writes exact ones, so the
  // run continues exactly as from the schema-3 file.
  const std::vector<morphology::LevelSetGrain> morph = {test::packing_ellipsoid()};
  dem::DemEngine<TEST_EXECSPACE> e(morph, restart_setup());
  e.run(5);
  const dem::DemEngineState st = e.save_state();
  const std::string path = scratch("schema2.h5");
  dem::write_dem_checkpoint(path, st, morph);
  {
    const io::h5::Location root = open_rw(path);
    ASSERT_GE(H5Adelete(root.id(), "schema_version"), 0);
    root.write_attr("schema_version", int64_t(2));
    const io::h5::Location state = root.open_group("state");
    ASSERT_GE(H5Adelete(state.id(), "state_digest"), 0);  // of the schema-3 arrays
    for (const char* g : {"pair_results", "wall_results"})
      ASSERT_GE(H5Ldelete(state.open_group(g).id(), "moment_first", H5P_DEFAULT), 0);
  }
  const dem::DemCheckpoint old = dem::read_dem_checkpoint(path);
  const auto& r = old.state.pair_results;
  ASSERT_EQ(r.moment_first.size(), st.pair_results.moment_first.size());
  int one_node = 0;
  for (size_t p = 0; p < r.node_count.size(); ++p) {
    if (r.node_count[p] != 1) continue;
    ++one_node;
    for (int k = 0; k < 6; ++k)
      EXPECT_NEAR(r.moment_first[6 * p + k], st.pair_results.moment_first[6 * p + k],
                  1e-12 * (std::fabs(st.pair_results.moment_first[6 * p + k]) + 1e-30));
  }
  std::printf("%d one-node contacts of %zu candidate pairs\n", one_node, r.node_count.size());
  dem::DemEngine<TEST_EXECSPACE> a(morph, st), b(old.morphologies, old.state);
  a.step();
  b.step();
  EXPECT_EQ(test::first_state_difference(a.save_state(), b.save_state()), "");
}

TEST(TEST_CATEGORY, dem_checkpoint_with_impossible_state_or_flipped_bits_is_refused) {
  const std::vector<morphology::LevelSetGrain> morph = {test::packing_ellipsoid()};
  dem::DemEngine<TEST_EXECSPACE> e(morph, restart_setup());
  e.run(5);
  const dem::DemEngineState st = e.save_state();
  ASSERT_FALSE(st.setup.walls.empty());
  const std::string path = scratch("impossible.h5");
  dem::write_dem_checkpoint(path, st, morph);
  EXPECT_EQ(read_error(path), "");  // the sound file reads
  // A NaN position of grain 3.
  std::vector<double> x = st.grains.position;
  x[3 * 3 + 1] = std::numeric_limits<double>::quiet_NaN();
  rewrite(path, "state/grains", "position", x);
  std::string msg = read_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("state/grains/position, grain 3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
  // An infinite velocity of grain 2.
  dem::write_dem_checkpoint(path, st, morph);
  std::vector<double> v = st.grains.velocity;
  v[3 * 2] = std::numeric_limits<double>::infinity();
  rewrite(path, "state/grains", "velocity", v);
  msg = read_error(path);
  EXPECT_NE(msg.find("state/grains/velocity, grain 2:"), std::string::npos) << msg;
  // Grain 5 moved 1 m behind wall 0 (along its inward normal).
  dem::write_dem_checkpoint(path, st, morph);
  x = st.grains.position;
  for (int a = 0; a < 3; ++a) x[3 * 5 + a] = st.wall_point[size_t(a)] - st.setup.walls[0].normal[size_t(a)];
  rewrite(path, "state/grains", "position", x);
  msg = read_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("state/grains/position, grain 5:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("outside wall"), std::string::npos) << msg;
  // A quaternion of norm 1.001 (grain 4): refused, not renormalised; 1 + 1e-9 is accepted.
  dem::write_dem_checkpoint(path, st, morph);
  std::vector<double> q = st.grains.orientation;
  for (int a = 0; a < 4; ++a) q[4 * 4 + size_t(a)] *= 1.001;
  rewrite(path, "state/grains", "orientation", q);
  msg = read_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("state/grains/orientation, grain 4:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("norm 1.001"), std::string::npos) << msg;
  dem::write_dem_checkpoint(path, st, morph);
  q = st.grains.orientation;
  for (int a = 0; a < 4; ++a) q[4 * 4 + size_t(a)] *= 1.0 + 1e-9;
  rewrite(path, "state/grains", "orientation", q);
  EXPECT_EQ(read_error(path), "");
  // A chunk zeroed together with its Fletcher32 checksum passes the filter (the checksum of
  // zeros is zero); the state digest is what refuses it. Zeroing is done through HDF5 here
  // (a rewrite that keeps the digest attribute), which is the same state change.
  dem::write_dem_checkpoint(path, st, morph);
  {
    const io::h5::Location root = open_rw(path);
    const io::h5::Location g = root.open_group("state").open_group("grains");
    const std::vector<hsize_t> dims = g.shape("angular_velocity");
    ASSERT_GE(H5Ldelete(g.id(), "angular_velocity", H5P_DEFAULT), 0);
    g.write("angular_velocity", std::vector<double>(st.grains.angular_velocity.size(), 0.0), dims);
  }
  msg = read_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not match its digest"), std::string::npos) << msg;
  // One flipped bit in the stored bytes of state/grains/velocity: the Fletcher32 checksum.
  dem::write_dem_checkpoint(path, st, morph);
  haddr_t address = 0;
  hsize_t bytes = 0;
  {
    const io::h5::Location root = io::h5::open_file(path);
    const hid_t ds = H5Dopen2(root.open_group("state").open_group("grains").id(), "velocity", H5P_DEFAULT);
    ASSERT_GE(ds, 0);
    const hid_t space = H5Dget_space(ds);
    unsigned mask = 0;
    hsize_t offset[2] = {0, 0};
    ASSERT_GE(H5Dget_chunk_info(ds, space, 0, offset, &mask, &address, &bytes), 0);
    H5Sclose(space);
    H5Dclose(ds);
  }
  ASSERT_GT(bytes, 16u);
  {
    std::FILE* f = std::fopen(path.c_str(), "r+b");
    ASSERT_NE(f, nullptr);
    const long at = static_cast<long>(address + bytes / 2);
    ASSERT_EQ(std::fseek(f, at, SEEK_SET), 0);
    const int c = std::fgetc(f);
    ASSERT_NE(c, EOF);
    ASSERT_EQ(std::fseek(f, at, SEEK_SET), 0);
    std::fputc(c ^ 0x10, f);
    ASSERT_EQ(std::fclose(f), 0);
  }
  msg = read_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("state/grains/velocity"), std::string::npos) << msg;
  EXPECT_NE(msg.find("checksum"), std::string::npos) << msg;
  std::remove(path.c_str());
}

/// Rows [r0, r0 + n) of a flat array with `cols` columns.
template <class T>
std::vector<T> rows(const std::vector<T>& v, size_t r0, size_t n, size_t cols) {
  return std::vector<T>(v.begin() + r0 * cols, v.begin() + (r0 + n) * cols);
}

/// Copy c (grains [g0, g0 + n)) of a cloned batch equals the single run bit for bit.
void expect_copy_bitwise(const dem::DemEngineState& sb, const dem::DemEngineState& s1, size_t g0, size_t n, int c) {
  EXPECT_TRUE(test::same_bits(rows(sb.grains.position, g0, n, 3), s1.grains.position)) << "copy " << c;
  EXPECT_TRUE(test::same_bits(rows(sb.grains.orientation, g0, n, 4), s1.grains.orientation)) << "copy " << c;
  EXPECT_TRUE(test::same_bits(rows(sb.grains.velocity, g0, n, 3), s1.grains.velocity)) << "copy " << c;
  EXPECT_TRUE(test::same_bits(rows(sb.grains.angular_velocity, g0, n, 3), s1.grains.angular_velocity))
      << "copy " << c;
  EXPECT_TRUE(test::same_bits(rows(sb.grains.force, g0, n, 3), s1.grains.force)) << "copy " << c;
  EXPECT_TRUE(test::same_bits(rows(sb.grains.torque, g0, n, 3), s1.grains.torque)) << "copy " << c;
  EXPECT_TRUE(test::same_bits(rows(sb.grains.dissipated_friction, g0, n, 1), s1.grains.dissipated_friction))
      << "copy " << c;
  EXPECT_TRUE(test::same_bits(rows(sb.grains.work_boundary, g0, n, 1), s1.grains.work_boundary))
      << "copy " << c;
}

TEST(TEST_CATEGORY, dem_cloned_specimens_step_bitwise_like_the_original) {
  const std::vector<morphology::LevelSetGrain> morph = {test::packing_ellipsoid()};
  dem::DemEngine<TEST_EXECSPACE> one(morph, restart_setup());
  one.set_wall_velocity(5, {0.0, 0.0, -0.2});
  one.run(30);  // a state with contacts, histories and moved walls
  const int copies = 3, K = 30;
  const dem::DemEngineState batch_state = dem::clone_specimen(one.save_state(), 0, copies);
  dem::DemEngine<TEST_EXECSPACE> batch(morph, batch_state);
  ASSERT_EQ(batch.n_specimens(), copies);
  ASSERT_EQ(batch.n_grains(), copies * one.n_grains());
  ASSERT_EQ(batch.n_pairs(), copies * one.n_pairs());
  const int rebuilds0 = one.rebuilds();
  one.run(K);
  batch.run(K);
  ASSERT_GT(one.rebuilds(), rebuilds0) << "the test needs list rebuilds after cloning";
  const dem::DemEngineState s1 = one.save_state(), sb = batch.save_state();
  const size_t n = size_t(one.n_grains());
  for (int c = 0; c < copies; ++c) {
    const size_t g0 = size_t(c) * n;
    if (!kBitwise) {  // atomic force scatter: copies agree to rounding (see expect_close_to_rounding)
      EXPECT_LT(test::max_abs_difference(rows(sb.grains.position, g0, n, 3), s1.grains.position), 1e-12);
      EXPECT_LT(test::max_abs_difference(rows(sb.grains.velocity, g0, n, 3), s1.grains.velocity), 1e-8);
    } else {
      expect_copy_bitwise(sb, s1, g0, n, c);
    }
  }
  const auto e1 = one.energies()[0];
  const auto eb = batch.energies();
  ASSERT_EQ(eb.size(), size_t(copies));
  for (int c = 0; c < copies && kBitwise; ++c) {
    EXPECT_EQ(eb[c].kinetic(), e1.kinetic()) << "copy " << c;
    EXPECT_EQ(eb[c].elastic, e1.elastic) << "copy " << c;
    EXPECT_EQ(eb[c].residual, e1.residual) << "copy " << c;
  }
  EXPECT_THROW(dem::clone_specimen(s1, 1, 2), Error);  // no specimen 1
}

// Batched campaigns (issue #25 item 7): copies of a wall-bounded specimen, each with its
// own wall motion, evolve as each would alone (bit for bit on host backends).
TEST(TEST_CATEGORY, dem_cloned_specimens_on_different_wall_paths_equal_each_alone) {
  const std::vector<morphology::LevelSetGrain> morph = {test::packing_ellipsoid()};
  dem::DemEngine<TEST_EXECSPACE> prep(morph, restart_setup());
  prep.set_wall_velocity(5, {0.0, 0.0, -0.2});
  prep.run(30);
  const dem::DemEngineState base = prep.save_state();
  const int nw = static_cast<int>(base.setup.walls.size());
  // Per copy: the velocities of the top wall (5) and of the +x wall (1).
  const std::vector<std::array<Vec3d, 2>> paths = {{Vec3d{0, 0, -0.2}, Vec3d{0, 0, 0}},
                                                   {Vec3d{0, 0, -0.4}, Vec3d{-0.1, 0, 0}},
                                                   {Vec3d{0, 0, 0.1}, Vec3d{0.05, 0, 0}}};
  const int copies = static_cast<int>(paths.size()), K = 40;
  dem::DemEngine<TEST_EXECSPACE> batch(morph, dem::clone_specimen(base, 0, copies));
  for (int c = 0; c < copies; ++c) {
    batch.set_wall_velocity(c * nw + 5, paths[c][0]);
    batch.set_wall_velocity(c * nw + 1, paths[c][1]);
  }
  batch.run(K);
  const dem::DemEngineState sb = batch.save_state();
  const std::vector<dem::DemEnergyReport> eb = batch.energies();
  const size_t n = size_t(base.n_grains());
  // The paths took the copies apart, else this tests nothing.
  ASSERT_GT(test::max_abs_difference(rows(sb.grains.position, 0, n, 3), rows(sb.grains.position, n, n, 3)), 1e-9);
  for (int c = 0; c < copies; ++c) {
    dem::DemEngine<TEST_EXECSPACE> alone(morph, base);
    alone.set_wall_velocity(5, paths[c][0]);
    alone.set_wall_velocity(1, paths[c][1]);
    alone.run(K);
    const dem::DemEngineState s1 = alone.save_state();
    std::printf("copy %d: %d list rebuilds alone, %d in the batch\n", c, s1.rebuilds, sb.rebuilds);
    const size_t g0 = size_t(c) * n;
    EXPECT_TRUE(test::same_bits(rows(sb.wall_point, size_t(c) * nw, nw, 3), s1.wall_point)) << "copy " << c;
    if (!kBitwise) {  // atomic force scatter: copies agree to rounding (see expect_close_to_rounding)
      EXPECT_LT(test::max_abs_difference(rows(sb.grains.position, g0, n, 3), s1.grains.position), 1e-12);
      EXPECT_LT(test::max_abs_difference(rows(sb.grains.velocity, g0, n, 3), s1.grains.velocity), 1e-8);
      continue;
    }
    expect_copy_bitwise(sb, s1, g0, n, c);
    EXPECT_EQ(eb[c].residual, alone.energies()[0].residual) << "copy " << c;
  }
}

}  // namespace
