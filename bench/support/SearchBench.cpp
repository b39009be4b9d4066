#include "bench/support/SearchBench.hpp"

#include <sys/resource.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bench/support/BenchArgs.hpp"
#include "host/common/Error.hpp"
#include "search/ClosestPointIndex.hpp"
#include "search/ClosestPointTracker.hpp"

namespace grainlab {
namespace bench {

namespace detail {

inline double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

inline uint64_t splitmix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Uniform in [0, 1) from (seed, stream, i): reproducible and parallel.
inline double uniform01(uint64_t seed, uint64_t stream, uint64_t i) {
  return double(splitmix(splitmix(seed ^ (stream * 0xD1B54A32D192ED03ull)) + i) >> 11) * 0x1.0p-53;
}

/// Standard normal (Box-Muller) from (seed, stream, i).
inline double normal(uint64_t seed, uint64_t stream, uint64_t i) {
  const double u1 = std::max(uniform01(seed, stream, 2 * i), 1e-300);
  const double u2 = uniform01(seed, stream, 2 * i + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

/// n points of dimension d: uniform in [0,1]^d, or random-walk "loading paths" of 1000
/// steps each (data sampled along stress/strain paths, as DEM campaigns produce).
inline std::vector<float> make_points(const std::string& distribution, int64_t n, int d, uint64_t seed,
                                      uint64_t stream) {
  std::vector<float> x(static_cast<size_t>(n * d));
  if (distribution == "uniform") {
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < n * d; ++i) x[i] = static_cast<float>(uniform01(seed, stream, i));
  } else if (distribution == "paths") {
    const int64_t steps = 1000;
    const double h = 0.01;
#pragma omp parallel for schedule(dynamic, 1)
    for (int64_t p0 = 0; p0 < n; p0 += steps) {
      std::vector<double> z(static_cast<size_t>(d)), dir(static_cast<size_t>(d));
      for (int j = 0; j < d; ++j) {
        z[j] = uniform01(seed, stream, p0 * d + j);
        dir[j] = normal(seed, stream + 1, p0 * d + j);
      }
      for (int64_t i = p0; i < std::min(n, p0 + steps); ++i) {
        double norm = 0.0;
        for (int j = 0; j < d; ++j) {
          dir[j] = 0.9 * dir[j] + 0.45 * normal(seed, stream + 2, i * d + j);
          norm += dir[j] * dir[j];
        }
        norm = std::sqrt(norm) + 1e-300;
        for (int j = 0; j < d; ++j) {
          z[j] += h * dir[j] / norm;
          if (z[j] < 0.0 || z[j] > 1.0) {
            dir[j] = -dir[j];
            z[j] = std::min(1.0, std::max(0.0, z[j]));
          }
          x[i * d + j] = static_cast<float>(z[j]);
        }
      }
    }
  } else {
    throw Error("bench_search: unknown --distribution '" + distribution + "' (uniform, paths)");
  }
  return x;
}

/// Rows [0, m) of the sample used for exactness checks: every stride-th query.
inline std::vector<int64_t> sample_rows(int64_t nq, int64_t sample) {
  std::vector<int64_t> rows;
  const int64_t m = sample <= 0 ? nq : std::min(nq, sample);
  for (int64_t i = 0; i < m; ++i) rows.push_back(m == nq ? i : i * nq / m);
  return rows;
}

inline std::vector<float> gather(const std::vector<float>& q, const std::vector<int64_t>& rows, int d) {
  std::vector<float> out(rows.size() * static_cast<size_t>(d));
  for (size_t i = 0; i < rows.size(); ++i) std::copy_n(q.data() + rows[i] * d, d, out.data() + i * d);
  return out;
}

/// Fraction of sampled rows whose nearest id equals the exact one, or whose distance
/// equals the exact distance within float rounding (an exact tie; FAISS computes
/// |x|^2 + |y|^2 - 2 x.y in float, a few ulp of 2d for unit-cube data: 1e-5).
inline double agreement(const search::KnnResult& r, const std::vector<int64_t>& rows,
                        const search::KnnResult& exact) {
  if (rows.empty()) return 1.0;
  int64_t ok = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const int64_t q = rows[i];
    const bool same = r.id(q) == exact.id(static_cast<int64_t>(i)) ||
                      r.sq_distance(q) <= exact.sq_distance(static_cast<int64_t>(i)) + 1e-5f;
    ok += same ? 1 : 0;
  }
  return double(ok) / double(rows.size());
}

/// Threads for index builds (0: unchanged); queries run with the caller's setting.
inline int& build_threads() {
  static int threads = 0;
  return threads;
}

inline std::unique_ptr<search::ClosestPointIndex> timed_build(const std::string& spec, int d,
                                                              const std::vector<float>& data,
                                                              double& build_s) {
  auto index = search::make_index(spec, d);
#ifdef _OPENMP
  const int query_threads = omp_get_max_threads();
  if (build_threads() > 0) omp_set_num_threads(build_threads());
#endif
  const double t0 = now_s();
  index->build(data.data(), static_cast<int64_t>(data.size() / d));
  build_s = now_s() - t0;
#ifdef _OPENMP
  omp_set_num_threads(query_threads);
#endif
  return index;
}

/// Material points of the fixed-point loop, coupled like a discretized boundary value
/// problem: the constraint set is E = {z : z_i = c_i + B_i t_i + C_i s}, with per-point
/// parameters t_i (dimension d/2, B_i orthonormal) standing for local compatibility and
/// a few global parameters s shared by all points standing for equilibrium, so that a
/// change of any assignment moves every local state a little. The local states
/// alternate z <- P_E(y) (global least squares), y <- P_D(z) (closest data points).
struct ConstraintSets {
  int d = 0;
  int m = 0;              // local parameters per point
  int ns = 0;             // global parameters
  std::vector<double> c;  // nmp x d
  std::vector<double> B;  // nmp x d x m
  std::vector<double> C;  // nmp x d x ns
  std::vector<double> A;  // ns x ns: sum_i C_i^T (I - B_i B_i^T) C_i
};

inline ConstraintSets make_constraints(int64_t nmp, int d, uint64_t seed) {
  ConstraintSets s;
  s.d = d;
  s.m = std::max(1, d / 2);
  s.ns = std::min(3, d - s.m);
  s.c.resize(static_cast<size_t>(nmp * d));
  s.B.resize(static_cast<size_t>(nmp * d * s.m));
  s.C.resize(static_cast<size_t>(nmp * d * s.ns));
#pragma omp parallel for schedule(static)
  for (int64_t i = 0; i < nmp; ++i) {
    for (int j = 0; j < d; ++j) s.c[i * d + j] = 0.2 + 0.6 * uniform01(seed, 11, i * d + j);
    double* B = s.B.data() + i * d * s.m;
    for (int a = 0; a < s.m; ++a) {  // Gram-Schmidt on Gaussian columns
      for (int j = 0; j < d; ++j) B[j * s.m + a] = normal(seed, 12, (i * s.m + a) * d + j);
      for (int b = 0; b < a; ++b) {
        double dot = 0.0;
        for (int j = 0; j < d; ++j) dot += B[j * s.m + a] * B[j * s.m + b];
        for (int j = 0; j < d; ++j) B[j * s.m + a] -= dot * B[j * s.m + b];
      }
      double norm = 0.0;
      for (int j = 0; j < d; ++j) norm += B[j * s.m + a] * B[j * s.m + a];
      norm = std::sqrt(norm);
      for (int j = 0; j < d; ++j) B[j * s.m + a] /= norm;
    }
    double* C = s.C.data() + i * d * s.ns;
    for (int j = 0; j < d * s.ns; ++j) C[j] = 0.3 * normal(seed, 13, i * d * s.ns + j);
  }
  s.A.assign(static_cast<size_t>(s.ns * s.ns), 0.0);
  std::vector<double> pc(static_cast<size_t>(d * s.ns));
  for (int64_t i = 0; i < nmp; ++i) {
    const double* B = s.B.data() + i * d * s.m;
    const double* C = s.C.data() + i * d * s.ns;
    for (int b = 0; b < s.ns; ++b)  // pc = (I - B B^T) C
      for (int j = 0; j < d; ++j) {
        double v = C[j * s.ns + b];
        for (int a = 0; a < s.m; ++a) {
          double bt = 0.0;
          for (int l = 0; l < d; ++l) bt += B[l * s.m + a] * C[l * s.ns + b];
          v -= B[j * s.m + a] * bt;
        }
        pc[j * s.ns + b] = v;
      }
    for (int a = 0; a < s.ns; ++a)
      for (int b = 0; b < s.ns; ++b)
        for (int j = 0; j < d; ++j) s.A[a * s.ns + b] += C[j * s.ns + a] * pc[j * s.ns + b];
  }
  return s;
}

/// z = P_E(y) for the assigned data points y (least squares over t_i and s).
inline void project(const ConstraintSets& s, const std::vector<float>& data,
                    const std::vector<int64_t>& assigned, std::vector<float>& z) {
  const int d = s.d, m = s.m, ns = s.ns;
  const int64_t nmp = static_cast<int64_t>(assigned.size());
  // g = sum_i C_i^T (I - B_i B_i^T)(y_i - c_i), reduced in a fixed order (deterministic).
  std::vector<double> g(static_cast<size_t>(ns), 0.0);
  for (int64_t i = 0; i < nmp; ++i) {
    const double* c = s.c.data() + i * d;
    const double* B = s.B.data() + i * d * m;
    const double* C = s.C.data() + i * d * ns;
    const float* y = data.data() + assigned[i] * d;
    double r[64], t[64];
    for (int j = 0; j < d; ++j) r[j] = double(y[j]) - c[j];
    for (int a = 0; a < m; ++a) {
      t[a] = 0.0;
      for (int j = 0; j < d; ++j) t[a] += B[j * m + a] * r[j];
    }
    for (int j = 0; j < d; ++j)
      for (int a = 0; a < m; ++a) r[j] -= B[j * m + a] * t[a];
    for (int b = 0; b < ns; ++b)
      for (int j = 0; j < d; ++j) g[b] += C[j * ns + b] * r[j];
  }
  // Solve A sg = g (ns <= 3, Gaussian elimination with partial pivoting).
  std::vector<double> A = s.A, sg = g;
  for (int col = 0; col < ns; ++col) {
    int piv = col;
    for (int r = col + 1; r < ns; ++r)
      if (std::fabs(A[r * ns + col]) > std::fabs(A[piv * ns + col])) piv = r;
    for (int j = 0; j < ns; ++j) std::swap(A[col * ns + j], A[piv * ns + j]);
    std::swap(sg[col], sg[piv]);
    for (int r = col + 1; r < ns; ++r) {
      const double f = A[r * ns + col] / A[col * ns + col];
      for (int j = col; j < ns; ++j) A[r * ns + j] -= f * A[col * ns + j];
      sg[r] -= f * sg[col];
    }
  }
  for (int r = ns - 1; r >= 0; --r) {
    for (int j = r + 1; j < ns; ++j) sg[r] -= A[r * ns + j] * sg[j];
    sg[r] /= A[r * ns + r];
  }
#pragma omp parallel for schedule(static)
  for (int64_t i = 0; i < nmp; ++i) {
    const double* c = s.c.data() + i * d;
    const double* B = s.B.data() + i * d * m;
    const double* C = s.C.data() + i * d * ns;
    const float* y = data.data() + assigned[i] * d;
    double base[64], t[64];
    for (int j = 0; j < d; ++j) {
      base[j] = c[j];
      for (int b = 0; b < ns; ++b) base[j] += C[j * ns + b] * sg[b];
    }
    for (int a = 0; a < m; ++a) {
      t[a] = 0.0;
      for (int j = 0; j < d; ++j) t[a] += B[j * m + a] * (double(y[j]) - base[j]);
    }
    for (int j = 0; j < d; ++j) {
      double v = base[j];
      for (int a = 0; a < m; ++a) v += B[j * m + a] * t[a];
      z[i * d + j] = static_cast<float>(v);
    }
  }
}

}  // namespace detail

SearchBenchOptions parse_search_bench_args(int argc, char** argv) {
  SearchBenchOptions o;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    size_t p = 0;
    while (p <= s.size()) {
      const size_t e = s.find(';', p);
      const std::string item = s.substr(p, e == std::string::npos ? std::string::npos : e - p);
      if (!item.empty()) out.push_back(item);
      if (e == std::string::npos) break;
      p = e + 1;
    }
    return out;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw Error("bench_search: flag " + a + " needs a value");
      return argv[++i];
    };
    // Counts may be written as numbers ("--data 1e7"), but must be whole and in range.
    auto count = [&](int64_t lo, int64_t hi) { return count_arg(a, value(), lo, hi); };
    const int64_t kMaxCount = std::numeric_limits<int32_t>::max();
    if (a == "--data")
      o.data_points = count(1, kMaxCount);
    else if (a == "--queries")
      o.queries = count(1, kMaxCount);
    else if (a == "--dims")
      o.dims = static_cast<int>(count(1, 4096));
    else if (a == "--indexes")
      o.indexes = split(value());
    else if (a == "--distribution")
      o.distribution = value();
    else if (a == "--exact-sample")
      o.exact_sample = count(0, kMaxCount);
    else if (a == "--move")
      o.move = number_arg(a, value(), 0, 1e6);
    else if (a == "--no-fixed-point")
      o.fixed_point = false;
    else if (a == "--no-warm-test")
      o.warm_test = false;
    else if (a == "--material-points")
      o.material_points = count(1, kMaxCount);
    else if (a == "--max-iterations")
      o.max_iterations = static_cast<int>(count(1, 100000000));
    else if (a == "--fixed-point-modes")
      o.fixed_point_modes = split(value());
    else if (a == "--warm-index")
      o.warm_index = value();
    else if (a == "--tracker-list")
      o.tracker_list = count(1, 1000000);
    else if (a == "--load-index")
      o.load_index = value();
    else if (a == "--save-index")
      o.save_index = value();
    else if (a == "--seed")
      o.seed = seed_arg(a, value());
    else if (a == "--build-threads")
      o.build_threads = static_cast<int>(count(0, 4096));
    else if (a == "--output")
      o.output = value();
    else if (a == "--help" || a == "-h") {
      std::printf(
          "bench_search: closest-point search benchmark (JSON on stdout)\n"
          "  --data N              data points (default 1e5)\n"
          "  --queries N           queries (default 1e4)\n"
          "  --dims D              dimension (default 12)\n"
          "  --indexes 'A;B;..'    index specs compared cold (default flat;hnsw:...;ivf:...)\n"
          "  --distribution S      uniform | paths (default uniform)\n"
          "  --exact-sample N      queries checked against exact search (default all)\n"
          "  --move X              warm test displacement / median NN distance (default 0.25)\n"
          "  --no-fixed-point      skip the fixed-point loop\n"
          "  --no-warm-test        skip the displaced-query warm-start test\n"
          "  --material-points N   fixed-point material points (default 2000)\n"
          "  --max-iterations N    fixed-point iteration cap (default 60)\n"
          "  --fixed-point-modes   subset of 'exact;cold;warm;tracked;tracked-exact'\n"
          "  --tracker-list K      candidates kept per material point by the tracker (default 16)\n"
          "  --warm-index SPEC     index of the warm/cold modes (default: first approximate of --indexes)\n"
          "  --load-index FILE     load the warm index instead of building it\n"
          "  --save-index FILE     save the built warm index\n"
          "  --build-threads N     OpenMP threads of index builds (default: OMP_NUM_THREADS)\n"
          "  --output FILE         write the JSON to FILE (default: stdout)\n"
          "  --seed N\n");
      std::exit(0);
    } else {
      throw Error("bench_search: unknown flag '" + a + "' (see --help)");
    }
  }
  if (o.data_points < 1 || o.queries < 1 || o.dims < 1 || o.dims > 64)
    throw Error("bench_search: --data, --queries must be >= 1 and --dims in [1, 64]");
  return o;
}

