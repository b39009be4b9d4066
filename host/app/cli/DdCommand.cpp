/// \file DdCommand.cpp
/// \brief `grainlab dd solve | generate | drive | info | index build | index info`.
#include "host/app/cli/DdCommand.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <utility>

#include "ddsolver/cauchy/DataAssigner.hpp"
#include "ddsolver/cauchy/MaterialPointDriver.hpp"
#include "ddsolver/micropolar/MicropolarData.hpp"
#include "ddsolver/synthetic/ElasticGrid.hpp"
#include "ddsolver/synthetic/MicropolarPlasticData.hpp"
#include "ddsolver/synthetic/Synthetic.hpp"
#include "host/app/dd/MicropolarRecipeRun.hpp"
#include "host/app/dd/Recipe.hpp"
#include "host/app/dd/RecipeRun.hpp"
#include "host/app/cli/Run.hpp"
#include "host/common/ExitCodes.hpp"
#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/io/MaterialDataSet.hpp"
#include "host/viz/Plot2D.hpp"

namespace grainlab {
namespace cli {
namespace {

dd::Vec6 vec6(const std::vector<double>& v, const char* opt) {
  require(v.size() == 6, opt, " takes 6 Mandel components (11,22,33,sqrt2*23,sqrt2*13,sqrt2*12), got ",
          v.size());
  dd::Vec6 x;
  for (int i = 0; i < 6; ++i) x[i] = v[static_cast<size_t>(i)];
  return x;
}

// ---------------------------------------------------------------- solve
int solve(const std::string& recipe, const std::string& output, bool check) {
  const dd::DdRecipe r = dd::parse_dd_recipe(recipe);
  if (check) {
    dd::check_dd_recipe_files(r);
    std::cout << recipe << ": valid (mesh, data set" << (r.index_file.empty() ? "" : ", index")
              << " opened)\n";
    return 0;
  }
  const dd::RecipeRunSummary s = r.is_micropolar() ? dd::run_micropolar_recipe(r, output, &std::cout)
                                                   : dd::run_dd_recipe(r, output, &std::cout);
  std::cout << "outputs in " << s.output_dir
            << " (solution.pvd, convergence.csv, steps.csv, summary.json, *.png)\n";
  if (!s.converged) {
    std::cerr << "grainlab: dd solve: NOT CONVERGED at load step " << s.steps.back().step << ": "
              << s.steps.back().reason << "\n";
    return exit_status(ExitCode::numerical_failure);
  }
  return 0;
}

// ---------------------------------------------------------------- generate
struct GenerateArgs {
  std::string kind;
  std::string output;
  double young = 100e6, poisson = 0.3;
  std::vector<int> components{0, 1, 5};
  std::vector<double> lo{-1e-3, -1e-3, -1e-3}, hi{1e-3, 1e-3, 1e-3};
  int points = 11;
  double yield_stress = 200e3, hardening = 20e6, step = 2.5e-4;
  std::vector<double> direction{1, 0, 0, 0, 0, 0};
  std::vector<double> peaks{2e-3, 4e-3, 6e-3};
  double noise = 0;
  uint64_t seed = 1;
  dd::MicropolarModuli moduli;  ///< micropolar: the material law of the grid
  std::string plane = "strain";
};

/// `dd generate micropolar`: the plane grid of MicropolarData.hpp over the 6 stress and
/// couple-stress components, strains and curvatures from the isotropic law.
io::MaterialDataSet micropolar_grid(const GenerateArgs& a) {
  require(
      a.lo.size() == 6 && a.hi.size() == 6,
      "dd generate micropolar: --lo and --hi need 6 values each (sigma11, sigma12, sigma21, sigma22 [Pa], "
      "mu31, mu32 [Pa m]), got ",
      a.lo.size(), " and ", a.hi.size());
  require(a.plane == "strain" || a.plane == "stress",
          "dd generate micropolar: --plane must be strain or stress, got '", a.plane, "'");
  dd::MicropolarPlaneGrid g;
  for (size_t i = 0; i < 6; ++i) g.lo[i] = a.lo[i], g.hi[i] = a.hi[i];
  g.n = a.points;
  const dd::PlaneCondition plane =
      a.plane == "strain" ? dd::PlaneCondition::Strain : dd::PlaneCondition::Stress;
  io::MaterialDataSet ds = dd::micropolar_dataset(dd::micropolar_plane_grid_points(a.moduli, plane, g));
  const dd::MicropolarModuli& m = a.moduli;
  for (const auto& kv :
       {std::make_pair("lambda", m.lambda), std::make_pair("mu", m.mu), std::make_pair("kappa", m.kappa),
        std::make_pair("beta", m.beta), std::make_pair("gamma", m.gamma)})
    ds.provenance.emplace_back(kv.first, cat(kv.second));
  ds.provenance.emplace_back("plane", a.plane);
  return ds;
}

/// `dd generate micropolar_plastic`: the hardening elastoplastic law of
/// MicropolarPlasticData.hpp (uniaxial sigma11 in the plane micropolar phase space, A, D).
io::MaterialDataSet micropolar_plastic(const GenerateArgs& a) {
  require(
      a.lo.size() == 1 && a.hi.size() == 1,
      "dd generate micropolar_plastic: --lo and --hi take one strain e11 each (multiples of --step), got ",
      a.lo.size(), " and ", a.hi.size());
  auto steps = [&](double e, const char* opt) {
    const double k = std::round(e / a.step);
    // Range first: never an undefined double -> int cast of a huge e / step.
    require(std::isfinite(k) && std::abs(k) <= 1e9, "dd generate micropolar_plastic: ", opt, " / --step = ", k,
            " strain steps is out of range [-1e9, 1e9]");
    require(std::abs(e - k * a.step) <= 1e-9 * a.step, "dd generate micropolar_plastic: ", opt, " = ", e,
            " is not a multiple of --step ", a.step);
    return static_cast<int>(k);
  };
  dd::MicropolarPlasticLaw law;
  law.young = a.young;
  law.yield_stress = a.yield_stress;
  law.hardening = a.hardening;
  law.strain_step = a.step;
  law.strain_lo = steps(a.lo[0], "--lo");
  law.strain_hi = steps(a.hi[0], "--hi");
  law.plastic_levels = a.points;
  return dd::micropolar_plastic_dataset(law);
}

/// The memory of the data set `dd generate` builds before it writes it, compared with the
/// memory available before anything is allocated (docs/cli.md "Limits on inputs"): the
/// rows --points gives (elastic: points^components, micropolar: points^6, micropolar_plastic:
/// at most (points + 1) levels of the strain range) x their values x 8 bytes. The streamed
/// elastic grid (no --noise) holds one block of rows whatever the size; j2 depends on
/// --peaks and --step, not on --points.
void require_generate_memory(const GenerateArgs& a) {
  require(a.points >= 1, "dd generate: --points must be >= 1, got ", a.points);
  double rows = 0, values = 0, copies = 1;
  if (a.kind == "elastic" && a.noise > 0) {
    rows = std::pow(static_cast<double>(a.points), static_cast<double>(a.components.size()));
    values = static_cast<double>(dd::elastic_columns().size());
  } else if (a.kind == "micropolar") {
    rows = std::pow(static_cast<double>(a.points), 6.0);
    values = 12;
    copies = 2;  // the grid points and the data set's copy
  } else if (a.kind == "micropolar_plastic" && a.lo.size() == 1 && a.hi.size() == 1 && a.step > 0 &&
             a.young > 0) {
    // Per plastic level the strains whose stress stays within the yield limit, at most the
    // whole strain range; the rows vector may hold twice its size while it grows.
    const double range = std::floor(std::abs(a.hi[0] - a.lo[0]) / a.step) + 1;
    const double levels = a.points + 1.0;
    const double max_limit = std::abs(a.yield_stress) + std::abs(a.hardening) * levels * a.step;
    rows = levels * std::min(range, 2.0 * max_limit / (a.young * a.step) + 3.0);
    values = 15;
    copies = 2;
  } else {
    return;
  }
  require_memory(rows * values * 8.0 * copies, cat("dd generate ", a.kind, ": --points ", a.points, " (", rows,
                                                   " rows of ", values, " values)"));
}

int generate(const GenerateArgs& a) {
  require_generate_memory(a);
  if (a.kind == "elastic" && a.noise == 0) {
    // Streamed block by block (memory: one block of 65 536 rows), so any grid size fits.
    const dd::ElasticGrid grid(dd::isotropic_stiffness_young(a.young, a.poisson), a.components, a.lo, a.hi,
                               a.points);
    const int64_t rows = dd::write_elastic_grid_dataset(
        a.output, grid, {{"young", cat(a.young)}, {"poisson", cat(a.poisson)}});
    std::cout << "wrote " << a.output << ": 1 trajectories, " << rows << " rows, columns "
              << dd::elastic_columns().size() << "\n";
    return 0;
  }
  io::MaterialDataSet ds;
  if (a.kind == "elastic") {
    ds = dd::elastic_grid_dataset(dd::isotropic_stiffness_young(a.young, a.poisson), a.components, a.lo, a.hi,
                                  a.points);
    ds.provenance.emplace_back("young", cat(a.young));
    ds.provenance.emplace_back("poisson", cat(a.poisson));
  } else if (a.kind == "j2") {
    dd::J2Parameters p;
    p.young = a.young;
    p.poisson = a.poisson;
    p.yield_stress = a.yield_stress;
    p.hardening = a.hardening;
    ds = dd::j2_cycle_dataset(p, vec6(a.direction, "--direction"), a.peaks, a.step);
  } else if (a.kind == "micropolar") {
    require(a.noise == 0, "dd generate micropolar: --noise is not supported (exact grid of the law)");
    ds = micropolar_grid(a);
  } else if (a.kind == "micropolar_plastic") {
    require(a.noise == 0,
            "dd generate micropolar_plastic: --noise is not supported (exact states of the law)");
    ds = micropolar_plastic(a);
  } else {
    throw Error("dd generate: unknown kind '" + a.kind +
                "' (known: elastic, j2, micropolar, micropolar_plastic)");
  }
  if (a.noise > 0) {
    dd::add_noise(ds, io::cauchy_state_columns(), a.noise, a.seed);
    ds.provenance.emplace_back("noise_relative_sd", cat(a.noise));
  }
  io::write_material_dataset(a.output, ds);
  std::cout << "wrote " << a.output << ": " << ds.trajectories.size() << " trajectories, " << ds.total_rows()
            << " rows, columns " << ds.columns.size() << "\n";
  return 0;
}

// ---------------------------------------------------------------- info
int info(const std::string& path) {
  // The header only (schema, columns, shapes): instant for files larger than the memory.
  const io::MaterialDataSetHeader h = io::read_material_dataset_header(path);
  const io::MaterialDataSet& ds = h.layout;
  std::cout << path << ": material data set, schema version " << io::kMaterialDatasetSchemaVersion
            << "\n  columns (" << ds.columns.size() << "):";
  for (const auto& c : ds.columns) std::cout << " " << c;
  std::cout << "\n  trajectories: " << ds.trajectories.size() << ", rows: " << h.total_rows() << "\n";
  for (const auto& a : ds.provenance) std::cout << "  provenance " << a.first << " = " << a.second << "\n";
  for (size_t t = 0; t < ds.trajectories.size() && t < 20; ++t)
    std::cout << "  " << ds.trajectories[t].name << ": " << h.rows[t] << " rows\n";
  if (ds.trajectories.size() > 20) std::cout << "  ... (" << ds.trajectories.size() - 20 << " more)\n";
  return 0;
}

// ---------------------------------------------------------------- drive
struct DriveArgs {
  std::string data;
  std::string output = "dd_drive";
  std::string mode = "strain";
  std::string history = "none";
  std::vector<std::string> iv_columns;
  double energy_weight = 1.0, rel_tol = 1e-3;
  double young = 0, poisson = 0.3;
  std::vector<double> direction{1, 0, 0, 0, 0, 0};
  double peak = 1e-3, end = 0, step = 1e-4;
  std::string index = "flat";
};

int drive(const DriveArgs& a) {
  require(a.young > 0, "dd drive: --young (metric Young's modulus [Pa]) is required");
  const dd::Metric metric = dd::Metric::isotropic(a.young, a.poisson);
  dd::HistorySpec h;
  h.mode = dd::parse_history_mode(a.history);
  h.energy_weight = a.energy_weight;
  h.dissipation_rel_tol = a.rel_tol;
  if (h.mode == dd::HistoryMode::InternalVariables) {
    require(!a.iv_columns.empty(), "dd drive: --history internal_variables needs --iv-columns");
    h.groups = {{"internal variables", a.iv_columns, 0.0}};
  }
  require(a.mode == "strain" || a.mode == "stress", "dd drive: --mode must be strain or stress, got '",
          a.mode, "'");
  const dd::DrivingMode mode = a.mode == "strain" ? dd::DrivingMode::Strain : dd::DrivingMode::Stress;
  const dd::DataPoints data = dd::read_data_points(a.data, h, metric);
  dd::DataAssigner assigner(
      data, metric, h,
      mode == dd::DrivingMode::Strain ? dd::StateCoordinates::Strain : dd::StateCoordinates::Stress, a.index);
  const dd::Vec6 dir = vec6(a.direction, "--direction");
  const std::vector<dd::Vec6> path = dd::linear_cycle_path(dir, a.peak, a.end, a.step);
  const std::vector<dd::DriverStep> steps = dd::drive_material_point(assigner, metric, mode, path);
  std::filesystem::create_directories(a.output);
  std::ostringstream csv;
  csv.precision(10);
  csv << "step";
  for (int i = 1; i <= 6; ++i) csv << ",imposed_" << i;
  for (int i = 1; i <= 6; ++i) csv << ",eps_" << i;
  for (int i = 1; i <= 6; ++i) csv << ",sig_" << i;
  csv << ",distance,trajectory,row,A,D,dD,D_accumulated\n";
  int c = 0;
  for (int i = 1; i < 6; ++i)
    if (std::abs(dir[i]) > std::abs(dir[c])) c = i;
  viz::PlotSeries ss, dd_series;
  for (size_t k = 0; k < steps.size(); ++k) {
    const dd::DriverStep& s = steps[k];
    csv << k;
    for (int i = 0; i < 6; ++i) csv << "," << s.imposed[i];
    for (int i = 0; i < 6; ++i) csv << "," << s.eps[i];
    for (int i = 0; i < 6; ++i) csv << "," << s.sig[i];
    csv << "," << s.distance << "," << data.trajectory_names[static_cast<size_t>(s.trajectory)] << ","
        << s.row << "," << s.A << "," << s.D << "," << s.dD << "," << s.D_accumulated << "\n";
    ss.x.push_back(s.eps[c]);
    ss.y.push_back(s.sig[c]);
    dd_series.x.push_back(static_cast<double>(k));
    dd_series.y.push_back(s.D_accumulated);
  }
  io::write_text_file_atomic(a.output + "/driver.csv", csv.str());
  ss.label = "data-driven path";
  ss.markers = true;
  viz::PlotOptions o;
  o.title = "material-point path";
  o.x_label = cat("strain component ", dd::mandel_component_name(c));
  o.y_label = cat("stress component ", dd::mandel_component_name(c), " [Pa]");
  viz::write_line_plot(a.output + "/stress_strain.png", {ss}, o);
  if (data.has_energy()) {
    dd_series.label = "dissipation (Eq. 4.15)";
    viz::PlotOptions od;
    od.title = "dissipation along the path";
    od.x_label = "step";
    od.y_label = "D [Pa]";
    viz::write_line_plot(a.output + "/dissipation.png", {dd_series}, od);
  }
  std::cout << "drove " << steps.size() << " steps through " << data.n << " data points ("
            << dd::history_mode_name(h.mode) << " history); wrote " << a.output << "/driver.csv and plots\n";
  return 0;
}

// ---------------------------------------------------------------- index
int index_build(const std::string& recipe, const std::string& output) {
  const dd::DdRecipe r = dd::parse_dd_recipe(recipe);
  const dd::Metric metric = dd::build_recipe_metric(r);
  const dd::DataPoints data = dd::read_data_points(r.data_file, r.history, metric);
  dd::DataAssigner a(data, metric, r.history, dd::StateCoordinates::StrainStress, r.index, r.warm_start);
  a.index().save(output, dd::index_provenance(a.phase_space(), data, r.data_file));
  std::cout << "wrote " << output << ": index " << a.index().name() << ", " << a.index().size() << " points, "
            << a.index().dims() << " dims, built in " << a.build_ms() << " ms\n";
  return 0;
}

int index_info(const std::string& path) {
  const search::SavedIndexInfo i = search::read_index_info(path);
  std::cout << path << ": closest-point index, schema version " << i.schema_version << "\n  spec " << i.spec
            << "\n  dims " << i.dims << "\n  points " << i.size << "\n  metric " << i.metric
            << "\n  coordinates " << i.transform << "\n";
  return 0;
}

}  // namespace

void add_dd_commands(CLI::App& app) {
  auto* group = app.add_subcommand(
      "dd", "Data-driven mechanics: solve, generate data, drive a material point, indices");
  group->require_subcommand(1);

  auto recipe = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto* solve_cmd = group->add_subcommand(
      "solve", "Solve a boundary value problem from a TOML recipe (docs/formats/dd-recipe.md)");
  solve_cmd->add_option("recipe", *recipe, "Recipe file")->required()->check(CLI::ExistingFile);
  solve_cmd->add_option("-o,--output", *out, "Output folder (default: the recipe's [output] directory)");
  auto solve_check = std::make_shared<bool>(false);
  solve_cmd->add_flag("--check", *solve_check, "only parse and validate the recipe and the files it names");
  solve_cmd->callback(
      [recipe, out, solve_check] { run_in_kokkos([&] { return solve(*recipe, *out, *solve_check); }); });

  auto g = std::make_shared<GenerateArgs>();
  auto* gen = group->add_subcommand(
      "generate",
      "Write a synthetic material data set (elastic grid, J2 cycles, micropolar grid or micropolar "
      "elastoplastic law)");
  gen->add_option("kind", g->kind, "elastic | j2 | micropolar | micropolar_plastic")->required();
  gen->add_option("-o,--output", g->output, "Output .h5 file")->required();
  gen->add_option("--young", g->young, "Young's modulus [Pa]");
  gen->add_option("--poisson", g->poisson, "Poisson's ratio");
  gen->add_option("--components", g->components, "elastic: Mandel strain components varied (0..5)")
      ->delimiter(',');
  gen->add_option("--lo", g->lo,
                  "elastic: lower strain bound per component; micropolar: lower bounds of sigma11, sigma12, "
                  "sigma21, sigma22 [Pa], mu31, mu32 [Pa m]; micropolar_plastic: lowest strain e11")
      ->delimiter(',');
  gen->add_option("--hi", g->hi,
                  "elastic: upper strain bound per component; micropolar: upper bounds; micropolar_plastic: "
                  "highest strain e11")
      ->delimiter(',');
  gen->add_option(
      "--points", g->points,
      "elastic, micropolar: grid points per component; micropolar_plastic: plastic strain levels");
  gen->add_option("--lambda", g->moduli.lambda, "micropolar: Lame lambda [Pa]");
  gen->add_option("--mu", g->moduli.mu, "micropolar: shear modulus mu [Pa]");
  gen->add_option("--kappa", g->moduli.kappa, "micropolar: Cosserat coupling modulus kappa [Pa]");
  gen->add_option("--beta", g->moduli.beta, "micropolar: curvature modulus beta [N]");
  gen->add_option("--gamma", g->moduli.gamma, "micropolar: curvature modulus gamma [N]");
  gen->add_option("--plane", g->plane, "micropolar: strain | stress (out-of-plane condition of the law)");
  gen->add_option("--yield-stress", g->yield_stress, "j2, micropolar_plastic: initial yield stress [Pa]");
  gen->add_option("--hardening", g->hardening, "j2, micropolar_plastic: isotropic hardening modulus [Pa]");
  gen->add_option("--direction", g->direction, "j2: Mandel strain direction (6 values)")->delimiter(',');
  gen->add_option("--peaks", g->peaks, "j2: peak strain amplitude of each trajectory")->delimiter(',');
  gen->add_option("--step", g->step,
                  "j2: strain amplitude increment; micropolar_plastic: strain step of the data");
  gen->add_option("--noise", g->noise, "relative standard deviation of Gaussian noise on strain and stress");
  gen->add_option("--seed", g->seed, "noise seed");
  gen->callback([g] { run_in_kokkos([&] { return generate(*g); }); });

  auto info_path = std::make_shared<std::string>();
  auto* inf = group->add_subcommand("info", "Summary of a material data set file");
  inf->add_option("file", *info_path, "Material data set (.h5)")->required()->check(CLI::ExistingFile);
  inf->callback([info_path] { run_in_kokkos([&] { return info(*info_path); }); });

  auto d = std::make_shared<DriveArgs>();
  auto* drv = group->add_subcommand(
      "drive", "Drive one material point along a strain or stress cycle through the data (Eq. 4.21)");
  drv->add_option("data", d->data, "Material data set (.h5)")->required()->check(CLI::ExistingFile);
  drv->add_option("-o,--output", d->output, "Output folder (driver.csv, PNG plots)");
  drv->add_option("--mode", d->mode, "strain | stress (which part of the state the path imposes)");
  drv->add_option("--history", d->history, "none | energy | internal_variables");
  drv->add_option("--iv-columns", d->iv_columns, "internal-variable columns (one group)")->delimiter(',');
  drv->add_option("--energy-weight", d->energy_weight,
                  "weight of the dissipation coordinate (energy history)");
  drv->add_option("--dissipation-rel-tol", d->rel_tol, "relative tolerance of Eq. 4.15");
  drv->add_option("--young", d->young, "metric Young's modulus [Pa]")->required();
  drv->add_option("--poisson", d->poisson, "metric Poisson's ratio");
  drv->add_option("--direction", d->direction, "Mandel direction of the path (6 values)")->delimiter(',');
  drv->add_option("--peak", d->peak, "peak amplitude");
  drv->add_option("--end", d->end, "final amplitude after unloading");
  drv->add_option("--step", d->step, "amplitude increment");
  drv->add_option("--index", d->index, "index spec (flat, hnsw:..., ivf:..., bruteforce)");
  drv->callback([d] { run_in_kokkos([&] { return drive(*d); }); });

  auto* idx = group->add_subcommand("index", "Build or inspect closest-point index files");
  idx->require_subcommand(1);
  auto ib_recipe = std::make_shared<std::string>();
  auto ib_out = std::make_shared<std::string>();
  auto* ib = idx->add_subcommand(
      "build", "Build the index of a recipe's data/metric/history/[search] index and save it");
  ib->add_option("recipe", *ib_recipe, "Recipe file")->required()->check(CLI::ExistingFile);
  ib->add_option("-o,--output", *ib_out, "Index file")->required();
  ib->callback([ib_recipe, ib_out] {
    run_in_kokkos([&] { return index_build(*ib_recipe, *ib_out); });
  });
  auto ii_path = std::make_shared<std::string>();
  auto* ii = idx->add_subcommand("info", "Print the header of a saved index file");
  ii->add_option("file", *ii_path, "Index file")->required()->check(CLI::ExistingFile);
  ii->callback([ii_path] { run_in_kokkos([&] { return index_info(*ii_path); }); });
}

}  // namespace cli
}  // namespace grainlab
