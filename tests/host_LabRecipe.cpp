// Recipe parsing (host/app/lab/LabRecipe.hpp), the time-series table and the triaxial summary.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "host/app/lab/LabRecipe.hpp"
#include "host/app/lab/TimeSeries.hpp"
#include "host/common/Error.hpp"
#include "host/io/Hdf5.hpp"
#include "host/lab/TriaxialSummary.hpp"
#include "host/lab/VoidRatioSearch.hpp"
#include "host/morphology/MorphologyGenerate.hpp"
#include "host/morphology/MorphologyLibrary.hpp"
#include "support/TestData.hpp"

namespace {

using namespace grainlab;
using namespace grainlab::lab;

std::string write_recipe(const std::string& name, const std::string& text) {
  const std::string path = std::string("lab_recipe_") + name + ".toml";
  std::ofstream(path) << text;
  return path;
}

const char* kGood = R"(
version = 1
[run]
name = "t"
seed = 3
[morphology]
kind = "sphere"
count = 2
diameter = 1e-3
cells_per_diameter = 16
nodes = 100
[material]
mu = 0.5
[[stage]]
type = "pluviate"
grains = 20
drop_height = 1e-3
[[stage]]
type = "consolidate"
name = "iso"
pressure = 5e4
[[stage]]
type = "triaxial"
axial_strain = 0.05
lateral_pressure = 5e4
)";

std::string error_of(const std::string& text) {
  try {
    parse_lab_recipe(write_recipe("bad", text));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& a, const std::string& b) {
  const auto k = s.find(a);
  if (k != std::string::npos) s.replace(k, a.size(), b);
  return s;
}

TEST(LabRecipe, parses_stages_with_defaults_from_table_3_1) {
  const LabRecipe r = parse_lab_recipe(write_recipe("good", kGood));
  ASSERT_EQ(r.stages.size(), 3u);
  EXPECT_EQ(r.stages[0].name, "1_pluviate");
  EXPECT_EQ(r.stages[1].name, "iso");
  EXPECT_EQ(std::get<ConsolidateStage>(r.stages[1].stage).pressure, 5e4);
  EXPECT_EQ(std::get<TriaxialStage>(r.stages[2].stage).axial_strain, 0.05);
  EXPECT_EQ(r.material.density, 2500.0);  // Table 3.1 defaults where the recipe is silent
  EXPECT_EQ(r.material.kn, 3e4);
  EXPECT_EQ(r.material.kt, 2.7e4);
  EXPECT_EQ(r.material.mu, 0.5);
  EXPECT_EQ(r.material.restitution, 0.6);
  EXPECT_EQ(r.seed, 3u);
  EXPECT_EQ(r.morphology.generate.count, 2);
}

TEST(LabRecipe, refuses_bad_input_naming_the_key) {
  // A typo in a key: named, with the known keys.
  EXPECT_NE(error_of(replace(kGood, "pressure = 5e4", "presure = 5e4")).find("unknown key 'presure'"),
            std::string::npos);
  // Out of range: named, with the allowed range.
  const std::string neg = error_of(replace(kGood, "pressure = 5e4", "pressure = -5e4"));
  EXPECT_NE(neg.find("pressure"), std::string::npos) << neg;
  EXPECT_NE(neg.find("iso"), std::string::npos) << neg;
  const std::string mu = error_of(replace(kGood, "mu = 0.5", "mu = -0.1"));
  EXPECT_NE(mu.find("[material] key 'mu' must be in [0, 10]"), std::string::npos) << mu;
  const std::string type = error_of(replace(kGood, "pressure = 5e4", "pressure = \"high\""));
  EXPECT_NE(type.find("'pressure' must be a number"), std::string::npos) << type;
  const std::string dt = error_of(replace(kGood, "[material]", "[engine]\ndt = 1e-3\n[material]"));
  EXPECT_NE(dt.find("above the stability limit"), std::string::npos) << dt;
  const std::string strain = error_of(replace(kGood, "axial_strain = 0.05", "axial_strain = 1.5"));
  EXPECT_NE(strain.find("axial_strain"), std::string::npos) << strain;
  const std::string order = error_of(replace(kGood, "type = \"consolidate\"\nname = \"iso\"\npressure = 5e4",
                                             "type = \"insert\"\ngrains = 3"));
  EXPECT_NE(order.find("only as the first stage"), std::string::npos) << order;
  const std::string ver = error_of(replace(kGood, "version = 1", "version = 2"));
  EXPECT_NE(ver.find("version 2 is not supported"), std::string::npos) << ver;
  const std::string stage = error_of(replace(kGood, "type = \"triaxial\"", "type = \"triax\""));
  EXPECT_NE(stage.find("unknown stage type 'triax'"), std::string::npos) << stage;
  // Every message names the file.
  EXPECT_NE(neg.find("lab_recipe_bad.toml"), std::string::npos) << neg;
}

TEST(LabTimeSeries, csv_and_hdf5_hold_the_rows) {
  TimeSeries ts({"step", "p"});
  ts.append("a", {0, 1.5});
  ts.append("a", {1, 2.5});
  ts.append("b", {2, 3.5});
  EXPECT_EQ(ts.values("p", "b"), std::vector<double>{3.5});
  EXPECT_THROW(ts.column("q"), Error);
  ts.write_csv("lab_ts.csv");
  ts.write_hdf5("lab_ts.h5");
  std::ifstream in("lab_ts.csv");
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, "stage,step,p");
  EXPECT_EQ(row, "a,0,1.5");
  const io::h5::Location f = io::h5::open_file("lab_ts.h5");
  io::h5::check_schema(f, kTimeSeriesFormat, kTimeSeriesVersion);
  std::vector<hsize_t> dims;
  const auto v = f.read<double>("values", &dims);
  ASSERT_EQ(dims.size(), 2u);
  EXPECT_EQ(dims[0], 3u);
  EXPECT_EQ(v[5], 3.5);
  EXPECT_EQ(io::h5::read_strings(f, "stage_names", 2), (std::vector<std::string>{"a", "b"}));
}

