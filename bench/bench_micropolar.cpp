/// \file bench_micropolar.cpp
/// \brief Convergence study of the micropolar data-driven solver (thesis 6.3.2, Fig. 6.3,
///        issue #8 item 5): the micropolar plate with a hole under isotropic tension
///        (plane stress), solved classically (the reference) and data-driven on uniform
///        grids of n points per dimension over the plane-stress subspace (sigma11, sigma12,
///        sigma21, sigma22, mu31, mu32), |D| = n^6, with the parameter-free metric and with
///        the fixed metric on the same data. Prints one JSON object (stdout) with, per run,
///        global distance, RMS_W / RMS_W* and their split, iterations, factorizations and
///        their cost, search time and candidates per query, plus the fitted power-law
///        exponents; a table on stderr; with --out DIR also table.md, study.json and PNG plots.
///        Usage: bench_micropolar [--min-n 2] [--max-n 10] [--mesh 8] [--ratio 2] [--index kdtree:leaf=8]
///               [--max-iterations 200] [--seed 1] [--out DIR]
#include <unistd.h>

#include <Kokkos_Core.hpp>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "ddsolver/micropolar/MicropolarAssigners.hpp"
#include "ddsolver/micropolar/MicropolarData.hpp"
#include "ddsolver/micropolar/MicropolarElasticity.hpp"
#include "ddsolver/micropolar/MicropolarSolver.hpp"
#include "bench/support/BenchArgs.hpp"
#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
#include "host/common/ThreadBinding.hpp"
#include "host/common/Timing.hpp"
#include "host/fem/BoundaryConditions.hpp"
#include "host/fem/MicropolarLoads.hpp"
#include "host/fem/MicropolarPoints.hpp"
#include "host/fem/StructuredMesh.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/viz/Plot2D.hpp"

using namespace grainlab;
using namespace grainlab::dd;

namespace {

struct StudyOptions {
  int min_n = 2, max_n = 10;
  int mesh = 8;        ///< elements along each half arc and radially (quarter plate)
  double ratio = 2.0;  ///< parameter-free bound ratio r
  std::string index = "kdtree:leaf=8";
  int max_iterations = 200;
  uint64_t seed = 1;
  std::string out;
};

/// The plate material (l = sqrt((beta + gamma) / mu) = 0.1 m against a hole of radius 0.2 m)
/// and the load, as in the FEM convergence test of the classical solution.
const MicropolarModuli kMaterial{1.0e9, 1.0e9, 0.5e9, 0.0, 0.5e7, 0.5e7};
const double kSigma0 = 1e6;  ///< isotropic tension [Pa]

/// Forwards to an assigner and sums its counters over the solver's iterations.
class CountingAssigner final : public MicropolarAssigner {
 public:
  explicit CountingAssigner(MicropolarIndexedAssigner& inner) : inner_(inner) {}
  void assign(const std::vector<double>& states, std::vector<int64_t>& ids,
              std::vector<MicropolarModuli>& metric, std::vector<double>& distance) override {
    inner_.assign(states, ids, metric, distance);
    const MicropolarAssignStats& s = inner_.last_stats();
    queries += s.queries;
    candidates += s.candidates;
    max_candidates = std::max(max_candidates, s.max_candidates);
    certified = certified && s.certified;
    search_ms += s.search_ms;
    per_call.push_back({s.queries > 0 ? double(s.candidates) / double(s.queries) : 0.0, s.search_ms});
  }
  MicropolarLayout layout() const override { return inner_.layout(); }
  int64_t size() const override { return inner_.size(); }
  std::vector<double> data_point(int64_t id) const override { return inner_.data_point(id); }
  std::string description() const override { return inner_.description(); }
  int64_t queries = 0, candidates = 0, max_candidates = 0;
  bool certified = true;
  double search_ms = 0;
  std::vector<std::array<double, 2>> per_call;  ///< candidates per query, search ms of each call

