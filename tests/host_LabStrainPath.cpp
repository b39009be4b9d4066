/// \file host_LabStrainPath.cpp
/// \brief Strain-path tables of periodic cells (host/lab/StrainPath.hpp): a table is read
///        exactly, its segment rates are the strain increments over the durations, its
///        steps round the durations, and every malformed table is refused naming the
///        file, the line and the column; strain-path sets (HDF5) are read back exactly,
///        refused naming the file and the path, and feed campaign recipes ([[path]] h5,
///        select); mixed tables (sig_ columns) are read and written back exactly;
///        generated strain and stress probes have the norm and direction asked for.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <string>

#include "host/app/lab/CampaignRecipe.hpp"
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
  expect_refused(std::string(kHead) + "0,0,0,1e-3,0,0,0\n1e-3,0,0,0,0,0,0\n", "the first row must be zero");
  expect_refused(std::string(kHead) + "0,0,0,0,0,0,0\n1e-3,0,0,2,0,0,0\n", "out of range [-1, 1]");
  expect_refused(std::string(kHead) + "0,0,0,0,0,0,0\n1e-12,0,0,0.1,0,0,0\n", "rate of");
  expect_refused(std::string(kHead), "at least two rows");
  expect_refused("", "no header line");
  // Mixed tables: every component once, in order, as eps_ or sig_.
  expect_refused("t,sig_xx,eps_yy,eps_zz,eps_yz,eps_xz\n0,0,0,0,0,0\n", "the header must be");
  expect_refused("t,eps_yy,eps_xx,eps_zz,eps_yz,eps_xz,eps_xy\n0,0,0,0,0,0,0\n", "the header must be");
  expect_refused("t,sig_xx,sig_yy,eps_zz,eps_yz,eps_xz,eps_xy\n0,0,0,0,0,0,0\n1e-3,2e9,0,0,0,0,0\n",
                 "row 2 column 'sig_xx' = 2000000000 is out of range");
  expect_refused("t,sig_xx,sig_yy,eps_zz,eps_yz,eps_xz,eps_xy\n0,0,5,0,0,0,0\n1e-3,0,0,0,0,0,0\n",
                 "column 'sig_yy' = 5");
}

TEST(LabStrainPath, a_mixed_table_names_its_stress_columns_and_round_trips) {
  // A drained triaxial path: eps_zz prescribed, the lateral and shear stresses held.
  const std::string path =
      write("triaxial.csv", "t, sig_xx, sig_yy, eps_zz, sig_yz, sig_xz, sig_xy\n"
                            "0, 0, 0, 0, 0, 0, 0\n"
                            "2e-3, -5e3, -5e3, -2e-3, 0, 0, 0\n");
  const lab::StrainPathTable p = lab::read_strain_path_csv(path);
  EXPECT_TRUE(p.mixed());
  EXPECT_EQ(p.stress, (std::array<uint8_t, 6>{1, 1, 0, 1, 1, 1}));
  ASSERT_EQ(p.sig.size(), 2u);
  EXPECT_EQ(p.sig[1][0], -5e3);
  EXPECT_EQ(p.eps[1][2], -2e-3);
  EXPECT_EQ(p.eps[1][0], 0.0);  // a stress column leaves the strain column at zero
  const dem::Mat3d L = lab::strain_path_rate(p, 0);
  EXPECT_DOUBLE_EQ(L[8], -1.0);
  EXPECT_EQ(L[0], 0.0);  // stress-controlled: no prescribed rate
  // CSV and HDF5 write it back as read.
  const std::string again = write("again.csv", "");
  lab::write_strain_path_csv(again, p);
  const lab::StrainPathTable q = lab::read_strain_path_csv(again);
  EXPECT_EQ(q.stress, p.stress);
  EXPECT_EQ(q.sig, p.sig);
  EXPECT_EQ(q.eps, p.eps);
  const std::string h5 = (test::process_scratch_dir("strain_path") / "mixed.h5").string();
  lab::StrainPathTable strain_only;
  strain_only.name = "strain";
  strain_only.t = {0, 1e-3};
  strain_only.eps = {{0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 1e-3}};
  lab::write_strain_paths_hdf5(h5, {q, strain_only});
  const std::vector<lab::StrainPathTable> back = lab::read_strain_paths_hdf5(h5);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].stress, p.stress);
  EXPECT_EQ(back[0].sig, p.sig);
  EXPECT_EQ(back[0].eps, p.eps);
  EXPECT_FALSE(back[1].mixed());
  EXPECT_TRUE(back[1].sig.empty());
}

