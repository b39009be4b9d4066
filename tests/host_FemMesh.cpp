/// \file host_FemMesh.cpp
/// \brief Structured meshes, the plate-with-a-hole mesher, Gmsh import and VTK output:
///        element counts, exact areas/volumes from the Gauss weights, boundary groups,
///        orientation and the refusal of bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "host/common/Error.hpp"
#include "host/fem/GmshReader.hpp"
#include "host/fem/MaterialPoints.hpp"
#include "host/fem/StructuredMesh.hpp"
#include "host/fem/VtkWriter.hpp"

using namespace grainlab;
using namespace grainlab::fem;

namespace {
std::string tmp_path(const std::string& name) {
  return ::testing::TempDir() + "grainlab_fem_" + std::to_string(::getpid()) + "_" + name;
}
void write_file(const std::string& p, const std::string& s) { std::ofstream(p) << s; }
std::string slurp(const std::string& p) {
  std::ifstream is(p);
  return std::string(std::istreambuf_iterator<char>(is), {});
}
}  // namespace

TEST(FemMesh, rectangle_quads_and_triangles_have_exact_area_and_boundaries) {
  for (bool tri : {false, true}) {
    const Mesh m = rectangle_mesh(2.0, 1.5, 4, 3, tri);
    m.validate("rectangle");
    EXPECT_EQ(m.node_count(), 5 * 4);
    EXPECT_EQ(m.element_count(), tri ? 24 : 12);
    const MaterialPoints mp = build_material_points(m);
    EXPECT_EQ(mp.count(), tri ? 24 : 48);  // 1 Gauss point per triangle, 2x2 per quad
    // Gauss weights integrate 1 exactly on affine elements: sum = area (round-off only).
    EXPECT_NEAR(mp.volume(), 3.0, 1e-13);
    EXPECT_EQ(m.boundary_nodes("xmin").size(), 4u);
    EXPECT_EQ(m.boundary_nodes("ymax").size(), 5u);
    for (int64_t n : m.boundary_nodes("xmax")) EXPECT_DOUBLE_EQ(m.x(n, 0), 2.0);
  }
}

