/// \file host_DdRecipe.cpp
/// \brief `dd solve` recipes: a small plate-with-a-hole run writes ParaView files, CSV,
///        JSON and PNG outputs whose numbers agree with the solver; a saved index is
///        reused; bad recipes (unknown key, version, metric, history columns) and bad data
///        are refused with messages naming the key.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "ddsolver/synthetic/Synthetic.hpp"
#include "host/app/dd/Recipe.hpp"
#include "host/app/dd/RecipeRun.hpp"
#include "host/common/Error.hpp"
#include "host/io/MaterialDataSet.hpp"
#include "host/viz/Plot2D.hpp"
#include "support/DdRecipeTestSupport.hpp"
#include "support/ErrorTestSupport.hpp"

using namespace grainlab;
using namespace grainlab::dd;

namespace {

std::string tmp_dir() { return test::recipe_tmp_dir("ddrecipe"); }
using test::slurp;

const char* kRecipe = R"(version = 1
[mesh]
type = "plate_with_hole"
half_width = 1.0
radius = 0.3
n_arc = 3
n_radial = 4
grading = 2.0
[load]
steps = 2
[[dirichlet]]
boundary = "xmin"
component = "x"
value = 0.0
[[dirichlet]]
boundary = "ymin"
component = 1
values = [0.0, 0.0]
[[neumann]]
boundary = "xmax"
traction = [1.0e6, 0.0]
factors = [0.5, 1.0]
[data]
file = "data.h5"
[metric]
type = "isotropic"
young = 100e6
poisson = 0.3
[search]
index = "flat"
[solver]
max_iterations = 200
[output]
directory = "out"
[reference]
young = 100e6
poisson = 0.3
)";

}  // namespace

TEST(DdRecipe, plate_recipe_runs_and_writes_all_outputs) {
  const std::string dir = tmp_dir();
  io::write_material_dataset(dir + "/data.h5",
                         elastic_grid_dataset(isotropic_stiffness_young(100e6, 0.3), {0, 1, 5},
                                              {0.0, -0.015, -0.016}, {0.034, 0.003, 0.004}, 13));
  test::write_text(dir + "/plate.toml", kRecipe);
  const DdRecipe r = parse_dd_recipe(dir + "/plate.toml");
  EXPECT_EQ(r.steps, 2);
  EXPECT_EQ(r.data_file, dir + "/data.h5");
  const RecipeRunSummary s = run_dd_recipe(r);
  ASSERT_TRUE(s.converged);
  ASSERT_EQ(s.steps.size(), 2u);
  ASSERT_EQ(s.errors.size(), 2u);
  // Errors of a 13-point grid on this plate: about 0.1 (the 17-point grid of
  // host_DdSolver gives 0.06-0.09); anything above 0.3 means a broken pipeline.
  EXPECT_LT(s.errors[1].stress, 0.3);
  for (const char* f : {"mesh_00000.vtu", "points_00001.vtu", "solution.pvd", "convergence.csv", "steps.csv",
                        "summary.json", "convergence.png", "reactions.png"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + f)) << f;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/out/summary.json"));
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["steps"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["steps"][1]["rms_stress"].get<double>(), s.errors[1].stress);
  // The x-reaction on the symmetry line balances the applied load (1 MPa x 1 m x factor)
  // to the precision of the data-driven equilibrium (exact: Eq. 4.10 is solved exactly).
  const std::string steps = slurp(dir + "/out/steps.csv");
  EXPECT_NE(steps.find("reaction_xmin_x"), std::string::npos);
  EXPECT_NE(steps.find(",-1000000,"), std::string::npos) << steps;
  const std::string png = slurp(dir + "/out/convergence.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  std::filesystem::remove_all(dir);
}

TEST(DdRecipe, bad_recipes_are_refused_naming_the_key) {
  const std::string dir = tmp_dir();
  const std::string p = dir + "/bad.toml";
  auto with = [&](const std::string& from, const std::string& to) {
    test::write_replaced(p, kRecipe, from, to);
  };
  with("[search]\nindex", "[search]\nindexx");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "unknown key 'indexx'");
  with("version = 1", "version = 7");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "version 7");
  with("values = [0.0, 0.0]", "values = [0.0]");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "[load] steps = 2");
  with("component = 1", "component = \"w\"");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "component");
  with("type = \"plate_with_hole\"", "type = \"sphere\"");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "unknown mesh type 'sphere'");
  with("poisson = 0.3\n[search]", "poisson = 0.5\n[search]");
  test::expect_error_containing([&] { build_recipe_metric(parse_dd_recipe(p)); }, "[metric]");
  with("[solver]", "[history]\nmode = \"internal_variables\"\n[solver]");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "history.group");
  with("[solver]", "[solver]\ninitial = \"predictor\"");
  test::expect_error_containing([&] { parse_dd_recipe(p); },
                                "[solver] key 'initial': unknown initial assignment");
  // A recipe's known names leave out 'given' (an API-only option), which it refuses.
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "(known: random, metric (= elastic_predictor))");
  with("[solver]", "[solver]\ninitial = \"given\"");
  test::expect_error_containing([&] { parse_dd_recipe(p); },
                                "[solver] key 'initial': initial assignment 'given' is an API option only");
  test::write_text(p, "version = 1\n[mesh\n");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "cannot read recipe");
  // Energy history on elastic data without a dissipation column.
  io::write_material_dataset(dir + "/data.h5", [] {
    io::MaterialDataSet ds = elastic_grid_dataset(isotropic_stiffness_young(100e6, 0.3), {0}, {0.0}, {1e-3}, 3);
    ds.columns[13] = "Diss";
    return ds;
  }());
  with("[solver]", "[history]\nmode = \"energy\"\n[solver]");
  test::expect_error_containing([&] { run_dd_recipe(parse_dd_recipe(p)); }, "no column 'D'");
  std::filesystem::remove_all(dir);
}

