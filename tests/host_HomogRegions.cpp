/// \file host_HomogRegions.cpp
/// \brief Host-only parts of the homogenization: region builders and their validation,
///        Mandel conversion, the DEM column list.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "ddsolver/micropolar/MicropolarData.hpp"
#include "host/common/Error.hpp"
#include "host/homog/MaterialRows.hpp"
#include "host/homog/MicroState.hpp"
#include "host/homog/Regions.hpp"

namespace {

using namespace grainlab;

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(homog_regions, boxes_assign_by_centroid_first_box_wins) {
  const std::vector<Vec3d> x = {{0.5, 0.5, 0.5}, {1.5, 0.5, 0.5}, {1.0, 0.2, 0.2}, {5, 5, 5}};
  homog::RegionBox a{{0, 0, 0}, {1, 1, 1}}, b{{1, 0, 0}, {2, 1, 1}};
  const homog::RegionSet rs = homog::regions_from_boxes(x, {a, b});
  EXPECT_EQ(rs.grain_region, (std::vector<int>{0, 1, 1, -1}));  // x = 1 lies in [1, 2): box 1
  EXPECT_DOUBLE_EQ(rs.volume[1], 1.0);
  EXPECT_DOUBLE_EQ(rs.centroid[1][0], 1.5);
  const std::string msg = error_of([&] { homog::regions_from_boxes(x, {a, homog::RegionBox{{0, 0, 0}, {1, 0, 1}}}); });
  EXPECT_NE(msg.find("box 1 is empty"), std::string::npos) << msg;
}

TEST(homog_regions, gauss_points_nearest_with_ties_to_the_lower_index) {
  const std::vector<Vec3d> pts = {{0, 0, 0}, {2, 0, 0}};
  const std::vector<Vec3d> x = {{0.9, 0, 0}, {1.0, 0, 0}, {1.1, 0, 0}};
  const homog::RegionSet rs = homog::regions_from_gauss_points(x, pts, {0.5, 0.25});
  EXPECT_EQ(rs.grain_region, (std::vector<int>{0, 0, 1}));
  EXPECT_EQ(rs.volume, (std::vector<double>{0.5, 0.25}));
  std::string msg = error_of([&] { homog::regions_from_gauss_points(x, pts, {0.5, -1.0}); });
  EXPECT_NE(msg.find("region 1 has volume -1"), std::string::npos) << msg;
  msg = error_of([&] { homog::regions_from_gauss_points(x, pts, {0.5}); });
  EXPECT_NE(msg.find("2 points but 1 weights"), std::string::npos) << msg;
}

TEST(homog_regions, whole_specimens_and_validation_messages) {
  const homog::RegionSet rs =
      homog::regions_whole_specimens({0, 0, 1}, {{0, 0, 0}, {3, 0, 0}, {1, 1, 1}}, {1.0, 2.0, 1.0}, {10.0, 20.0});
  EXPECT_DOUBLE_EQ(rs.centroid[0][0], 2.0);  // volume-weighted: (0 x 1 + 3 x 2) / 3
  EXPECT_DOUBLE_EQ(rs.centroid[1][2], 1.0);
  homog::RegionSet bad = rs;
  bad.grain_region[2] = 5;
  std::string msg = error_of([&] { bad.validate(3, "test"); });
  EXPECT_NE(msg.find("grain 2 is assigned to region 5"), std::string::npos) << msg;
  msg = error_of([&] { rs.validate(4, "test"); });
  EXPECT_NE(msg.find("maps 3 grains, the engine has 4"), std::string::npos) << msg;
}

TEST(homog_rows, mandel_and_columns) {
  const homog::Sym6 t{1, 2, 3, 4, 5, 6};
  const auto m = homog::mandel(t);
  EXPECT_EQ(m[0], 1.0);
  EXPECT_DOUBLE_EQ(m[3], 4 * std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(m[5], 6 * std::sqrt(2.0));
  // Mandel norm = Frobenius norm.
  double a = 0, b = 0;
  for (double v : m) a += v * v;
  for (int k = 0; k < 6; ++k) b += (k < 3 ? 1.0 : 2.0) * t[k] * t[k];
  EXPECT_NEAR(a, b, 1e-12);
  const homog::Tensor9 full{1, 2, 3, 4, 5, 6, 7, 8, 9};
  const homog::Sym6 s = homog::symmetric_part(full);
  EXPECT_EQ(s, (homog::Sym6{1, 5, 9, 7, 5, 3}));
  const auto& cols = homog::dem_material_columns();
  EXPECT_EQ(std::set<std::string>(cols.begin(), cols.end()).size(), cols.size()) << "duplicate column";
  EXPECT_EQ(cols[0], "eps_1");
  EXPECT_EQ(cols[6], "sig_1");
  homog::MicroState st;
  st.volume = 1;
  st.grains = 1;
  st.solid_volume = 0.5;
  EXPECT_EQ(homog::dem_material_row(st, {}).size(), cols.size());
  // With kinematics: 27 more columns, last, in row-major order: the kinematic strain,
  // the curvature and the full Love-Weber stress (the micropolar solver's gam_, kap_, tau_).
  const auto& kc = homog::dem_material_columns(true);
  ASSERT_EQ(kc.size(), cols.size() + 27);
  EXPECT_EQ(std::set<std::string>(kc.begin(), kc.end()).size(), kc.size()) << "duplicate column";
  EXPECT_EQ(kc[cols.size()], "gam_11");
  EXPECT_EQ(kc[cols.size() + 1], "gam_12");
  EXPECT_EQ(kc[cols.size() + 9], "kap_11");
  EXPECT_EQ(kc[cols.size() + 17], "kap_33");
  EXPECT_EQ(kc[cols.size() + 18], "tau_11");
  EXPECT_EQ(kc.back(), "tau_33");
  st.kinematics = true;
  st.kinematic_strain[1] = 0.25;
  st.curvature[8] = 3.0;
  st.stress[3] = -7.0;  // sigma_21
  const auto row = homog::dem_material_row(st, {});
  ASSERT_EQ(row.size(), kc.size());
  EXPECT_EQ(row[cols.size() + 1], 0.25);
  EXPECT_EQ(row[cols.size() + 17], 3.0);
  EXPECT_EQ(row[cols.size() + 21], -7.0);
}

// A DEM data set with kinematic columns is a micropolar data set under the solver's
// default column names: the 3D gather returns [gam, kap, tau, mu] of each row, exactly.
TEST(homog_rows, kinematic_rows_feed_the_micropolar_solver) {
  homog::MicroState st;
  st.grains = 1;
  st.solid_volume = 0.5;
  st.kinematics = true;
  for (int k = 0; k < 9; ++k) {
    st.kinematic_strain[k] = 1e-3 * (k + 1);
    st.curvature[k] = 2.0 * (k + 1);
    st.stress[k] = -1e5 * (k + 1);
    st.couple_stress_boundary[k] = 0.5 * (k + 1);
  }
  io::MaterialDataSet ds;
  ds.columns = homog::dem_material_columns(true);
  ds.add_trajectory("region_0", homog::dem_material_row(st, {}));
  const dd::MicropolarDataPoints pts =
      dd::gather_micropolar_points(ds, dd::MicropolarDimension::Spatial, "DEM rows");
  ASSERT_EQ(pts.n, 1);
  for (int k = 0; k < 9; ++k) {
    EXPECT_EQ(pts.point(0)[k], st.kinematic_strain[k]);
    EXPECT_EQ(pts.point(0)[9 + k], st.curvature[k]);
    EXPECT_EQ(pts.point(0)[18 + k], st.stress[k]);
    EXPECT_EQ(pts.point(0)[27 + k], st.couple_stress_boundary[k]);
  }
}

// Voronoi cells of a tensor grid: the 2x2x2 Gauss points of two hexahedra along x (a mesh
// of [0, 2] x [0, 1] x [0, 1]) give the element octants, volume = Gauss weight = 1/8.
TEST(homog_regions, tensor_grid_cells_of_gauss_points_are_element_octants) {
  const double a = 0.5 - 0.5 / std::sqrt(3.0);
  std::vector<Vec3d> pts;
  for (int e = 0; e < 2; ++e)
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) pts.push_back({e + (i ? 1 - a : a), j ? 1 - a : a, k ? 1 - a : a});
  const homog::RegionBox domain{{0, 0, 0}, {2, 1, 1}};
  const auto cells = homog::tensor_grid_cells(pts, domain);
  ASSERT_EQ(cells.size(), pts.size());
  for (size_t q = 0; q < pts.size(); ++q) {
    EXPECT_NEAR(cells[q].volume(), 0.125, 1e-15) << "point " << q;
    EXPECT_TRUE(cells[q].contains(pts[q])) << "point " << q;
    for (int d = 0; d < 3; ++d) {
      // Faces at the element boundaries or centres: multiples of 1/2.
      EXPECT_NEAR(std::fmod(cells[q].lo[d] * 2, 1.0), 0.0, 1e-15);
      EXPECT_NEAR(std::fmod(cells[q].hi[d] * 2, 1.0), 0.0, 1e-15);
    }
  }
  pts.pop_back();
  const std::string msg = error_of([&] { homog::tensor_grid_cells(pts, domain); });
  EXPECT_NE(msg.find("15 points are not a tensor grid"), std::string::npos) << msg;
  homog::RegionSet rs;
  rs.grain_region = {};
  rs.volume = {1.0};
  rs.centroid = {{0, 0, 0}};
  rs.cells = {domain, domain};
  const std::string m2 = error_of([&] { rs.validate(0, "test"); });
  EXPECT_NE(m2.find("2 region cells for 1 regions"), std::string::npos) << m2;
}

}  // namespace