 private:
  MicropolarIndexedAssigner& inner_;
};

struct Plate {
  fem::Mesh mesh;
  fem::MaterialPoints mp;
  std::vector<int64_t> fixed;
  Eigen::VectorXd loads, prescribed;
  MicropolarElasticSolution reference;
  MicropolarPlaneGrid box;  ///< data box: the reference's range of each stress component
};

Plate make_plate(const StudyOptions& o) {
  fem::PlateWithHoleSpec s;
  s.half_width = 1.0;
  s.radius = 0.2;
  s.n_arc = o.mesh;
  s.n_radial = o.mesh;
  s.grading = 3.0;
  Plate p{fem::plate_with_hole_mesh(s), {}, {}, {}, {}, {}, {}};
  p.mp = fem::build_micropolar_points(p.mesh);
  // Symmetry lines: normal displacement and theta3 (odd under the reflections) vanish.
  const std::vector<fem::DirichletCondition> bc{
      {"xmin", 0, {0.0}}, {"ymin", 1, {0.0}}, {"xmin", 2, {0.0}}, {"ymin", 2, {0.0}}};
  const std::vector<fem::NeumannCondition> forces{{"xmax", {kSigma0, 0, 0}, {1.0}},
                                                  {"ymax", {0, kSigma0, 0}, {1.0}}};
  p.fixed = fem::constrained_dofs(p.mesh, bc, 3);
  p.loads = fem::micropolar_loads(p.mesh, forces, {}, 0);
  p.prescribed = fem::prescribed_displacements(p.mesh, bc, 0, 3);
  p.reference =
      solve_micropolar_elastic(p.mp, kMaterial, PlaneCondition::Stress, p.fixed, p.loads, p.prescribed);
  for (int c = 0; c < 6; ++c) {
    double lo = INFINITY, hi = -INFINITY;
    for (int64_t e = 0; e < p.mp.count(); ++e) {
      const double v = p.reference.states[static_cast<size_t>(e * 12 + 6 + c)];
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    p.box.lo[static_cast<size_t>(c)] = lo;
    p.box.hi[static_cast<size_t>(c)] = hi;
  }
  return p;
}

/// Metric whose C, D are the material's plane-stress tensors in the solver's metric family
/// (Eq. 6.10 restricted to the plane): lambda -> 2 lambda mu / (lambda + 2 mu).
MicropolarMetricOptions metric_of_material(double ratio) {
  MicropolarMetricOptions m;
  m.dimension = MicropolarDimension::Plane;
  m.plane = PlaneCondition::Strain;
  m.reference = kMaterial;
  m.reference.lambda = 2.0 * kMaterial.lambda * kMaterial.mu / (kMaterial.lambda + 2.0 * kMaterial.mu);
  m.bound_ratio = ratio;
  return m;
}

nlohmann::json run_one(const Plate& plate, const MicropolarDataPoints& data, bool parameter_free,
                       const StudyOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<MicropolarIndexedAssigner> inner;
  if (parameter_free)
    inner = std::make_unique<ParameterFreeAssigner>(data, metric_of_material(o.ratio), o.index);
  else
    inner = std::make_unique<FixedMetricAssigner>(data, metric_of_material(1.0), o.index);
  CountingAssigner assigner(*inner);
  MicropolarSolverOptions so;
  so.initial = InitialAssignment::Random;
  so.seed = o.seed;
  so.max_iterations = o.max_iterations;
  so.initial_metric = metric_of_material(1.0).reference;
  MicropolarSolver solver(plate.mp, plate.fixed, assigner, so);
  const StepResult r = solver.solve_step(0, plate.loads, plate.prescribed);
  const MicropolarErrors err =
      micropolar_errors(plate.mp.weight, kMaterial, MicropolarDimension::Plane, PlaneCondition::Stress,
                        solver.states(), plate.reference.states);
  double sum_wd = 0;  // sum_e w_e |z^e - z^e*| (Eq. 6.9 quadratic form): the squared global distance
  for (int64_t e = 0; e < plate.mp.count(); ++e)
    sum_wd += plate.mp.weight[static_cast<size_t>(e)] * solver.local_distance()[static_cast<size_t>(e)];
  nlohmann::json j;
  j["metric"] = parameter_free ? "parameter-free" : "fixed";
  j["data_points"] = data.n;
  j["converged"] = r.converged;
  j["reason"] = r.reason;
  j["iterations"] = r.iterations;
  j["global_distance"] = r.global_distance;
  j["global_distance_squared"] = sum_wd;
  j["relative_distance"] = r.relative_distance;
  j["rms_w"] = err.strain;
  j["rms_w_eps"] = err.strain_eps;
  j["rms_w_kappa"] = err.strain_kappa;
  j["rms_wstar"] = err.stress;
  j["rms_wstar_sigma"] = err.stress_sigma;
  j["rms_wstar_mu"] = err.stress_mu;
  j["factorizations"] = solver.factorization_count();
  j["factorization_ms"] = solver.factorization_ms();
  j["solve_ms"] = r.solve_ms;
  j["search_ms"] = assigner.search_ms;
  j["index_build_ms"] = inner->build_ms();
  j["candidates_per_query"] =
      assigner.queries > 0 ? double(assigner.candidates) / double(assigner.queries) : 0.0;
  j["max_candidates"] = assigner.max_candidates;
  j["certified_exact"] = assigner.certified;
  j["total_ms"] = ms_since(t0);
  j["assigner"] = assigner.description();
  // Per iteration: changed, metric changed, global distance, candidates per query, search ms.
  nlohmann::json history = nlohmann::json::array();
  for (size_t i = 0; i < solver.iterations().size(); ++i) {
    const IterationRecord& it = solver.iterations()[i];
    const std::array<double, 2> c =
        i < assigner.per_call.size() ? assigner.per_call[i] : std::array<double, 2>{};
    history.push_back({it.changed, it.metric_changed, it.global_distance, c[0], c[1]});
  }
  j["history"] = history;
  // Iterations until the global distance is within 1 % of its final value (the tail of
  // small reassignments that "no assignment changes" waits for is excluded).
  int within = r.iterations;
  for (size_t i = solver.iterations().size(); i-- > 0;)
    if (solver.iterations()[i].global_distance <= 1.01 * r.global_distance) within = static_cast<int>(i) + 1;
  j["iterations_to_1pct"] = within;
  return j;
}

/// Least-squares slope of log y against log x (points with y > 0).
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int m = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    if (!(y[i] > 0)) continue;
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly, ++m;
  }
  if (m < 2) return NAN;
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

std::string table(const nlohmann::json& runs) {
  std::ostringstream t;
  t << "| metric | n | abs(D) | iterations (to 1 %) | converged | global distance | sum w d | RMS_W (eps, "
       "kappa) | "
       "RMS_W* (sigma, mu) | factorizations (ms) | search ms | candidates/query |\n"
    << "| --- | ---: | ---: | ---: | --- | ---: | ---: | --- | --- | ---: | ---: | ---: |\n";
  char buf[512];
  for (const auto& r : runs) {
    std::snprintf(
        buf, sizeof buf,
        "| %s | %d | %lld | %d (%d) | %s | %.4g | %.4g | %.3g (%.3g, %.3g) | %.3g (%.3g, %.3g) | %d "
        "(%.0f) | %.0f | "
        "%.1f |\n",
        r["metric"].get<std::string>().c_str(), r["n"].get<int>(), r["data_points"].get<long long>(),
        r["iterations"].get<int>(), r["iterations_to_1pct"].get<int>(),
        r["converged"].get<bool>() ? "yes" : "no", r["global_distance"].get<double>(),
        r["global_distance_squared"].get<double>(), r["rms_w"].get<double>(), r["rms_w_eps"].get<double>(),
        r["rms_w_kappa"].get<double>(), r["rms_wstar"].get<double>(), r["rms_wstar_sigma"].get<double>(),
        r["rms_wstar_mu"].get<double>(), r["factorizations"].get<int>(), r["factorization_ms"].get<double>(),
        r["search_ms"].get<double>(), r["candidates_per_query"].get<double>());
    t << buf;
  }
  return t.str();
}

void plots(const nlohmann::json& runs, const std::string& dir) {
  std::vector<viz::PlotSeries> dist, err, iters;
  int c = 0;
  for (const char* m : {"parameter-free", "fixed"}) {
    viz::PlotSeries d{std::string(m) + " sum w d", {}, {}, viz::plot_color(c), true};
    viz::PlotSeries w{std::string(m) + " RMS_W", {}, {}, viz::plot_color(2 * c), true};
    viz::PlotSeries ws{std::string(m) + " RMS_W*", {}, {}, viz::plot_color(2 * c + 1), true};
    viz::PlotSeries it{m, {}, {}, viz::plot_color(c), true};
    for (const auto& r : runs) {
      if (r["metric"] != m) continue;
      const double n = r["n"].get<int>();
      d.x.push_back(n), d.y.push_back(r["global_distance_squared"].get<double>());
      w.x.push_back(n), w.y.push_back(r["rms_w"].get<double>());
      ws.x.push_back(n), ws.y.push_back(r["rms_wstar"].get<double>());
      it.x.push_back(n), it.y.push_back(r["iterations"].get<int>());
    }
    dist.push_back(d), err.push_back(w), err.push_back(ws), iters.push_back(it);
    ++c;
  }
  viz::PlotSeries line{"iterations = n", {}, {}, {128, 128, 128}, false};
  for (const auto& p : iters.front().x) line.x.push_back(p), line.y.push_back(p);
  iters.push_back(line);
  viz::PlotOptions po;
  po.log_x = po.log_y = true;
  po.x_label = "points per dimension n";
  po.title = "Global distance vs data set size (|D| = n^6)";
  po.y_label = "sum_e w_e |z^e - z^e*| [J]";
  viz::write_line_plot(dir + "/distance.png", dist, po);
  po.title = "RMS errors against the classical solution";
  po.y_label = "RMS_W, RMS_W*";
  viz::write_line_plot(dir + "/errors.png", err, po);
  po.log_y = false;
  po.log_x = false;
  po.title = "Fixed-point iterations vs points per dimension";
  po.y_label = "iterations";
  viz::write_line_plot(dir + "/iterations.png", iters, po);
}

}  // namespace