TEST(DdRecipe, physical_values_outside_their_ranges_are_refused) {
  // Issue #24: every physical value of a recipe has a plausible range
  // (docs/formats/dd-recipe.md "Ranges"); a value outside it is refused naming the key,
  // the value and the range, one inside it (however large) is accepted.
  const std::string dir = tmp_dir();
  const std::string p = dir + "/range.toml";
  auto error_with = [&](const std::string& from, const std::string& to, const std::string& needle) {
    test::write_replaced(p, kRecipe, from, to);
    test::expect_error_containing([&] { parse_dd_recipe(p); }, needle);
  };
  error_with("value = 0.0", "value = -9223372036854775808",
             "[[dirichlet]] #1 key 'value' = -9.223372037e+18 is out of range [-1000000000, 1000000000] m");
  error_with("value = 0.0", "value = 4294967297",
             "[[dirichlet]] #1 key 'value' = 4294967297 is out of range");
  error_with("values = [0.0, 0.0]", "values = [0.0, 1e300]",
             "[[dirichlet]] #2 key 'values' entry 2 = 1e+300 is out of range [-1000000000, 1000000000] m");
  error_with("traction = [1.0e6, 0.0]", "traction = [1.0e6, -2e12]",
             "[[neumann]] #1 key 'traction' entry 2 = -2e+12 is out of range [-1e+12, 1e+12] Pa");
  error_with("factors = [0.5, 1.0]", "factors = [0.5, 1e300]",
             "[[neumann]] #1 key 'factors' entry 2 = 1e+300 is out of range [-1e+12, 1e+12]");
  error_with(
      "factors = [0.5, 1.0]", "factors = [0.5, 2e6]",
      "[[neumann]] #1: traction x factor = 2e+12 Pa at load step 1 is out of range [-1e+12, 1e+12] Pa");
  error_with("young = 100e6\npoisson = 0.3\n[search]", "young = 1e300\npoisson = 0.3\n[search]",
             "[metric] key 'young' = 1e+300 is out of range [1e-06, 1e+13] Pa");
  error_with("young = 100e6\npoisson = 0.3\n[search]", "young = 100e6\npoisson = -1\n[search]",
             "[metric] key 'poisson' = -1 is out of range (-1, 0.5)");
  error_with("[reference]\nyoung = 100e6", "[reference]\nyoung = -5",
             "[reference] key 'young' = -5 is out of range [1e-06, 1e+13] Pa");
  error_with("half_width = 1.0", "half_width = 1e300", "[mesh] key 'half_width' = 1e+300 is out of range");
  error_with("radius = 0.3", "radius = 0", "[mesh] key 'radius' = 0 is out of range [1e-09, 1000000000] m");
  error_with("grading = 2.0", "grading = 1e-300",
             "[mesh] key 'grading' = 1e-300 is out of range [0.001, 1000]");
  error_with("[solver]\n", "[solver]\ndistance_tolerance = 2\n",
             "[solver] key 'distance_tolerance' = 2 is out of range [0, 1]");
  error_with("[solver]", "[history]\ndissipation_rel_tol = 1e300\n[solver]",
             "[history] key 'dissipation_rel_tol' = 1e+300 is out of range [0, 1]");
  error_with("[solver]", "[history]\ndissipation_abs_tol = -1\n[solver]",
             "[history] key 'dissipation_abs_tol' = -1 is out of range [0, 1e+12] Pa");
  error_with("[solver]", "[history]\nenergy_weight = 1e7\n[solver]",
             "[history] key 'energy_weight' = 10000000 is out of range [0, 1000000]");
  error_with(
      "[solver]",
      "[history]\nmode = \"internal_variables\"\n[[history.group]]\ncolumns = [\"q\"]\nweight = 1e300\n"
      "[solver]",
      "[[history.group]] #1 key 'weight' = 1e+300 is out of range [-10000000, 10000000] sqrt(Pa)");
  error_with("type = \"isotropic\"\nyoung = 100e6\npoisson = 0.3",
             "type = \"parameter_free\"\nyoung = 100e6\npoisson = 0.3\nbound_ratio = 1e300",
             "[metric] key 'bound_ratio' = 1e+300 is out of range [1, 1000000]");
  std::string matrix = "type = \"matrix\"\nmatrix = [";
  for (int i = 0; i < 6; ++i) {
    matrix += i ? ", [" : "[";
    for (int j = 0; j < 6; ++j) matrix += cat(j ? ", " : "", i == j ? (i == 2 ? "1e300" : "1e8") : "0");
    matrix += "]";
  }
  matrix += "]";
  error_with("type = \"isotropic\"\nyoung = 100e6\npoisson = 0.3", matrix,
             "[metric] key 'matrix' row 3 entry 3 = 1e+300 is out of range [-1e+13, 1e+13] Pa");
  // Inside the ranges, however large: accepted.
  test::write_replaced(p, kRecipe, "young = 100e6\npoisson = 0.3\n[search]",
                       "young = 4294967297\npoisson = 0.3\n[search]");
  EXPECT_EQ(parse_dd_recipe(p).metric.young, 4294967297.0);
  test::write_replaced(p, kRecipe, "factors = [0.5, 1.0]", "factors = [0.5, 1e6]");
  EXPECT_EQ(parse_dd_recipe(p).neumann.at(0).factors.at(1), 1e6);
  std::filesystem::remove_all(dir);
}

