/// \file host_DdMicropolarRecipe.cpp
/// \brief Micropolar `dd solve` recipes ([solver] continuum = "micropolar"): parsing of the
///        metric (plane-stress mapping to the solver's family), couples and microrotation
///        components; bad micropolar recipes refused naming the key; a 3D recipe whose data
///        hold the classical solution's states reproduces it and writes the micropolar fields.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ddsolver/micropolar/MicropolarData.hpp"
#include "ddsolver/micropolar/MicropolarElasticity.hpp"
#include "host/app/dd/MicropolarRecipeRun.hpp"
#include "host/app/dd/Recipe.hpp"
#include "host/common/Error.hpp"
#include "host/fem/MicropolarLoads.hpp"
#include "host/fem/MicropolarPoints.hpp"
#include "host/io/MaterialDataSet.hpp"
#include "support/DdRecipeTestSupport.hpp"
#include "support/MicropolarTestSupport.hpp"

using namespace grainlab;
using namespace grainlab::dd;

namespace {

std::string tmp_dir() { return test::recipe_tmp_dir("ddmicropolar"); }
using test::slurp;

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, sep);) out.push_back(f);
  return out;
}
/// Value of column `name` in line `row` (0: the header) of a CSV text.
double csv_value(const std::string& csv, size_t row, const std::string& name) {
  const std::vector<std::string> lines = split(csv, '\n');
  const std::vector<std::string> head = split(lines.at(0), ',');
  const size_t c = static_cast<size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  return std::stod(split(lines.at(row), ',').at(c));
}

const char* kPlane = R"(version = 2
[mesh]
type = "rectangle"
size = [1.0, 0.5]
cells = [2, 1]
[load]
steps = 2
[[dirichlet]]
boundary = "xmin"
component = "x"
[[dirichlet]]
boundary = "ymin"
component = "y"
[[dirichlet]]
boundary = "xmin"
component = "theta_z"
[[neumann]]
boundary = "xmax"
traction = [1.0e6, 0.0]
[[couple]]
boundary = "xmax"
couple = 5.0
factors = [0.5, 1.0]
[data]
file = "data.h5"
[metric]
type = "parameter_free"
plane = "stress"
bound_ratio = 3.0
lambda = 1.0e9
mu = 1.0e9
kappa = 0.5e9
beta = 0.5e7
gamma = 0.5e7
[solver]
continuum = "micropolar"
[reference]
plane = "stress"
lambda = 1.0e9
mu = 1.0e9
kappa = 0.5e9
beta = 0.5e7
gamma = 0.5e7
)";

}  // namespace

TEST(DdMicropolarRecipe, parses_metric_couples_and_rotation_components) {
  const std::string dir = tmp_dir();
  test::write_text(dir + "/r.toml", kPlane);
  const DdRecipe r = parse_dd_recipe(dir + "/r.toml");
  EXPECT_TRUE(r.is_micropolar());
  EXPECT_EQ(r.micropolar.metric_type, "parameter_free");
  EXPECT_EQ(r.micropolar.reference_plane, PlaneCondition::Stress);
  ASSERT_EQ(r.micropolar.couples.size(), 1u);
  EXPECT_EQ(r.micropolar.couples[0].traction[2],
            5.0);  // one number: the plane moment m3
  EXPECT_EQ(r.micropolar.couples[0].factor(1), 1.0);
  ASSERT_EQ(r.dirichlet.size(), 3u);
  EXPECT_EQ(r.dirichlet[2].component, kRotationComponent + 2);
  // Plane stress: the solver's family (Eq. 6.10 in the plane) carries the plane-stress
  // lambda* = 2 lambda mu / (lambda + 2 mu) = 2e18 / 3e9 (bench_micropolar's mapping).
  const MicropolarMetricOptions m = build_recipe_micropolar_metric(r, 2);
  EXPECT_EQ(m.plane, PlaneCondition::Strain);
  EXPECT_DOUBLE_EQ(m.reference.lambda, 2.0e18 / 3.0e9);
  EXPECT_EQ(m.reference.mu, 1.0e9);
  EXPECT_EQ(m.bound_ratio, 3.0);
  // Dof components: theta3 is dof 2 of a plane node, theta_z dof 5 of a spatial node.
  EXPECT_EQ(micropolar_dirichlet(r.dirichlet, 2, "r")[2].component, 2);
  EXPECT_EQ(micropolar_dirichlet(r.dirichlet, 3, "r")[2].component, 5);
  EXPECT_EQ(micropolar_dirichlet(r.dirichlet, 2, "r")[1].component, 1);
  std::filesystem::remove_all(dir);
}