TEST(LabTimeSeries, reads_back_and_truncates) {
  TimeSeries ts({"step", "p"});
  ts.append("a", {0, 1.5});
  ts.append("a", {1, 0.1 + 0.2});
  ts.append("b", {2, 3.5});
  ts.write_hdf5("lab_ts_back.h5");
  TimeSeries back = TimeSeries::read_hdf5("lab_ts_back.h5");
  EXPECT_EQ(back.columns(), ts.columns());
  EXPECT_EQ(back.stages(), ts.stages());
  EXPECT_EQ(back.values("p"), ts.values("p"));  // bit for bit
  back.truncate(2);
  EXPECT_EQ(back.rows(), 2u);
  EXPECT_EQ(back.stages(), std::vector<std::string>{"a"});
  EXPECT_THROW(back.truncate(3), Error);
}

TEST(LabRecipe, parses_checkpoint_keys_and_refuses_dot_names) {
  const LabRecipe d = parse_lab_recipe(write_recipe("ck_default", kGood));
  EXPECT_EQ(d.checkpoint_every_steps, 0);
  EXPECT_EQ(d.checkpoint_every_seconds, 300.0);
  const LabRecipe r = parse_lab_recipe(write_recipe(
      "ck", replace(kGood, "seed = 3", "seed = 3\ncheckpoint_every_steps = 500\ncheckpoint_every_seconds = 60")));
  EXPECT_EQ(r.checkpoint_every_steps, 500);
  EXPECT_EQ(r.checkpoint_every_seconds, 60.0);
  const std::string neg = error_of(replace(kGood, "seed = 3", "seed = 3\ncheckpoint_every_steps = -1"));
  EXPECT_NE(neg.find("checkpoint_every_steps"), std::string::npos) << neg;
  const std::string inf = error_of(replace(kGood, "seed = 3", "seed = 3\ncheckpoint_every_seconds = inf"));
  EXPECT_NE(inf.find("checkpoint_every_seconds"), std::string::npos) << inf;
  for (const char* name : {"..", "."}) {
    const std::string e = error_of(replace(kGood, "name = \"t\"", std::string("name = \"") + name + "\""));
    EXPECT_NE(e.find("not only dots"), std::string::npos) << e;
  }
  EXPECT_NO_THROW(parse_lab_recipe(write_recipe("dotted", replace(kGood, "name = \"t\"", "name = \"a.b\""))));
}

