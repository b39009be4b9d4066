/// \file host_DdDataSet.cpp
/// \brief Material data set files: round trip with provenance and trajectory order,
///        appending to extendible trajectories, streamed writing and chunked reading
///        (bitwise the in-memory results), and the refusal of bad files (schema version,
///        NaN naming trajectory/row/column, shapes, columns).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "ddsolver/core/DataPoints.hpp"
#include "ddsolver/synthetic/ElasticGrid.hpp"
#include "ddsolver/synthetic/Synthetic.hpp"
#include "host/common/Error.hpp"
#include "host/io/Hdf5.hpp"
#include "host/io/Hdf5Append.hpp"
#include "host/io/MaterialDataSet.hpp"
#include "support/ErrorTestSupport.hpp"

using namespace grainlab;
using namespace grainlab::dd;

namespace {
std::string tmp_path(const std::string& name) {
  return ::testing::TempDir() + "grainlab_dd_" + std::to_string(::getpid()) + "_" + name;
}
using test::expect_error_containing;
// Bitwise equal data points (values, history columns, trajectories, rows).
void expect_same_points(const DataPoints& d, const DataPoints& ref, int64_t block) {
  EXPECT_EQ(d.n, ref.n) << block;
  EXPECT_EQ(d.eps, ref.eps) << block;
  EXPECT_EQ(d.sig, ref.sig) << block;
  EXPECT_EQ(d.A, ref.A) << block;
  EXPECT_EQ(d.D, ref.D) << block;
  EXPECT_EQ(d.trajectory, ref.trajectory) << block;
  EXPECT_EQ(d.row, ref.row) << block;
  EXPECT_EQ(d.trajectory_names, ref.trajectory_names) << block;
}
io::MaterialDataSet small() {
  J2Parameters p;
  Vec6 d = Vec6::Zero();
  d[5] = 1.0;  // simple shear (Mandel sqrt2*12)
  io::MaterialDataSet ds = j2_cycle_dataset(p, d, {3e-3, 1e-3}, 5e-4);
  ds.provenance.emplace_back("source", "unit test");
  return ds;
}
}  // namespace

TEST(DdDataSet, round_trip_keeps_columns_values_order_and_provenance) {
  const std::string p = tmp_path("rt.h5");
  io::MaterialDataSet ds = small();
  ds.trajectories[0].name = "zeta";  // not alphabetical: order must survive
  ds.trajectories[1].name = "alpha";
  io::write_material_dataset(p, ds);
  const io::MaterialDataSet r = io::read_material_dataset(p);
  EXPECT_EQ(r.columns, ds.columns);
  ASSERT_EQ(r.trajectories.size(), 2u);
  EXPECT_EQ(r.trajectories[0].name, "zeta");
  EXPECT_EQ(r.trajectories[1].name, "alpha");
  EXPECT_EQ(r.trajectories[0].values, ds.trajectories[0].values);  // bitwise (float64)
  EXPECT_EQ(r.total_rows(), ds.total_rows());
  bool found = false;
  for (const auto& a : r.provenance) found = found || (a.first == "source" && a.second == "unit test");
  EXPECT_TRUE(found);
  bool peak = false;
  for (const auto& a : r.trajectories[0].attributes) peak = peak || a.first == "peak";
  EXPECT_TRUE(peak);
  std::remove(p.c_str());
}

TEST(DdDataSet, append_extends_trajectories_in_place) {
  const std::string p = tmp_path("append.h5");
  io::MaterialDataSet ds = small();
  io::write_material_dataset(p, ds);
  const size_t nc = ds.columns.size();
  const std::vector<double> extra(ds.trajectories[1].values.begin(),
                                  ds.trajectories[1].values.begin() + 2 * nc);
  const int64_t before = ds.rows(0);
  EXPECT_EQ(io::append_material_rows(p, ds.trajectories[0].name, extra), before + 2);
  EXPECT_EQ(io::append_material_rows(p, "new_run", extra, {{"specimen", "7"}}), 2);
  EXPECT_EQ(io::append_material_rows(p, "new_run", extra), 4);
  const io::MaterialDataSet r = io::read_material_dataset(p);
  ASSERT_EQ(r.trajectories.size(), 3u);
  EXPECT_EQ(r.rows(0), before + 2);
  EXPECT_EQ(r.trajectories[2].name, "new_run");
  EXPECT_EQ(r.rows(2), 4);
  EXPECT_EQ(r.trajectories[0].values[static_cast<size_t>(before) * nc + 3], extra[3]);
  // Not whole rows / NaN rows are refused before anything is written.
  expect_error_containing([&] { io::append_material_rows(p, "new_run", std::vector<double>(nc + 1, 0.0)); },
                          "not whole rows");
  std::vector<double> nan_row(nc, 0.0);
  nan_row[7] = std::numeric_limits<double>::quiet_NaN();
  expect_error_containing([&] { io::append_material_rows(p, "new_run", nan_row); },
                          "trajectory 'new_run' row 4 column 'sig_2'");
  EXPECT_EQ(io::read_material_dataset(p).rows(2), 4);
  std::remove(p.c_str());
}