/// A numeric option's value in [lo, hi], or exit 1 naming the option (no silent wrap).
static int64_t parse_int_or_exit(const std::string& option, const std::string& text, int64_t lo, int64_t hi) {
  try {
    return grainlab::parse_int_in(text, lo, hi, "bench_micropolar: " + option);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    std::exit(1);
  }
}
static int int_option(const std::string& option, const std::string& text, int64_t lo, int64_t hi) {
  return static_cast<int>(parse_int_or_exit(option, text, lo, hi));
}
/// A number option's value in [lo, hi], or exit 1 naming the option.
static double number_option(const std::string& option, const std::string& text, double lo, double hi) {
  try {
    return grainlab::parse_number_in(text, lo, hi, "bench_micropolar: " + option);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    std::exit(1);
  }
}

int main(int argc, char** argv) {
  grainlab::default_thread_binding();
  Kokkos::ScopeGuard kokkos(argc, argv);
  StudyOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "bench_micropolar: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--min-n")
      o.min_n = int_option(a, value(), 2, 64);
    else if (a == "--max-n")
      o.max_n = int_option(a, value(), 2, 64);
    else if (a == "--mesh")
      o.mesh = int_option(a, value(), 1, 4096);
    else if (a == "--ratio")
      o.ratio = number_option(a, value(), 1.0, 1e6);
    else if (a == "--index")
      o.index = value();
    else if (a == "--max-iterations")
      o.max_iterations = int_option(a, value(), 1, 100000000);
    else if (a == "--seed")
      o.seed = static_cast<uint64_t>(parse_int_or_exit(a, value(), 0, std::numeric_limits<int64_t>::max()));
    else if (a == "--out")
      o.out = value();
    else {
      std::cerr << "usage: bench_micropolar [--min-n 2] [--max-n 10] [--mesh 8] [--ratio 2] [--index "
                   "kdtree:leaf=8] "
                   "[--max-iterations 200] [--seed 1] [--out DIR]\n";
      return grainlab::bench::kUsageExit;
    }
  }
  try {
    require(o.min_n >= 2 && o.max_n >= o.min_n, "bench_micropolar: need 2 <= --min-n <= --max-n");
    // The output folder before the study runs (not after it: a bad --out would lose it).
    if (!o.out.empty()) {
      io::ensure_directory(o.out);
      require(::access(o.out.c_str(), W_OK) == 0, "bench_micropolar: --out '", o.out, "' is not writable");
    }
    const auto t0 = std::chrono::steady_clock::now();
    const Plate plate = make_plate(o);
    nlohmann::json runs = nlohmann::json::array();
    std::vector<double> ns, dpf, dfx, gpf, itpf;
    for (int n = o.min_n; n <= o.max_n; ++n) {
      MicropolarPlaneGrid g = plate.box;
      g.n = n;
      const auto tg = std::chrono::steady_clock::now();
      const MicropolarDataPoints data = micropolar_plane_grid_points(kMaterial, PlaneCondition::Stress, g);
      const double grid_ms = ms_since(tg);
      for (bool pf : {true, false}) {
        nlohmann::json r = run_one(plate, data, pf, o);
        r["n"] = n;
        r["grid_ms"] = grid_ms;
        std::cerr << "n=" << n << " " << r["metric"].get<std::string>() << ": " << r["iterations"]
                  << " iterations, "
                  << "sum w d " << r["global_distance_squared"] << ", RMS_W " << r["rms_w"] << ", RMS_W* "
                  << r["rms_wstar"] << ", " << r["total_ms"] << " ms" << std::endl;
        (pf ? dpf : dfx).push_back(r["global_distance_squared"].get<double>());
        if (pf) gpf.push_back(r["global_distance"].get<double>()), itpf.push_back(r["iterations"].get<int>());
        runs.push_back(r);
      }
      ns.push_back(n);
    }
    nlohmann::json out;
    out["benchmark"] = "micropolar_plate_convergence";
    out["problem"] = {
        {"mesh", o.mesh},
        {"material_points", plate.mp.count()},
        {"dofs", plate.mp.n_dofs},
        {"plane", "stress"},
        {"sigma0", kSigma0},
        {"moduli",
         {kMaterial.lambda, kMaterial.mu, kMaterial.kappa, kMaterial.alpha, kMaterial.beta, kMaterial.gamma}},
        {"box_lo", plate.box.lo},
        {"box_hi", plate.box.hi},
        {"bound_ratio", o.ratio},
        {"index", o.index},
        {"reference_setup_ms", plate.reference.setup_ms},
        {"threads", Kokkos::DefaultHostExecutionSpace::concurrency()}};
    out["runs"] = runs;
    out["fit"] = {{"exponent_sum_w_d_parameter_free", -loglog_slope(ns, dpf)},
                  {"exponent_sum_w_d_fixed", -loglog_slope(ns, dfx)},
                  {"exponent_global_distance_parameter_free", -loglog_slope(ns, gpf)},
                  {"iterations_vs_n_slope_parameter_free", loglog_slope(ns, itpf)}};
    out["total_s"] = ms_since(t0) / 1000.0;
    std::cout << out.dump() << std::endl;
    const std::string tab = table(runs);
    std::cerr << tab << "fitted exponents (sum w d ~ n^-p): parameter-free p = "
              << out["fit"]["exponent_sum_w_d_parameter_free"]
              << ", fixed p = " << out["fit"]["exponent_sum_w_d_fixed"] << "; total " << out["total_s"]
              << " s\n";
    if (!o.out.empty()) {
      io::write_text_file_atomic(o.out + "/study.json", out.dump(2) + "\n");
      io::write_text_file_atomic(o.out + "/table.md", tab);
      plots(runs, o.out);
    }
  } catch (const std::exception& e) {
    return grainlab::bench::bench_failure("bench_micropolar", e);
  }
  return 0;
}