// Synthetic curve with known figures: sigma_r = 100 kPa; the principal stress ratio rises
// linearly to that of phi = 40 deg at 2% strain and falls to phi = 30 deg at 6%, then stays;
// eps_v rises with slope 0.5 to 1% strain, then falls with slope -0.6 (sin psi = 0.6 / 2.6).
TEST(LabTriaxialSummary, recovers_friction_and_dilatancy_angles_of_a_synthetic_curve) {
  TriaxialCurve c;
  const double sr = 1e5, deg = M_PI / 180;
  const double k40 = (1 + std::sin(40 * deg)) / (1 - std::sin(40 * deg));
  const double k30 = (1 + std::sin(30 * deg)) / (1 - std::sin(30 * deg));
  for (int i = 0; i <= 1000; ++i) {
    const double e = 1e-4 * i;
    const double k =
        e < 0.02 ? 1 + (k40 - 1) * e / 0.02 : (e < 0.06 ? k40 + (k30 - k40) * (e - 0.02) / 0.04 : k30);
    c.eps_a.push_back(e);
    c.sigma_a.push_back(k * sr);
    c.sigma_r.push_back(sr);
    c.eps_v.push_back(e < 0.01 ? 0.5 * e : 0.005 - 0.6 * (e - 0.01));
  }
  const TriaxialFigures f = summarize_triaxial(c, 0.005);
  // The peak is a sample point, so the angle is exact to round-off.
  EXPECT_NEAR(f.peak_friction_angle, 40.0, 1e-9);
  EXPECT_NEAR(f.peak_axial_strain, 0.02, 1e-12);
  EXPECT_NEAR(f.end_friction_angle, 30.0, 1e-9);  // constant over the last 10%
  EXPECT_TRUE(f.has_peak);
  EXPECT_TRUE(f.dilates);
  EXPECT_NEAR(f.max_contraction, 0.005, 1e-12);
  EXPECT_NEAR(f.max_contraction_strain, 0.01, 1e-12);
  // Windows entirely in the linear dilating branch fit the slope exactly.
  EXPECT_NEAR(f.max_dilatancy_angle, std::asin(0.6 / 2.6) / deg, 1e-6);
  EXPECT_FALSE(describe_triaxial(f, sr).empty());
  // A monotonic curve has no peak even though its maximum exceeds the mean of the last 10%.
  TriaxialCurve m = c;
  for (size_t i = 0; i < m.eps_a.size(); ++i) m.sigma_a[i] = sr * (1 + 3 * m.eps_a[i]);
  EXPECT_FALSE(summarize_triaxial(m).has_peak);
}

using test::test_data_file;

TEST(LabRecipe, parses_a_periodic_recipe) {
  const LabRecipe r = parse_lab_recipe(test_data_file("lab_periodic.toml"));
  EXPECT_TRUE(r.periodic);
  ASSERT_EQ(r.stages.size(), 5u);
  EXPECT_EQ(std::get<InsertStage>(r.stages[0].stage).solid_fraction, 0.3);
  EXPECT_EQ(std::get<ConsolidateStage>(r.stages[1].stage).equilibrium.kinetic_energy_ratio, 5e-2);
  EXPECT_EQ(std::get<TriaxialStage>(r.stages[2].stage).lateral_pressure, 50e3);
  const auto& sh = std::get<SimpleShearStage>(r.stages[4].stage);
  EXPECT_EQ(r.stages[4].type, "simple_shear");
  EXPECT_EQ(sh.shear_strain, 0.01);
  EXPECT_EQ(sh.normal_pressure, 50e3);
  EXPECT_FALSE(sh.reverse);
  EXPECT_FALSE(parse_lab_recipe(write_recipe("walls", kGood)).periodic);  // default boundary: walls
}

TEST(LabRecipe, refuses_stages_of_the_other_boundary_naming_the_key) {
  // A periodic stage in a wall-bounded run.
  const std::string shear =
      error_of(replace(kGood, "type = \"triaxial\"\naxial_strain = 0.05\nlateral_pressure = 5e4",
                       "type = \"simple_shear\"\nshear_strain = 0.05"));
  EXPECT_NE(shear.find("[[stage]] #3 key 'type': stage type 'simple_shear' needs a periodic cell"),
            std::string::npos)
      << shear;
  EXPECT_NE(shear.find("boundary = \"walls\""), std::string::npos) << shear;
  // Wall-only stages and keys in a periodic run.
  const std::string periodic = replace(kGood, "seed = 3", "seed = 3\nboundary = \"periodic\"");
  const std::string plu = error_of(periodic);
  EXPECT_NE(plu.find("[[stage]] #1 key 'type': stage type 'pluviate' needs the wall box"), std::string::npos)
      << plu;
  const std::string ins = replace(periodic, "type = \"pluviate\"\ngrains = 20\ndrop_height = 1e-3",
                                  "type = \"insert\"\ngrains = 20");
  EXPECT_EQ(error_of(ins), "");
  const std::string cv =
      error_of(replace(ins, "axial_strain = 0.05", "axial_strain = 0.05\nconstant_volume = true"));
  EXPECT_NE(cv.find("key 'constant_volume': constant-volume compression is for wall-bounded runs"),
            std::string::npos)
      << cv;
  const std::string box = error_of(replace(ins, "grains = 20", "grains = 20\nbox = [1e-2, 1e-2, 1e-2]"));
  EXPECT_NE(box.find("key 'box'"), std::string::npos) << box;
  const std::string bnd = error_of(replace(kGood, "seed = 3", "seed = 3\nboundary = \"torus\""));
  EXPECT_NE(bnd.find("[run] key 'boundary' must be \"walls\" or \"periodic\""), std::string::npos) << bnd;
}