TEST(DdRecipe, line_plot_renders_axes_and_series) {
  viz::PlotSeries a;
  a.x = {1, 2, 3, 4};
  a.y = {1e-1, 3e-2, 1e-2, 2e-3};
  a.label = "decay";
  viz::PlotOptions o;
  o.title = "test";
  o.log_y = true;
  const io::RgbImage img = viz::plot_lines({a}, o);
  EXPECT_EQ(img.width, 800);
  int colored = 0;
  for (size_t i = 0; i + 2 < img.rgb.size(); i += 3)
    if (img.rgb[i] == a.color[0] && img.rgb[i + 1] == a.color[1] && img.rgb[i + 2] == a.color[2]) ++colored;
  EXPECT_GT(colored, 200);  // the curve and its legend sample are drawn
  viz::PlotSeries empty;
  empty.x = {1};
  empty.y = {-1};  // not plottable on a log axis
  EXPECT_THROW(viz::plot_lines({empty}, o), Error);
}

// [search] tracker: the certified tracker answers the same assignments as the exact flat
// index, so the run gives the same steps; the combinations it does not serve are refused.
TEST(DdRecipe, tracker_gives_the_same_run_and_bad_combinations_are_refused) {
  const std::string dir = tmp_dir();
  io::write_material_dataset(dir + "/data.h5",
                         elastic_grid_dataset(isotropic_stiffness_young(100e6, 0.3), {0, 1, 5},
                                              {0.0, -0.015, -0.016}, {0.034, 0.003, 0.004}, 13));
  test::write_text(dir + "/plain.toml", kRecipe);
  test::write_replaced(dir + "/tracked.toml", kRecipe, "index = \"flat\"",
                       "index = \"flat\"\ntracker = true\ntracker_list = 8");
  const DdRecipe tracked = parse_dd_recipe(dir + "/tracked.toml");
  EXPECT_TRUE(tracked.tracker);
  EXPECT_EQ(tracked.tracker_list, 8);
  const RecipeRunSummary a = run_dd_recipe(parse_dd_recipe(dir + "/plain.toml"), dir + "/out_plain");
  const RecipeRunSummary b = run_dd_recipe(tracked, dir + "/out_tracked");
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (size_t k = 0; k < a.steps.size(); ++k) {
    EXPECT_EQ(a.steps[k].iterations, b.steps[k].iterations) << k;
    EXPECT_EQ(a.steps[k].global_distance, b.steps[k].global_distance) << k;
  }
  const std::string p = dir + "/bad.toml";
  test::write_replaced(p, kRecipe, "index = \"flat\"", "index = \"flat\"\ntracker_list = 0");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "[search] key 'tracker_list' must be >= 1");
  test::write_replaced(p, kRecipe, "index = \"flat\"",
                       "index = \"flat\"\ntracker = true\n[history]\nmode = \"energy\"");
  test::expect_error_containing([&] { parse_dd_recipe(p); },
                                "the energy-based history restricts every search");
  test::write_replaced(p, kRecipe, "index = \"flat\"", "index = \"flat\"\ntracker = true");
  test::write_replaced(p, slurp(p), "type = \"isotropic\"", "type = \"parameter_free\"");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "the certified tracker serves the fixed metric");
  std::filesystem::remove_all(dir);
}