TEST(LabStrainPath, settle_rows_are_read_checked_and_round_trip) {
  // Compression, a settle of at most 5 ms, then unloading: the settle row repeats the row
  // before it.
  const std::string path = write("settle.csv", "t, eps_xx, eps_yy, eps_zz, eps_yz, eps_xz, eps_xy, settle\n"
                                               "0, 0, 0, 0, 0, 0, 0, 0\n"
                                               "1e-3, 0, 0, -1e-3, 0, 0, 0, 0\n"
                                               "6e-3, 0, 0, -1e-3, 0, 0, 0, 1\n"
                                               "7e-3, 0, 0, 0, 0, 0, 0, 0\n");
  const lab::StrainPathTable p = lab::read_strain_path_csv(path);
  EXPECT_EQ(p.settle, (std::vector<uint8_t>{0, 0, 1, 0}));
  EXPECT_FALSE(p.settles(0));
  EXPECT_TRUE(p.settles(1));
  EXPECT_FALSE(p.settles(2));
  EXPECT_EQ(lab::strain_path_rate(p, 1)[8], 0.0);  // a hold
  const std::string again = write("settle_again.csv", "");
  lab::write_strain_path_csv(again, p);
  EXPECT_EQ(lab::read_strain_path_csv(again).settle, p.settle);
  const std::string h5 = (test::process_scratch_dir("strain_path") / "settle.h5").string();
  lab::write_strain_paths_hdf5(h5, {p});
  EXPECT_EQ(lab::read_strain_paths_hdf5(h5).at(0).settle, p.settle);
  const std::string head = "t,eps_xx,eps_yy,eps_zz,eps_yz,eps_xz,eps_xy,settle\n";
  expect_refused(head + "0,0,0,0,0,0,0,0\n1e-3,0,0,-1e-3,0,0,0,1\n", "row 2 settles, so it must repeat row 1");
  expect_refused(head + "0,0,0,0,0,0,0,1\n1e-3,0,0,0,0,0,0,0\n", "the first row cannot settle");
  expect_refused(head + "0,0,0,0,0,0,0,0\n1e-3,0,0,0,0,0,0,2\n", "line 3 column 'settle'");
  expect_refused(head + "0,0,0,0,0,0,0,0\n1e-3,0,0,0,0,0,0\n", "line 3: 7 columns, expected 8");
  expect_refused("t,eps_xx,eps_yy,eps_zz,eps_yz,eps_xz,eps_xy,hold\n0,0,0,0,0,0,0,0\n", "the header must be");
  // A probe with settles: after its loading and after its unloading.
  const lab::StrainPathTable q =
      lab::probe_path("q", lab::ProbeControl::stress, lab::ProbePlane::rendulic, 90.0, 5e3, 1e-3, true, 4e-3);
  EXPECT_EQ(q.t, (std::vector<double>{0, 1e-3, 5e-3, 6e-3, 10e-3}));
  EXPECT_EQ(q.settle, (std::vector<uint8_t>{0, 0, 1, 0, 1}));
  EXPECT_EQ(q.sig[2], q.sig[1]);
  EXPECT_EQ(q.sig[4], q.sig[3]);
  EXPECT_DOUBLE_EQ(q.sig[1][2], -5e3);
  EXPECT_EQ(lab::probe_path("r", lab::ProbeControl::strain, lab::ProbePlane::rendulic, 90.0, 1e-3, 1e-3, false)
                .settle.size(),
            0u);
}

lab::StrainPathTable gauss_point(const std::string& name, double e) {
  lab::StrainPathTable p;
  p.name = name;
  p.t = {0.0, 1e-3, 2.5e-3};
  p.eps = {{0, 0, 0, 0, 0, 0}, {e, 0, -2 * e, 0, 0, 0.5 * e}, {e, 0.25 * e, -e, 0, 1e-5, 0}};
  return p;
}