TEST(DdDataSet, streamed_data_points_equal_the_in_memory_gather_for_any_block_size) {
  // The streaming read (only the needed columns, block by block) must give exactly the
  // arrays of read + gather: same values (bitwise), trajectories, rows, for blocks smaller
  // than, equal to and larger than a trajectory, with energy history columns.
  const std::string p = tmp_path("stream.h5");
  const io::MaterialDataSet ds = small();
  io::write_material_dataset(p, ds);
  HistorySpec h;
  h.mode = HistoryMode::Energy;
  const Metric m = Metric::isotropic(2e9, 0.3);
  const DataPoints ref = gather_data_points(io::read_material_dataset(p), h, m, "ref");
  for (const int64_t block : {int64_t(1), int64_t(7), ds.rows(0), int64_t(1) << 16})
    expect_same_points(read_data_points(p, h, m, block), ref, block);
  // A non-finite value deep in a trajectory is named by trajectory, row and column; a
  // missing history column by name.
  {
    io::h5::Location root = io::h5::open_file_rw(p);
    io::h5::Location g = root.open_group("trajectories").open_group(ds.trajectories[1].name);
    std::vector<double> row(ds.columns.size(), 1.0);
    row[7] = std::numeric_limits<double>::quiet_NaN();
    io::h5::append_rows(g, "states", row);
  }
  expect_error_containing(
      [&] { read_data_points(p, h, m, 5); },
      "trajectory '" + ds.trajectories[1].name + "' row " + std::to_string(ds.rows(1)) + " column 'sig_2'");
  h.free_energy_column = "no_such_column";
  expect_error_containing([&] { read_data_points(p, h, m, 5); }, "no_such_column");
  std::remove(p.c_str());
}

TEST(DdDataSet, streamed_grid_file_reads_back_over_several_hdf5_chunks) {
  // 17^3 = 4913 rows: five HDF5 chunks of 1024 rows. The streamed generator (blocks of 1000
  // rows, not aligned with the chunks) must write the same rows and provenance as the
  // in-memory generator, bitwise; the chunked reader must give the same data points as the
  // in-memory gather for blocks below, at and across the chunk size.
  const std::string p = tmp_path("grid.h5");
  const Mat6 C = isotropic_stiffness_young(100e6, 0.3);
  const std::vector<int> comps{0, 1, 5};
  const std::vector<double> lo{-1e-3, -2e-3, -5e-4}, hi{2e-3, 1e-3, 5e-4};
  const ElasticGrid grid(C, comps, lo, hi, 17);
  EXPECT_EQ(write_elastic_grid_dataset(p, grid, {{"young", "1e+08"}}, 1000), 4913);
  io::MaterialDataSet mem = elastic_grid_dataset(C, comps, lo, hi, 17);
  mem.provenance.emplace_back("young", "1e+08");
  const io::MaterialDataSet file = io::read_material_dataset(p);
  EXPECT_EQ(file.columns, mem.columns);
  ASSERT_EQ(file.trajectories.size(), 1u);
  EXPECT_EQ(file.trajectories[0].name, "grid");
  EXPECT_EQ(file.trajectories[0].values, mem.trajectories[0].values);  // bitwise (float64)
  auto sorted = [](io::Attributes a) {
    std::sort(a.begin(), a.end());
    return a;
  };
  EXPECT_EQ(sorted(file.provenance), sorted(mem.provenance));
  const HistorySpec none;
  const Metric m = Metric::isotropic(100e6, 0.3);
  const DataPoints ref = gather_data_points(mem, none, m, "ref");
  for (const int64_t block : {int64_t(1000), int64_t(1024), int64_t(3000), int64_t(1) << 16})
    expect_same_points(read_data_points(p, none, m, block), ref, block);
  // A NaN in the fourth chunk (row 3500, inside the reader's fourth block of 1000) is
  // refused naming the file, the trajectory, the row and the column.
  {
    io::h5::Location root = io::h5::open_file_rw(p);
    io::h5::Location g = root.open_group("trajectories").open_group("grid");
    io::h5::Handle ds(H5Dopen2(g.id(), "states", H5P_DEFAULT));
    io::h5::Handle fspace(H5Dget_space(ds.id()));
    const hsize_t start[2] = {3500, 7}, count[2] = {1, 1};
    H5Sselect_hyperslab(fspace.id(), H5S_SELECT_SET, start, nullptr, count, nullptr);
    io::h5::Handle mspace(H5Screate_simple(2, count, nullptr));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    ASSERT_GE(H5Dwrite(ds.id(), H5T_NATIVE_DOUBLE, mspace.id(), fspace.id(), H5P_DEFAULT, &nan), 0);
  }
  expect_error_containing([&] { read_data_points(p, none, m, 1000); },
                          "material data set '" + p + "': trajectory 'grid' row 3500 column 'sig_2'");
  std::remove(p.c_str());
}