TEST(LabRecipe, parses_and_checks_target_void_ratio_keys) {
  const std::string target =
      "pressure = 5e4\ntarget_void_ratio = 0.62\nvoid_ratio_tolerance = 0.005\n"
      "friction_range = [0.0, 0.8]\nmax_trials = 6";
  const LabRecipe r = parse_lab_recipe(write_recipe("target", replace(kGood, "pressure = 5e4", target)));
  const auto& c = std::get<ConsolidateStage>(r.stages[1].stage);
  EXPECT_EQ(c.target_void_ratio, 0.62);
  EXPECT_EQ(c.void_ratio_tolerance, 0.005);
  EXPECT_EQ(c.friction_range[1], 0.8);
  EXPECT_EQ(c.max_trials, 6);
  const std::string fr = error_of(replace(kGood, "pressure = 5e4", target + "\nfriction = 0.3"));
  EXPECT_NE(fr.find("lab stage 'iso' (consolidate): friction = 0.3 is out of range"), std::string::npos)
      << fr;
  const std::string tol = error_of(replace(kGood, "pressure = 5e4",
                                           "pressure = 5e4\ntarget_void_ratio = 0.6\n"
                                           "void_ratio_tolerance = 0.9"));
  EXPECT_NE(tol.find("void_ratio_tolerance = 0.9"), std::string::npos) << tol;
  const std::string rng = error_of(replace(kGood, "pressure = 5e4",
                                           "pressure = 5e4\ntarget_void_ratio = 0.6\n"
                                           "friction_range = [0.5, 0.2]"));
  EXPECT_NE(rng.find("friction_range[1]"), std::string::npos) << rng;
  // Periodic runs: the same keys, accepted, and the same checks naming the key.
  const std::string periodic =
      replace(replace(kGood, "seed = 3", "seed = 3\nboundary = \"periodic\""),
              "type = \"pluviate\"\ngrains = 20\ndrop_height = 1e-3", "type = \"insert\"\ngrains = 20");
  const LabRecipe p =
      parse_lab_recipe(write_recipe("periodic_target", replace(periodic, "pressure = 5e4", target)));
  EXPECT_TRUE(p.periodic);
  EXPECT_EQ(std::get<ConsolidateStage>(p.stages[1].stage).target_void_ratio, 0.62);
  const std::string ptol = error_of(replace(periodic, "pressure = 5e4",
                                            "pressure = 5e4\ntarget_void_ratio = 0.6\n"
                                            "void_ratio_tolerance = 0.9"));
  EXPECT_NE(ptol.find("lab stage 'iso' (consolidate): void_ratio_tolerance = 0.9 is out of range"),
            std::string::npos)
      << ptol;
  const std::string ptrials = error_of(
      replace(periodic, "pressure = 5e4", "pressure = 5e4\ntarget_void_ratio = 0.6\nmax_trials = 1"));
  EXPECT_NE(ptrials.find("max_trials = 1 is out of range"), std::string::npos) << ptrials;
}

