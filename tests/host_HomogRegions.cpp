/// \file host_HomogRegions.cpp
/// \brief Host-only parts of the homogenization: region builders and their validation,
///        Mandel conversion, the DEM column list.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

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
  RegionBox a{{0, 0, 0}, {1, 1, 1}}, b{{1, 0, 0}, {2, 1, 1}};
  const RegionSet rs = regions_from_boxes(x, {a, b});
  EXPECT_EQ(rs.grain_region, (std::vector<int>{0, 1, 1, -1}));  // x = 1 lies in [1, 2): box 1
  EXPECT_DOUBLE_EQ(rs.volume[1], 1.0);
  EXPECT_DOUBLE_EQ(rs.centroid[1][0], 1.5);
  const std::string msg = error_of([&] { regions_from_boxes(x, {a, RegionBox{{0, 0, 0}, {1, 0, 1}}}); });
  EXPECT_NE(msg.find("box 1 is empty"), std::string::npos) << msg;
}

TEST(homog_regions, gauss_points_nearest_with_ties_to_the_lower_index) {
  const std::vector<Vec3d> pts = {{0, 0, 0}, {2, 0, 0}};
  const std::vector<Vec3d> x = {{0.9, 0, 0}, {1.0, 0, 0}, {1.1, 0, 0}};
  const RegionSet rs = regions_from_gauss_points(x, pts, {0.5, 0.25});
  EXPECT_EQ(rs.grain_region, (std::vector<int>{0, 0, 1}));
  EXPECT_EQ(rs.volume, (std::vector<double>{0.5, 0.25}));
  std::string msg = error_of([&] { regions_from_gauss_points(x, pts, {0.5, -1.0}); });
  EXPECT_NE(msg.find("region 1 has volume -1"), std::string::npos) << msg;
  msg = error_of([&] { regions_from_gauss_points(x, pts, {0.5}); });
  EXPECT_NE(msg.find("2 points but 1 weights"), std::string::npos) << msg;
}

TEST(homog_regions, whole_specimens_and_validation_messages) {
  const RegionSet rs =
      regions_whole_specimens({0, 0, 1}, {{0, 0, 0}, {3, 0, 0}, {1, 1, 1}}, {1.0, 2.0, 1.0}, {10.0, 20.0});
  EXPECT_DOUBLE_EQ(rs.centroid[0][0], 2.0);  // volume-weighted: (0 x 1 + 3 x 2) / 3
  EXPECT_DOUBLE_EQ(rs.centroid[1][2], 1.0);
  RegionSet bad = rs;
  bad.grain_region[2] = 5;
  std::string msg = error_of([&] { bad.validate(3, "test"); });
  EXPECT_NE(msg.find("grain 2 is assigned to region 5"), std::string::npos) << msg;
  msg = error_of([&] { rs.validate(4, "test"); });
  EXPECT_NE(msg.find("maps 3 grains, the engine has 4"), std::string::npos) << msg;
}

TEST(homog_rows, mandel_and_columns) {
  const Sym6 t{1, 2, 3, 4, 5, 6};
  const auto m = mandel(t);
  EXPECT_EQ(m[0], 1.0);
  EXPECT_DOUBLE_EQ(m[3], 4 * std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(m[5], 6 * std::sqrt(2.0));
  // Mandel norm = Frobenius norm.
  double a = 0, b = 0;
  for (double v : m) a += v * v;
  for (int k = 0; k < 6; ++k) b += (k < 3 ? 1.0 : 2.0) * t[k] * t[k];
  EXPECT_NEAR(a, b, 1e-12);
  const Tensor9 full{1, 2, 3, 4, 5, 6, 7, 8, 9};
  const Sym6 s = symmetric_part(full);
  EXPECT_EQ(s, (Sym6{1, 5, 9, 7, 5, 3}));
  const auto& cols = dem_material_columns();
  EXPECT_EQ(std::set<std::string>(cols.begin(), cols.end()).size(), cols.size()) << "duplicate column";
  EXPECT_EQ(cols[0], "eps_1");
  EXPECT_EQ(cols[6], "sig_1");
  MicroState st;
  st.volume = 1;
  st.grains = 1;
  st.solid_volume = 0.5;
  EXPECT_EQ(dem_material_row(st, {}).size(), cols.size());
}

}  // namespace