TEST(DdMicropolarRecipe, bad_micropolar_recipes_are_refused_naming_the_key) {
  const std::string dir = tmp_dir();
  const std::string p = dir + "/bad.toml";
  auto with = [&](const std::string& from, const std::string& to) {
    test::write_replaced(p, kPlane, from, to);
  };
  // The constraints after Eq. 6.11, strict: a coefficient at the boundary (here lambda =
  // -2 mu / 3 exactly) is refused.
  with(
      "[metric]\ntype = \"parameter_free\"\nplane = \"stress\"\nbound_ratio = 3.0\nlambda = 1.0e9\nmu = "
      "1.0e9",
      "[metric]\nlambda = -2.0e9\nmu = 3.0e9");
  test::expect_error_containing(
      [&] { parse_dd_recipe(p); },
      "[metric] (constraints after thesis Eq. 6.11): micropolar coefficient lambda");
  with("kappa = 0.5e9\nbeta = 0.5e7\ngamma = 0.5e7\n[solver]",
       "kappa = 0.5e9\nbeta = 0.5e7\ngamma = -0.5e7\n[solver]");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "beta + gamma");
  with("bound_ratio = 3.0", "bound_ratio = 0.5");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "[metric] key 'bound_ratio'");
  with("type = \"parameter_free\"", "type = \"adaptive\"");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "unknown micropolar metric 'adaptive'");
  with("plane = \"stress\"\nbound_ratio", "plane = \"membrane\"\nbound_ratio");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "[metric] key 'plane'");
  with("bound_ratio = 3.0", "young = 1e9");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "unknown key 'young'");
  // Both history parametrizations are micropolar modes: the energy history (section 6.4)
  // and the internal variables (Eq. 4.17), the latter with at least one group.
  with("[solver]\ncontinuum", "[history]\nmode = \"energy\"\n[solver]\ncontinuum");
  EXPECT_EQ(parse_dd_recipe(p).history.mode, HistoryMode::Energy);
  with("[solver]\ncontinuum",
       "[history]\nmode = \"internal_variables\"\n[[history.group]]\ncolumns = [\"q\"]\n[solver]\ncontinuum");
  EXPECT_EQ(parse_dd_recipe(p).history.mode, HistoryMode::InternalVariables);
  with("[solver]\ncontinuum", "[history]\nmode = \"internal_variables\"\n[solver]\ncontinuum");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "needs at least one [[history.group]]");
  with("continuum = \"micropolar\"", "continuum = \"cosserat\"");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "unknown continuum 'cosserat'");
  with("version = 2", "version = 1");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "needs version = 2");
  with("version = 2", "version = 3");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "version 3 is not supported");
  // Cauchy recipes take neither couples nor microrotations.
  with("continuum = \"micropolar\"", "continuum = \"cauchy\"");
  test::expect_error_containing([&] { parse_dd_recipe(p); },
                                "'theta_z' (a microrotation) needs [solver] continuum");
  // A rotation about an in-plane axis does not exist in a plane problem.
  with("component = \"theta_z\"", "component = \"theta_x\"");
  test::expect_error_containing([&] { micropolar_dirichlet(parse_dd_recipe(p).dirichlet, 2, "r"); },
                                "theta_x in a 2D mesh");
  // Issue #24: plausible ranges (docs/formats/dd-recipe.md "Ranges") before the
  // constraints: moduli within 1e13 (Pa or N), microrotations within 1e3 rad, couples
  // (also times their factors) within 1e12.
  with("lambda = 1.0e9\nmu = 1.0e9\nkappa = 0.5e9\nbeta = 0.5e7\ngamma = 0.5e7\n[solver]",
       "lambda = 1.0e9\nmu = 1.0e9\nkappa = 0.5e9\nbeta = 1e300\ngamma = 0.5e7\n[solver]");
  test::expect_error_containing([&] { parse_dd_recipe(p); },
                                "[metric] key 'beta' = 1e+300 is out of range [-1e+13, 1e+13] N");
  with("plane = \"stress\"\nlambda = 1.0e9", "plane = \"stress\"\nlambda = -9223372036854775808");
  test::expect_error_containing(
      [&] { parse_dd_recipe(p); },
      "[reference] key 'lambda' = -9.223372037e+18 is out of range [-1e+13, 1e+13] Pa");
  with("component = \"theta_z\"", "component = \"theta_z\"\nvalue = 4294967297");
  test::expect_error_containing(
      [&] { parse_dd_recipe(p); },
      "[[dirichlet]] #3 key 'value' = 4294967297 is out of range [-1000, 1000] rad");
  with("couple = 5.0", "couple = 2e12");
  test::expect_error_containing([&] { parse_dd_recipe(p); },
                                "[[couple]] #1 key 'couple' = 2e+12 is out of range [-1e+12, 1e+12] N/m");
  with("couple = 5.0\nfactors = [0.5, 1.0]", "couple = 5.0\nfactors = [0.5, 1e12]");
  test::expect_error_containing([&] { parse_dd_recipe(p); },
                                "[[couple]] #1: couple x factor = 5e+12 N/m at load step 1 is out of range");
  // In 3D beta and gamma are constrained separately (in 2D only beta + gamma enters).
  std::string spatial = kPlane;
  auto swap = [&](const std::string& from, const std::string& to) {
    spatial.replace(spatial.find(from), from.size(), to);
  };
  swap("type = \"rectangle\"\nsize = [1.0, 0.5]\ncells = [2, 1]",
       "type = \"box\"\nsize = [1.0, 0.5, 0.5]\ncells = [2, 1, 1]");
  swap("beta = 0.5e7\ngamma = 0.5e7\n[solver]", "beta = 1.0e7\ngamma = 0.0\n[solver]");
  test::write_text(p, spatial);
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "micropolar coefficient gamma = 0 must be > 0");
  std::filesystem::remove_all(dir);
}