// Friction search on a synthetic monotonic void-ratio curve e(mu) = 0.55 + 0.25 tanh(2 mu)
// (the shape measured: fast rise at low friction, plateau beyond mu ~ 1): the target
// 0.70 (mu* = atanh(0.6) / 2 = 0.3466) is reached within 1e-3 in a few secant steps.
TEST(LabVoidRatioSearch, finds_the_friction_of_a_target_on_a_monotonic_curve) {
  const auto e = [](double mu) { return 0.55 + 0.25 * std::tanh(2 * mu); };
  VoidRatioSearch s(0.70, 1e-3, 0.0, 1.0, 12);
  while (!s.done()) {
    const double mu = s.next();
    s.add({mu, e(mu), true});
  }
  EXPECT_TRUE(s.reached()) << s.describe();
  EXPECT_NEAR(s.best().friction, 0.5 * std::atanh(0.6), 0.01) << s.describe();
  EXPECT_LE(s.trials().size(), 8u) << s.describe();  // bisection alone would need ~9
  // A target outside the curve's range stops after the two ends, with the nearer end best.
  VoidRatioSearch out(0.90, 1e-3, 0.0, 1.0, 12);
  while (!out.done()) {
    const double mu = out.next();
    out.add({mu, e(mu), true});
  }
  EXPECT_EQ(out.trials().size(), 2u);
  EXPECT_FALSE(out.reached());
  EXPECT_EQ(out.best().friction, 1.0);
  EXPECT_NE(out.describe().find("outside the void ratios"), std::string::npos) << out.describe();
}

}  // namespace

namespace {
void expect_has(const std::string& msg, const std::string& needle) {
  EXPECT_NE(msg.find(needle), std::string::npos) << "expected '" << needle << "' in: " << msg;
}
}  // namespace

// Issue #24 item 4: 64-bit integers are range-checked before they are narrowed.
TEST(LabRecipe, integer_keys_never_wrap) {
  // 4294967316 = 2^32 + 20 used to run with 20 grains.
  expect_has(error_of(replace(kGood, "grains = 20", "grains = 4294967316")),
             "[[stage]] #1 key 'grains' = 4294967316 is out of range [1, 2147483647]");
  expect_has(error_of(replace(kGood, "seed = 3", "seed = -1")),
             "[run] key 'seed' = -1 is out of range [0, 9223372036854775807]");
  expect_has(error_of(replace(kGood, "nodes = 100", "nodes = 4294967396")),
             "[morphology] key 'nodes' = 4294967396 is out of range [4, 100000]");
  expect_has(error_of(replace(kGood, "count = 2", "count = 4294967298")),
             "[morphology] key 'count' = 4294967298 is out of range [1, 1000000]");
  expect_has(error_of(replace(kGood, "count = 2", "count = 2\nseed = -5")),
             "[morphology] key 'seed' = -5 is out of range");
  expect_has(error_of(replace(kGood, "[material]", "[output]\nsample_every = -1\n[material]")),
             "[output] key 'sample_every' = -1 is out of range [0, 10000000000]");
  expect_has(error_of(replace(kGood, "[material]", "[engine]\nhistory_slots = 4294967304\n[material]")),
             "[engine] key 'history_slots' = 4294967304 is out of range [1, 1024]");
  expect_has(error_of(replace(kGood, "drop_height = 1e-3",
                              "drop_height = 1e-3\n[stage.equilibrium]\ncheck_every = 4294967496")),
             "key 'check_every' = 4294967496 is out of range [1, 2147483647]");
}