nlohmann::json run_search_bench(const SearchBenchOptions& o, const std::function<void(const nlohmann::json&)>& progress) {
  using nlohmann::json;
  using namespace detail;
  const int d = o.dims;
  json out;
  out["benchmark"] = "search";
  out["data_points"] = o.data_points;
  out["queries"] = o.queries;
  out["dims"] = d;
  out["distribution"] = o.distribution;
  build_threads() = o.build_threads;
#ifdef _OPENMP
  out["threads"] = omp_get_max_threads();
  out["build_threads"] = o.build_threads > 0 ? o.build_threads : omp_get_max_threads();
#endif
  double t0 = now_s();
  const std::vector<float> data = make_points(o.distribution, o.data_points, d, o.seed, 1);
  const std::vector<float> queries = make_points(o.distribution, o.queries, d, o.seed, 5);
  out["generate_s"] = now_s() - t0;

  // Exact reference on the sample (FAISS flat, BLAS), timed as the exact baseline.
  const std::vector<int64_t> rows = sample_rows(o.queries, o.exact_sample);
  const std::vector<float> sample_q = gather(queries, rows, d);
  double flat_build_s = 0.0;
  auto flat = timed_build("flat", d, data, flat_build_s);
  t0 = now_s();
  const search::KnnResult exact = flat->query(sample_q.data(), static_cast<int64_t>(rows.size()), 1);
  const double exact_s = now_s() - t0;
  out["exact_sample"] = rows.size();
  out["exact_sample_query_s"] = exact_s;

  // Median NN distance: the unit of the warm-start displacement.
  std::vector<float> nn;
  for (size_t i = 0; i < rows.size(); ++i)
    nn.push_back(std::sqrt(exact.sq_distance(static_cast<int64_t>(i))));
  std::nth_element(nn.begin(), nn.begin() + nn.size() / 2, nn.end());
  const double median_nn = nn[nn.size() / 2];
  out["median_nn_distance"] = median_nn;

  // Cold searches, every index in the same run.
  json cold = json::array();
  std::string warm_spec = o.warm_index;
  std::unique_ptr<search::ClosestPointIndex> warm;
  for (const std::string& spec : o.indexes) {
    json e;
    double build_s = 0.0;
    std::unique_ptr<search::ClosestPointIndex> index;
    if (spec == "flat") {
      e["build_s"] = flat_build_s;
    } else {
      index = timed_build(spec, d, data, build_s);
      e["build_s"] = build_s;
    }
    const search::ClosestPointIndex& idx = index ? *index : *flat;
    const bool is_warm =
        o.load_index.empty() && !warm && index && !idx.is_exact() && (warm_spec.empty() || warm_spec == spec);
    t0 = now_s();
    const search::KnnResult r = idx.query(queries.data(), o.queries, 1);
    const double qs = now_s() - t0;
    e["index"] = idx.name();
    e["data_points"] = o.data_points;
    e["queries"] = o.queries;
    e["dims"] = d;
    e["query_s"] = qs;
    e["queries_per_s"] = double(o.queries) / qs;
    e["recall_at_1"] = agreement(r, rows, exact);
    cold.push_back(e);
    if (is_warm) {
      warm = std::move(index);
      out["warm_index_build_s"] = build_s;
    }
  }
  out["cold"] = cold;
  if (progress) progress(out);

  // Warm start: queries displaced by `move` median NN distances, started from the
  // exact assignment of the undisplaced query.
  if (!o.load_index.empty()) {
    t0 = now_s();
    warm = search::load_index(o.load_index, d);
    out["load_s"] = now_s() - t0;
  } else if (!warm && !warm_spec.empty()) {
    double build_s = 0.0;
    warm = timed_build(warm_spec, d, data, build_s);
    out["warm_index_build_s"] = build_s;
  }
  if (warm && !o.save_index.empty()) {
    t0 = now_s();
    warm->save(o.save_index, "bench_search " + o.distribution);
    out["save_s"] = now_s() - t0;
  }
  if (warm && o.warm_test) {
    const search::KnnResult start = warm->query(queries.data(), o.queries, 1);
    std::vector<int64_t> previous(start.ids.begin(), start.ids.end());
    std::vector<float> moved_q(queries.size());
    for (int64_t i = 0; i < o.queries; ++i) {
      double norm = 0.0;
      std::vector<double> g(static_cast<size_t>(d));
      for (int j = 0; j < d; ++j) {
        g[j] = normal(o.seed, 21, i * d + j);
        norm += g[j] * g[j];
      }
      norm = std::sqrt(norm);
      for (int j = 0; j < d; ++j)
        moved_q[i * d + j] = static_cast<float>(queries[i * d + j] + o.move * median_nn * g[j] / norm);
    }
    const std::vector<float> moved_sample = gather(moved_q, rows, d);
    const search::KnnResult moved_exact =
        flat->query(moved_sample.data(), static_cast<int64_t>(rows.size()), 1);
    json w;
    w["index"] = warm->name();
    w["move_in_median_nn"] = o.move;
    t0 = now_s();
    const search::KnnResult cold_r = warm->query(moved_q.data(), o.queries, 1);
    const double cold_s = now_s() - t0;
    w["cold_query_s"] = cold_s;
    w["cold_queries_per_s"] = double(o.queries) / cold_s;
    w["cold_recall_at_1"] = agreement(cold_r, rows, moved_exact);
    search::WarmStats ws;
    t0 = now_s();
    const search::KnnResult warm_r = warm->query_warm(moved_q.data(), o.queries, 1, previous.data(), &ws);
    const double warm_s = now_s() - t0;
    w["query_s"] = warm_s;
    w["queries_per_s"] = double(o.queries) / warm_s;
    w["recall_at_1"] = agreement(warm_r, rows, moved_exact);
    w["warm_start_fraction"] = double(ws.warm_started) / double(ws.queries);
    w["moves"] = ws.moved;
    w["moved_fraction"] = double(ws.moved) / double(ws.queries);
    w["hops_per_query"] = double(ws.hops) / double(ws.queries);
    w["distances_per_query"] = double(ws.distance_evaluations) / double(ws.queries);
    out["warm"] = w;
    if (progress) progress(out);
  }

  // Fixed-point loop: converged assignments under exact, cold and warm search.
  if (o.fixed_point && warm) {
    const int64_t nmp = o.material_points;
    const ConstraintSets cs = make_constraints(nmp, d, o.seed);
    std::vector<float> z0(static_cast<size_t>(nmp * d));
    for (int64_t i = 0; i < nmp * d; ++i) z0[i] = static_cast<float>(cs.c[i]);
    const std::vector<int64_t> fp_rows = sample_rows(nmp, o.exact_sample);
    json fp = json::object();
    fp["material_points"] = nmp;
    fp["index"] = warm->name();
    std::vector<int64_t> exact_final;
    json modes = json::array();
    for (const std::string& mode : o.fixed_point_modes) {
      const bool tracked = mode == "tracked" || mode == "tracked-exact";
      if (mode != "exact" && mode != "cold" && mode != "warm" && !tracked)
        throw Error("bench_search: unknown fixed-point mode '" + mode +
                                 "' (exact, cold, warm, tracked, tracked-exact)");
      search::TrackerOptions topt;
      topt.list_size = o.tracker_list;
      topt.refresh = mode == "tracked" ? search::TrackerRefresh::warm : search::TrackerRefresh::exact;
      std::unique_ptr<search::ClosestPointTracker> tracker;
      if (tracked) tracker = std::make_unique<search::ClosestPointTracker>(*warm, nmp, topt);
      std::vector<float> z = z0;
      std::vector<int64_t> assigned(static_cast<size_t>(nmp), -1);
      int it = 0;
      bool converged = false;
      double first_s = 0.0, rest_s = 0.0, last_s = 0.0;
      json per_iter = json::array();
      int64_t moves_total = 0;
      for (it = 1; it <= o.max_iterations; ++it) {
        t0 = now_s();
        search::KnnResult r;
        search::WarmStats ws;
        search::TrackerStats ts;
        if (tracked)
          r = tracker->assign(z.data(), &ts);
        else if (mode == "exact")
          r = flat->query(z.data(), nmp, 1);
        else if (mode == "cold" || it == 1)
          r = warm->query(z.data(), nmp, 1);
        else
          r = warm->query_warm(z.data(), nmp, 1, assigned.data(), &ws);
        const double s = now_s() - t0;
        (it == 1 ? first_s : rest_s) += s;
        last_s = s;
        int64_t changed = 0;
        for (int64_t i = 0; i < nmp; ++i) changed += r.id(i) != assigned[i] ? 1 : 0;
        json rec = {{"iteration", it}, {"search_s", s}, {"changed", changed}};
        if (mode != "exact") {
          // Agreement of this iteration's assignment with the exact closest point.
          const std::vector<float> zs = gather(z, fp_rows, d);
          const search::KnnResult ex = flat->query(zs.data(), static_cast<int64_t>(fp_rows.size()), 1);
          rec["agreement_with_exact"] = agreement(r, fp_rows, ex);
        }
        if (mode == "warm" && it > 1) rec["hops_per_query"] = double(ws.hops) / double(nmp);
        if (tracked) rec["certified_fraction"] = double(ts.certified) / double(nmp);
        per_iter.push_back(rec);
        moves_total += changed;
        assigned.assign(r.ids.begin(), r.ids.end());
        if (changed == 0) {
          converged = true;
          break;
        }
        project(cs, data, assigned, z);
      }
      json m;
      m["mode"] = mode;
      m["converged"] = converged;
      m["iterations"] = std::min(it, o.max_iterations);
      m["first_iteration_search_s"] = first_s;
      m["mean_later_iteration_search_s"] = it > 1 ? rest_s / double(std::min(it, o.max_iterations) - 1) : 0.0;
      m["last_iteration_search_s"] = last_s;
      m["assignment_changes"] = moves_total;
      m["per_iteration"] = per_iter;
      if (mode == "exact") exact_final = assigned;
      if (!exact_final.empty() && mode != "exact") {
        int64_t differ = 0;
        for (int64_t i = 0; i < nmp; ++i) differ += assigned[i] != exact_final[i] ? 1 : 0;
        m["final_assignment_differs_from_exact"] = double(differ) / double(nmp);
      }
      modes.push_back(m);
      fp["modes"] = modes;
      out["fixed_point"] = fp;
      if (progress) progress(out);
    }
    fp["modes"] = modes;
    out["fixed_point"] = fp;
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  out["peak_rss_gib"] = double(usage.ru_maxrss) / (1024.0 * 1024.0);  // ru_maxrss is in KiB on Linux
  return out;
}

}  // namespace bench
}  // namespace grainlab