TEST(DdMicropolarRecipe, spatial_recipe_reproduces_the_classical_solution_in_its_data) {
  const std::string dir = tmp_dir();
  std::string text = kPlane;
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("type = \"rectangle\"\nsize = [1.0, 0.5]\ncells = [2, 1]",
          "type = \"box\"\nsize = [2.0, 1.0, 1.0]\ncells = [2, 1, 1]");
  replace("[load]\nsteps = 2\n", "");
  replace("[[couple]]", "[[dirichlet]]\nboundary = \"zmin\"\ncomponent = \"z\"\n[[couple]]");
  replace("couple = 5.0\nfactors = [0.5, 1.0]", "couple = 0.0");
  replace("type = \"parameter_free\"\nplane = \"stress\"\nbound_ratio = 3.0",
          "type = \"fixed\"\nalpha = 1.0e6");
  replace("[reference]\nplane = \"stress\"", "[reference]\nalpha = 1.0e6");
  replace("continuum = \"micropolar\"", "continuum = \"micropolar\"\ninitial = \"elastic_predictor\"");
  replace("[reference]", "[output]\ndirectory = \"out\"\n[reference]");
  test::write_text(dir + "/r.toml", text);
  const DdRecipe r = parse_dd_recipe(dir + "/r.toml");
  // The classical solution (uniaxial tension with free lateral faces: a uniform state,
  // theta = 0), computed independently of the recipe run: its states and copies scaled by
  // 0.7 and 1.3 (distractors) are the data set.
  const fem::Mesh mesh = build_recipe_mesh(r);
  const fem::MaterialPoints mp = fem::build_micropolar_points(mesh);
  const std::vector<fem::DirichletCondition> bcs = micropolar_dirichlet(r.dirichlet, 3, "r");
  const MicropolarElasticSolution ref = solve_micropolar_elastic(
      mp, r.micropolar.reference, PlaneCondition::Strain, fem::constrained_dofs(mesh, bcs, 6),
      fem::micropolar_loads(mesh, r.neumann, r.micropolar.couples, 0),
      fem::prescribed_displacements(mesh, bcs, 0, 6));
  MicropolarDataPoints data;
  data.dimension = MicropolarDimension::Spatial;
  for (double scale : {1.0, 0.7, 1.3})
    for (double v : ref.states) data.values.push_back(scale * v);
  data.n = static_cast<int64_t>(data.values.size() / 36);
  io::write_material_dataset(dir + "/data.h5", micropolar_dataset(data));
  const RecipeRunSummary s = run_micropolar_recipe(r);
  ASSERT_TRUE(s.converged);
  ASSERT_EQ(s.errors.size(), 1u);
  EXPECT_EQ(s.search_dims, 36);
  // The metric is the material law: the elastic predictor is the classical solution, whose
  // states are data points (distance 0), so the data-driven solution is the classical one up
  // to round-off (1e-9 in relative energy norm; measured ~1e-15). The state is uniform on
  // purpose: the float32 index cannot rank data points closer than ~1e-5 |z|^2 in squared
  // distance, so the nearly equal states of neighbouring points of a non-uniform field would
  // be interchangeable at the 1e-6 level.
  EXPECT_LT(s.errors[0].strain, 1e-9);
  EXPECT_LT(s.errors[0].stress, 1e-9);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/out/summary.json"));
  EXPECT_EQ(j["continuum"], "micropolar");
  EXPECT_EQ(j["steps"].size(), 1u);
  const std::string vtu = slurp(dir + "/out/mesh_00000.vtu");
  for (const char* f : {"\"displacement\"", "\"microrotation\"", "\"couple_stress\"", "\"curvature\""})
    EXPECT_NE(vtu.find(f), std::string::npos) << f;
  // Equilibrium: the x-reaction on x = 0 balances the 1 MPa traction on the 1 m^2 face.
  const std::string csv = slurp(dir + "/out/steps.csv");
  EXPECT_NE(csv.find("reaction_xmin_theta_z"), std::string::npos) << csv;
  EXPECT_NEAR(csv_value(csv, 1, "reaction_xmin_x"), -1.0e6, 1e-3);
  std::filesystem::remove_all(dir);
}