TEST(DdDataSet, streamed_writer_refuses_bad_rows_and_leaves_no_file) {
  // Validation as write_material_dataset: whole finite rows, named by trajectory and row
  // (counted across blocks); without commit nothing appears at the target path.
  const std::string p = tmp_path("refused.h5");
  std::remove(p.c_str());
  const io::MaterialDataSet ds = small();
  const size_t nc = ds.columns.size();
  {
    io::MaterialDataSetWriter w(p, ds.columns, ds.provenance);
    w.begin_trajectory("run-1");
    w.append_rows(std::vector<double>(3 * nc, 0.0));
    std::vector<double> block(2 * nc, 0.0);
    block[nc + 2] = std::numeric_limits<double>::infinity();
    expect_error_containing([&] { w.append_rows(block); }, "trajectory 'run-1' row 4 column 'eps_3'");
    expect_error_containing([&] { w.append_rows(std::vector<double>(nc + 1, 0.0)); }, "not whole rows");
    expect_error_containing([&] { w.begin_trajectory("run-1"); }, "appears twice");
  }
  EXPECT_EQ(std::fopen(p.c_str(), "rb"), nullptr);
  expect_error_containing([&] { io::MaterialDataSetWriter(p, {"eps_1", "eps_1"}, {}); }, "appears twice");
}

TEST(DdDataSet, bad_files_are_refused_with_clear_messages) {
  const std::string p = tmp_path("bad.h5");
  io::MaterialDataSet ds = small();
  // NaN written by another tool (bypassing the writer's validation).
  io::write_material_dataset(p, ds);
  {
    io::h5::Location root = io::h5::open_file_rw(p);
    io::h5::Location g = root.open_group("trajectories").open_group(ds.trajectories[1].name);
    std::vector<double> row(ds.columns.size(), 1.0);
    row[2] = std::numeric_limits<double>::infinity();
    io::h5::append_rows(g, "states", row);
  }
  expect_error_containing(
      [&] { io::read_material_dataset(p); },
      "trajectory '" + ds.trajectories[1].name + "' row " + std::to_string(ds.rows(1)) + " column 'eps_3'");
  // Unknown schema version.
  io::write_material_dataset(p, ds);
  {
    io::h5::Location root = io::h5::open_file_rw(p);
    root.write_attr("schema_version", int64_t(99));
  }
  expect_error_containing([&] { io::read_material_dataset(p); }, "schema version 99");
  // Another grainlab format.
  {
    io::h5::Location root = io::h5::create_file(p);
    io::h5::write_schema(root, "grainlab-morphology-library", 1);
  }
  expect_error_containing([&] { io::read_material_dataset(p); }, "expected 'grainlab-material-dataset'");
  // Shape that does not match the column list.
  io::write_material_dataset(p, ds);
  {
    io::h5::Location root = io::h5::open_file_rw(p);
    root.write_attr("columns", std::string("eps_1,eps_2"));
  }
  expect_error_containing([&] { io::read_material_dataset(p); }, "expected rows x 2");
  // Writer-side validation: duplicate and invalid column names.
  io::MaterialDataSet dup = ds;
  dup.columns[1] = "eps_1";
  expect_error_containing([&] { io::write_material_dataset(p, dup); }, "appears twice");
  io::MaterialDataSet badname = ds;
  badname.columns[0] = "eps 1";
  expect_error_containing([&] { io::write_material_dataset(p, badname); }, "invalid column name");
  expect_error_containing([&] { io::read_material_dataset(tmp_path("missing.h5")); }, "no such file");
  std::remove(p.c_str());
}

TEST(DdDataSet, extendible_dataset_primitive) {
  const std::string p = tmp_path("ext.h5");
  {
    io::h5::Location root = io::h5::create_file(p);
    io::h5::create_extendible_rows(root, "x", 3, {}, 4);
    EXPECT_TRUE(io::h5::is_extendible(root, "x"));
    EXPECT_EQ(io::h5::append_rows(root, "x", {1, 2, 3, 4, 5, 6}), 2);
    EXPECT_EQ(io::h5::append_rows(root, "x", {7, 8, 9}), 3);
    root.write<double>("fixed", {1, 2, 3, 4}, {2, 2});
    EXPECT_FALSE(io::h5::is_extendible(root, "fixed"));
    EXPECT_THROW(io::h5::append_rows(root, "fixed", {1, 2}), Error);
  }
  io::h5::Location r = io::h5::open_file(p);
  std::vector<hsize_t> dims;
  EXPECT_EQ(r.read<double>("x", &dims), (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(dims, (std::vector<hsize_t>{3, 3}));
  std::remove(p.c_str());
}