TEST(LabStrainPath, a_set_of_paths_is_written_read_back_and_feeds_a_campaign) {
  const std::string file = (test::process_scratch_dir("strain_path") / "gauss.h5").string();
  const std::vector<lab::StrainPathTable> set = {gauss_point("gp0", 1e-3), gauss_point("gp1", -2e-3),
                                                 gauss_point("gp2", 5e-4)};
  lab::write_strain_paths_hdf5(file, set);
  const std::vector<lab::StrainPathTable> back = lab::read_strain_paths_hdf5(file);
  ASSERT_EQ(back.size(), set.size());
  for (size_t k = 0; k < set.size(); ++k) {
    EXPECT_EQ(back[k].name, set[k].name);
    EXPECT_EQ(back[k].t, set[k].t);  // exact: float64 throughout
    EXPECT_EQ(back[k].eps, set[k].eps);
  }
  // A campaign takes the whole set, or the paths it selects, in the file's order.
  const std::string dir = test::process_scratch_dir("strain_path").string();
  const auto recipe = [&](const std::string& name, const std::string& path_table) {
    const std::string r = dir + "/" + name;
    std::ofstream(r) << "version = 1\n[base]\ncheckpoint = \"" << file << "\"\n[[path]]\n" << path_table;
    return r;
  };
  const lab::CampaignRecipe all = lab::parse_campaign_recipe(recipe("all.toml", "h5 = \"gauss.h5\"\n"));
  ASSERT_EQ(all.paths.size(), 3u);
  EXPECT_EQ(all.paths[2].table.name, "gp2");
  EXPECT_EQ(all.paths[1].table.eps, set[1].eps);
  const lab::CampaignRecipe two =
      lab::parse_campaign_recipe(recipe("two.toml", "h5 = \"gauss.h5\"\nselect = [\"gp2\", \"gp0\"]\n"));
  ASSERT_EQ(two.paths.size(), 2u);
  EXPECT_EQ(two.paths[0].table.name, "gp0");
  EXPECT_EQ(two.paths[1].table.name, "gp2");
  try {
    lab::parse_campaign_recipe(recipe("missing.toml", "h5 = \"gauss.h5\"\nselect = [\"gp9\"]\n"));
    ADD_FAILURE() << "a missing selection was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("has no path 'gp9'"), std::string::npos) << e.what();
  }
  // A bad path in a set is refused naming the file and the path.
  std::vector<lab::StrainPathTable> bad = set;
  bad[1].eps[0][2] = 1e-4;  // a path starts from zero strain
  EXPECT_THROW(lab::write_strain_paths_hdf5(file + ".bad", bad), Error);
  bad[1].eps[0][2] = 0.0;
  bad[2].name = "gp0";  // names are unique
  EXPECT_THROW(lab::write_strain_paths_hdf5(file + ".bad", bad), Error);
}