// [metric] type = "parameter_free" (thesis Eq. 6.9 for the local continuum): the plate
// recipe runs with bound_ratio = 2 to the accuracy of the fixed metric's run (the same
// 0.3 bound on the 13-point grid's error); bound_ratio = 1 reproduces the fixed metric's
// run (same iterations, global distances to round-off of the two evaluations, 1e-10);
// bad bound ratios are refused naming the key.
TEST(DdRecipe, parameter_free_metric_recipe_runs_and_bad_keys_are_refused) {
  const std::string dir = tmp_dir();
  write_material_dataset(dir + "/data.h5",
                         elastic_grid_dataset(isotropic_stiffness_young(100e6, 0.3), {0, 1, 5},
                                              {0.0, -0.015, -0.016}, {0.034, 0.003, 0.004}, 13));
  const std::string pf = "type = \"parameter_free\"";
  test::write_text(dir + "/fixed.toml", kRecipe);
  test::write_replaced(dir + "/pf.toml", kRecipe, "type = \"isotropic\"", pf + "\nbound_ratio = 2.0");
  test::write_replaced(dir + "/one.toml", kRecipe, "type = \"isotropic\"", pf + "\nbound_ratio = 1.0");
  const DdRecipe r = parse_dd_recipe(dir + "/pf.toml");
  EXPECT_EQ(r.metric.type, "parameter_free");
  EXPECT_EQ(r.metric.bound_ratio, 2.0);
  const RecipeRunSummary s = run_dd_recipe(r, dir + "/out_pf");
  ASSERT_TRUE(s.converged);
  ASSERT_EQ(s.errors.size(), 2u);
  EXPECT_LT(s.errors[1].strain, 0.3);
  EXPECT_LT(s.errors[1].stress, 0.3);
  const RecipeRunSummary a = run_dd_recipe(parse_dd_recipe(dir + "/fixed.toml"), dir + "/out_fixed");
  const RecipeRunSummary b = run_dd_recipe(parse_dd_recipe(dir + "/one.toml"), dir + "/out_one");
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (size_t k = 0; k < a.steps.size(); ++k) {
    EXPECT_EQ(a.steps[k].iterations, b.steps[k].iterations) << k;
    EXPECT_NEAR(a.steps[k].global_distance, b.steps[k].global_distance, 1e-10 * a.steps[k].global_distance)
        << k;
  }
  const std::string p = dir + "/bad.toml";
  test::write_replaced(p, kRecipe, "type = \"isotropic\"", pf + "\nbound_ratio = 0.5");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "[metric] key 'bound_ratio' must be >= 1");
  test::write_replaced(p, kRecipe, "poisson = 0.3\n[search]", "poisson = 0.3\nbound_ratio = 2.0\n[search]");
  test::expect_error_containing([&] { parse_dd_recipe(p); }, "applies to type = \"parameter_free\" only");
  std::filesystem::remove_all(dir);
}