// Issue #24 item 5: huge finite values are refused with their range.
TEST(LabRecipe, physical_keys_have_a_plausible_range) {
  expect_has(error_of(replace(kGood, "mu = 0.5", "mu = 0.5\ndensity = 1e300")),
             "[material] key 'density' = 1e+300 is out of range [1, 100000] kg/m^3");
  expect_has(error_of(replace(kGood, "mu = 0.5", "mu = 0.5\nkn = 1e300")),
             "[material] key 'kn' = 1e+300 is out of range [1e-06, 1e+12] N/m");
  expect_has(error_of(replace(kGood, "mu = 0.5", "mu = 1e300")), "[material] key 'mu' must be in [0, 10]");
  expect_has(
      error_of(replace(kGood, "pressure = 5e4", "pressure = 1e300")),
      "lab stage 'iso' (consolidate): pressure = 1e+300 is out of range; allowed: > 0 Pa and <= 1e10 Pa");
  expect_has(error_of(replace(kGood, "lateral_pressure = 5e4", "lateral_pressure = 1e300")),
             "lateral_pressure = 1e+300 is out of range; allowed: [0, 1e10] Pa");
  expect_has(error_of(replace(kGood, "drop_height = 1e-3", "drop_height = 1e-3\nfriction = 1e300")),
             "friction = 1e+300 is out of range; allowed: [0, 10]");
  expect_has(error_of(replace(kGood, "drop_height = 1e-3", "drop_height = 1e-3\nsettle_damping = 1e300")),
             "settle_damping = 1e+300 is out of range");
  expect_has(error_of(replace(kGood, "drop_height = 1e-3", "drop_height = 1e300")),
             "drop_height = 1e+300 is out of range; allowed: [0, 1000] m");
  expect_has(error_of(replace(kGood, "drop_height = 1e-3", "gravity = 1e300")),
             "gravity = 1e+300 is out of range; allowed: (0, 1e4] m/s^2");
  const std::string hold =
      replace(kGood, "[[stage]]\ntype = \"triaxial\"",
              "[[stage]]\ntype = \"hold\"\ntime = 1e300\n[[stage]]\ntype = \"triaxial\"");
  expect_has(error_of(hold), "time = 1e+300 is out of range; allowed: (0, 1000] s");
  // dt = 1e-300 s would take forever: refused; a hold of 1000 s at dt 1e-11 s exceeds the steps.
  expect_has(error_of(replace(kGood, "[material]", "[engine]\ndt = 1e-300\n[material]")),
             "[engine] key 'dt' = 1e-300 is out of range: 0 (automatic) or [1e-12, 1] s");
  const std::string long_hold =
      replace(replace(hold, "time = 1e300", "time = 1000"), "[material]", "[engine]\ndt = 1e-11\n[material]");
  expect_has(error_of(long_hold), "exceeds 1e+10 (the most steps a stage may take)");
  expect_has(error_of(replace(kGood, "[material]", "[engine]\nskin = 1e300\n[material]")),
             "[engine] key 'skin' = 1e+300 is out of range [0, 1] m");
  expect_has(error_of(replace(kGood, "diameter = 1e-3", "diameter = 1e300")),
             "[morphology] key 'diameter' = 1e+300 is out of range [1e-07, 10] m");
}

// Issue #24 item 3: sizes that cannot fit this machine are refused with the estimate.
TEST(LabRecipe, absurd_sizes_are_refused_with_the_memory_estimate) {
  const std::string grains = error_of(replace(kGood, "grains = 20", "grains = 2000000000"));
  expect_has(grains, "[[stage]] key 'grains' = 2000000000 grains needs about");
  expect_has(grains, "available");
  const std::string count = error_of(replace(replace(kGood, "count = 2", "count = 1000000"),
                                             "cells_per_diameter = 16", "cells_per_diameter = 400"));
  expect_has(count, "[morphology] key 'count' = 1000000 morphologies of 400 cells per diameter needs about");
}

// Issue #24 item 7: a library's grains get the stability check of a given dt; --check opens
// the files a recipe names; a missing file names its key.
TEST(LabRecipe, library_files_are_opened_and_checked_naming_the_key) {
  const std::string lib = "lab_recipe_lib.h5";
  morphology::MorphologySpec spec;
  spec.kind = "sphere";
  spec.count = 1;
  spec.diameter = 1e-3;
  spec.cells_per_diameter = 12;
  spec.nodes = 60;
  morphology::MorphologyLibrary l;
  l.grains = morphology::generate_morphologies(spec, [](const std::string& k) { return k; });
  morphology::write_morphology_library(lib, l);
  const std::string with_lib = replace(
      replace(kGood, "kind = \"sphere\"\ncount = 2\ndiameter = 1e-3\ncells_per_diameter = 16\nnodes = 100",
              "library = \"" + lib + "\""),
      "[material]", "[engine]\ndt = 1e-3\n[material]");
  const LabRecipe r = parse_lab_recipe(write_recipe("lib", with_lib));  // the library is read later
  try {
    check_lab_recipe_files(r);
    ADD_FAILURE() << "dt above the stability limit accepted with a library";
  } catch (const Error& e) {
    expect_has(e.what(), "[engine] key 'dt' = 0.001 s is above the stability limit");
  }
  try {
    recipe_morphologies(r, nullptr);
    ADD_FAILURE() << "dt above the stability limit accepted with a library";
  } catch (const Error& e) {
    expect_has(e.what(), "above the stability limit");
  }
  const LabRecipe missing =
      parse_lab_recipe(write_recipe("missing", replace(with_lib, lib, "no-such-lib.h5")));
  try {
    check_lab_recipe_files(missing);
    ADD_FAILURE() << "a missing library passed the check";
  } catch (const Error& e) {
    expect_has(e.what(), "[morphology] key 'library': cannot open");
    expect_has(e.what(), "no-such-lib.h5");
  }
  std::remove(lib.c_str());
}