TEST(LabStrainPath, strain_probes_have_the_norm_and_direction_asked_for) {
  const double m = 1e-3;
  const auto norm = [](const std::array<double, 6>& e) {
    return std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + 2 * (e[3] * e[3] + e[4] * e[4] + e[5] * e[5]));
  };
  // Rendulic 90 deg: axial compression at zero lateral strain; 35.26 deg: isotropic.
  const auto axial = lab::probe_path("a", lab::ProbeControl::strain, lab::ProbePlane::rendulic, 90.0, m, 1e-3, true);
  ASSERT_EQ(axial.t.size(), 3u);
  EXPECT_NEAR(axial.eps[1][2], -m, 1e-18);
  EXPECT_NEAR(axial.eps[1][0], 0.0, 1e-18);
  EXPECT_EQ(axial.eps[2], (std::array<double, 6>{}));  // unloaded back to zero strain
  const auto iso =
      lab::probe_path("i", lab::ProbeControl::strain, lab::ProbePlane::rendulic, std::atan(1.0 / std::sqrt(2.0)) * 180.0 / std::acos(-1.0),
                             m, 1e-3, false);
  ASSERT_EQ(iso.t.size(), 2u);
  EXPECT_NEAR(iso.eps[1][0], iso.eps[1][2], 1e-18);
  EXPECT_NEAR(norm(iso.eps[1]), m, 1e-18);
  // Deviatoric: zero volume change, norm m, 0 deg the axial-compression direction.
  for (double a : {0.0, 45.0, 130.0, 275.0}) {
    const auto d = lab::probe_path("d", lab::ProbeControl::strain, lab::ProbePlane::deviatoric, a, m, 1e-3, false);
    EXPECT_NEAR(d.eps[1][0] + d.eps[1][1] + d.eps[1][2], 0.0, 1e-18) << a;
    EXPECT_NEAR(norm(d.eps[1]), m, 1e-18) << a;
  }
  const auto tc = lab::probe_path("tc", lab::ProbeControl::strain, lab::ProbePlane::deviatoric, 0.0, m, 1e-3, false);
  EXPECT_LT(tc.eps[1][2], 0.0);
  EXPECT_NEAR(tc.eps[1][0], tc.eps[1][1], 1e-18);
  EXPECT_THROW(lab::probe_plane("octahedral", "plane"), Error);
  // Stress probes: the same directions in stress space, all six components servoed.
  const double ds = 5e3;
  const auto sa = lab::probe_path("sa", lab::ProbeControl::stress, lab::ProbePlane::rendulic, 90.0, ds, 1e-3, true);
  EXPECT_EQ(sa.stress, (std::array<uint8_t, 6>{1, 1, 1, 1, 1, 1}));
  ASSERT_EQ(sa.sig.size(), 3u);
  EXPECT_NEAR(sa.sig[1][2], -ds, 1e-9);  // axial loading at constant lateral stress
  EXPECT_NEAR(sa.sig[1][0], 0.0, 1e-9);
  EXPECT_EQ(sa.sig[2], (std::array<double, 6>{}));
  EXPECT_EQ(sa.eps[1], (std::array<double, 6>{}));
  const auto sd = lab::probe_path("sd", lab::ProbeControl::stress, lab::ProbePlane::deviatoric, 45.0, ds, 1e-3, false);
  EXPECT_NEAR(sd.sig[1][0] + sd.sig[1][1] + sd.sig[1][2], 0.0, 1e-9);  // constant mean stress
  EXPECT_NEAR(norm(sd.sig[1]), ds, 1e-9);
  EXPECT_THROW(lab::probe_control("mixed", "control"), Error);
}

TEST(LabStrainPath, a_probe_grid_of_stress_levels_loads_every_level_at_one_rate) {
  const std::string dir = test::process_scratch_dir("strain_path").string();
  const std::string base = dir + "/grid_base.h5";
  std::ofstream(base) << "";  // the recipe only names it here
  const auto recipe = [&](const std::string& name, const std::string& probes) {
    const std::string r = dir + "/" + name;
    std::ofstream(r) << "version = 1\n[base]\ncheckpoint = \"grid_base.h5\"\n[[probes]]\n" << probes;
    return r;
  };
  const lab::CampaignRecipe g = lab::parse_campaign_recipe(recipe(
      "grid.toml", "control = \"stress\"\nangles = [90, 270]\nmagnitudes = [5e3, 1e4, 2e4]\nduration = 2e-3\n"));
  ASSERT_EQ(g.paths.size(), 6u);  // angles x levels, angle-major
  EXPECT_EQ(g.paths[0].table.name, "probe_00_m00");
  EXPECT_EQ(g.paths[5].table.name, "probe_01_m02");
  // Level k reaches its magnitude at the rate of the largest: duration 2e-3 s x m_k / 2e4.
  EXPECT_NEAR(g.paths[0].table.t[1], 0.5e-3, 1e-18);
  EXPECT_NEAR(g.paths[2].table.t[1], 2e-3, 1e-18);
  EXPECT_NEAR(g.paths[1].table.sig[1][2], -1e4, 1e-9);  // 90 deg: axial loading
  EXPECT_NEAR(g.paths[4].table.sig[1][2], 1e4, 1e-9);   // 270 deg: axial unloading
  for (const auto& p : g.paths) EXPECT_TRUE(p.table.mixed());
  const auto refused = [&](const std::string& name, const std::string& probes, const std::string& message) {
    try {
      lab::parse_campaign_recipe(recipe(name, probes));
      ADD_FAILURE() << "accepted: " << probes;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  refused("both.toml", "count = 2\nmagnitude = 1e-3\nmagnitudes = [1e-3]\nduration = 1e-3\n",
          "either 'magnitude' or 'magnitudes'");
  refused("big.toml", "count = 2\nmagnitudes = [1e-3, 0.9]\nduration = 1e-3\n", "0.9 is out of range");
}

}  // namespace
