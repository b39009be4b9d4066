/// \file DdBench.cpp
/// \brief The data-driven benchmark: plate with a hole, elastic grid data generated
///        straight into the solver's data points (no intermediate material data set,
///        so 10^8 points fit in memory), one load step per mode of the comparison.
#include "bench/support/DdBench.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "ddsolver/cauchy/DataAssigner.hpp"
#include "ddsolver/cauchy/FixedPointSolver.hpp"
#include "ddsolver/core/ErrorNorms.hpp"
#include "ddsolver/core/LoadStepping.hpp"
#include "ddsolver/synthetic/ElasticGrid.hpp"
#include "host/common/Error.hpp"
#include "host/common/Timing.hpp"
#include "host/fem/StructuredMesh.hpp"
#include "search/SearchError.hpp"

namespace grainlab {
namespace dd {
namespace {

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

/// Elastic grid data (sigma = C eps on a regular grid of the given strain components,
/// first component fastest, the row order of elastic_grid_dataset) written directly into
/// DataPoints: 108 bytes per point instead of the data set's columns plus the copy.
DataPoints elastic_grid_points(const ElasticGrid& g) {
  const int64_t total = g.rows();
  DataPoints d;
  d.n = total;
  d.eps.resize(static_cast<size_t>(6 * total));
  d.sig.resize(static_cast<size_t>(6 * total));
  d.trajectory.assign(static_cast<size_t>(total), 0);
  d.row.resize(static_cast<size_t>(total));
  d.trajectory_names = {"grid"};
#pragma omp parallel for schedule(static)
  for (int64_t p = 0; p < total; ++p) {
    const Vec6 e = g.strain(p);
    const Vec6 s = g.C * e;
    for (int c = 0; c < 6; ++c) {
      d.eps[static_cast<size_t>(6 * p + c)] = e[c];
      d.sig[static_cast<size_t>(6 * p + c)] = s[c];
    }
    d.row[static_cast<size_t>(p)] = p;
  }
  return d;
}

/// One entry of --compare.
struct Mode {
  std::string text;
  std::string spec;  ///< index spec
  bool tracker = false;
};

/// Splits the comparison list at commas; a piece with '=' but no ':' continues the
/// previous entry's parameters ("hnsw:M=16,efSearch=64,tracker").
std::vector<Mode> parse_modes(const std::string& list) {
  std::vector<std::string> pieces;
  size_t start = 0;
  for (;;) {
    const size_t comma = list.find(',', start);
    std::string piece = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    while (!piece.empty() && piece.front() == ' ') piece.erase(piece.begin());
    while (!piece.empty() && piece.back() == ' ') piece.pop_back();
    const size_t eq = piece.find('='), colon = piece.find(':');
    if (!pieces.empty() && eq != std::string::npos && (colon == std::string::npos || colon > eq))
      pieces.back() += "," + piece;
    else if (!piece.empty())
      pieces.push_back(piece);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  require(!pieces.empty(), "bench dd: --compare '", list, "' names no mode");
  std::vector<Mode> modes;
  for (const std::string& p : pieces) {
    Mode m;
    m.text = p;
    if (p == "tracker") {
      m.tracker = true;
      m.spec = "hnsw";
    } else if (p.rfind("tracker-", 0) == 0) {
      m.tracker = true;
      m.spec = p.substr(8);
    } else {
      m.spec = p;
    }
    require(!m.spec.empty(), "bench dd: --compare entry '", p, "' names no index");
    modes.push_back(m);
  }
  return modes;
}

/// Builds indices once per spec; the k-d tree takes over the coordinate array (no copy).
class AssignerCache {
 public:
  AssignerCache(const DataPoints& data, const Metric& metric) : data_(data), metric_(metric) {}

  DataAssigner& get(const std::string& spec, double* build_ms) {
    auto it = cache_.find(spec);
    if (it != cache_.end()) {
      if (build_ms) *build_ms = build_ms_[spec];
      return *it->second;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const HistorySpec none;
    const PhaseSpace space(metric_, none, data_, StateCoordinates::StrainStress);
    std::unique_ptr<search::ClosestPointIndex> index;
    try {
      index = search::build_index(spec, space.dims(), space.data_coordinates(data_));
    } catch (const search::SearchError& e) {
      throw Error(cat("bench dd: closest-point index '", spec, "': ", e.what()));
    }
    auto a = std::make_unique<DataAssigner>(data_, metric_, none, StateCoordinates::StrainStress,
                                            std::move(index));
    build_ms_[spec] = ms_since(t0);
    if (build_ms) *build_ms = build_ms_[spec];
    return *(cache_[spec] = std::move(a));
  }

 private:
  const DataPoints& data_;
  Metric metric_;
  std::map<std::string, std::unique_ptr<DataAssigner>> cache_;
  std::map<std::string, double> build_ms_;
};

}  // namespace

std::vector<DdBenchResult> run_dd_benchmark_compare(const DdBenchOptions& o) {
  require(o.data_points >= 8 && o.data_points <= 130000000,
          "bench dd: --data-points must be in [8, 1.3e8], got ", o.data_points);
  require(o.material_points >= 32 && o.material_points <= 10000000,
          "bench dd: --material-points must be in [32, 1e7], got ", o.material_points);
  require(o.exact_sample >= 0 && o.validate_sample >= 0,
          "bench dd: --exact-sample and --validate-sample must be >= 0");
  require(o.tracker_list >= 1, "bench dd: --tracker-list must be >= 1, got ", o.tracker_list);
  const std::vector<Mode> modes = parse_modes(o.compare.empty() ? o.index : o.compare);
  const double E = 100e6, nu = 0.3, traction = 1e6;
  fem::PlateWithHoleSpec spec;
  spec.half_width = 1.0;
  spec.radius = 0.3;
  spec.n_arc = std::max(1, static_cast<int>(std::lround(std::sqrt(o.material_points / 8.0))));
  spec.n_radial = std::max(1, static_cast<int>(std::lround(o.material_points / (8.0 * spec.n_arc))));
  spec.grading = 2.0;
  const fem::Mesh mesh = fem::plate_with_hole_mesh(spec);
  const fem::MaterialPoints mp = fem::build_material_points(mesh);
  const std::vector<fem::DirichletCondition> bcs{{"xmin", 0, {0.0}}, {"ymin", 1, {0.0}}};
  const std::vector<fem::NeumannCondition> loads{{"xmax", {traction, 0, 0}, {1.0}}};
  const Metric metric = Metric::isotropic(E, nu);
  // FEM reference (metric = material stiffness) and the data range around it.
  const fem::ConstrainedSystem ref(mp, metric.C(), mesh.node_count() * 2, fem::constrained_dofs(mesh, bcs));
  const Eigen::VectorXd uref =
      ref.solve(fem::neumann_forces(mesh, loads, 0), fem::prescribed_displacements(mesh, bcs, 0));
  std::vector<Vec6> eref, sref;
  for (int64_t e = 0; e < mp.count(); ++e) {
    eref.push_back(mp.strain(e, uref));
    sref.push_back(metric.C() * eref.back());
  }
  const std::vector<int> comps{0, 1, 5};
  std::vector<double> lo, hi;
  for (int c : comps) {
    double a = 1e300, b = -1e300;
    for (const Vec6& e : eref) a = std::min(a, e[c]), b = std::max(b, e[c]);
    lo.push_back(a - 0.05 * (b - a));
    hi.push_back(b + 0.05 * (b - a));
  }
  const int n = std::max(2, static_cast<int>(std::lround(std::cbrt(static_cast<double>(o.data_points)))));
  const auto t_data = std::chrono::steady_clock::now();
  const DataPoints data = elastic_grid_points(ElasticGrid(metric.C(), comps, lo, hi, n));
  const double data_ms = ms_since(t_data);
  AssignerCache cache(data, metric);
  const HistorySpec none;
  std::unique_ptr<search::ClosestPointIndex> flat;  // validation of exact kinds, built on first use

  std::vector<DdBenchResult> results;
  for (const Mode& mode : modes) {
    DdBenchResult r;
    DataAssigner& assigner = cache.get(mode.spec, &r.index_build_ms);
    const bool exact_index = assigner.index().is_exact();
    // Agreement reference: the mode's own index when exact, else an exact k-d tree.
    DataAssigner& reference = exact_index ? assigner : cache.get("kdtree", nullptr);
    search::TrackerOptions to;
    to.list_size = o.tracker_list;
    to.refresh = exact_index ? search::TrackerRefresh::exact : search::TrackerRefresh::warm;
    assigner.set_tracker(mode.tracker, to);
    SolverOptions so;
    so.max_iterations = o.max_iterations;
    so.seed = o.seed;
    so.initial = parse_initial_assignment(o.initial, false);
    FixedPointSolver solver(mp, mesh.node_count() * 2, fem::constrained_dofs(mesh, bcs), metric, assigner,
                            so);
    double agree = 0, exact_ms = 0;
    int64_t compared = 0;
    const int64_t m = mp.count();
    const int64_t stride = o.exact_sample > 0 && o.exact_sample < m ? m / o.exact_sample : 1;
    solver.set_assignment_observer([&](const std::vector<Vec6>& eps, const std::vector<Vec6>& sig,
                                       const std::vector<HistoryState>& hist, const std::vector<int64_t>&,
                                       const std::vector<double>& sqd) {
      if (mode.tracker)
        r.iteration_certified.push_back(static_cast<double>(assigner.last_tracker_stats().certified) /
                                        static_cast<double>(eps.size()));
      const auto t0 = std::chrono::steady_clock::now();
      std::vector<Vec6> se, ss;
      std::vector<HistoryState> sh;
      std::vector<size_t> rows;
      for (size_t e = 0; e < eps.size(); e += static_cast<size_t>(stride)) {
        se.push_back(eps[e]);
        ss.push_back(sig[e]);
        sh.push_back(hist[e]);
        rows.push_back(e);
      }
      std::vector<double> dex;
      reference.assign_exact(se, ss, sh, dex);
      exact_ms += ms_since(t0);
      for (size_t i = 0; i < rows.size(); ++i) {
        // As close as the exact nearest point (ties count), within float search precision.
        if (sqd[rows[i]] <= dex[i] * (1 + 1e-5) + 1e-12) agree += 1;
        ++compared;
      }
    });
    const RunResult run = run_load_steps(solver, mesh, bcs, loads, 1);
    const StepResult& s = run.steps.back();
    r.data_points = data.n;
    r.material_points = m;
    r.dims = assigner.phase_space().dims();
    r.index = assigner.index().name();
    r.mode = mode.tracker ? "tracker-" + r.index : r.index;
    r.initial = o.initial;
    r.iterations = s.iterations;
    r.converged = s.converged;
    r.search_ms = s.search_ms / s.iterations;
    r.solve_ms = s.solve_ms / s.iterations;
    r.ms_per_iteration = r.search_ms + r.solve_ms;
    r.exact_search_ms = exact_ms / s.iterations * static_cast<double>(stride);
    r.exact_compared = compared;
    r.agreement_with_exact = compared > 0 ? agree / static_cast<double>(compared) : 0.0;
    r.setup_ms = solver.system().setup_ms();
    r.initial_ms = solver.initial_assignment_ms();
    r.data_ms = data_ms;
    r.rms_stress_error =
        energy_errors(mp.weight, metric.C(), solver.strain(), solver.stress(), eref, sref).stress;
    for (const IterationRecord& it : solver.iterations()) {
      r.iteration_search_ms.push_back(it.search_ms);
      r.iteration_changed.push_back(it.changed);
    }
    // Exact kinds: the final queries of a sample of material points against FAISS flat.
    if (exact_index && o.validate_sample > 0 && data.n <= 20000000) {
      try {
        if (!flat) {
          const std::vector<float> x = assigner.phase_space().data_coordinates(data);
          flat = search::make_index("flat", r.dims);
          flat->build(x.data(), data.n);
        }
        const int64_t count = std::min<int64_t>(o.validate_sample, m);
        std::vector<float> q(static_cast<size_t>(count * r.dims));
        std::vector<double> qd(static_cast<size_t>(r.dims));
        for (int64_t i = 0; i < count; ++i) {
          const size_t e = static_cast<size_t>(i * (m / count));
          assigner.phase_space().query(solver.strain()[e], solver.stress()[e], solver.history()[e],
                                       qd.data());
          for (int c = 0; c < r.dims; ++c) q[static_cast<size_t>(i * r.dims + c)] = static_cast<float>(qd[c]);
        }
        const search::KnnResult a = assigner.index().query(q.data(), count, 1);
        const search::KnnResult b = flat->query(q.data(), count, 1);
        int64_t same = 0;
        for (int64_t i = 0; i < count; ++i)
          same += (a.id(i) == b.id(i) ||
                   std::fabs(a.sq_distance(i) - b.sq_distance(i)) <= 1e-5 * std::max(1.0f, b.sq_distance(i)))
                      ? 1
                      : 0;
        r.flat_validated = count;
        r.flat_agreement = static_cast<double>(same) / static_cast<double>(count);
      } catch (const search::SearchError& e) {
        throw Error(cat("bench dd: validation against flat: ", e.what()));
      }
    }
    assigner.set_tracker(false);
    r.peak_rss_mb = peak_rss_mb();
    r.loadavg = load_average();
    results.push_back(std::move(r));
  }
  return results;
}

DdBenchResult run_dd_benchmark(const DdBenchOptions& options) {
  DdBenchOptions o = options;
  o.compare.clear();
  o.validate_sample = 0;
  return run_dd_benchmark_compare(o).front();
}

std::string dd_bench_json(const DdBenchResult& r, int indent) {
  nlohmann::json j{{"data_points", r.data_points},
                   {"material_points", r.material_points},
                   {"dims", r.dims},
                   {"index", r.index},
                   {"mode", r.mode},
                   {"initial", r.initial},
                   {"iterations", r.iterations},
                   {"converged", r.converged},
                   {"ms_per_iteration", r.ms_per_iteration},
                   {"search_ms", r.search_ms},
                   {"solve_ms", r.solve_ms},
                   {"exact_search_ms", r.exact_search_ms},
                   {"agreement_with_exact", r.agreement_with_exact},
                   {"exact_compared", r.exact_compared},
                   {"index_build_ms", r.index_build_ms},
                   {"data_ms", r.data_ms},
                   {"setup_ms", r.setup_ms},
                   {"initial_ms", r.initial_ms},
                   {"rms_stress_error", r.rms_stress_error},
                   {"peak_rss_mb", r.peak_rss_mb},
                   {"loadavg", r.loadavg},
                   {"iteration_search_ms", r.iteration_search_ms},
                   {"iteration_changed", r.iteration_changed}};
  if (!r.iteration_certified.empty()) j["iteration_certified"] = r.iteration_certified;
  if (r.flat_validated > 0) {
    j["flat_validated"] = r.flat_validated;
    j["flat_agreement"] = r.flat_agreement;
  }
  return j.dump(indent);
}

}  // namespace dd
}  // namespace grainlab
