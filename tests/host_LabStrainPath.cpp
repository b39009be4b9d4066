/// \file host_LabStrainPath.cpp
/// \brief Strain-path tables of periodic cells (host/lab/StrainPath.hpp): a table is read
///        exactly, its segment rates are the strain increments over the durations, its
///        steps round the durations, and every malformed table is refused naming the
///        file, the line and the column.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "host/common/Error.hpp"
#include "host/lab/StrainPath.hpp"
#include "support/ScratchDir.hpp"

namespace {

using namespace grainlab;

std::string write(const std::string& name, const std::string& text) {
  const std::string path = (test::process_scratch_dir("strain_path") / name).string();
  std::ofstream(path) << text;
  return path;
}

void expect_refused(const std::string& text, const std::string& message) {
  const std::string path = write("bad.csv", text);
  try {
    lab::read_strain_path_csv(path);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(message), std::string::npos) << what;
  }
}

const char* kHead = "t,eps_xx,eps_yy,eps_zz,eps_yz,eps_xz,eps_xy\n";

TEST(LabStrainPath, a_table_is_read_and_gives_its_rates_and_steps) {
  const std::string path = write("gauss7.csv", std::string("# a Gauss point's strain\n") + kHead +
                                                   "0, 0, 0, 0, 0, 0, 0\n"
                                                   "1e-3, 0, 0, -1e-3, 0, 0, 2e-4\n"
                                                   "3e-3, 5e-4, 0, -1e-3, 0, 0, 2e-4\n");
  const lab::StrainPathTable p = lab::read_strain_path_csv(path);
  EXPECT_EQ(p.name, "gauss7");
  ASSERT_EQ(p.t.size(), 3u);
  EXPECT_EQ(p.eps[1][2], -1e-3);
  const dem::Mat3d L0 = lab::strain_path_rate(p, 0), L1 = lab::strain_path_rate(p, 1);
  EXPECT_DOUBLE_EQ(L0[8], -1.0);   // zz: -1e-3 over 1e-3 s
  EXPECT_DOUBLE_EQ(L0[1], 0.2);    // xy and yx: tensor component, symmetric
  EXPECT_DOUBLE_EQ(L0[3], 0.2);
  EXPECT_DOUBLE_EQ(L1[0], 0.25);   // xx: 5e-4 over 2e-3 s
  EXPECT_EQ(L1[8], 0.0);
  const std::vector<int64_t> n = lab::strain_path_steps(p, 3e-7);
  ASSERT_EQ(n.size(), 2u);
  EXPECT_EQ(n[0], 3333);  // round(1e-3 / 3e-7)
  EXPECT_EQ(n[1], 6667);
}

TEST(LabStrainPath, malformed_tables_are_refused_naming_file_line_and_column) {
  expect_refused("t,eps_xx,eps_yy\n0,0,0\n", "the header must be");
  expect_refused(std::string(kHead) + "0,0,0,0,0,0,0\n", "at least two rows");
  expect_refused(std::string(kHead) + "0,0,0,0,0,0,0\n1e-3,0,0,x,0,0,0\n", "line 3 column 'eps_zz'");
  expect_refused(std::string(kHead) + "0,0,0,0,0,0,0\n1e-3,0,0,0,0,0\n", "line 3: 6 columns, expected 7");
  expect_refused(std::string(kHead) + "0,0,0,0,0,0,0\n0,0,0,-1e-3,0,0,0\n", "times must increase strictly");
  expect_refused(std::string(kHead) + "1e-3,0,0,0,0,0,0\n2e-3,0,0,0,0,0,0\n", "the first time must be 0");
  expect_refused(std::string(kHead) + "0,0,0,1e-3,0,0,0\n1e-3,0,0,0,0,0,0\n", "the first strain must be zero");
  expect_refused(std::string(kHead) + "0,0,0,0,0,0,0\n1e-3,0,0,2,0,0,0\n", "out of range [-1, 1]");
  expect_refused(std::string(kHead) + "0,0,0,0,0,0,0\n1e-12,0,0,0.1,0,0,0\n", "rate of");
  expect_refused(std::string(kHead), "at least two rows");
  expect_refused("", "no header line");
}

}  // namespace