TEST(FemMesh, box_hexahedra_and_kuhn_tetrahedra_fill_the_box) {
  for (bool tet : {false, true}) {
    const Mesh m = box_mesh(1.0, 2.0, 3.0, 2, 3, 2, tet);
    m.validate("box");
    EXPECT_EQ(m.element_count(), tet ? 6 * 12 : 12);
    const MaterialPoints mp = build_material_points(m);
    EXPECT_NEAR(mp.volume(), 6.0, 1e-12);
    for (const char* b : {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"})
      EXPECT_TRUE(m.boundaries.count(b)) << b;
    EXPECT_EQ(m.boundary_nodes("zmax").size(), 3u * 4u);
    for (int64_t n : m.boundary_nodes("ymax")) EXPECT_DOUBLE_EQ(m.x(n, 1), 2.0);
  }
}

TEST(FemMesh, plate_with_hole_area_equals_square_minus_inscribed_polygon) {
  PlateWithHoleSpec s;
  s.half_width = 1.0;
  s.radius = 0.25;
  s.n_arc = 5;
  s.n_radial = 6;
  s.grading = 3.0;
  for (bool tri : {false, true}) {
    s.triangles = tri;
    const Mesh m = plate_with_hole_mesh(s);
    m.validate("plate");
    // Straight-edged elements: the hole is the polygon through 2*n_arc+1 arc nodes, area
    // (a^2/2) N sin(pi/(2N)), N = 2 n_arc. Exact up to round-off.
    const int N = 2 * s.n_arc;
    const double hole = 0.5 * s.radius * s.radius * N * std::sin(std::acos(-1.0) / (2 * N));
    EXPECT_NEAR(build_material_points(m).volume(), 1.0 - hole, 1e-12);
    for (int64_t n : m.boundary_nodes("hole")) EXPECT_NEAR(std::hypot(m.x(n, 0), m.x(n, 1)), s.radius, 1e-14);
    for (int64_t n : m.boundary_nodes("xmin")) EXPECT_EQ(m.x(n, 0), 0.0);
    for (int64_t n : m.boundary_nodes("ymin")) EXPECT_EQ(m.x(n, 1), 0.0);
    for (int64_t n : m.boundary_nodes("xmax")) EXPECT_DOUBLE_EQ(m.x(n, 0), 1.0);
    EXPECT_EQ(m.boundary_nodes("ymax").size(), static_cast<size_t>(s.n_arc + 1));
  }
  s.radius = 1.5;
  EXPECT_THROW(plate_with_hole_mesh(s), Error);
}

TEST(FemMesh, inverted_element_is_refused) {
  Mesh m = rectangle_mesh(1, 1, 1, 1);
  std::swap(m.conn[1], m.conn[3]);
  EXPECT_THROW(m.validate("inverted"), Error);
}

namespace {
// Unit square: two quads (x in [0,0.5] and [0.5,1]) on surface 1, physical lines "left"
// (x = 0) and "right" (x = 1), a physical point "corner"; one quad written clockwise.
const char* kSquareMsh = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
4
0 4 "corner"
1 1 "left"
1 2 "right"
2 3 "domain with spaces"
$EndPhysicalNames
$Entities
1 2 1 0
7 0 0 0 1 4
1 0 0 0 0 1 0 1 1 2 7 8
2 1 0 0 1 1 0 1 2 2 9 10
1 0 0 0 1 1 0 1 3 2 1 2
$EndEntities
$Nodes
1 6 10 15
2 1 0 6
10
11
12
13
14
15
0 0 0
0.5 0 0
1 0 0
0 1 0
0.5 1 0
1 1 0
$EndNodes
$Elements
4 5 1 5
0 7 15 1
1 10
1 1 1 1
2 10 13
1 2 1 1
3 12 15
2 1 3 2
4 10 11 14 13
5 11 14 15 12
$EndElements
)";
}  // namespace

TEST(FemMesh, gmsh_v41_import_with_physical_groups_and_orientation_fix) {
  const std::string p = tmp_path("square.msh");
  write_file(p, kSquareMsh);
  const Mesh m = read_gmsh(p);
  EXPECT_EQ(m.dim, 2);
  EXPECT_EQ(m.node_count(), 6);
  EXPECT_EQ(m.element_count(), 2);
  EXPECT_EQ(m.boundaries.size(), 3u);
  ASSERT_TRUE(m.boundaries.count("left"));
  ASSERT_TRUE(m.boundaries.count("right"));
  ASSERT_TRUE(m.boundaries.count("corner"));
  for (int64_t n : m.boundary_nodes("left")) EXPECT_EQ(m.x(n, 0), 0.0);
  for (int64_t n : m.boundary_nodes("right")) EXPECT_EQ(m.x(n, 0), 1.0);
  EXPECT_EQ(m.boundary_nodes("corner").size(), 1u);
  // The clockwise quad was reordered: validate() checks positive Jacobians; area exact.
  EXPECT_NEAR(build_material_points(m).volume(), 1.0, 1e-14);
  std::remove(p.c_str());
}

TEST(FemMesh, gmsh_bad_files_are_refused_with_a_message) {
  const std::string p = tmp_path("bad.msh");
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    write_file(p, text);
    try {
      read_gmsh(p);
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n", "2.2");
  expect_error("$MeshFormat\n4.1 1 8\n$EndMeshFormat\n", "binary");
  std::string second_order = kSquareMsh;
  second_order.replace(second_order.find("2 1 3 2"), 7, "2 1 9 2");  // 6-node triangles
  expect_error(second_order, "not a linear element");
  std::string truncated = kSquareMsh;
  truncated.resize(truncated.find("0.5 1 0"));
  expect_error(truncated, "truncated");
  EXPECT_THROW(read_gmsh(tmp_path("missing.msh")), Error);
  // Issue #24 items 3 and 9: a node count of -1 (never a length_error or bad_alloc), a
  // duplicated element, a quad with a repeated node, each refused naming the element.
  std::string negative = kSquareMsh;
  negative.replace(negative.find("2 1 0 6"), 7, "2 1 0 -1");
  expect_error(negative, "node block 1 has -1 nodes (out of range [0, 2000000000])");
  std::string huge = kSquareMsh;
  huge.replace(huge.find("2 1 0 6"), 7, "2 1 0 1999999999");
  ::setenv("GRAINLAB_MEMORY_LIMIT", "100000000", 1);  // 100 MB, whatever the machine has
  expect_error(huge, "1999999999 nodes needs about");
  ::unsetenv("GRAINLAB_MEMORY_LIMIT");
  std::string duplicated = kSquareMsh;
  duplicated.replace(duplicated.find("4 5 1 5"), 7, "4 6 1 6");
  duplicated.replace(duplicated.find("2 1 3 2"), 7, "2 1 3 3");
  duplicated.replace(duplicated.find("5 11 14 15 12"), 13, "5 11 14 15 12\n6 12 15 14 11");
  expect_error(duplicated, "element 6 duplicates element 5 (the same nodes)");
  std::string repeated = kSquareMsh;
  repeated.replace(repeated.find("5 11 14 15 12"), 13, "5 11 14 15 15");
  expect_error(repeated, "element 5 (type 3) repeats node 15");
  std::remove(p.c_str());
}

TEST(FemMesh, validate_refuses_an_element_with_a_repeated_node) {
  Mesh m = rectangle_mesh(1.0, 1.0, 1, 1, false);
  m.conn[3] = m.conn[2];
  try {
    m.validate("test mesh");
    ADD_FAILURE() << "a degenerate quad was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("element 0 (quad"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("repeats node"), std::string::npos) << e.what();
  }
}

TEST(FemMesh, vtu_output_holds_cells_and_fields) {
  const Mesh m = rectangle_mesh(1, 1, 2, 1);
  const std::string p = tmp_path("mesh.vtu");
  VtkField u{"displacement", 3, std::vector<double>(3 * 6, 0.5)};
  VtkField s{"stress", 6, std::vector<double>(6 * 2, 1.0)};
  write_vtu_mesh(p, m, {u}, {s});
  const std::string t = slurp(p);
  EXPECT_NE(t.find("NumberOfCells=\"2\""), std::string::npos);
  EXPECT_NE(t.find("Name=\"displacement\""), std::string::npos);
  VtkField bad{"bad", 2, {1.0}};
  EXPECT_THROW(write_vtu_mesh(p, m, {bad}, {}), Error);
  std::remove(p.c_str());
}
