/// \file host_SearchWarm.cpp
/// \brief Warm starts across fixed-point iterations: the HNSW level-0 walk from the
///        previous assignment, the certified ClosestPointTracker, and a small
///        data-driven-like fixed-point loop whose converged assignments are compared.
#include <gtest/gtest.h>

#include <cmath>

#include "search/ClosestPointIndex.hpp"
#include "search/ClosestPointTracker.hpp"
#include "search/SearchError.hpp"
#include "support/SearchTestSupport.hpp"

namespace {

using namespace grainlab;

/// queries + scale * (uniform direction per row), scale in units of `unit`.
std::vector<float> displaced(const std::vector<float>& q, int d, const std::vector<double>& scale,
                             double unit, uint64_t seed) {
  std::vector<float> out(q.size());
  const int64_t nq = static_cast<int64_t>(q.size()) / d;
  for (int64_t i = 0; i < nq; ++i) {
    std::vector<double> g(static_cast<size_t>(d));
    double norm = 0.0;
    for (int j = 0; j < d; ++j) {
      g[j] = search_test::uniform01(seed, static_cast<uint64_t>(i * d + j)) - 0.5;
      norm += g[j] * g[j];
    }
    norm = std::sqrt(norm);
    for (int j = 0; j < d; ++j)
      out[i * d + j] = static_cast<float>(q[i * d + j] + scale[static_cast<size_t>(i)] * unit * g[j] / norm);
  }
  return out;
}

double median_nn(const std::vector<std::vector<std::pair<double, int64_t>>>& ref) {
  std::vector<double> v;
  for (const auto& r : ref) v.push_back(std::sqrt(r[0].first));
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(SearchWarm, hnsw_walk_from_previous_assignment) {
  const int d = 12;
  const int64_t n = 8000, nq = 400;
  const auto data = search_test::random_points(n, d, 31);
  const auto q0 = search_test::random_points(nq, d, 32);
  auto index = search::make_index("hnsw:M=16,efSearch=64,efWarm=16", d);
  index->build(data.data(), n);
  const auto ref0 = search_test::naive_knn(data, q0, d, 1);
  std::vector<int64_t> previous;
  for (const auto& r : ref0) previous.push_back(r[0].second);
  const auto q1 = displaced(q0, d, std::vector<double>(nq, 0.25), median_nn(ref0), 33);
  const auto ref1 = search_test::naive_knn(data, q1, d, 1);
  search::WarmStats st;
  const auto r = index->query_warm(q1.data(), nq, 1, previous.data(), &st);
  int64_t ok = 0;
  for (int64_t q = 0; q < nq; ++q) ok += r.id(q) == ref1[q][0].second ? 1 : 0;
  // A beam of 16 from the previous nearest point, queries moved by a quarter of the
  // nearest-neighbour distance: measured about 0.99 on uniform 12-d data (bench_search).
  EXPECT_GE(double(ok) / nq, 0.95);
  EXPECT_EQ(st.queries, nq);
  EXPECT_EQ(st.warm_started, nq);
  EXPECT_GT(st.moved, 0);
  EXPECT_LT(st.moved, nq);
  EXPECT_GE(st.hops, nq);
  // No previous id: the cold search, identical to query().
  const std::vector<int64_t> none(nq, -1);
  EXPECT_EQ(index->query_warm(q1.data(), nq, 1, none.data()).ids, index->query(q1.data(), nq, 1).ids);
  // Exact kinds answer warm queries exactly.
  auto flat = search::make_index("flat", d);
  flat->build(data.data(), n);
  const auto fr = flat->query_warm(q1.data(), nq, 1, previous.data(), &st);
  for (int64_t q = 0; q < nq; ++q) EXPECT_EQ(fr.id(q), ref1[q][0].second);
  std::vector<int64_t> bad = previous;
  bad[3] = n;
  EXPECT_THROW(index->query_warm(q1.data(), nq, 1, bad.data()), search::SearchError);
}

TEST(SearchWarm, tracker_with_exact_refresh_is_exact_under_any_motion) {
  const int d = 8;
  const int64_t n = 5000, nq = 300, k = 2;
  const auto data = search_test::random_points(n, d, 41);
  std::vector<float> q = search_test::random_points(nq, d, 42);
  const double unit = median_nn(search_test::naive_knn(data, q, d, 1));
  for (const char* spec : {"flat", "hnsw:M=16,efSearch=32"}) {
    auto index = search::make_index(spec, d);
    index->build(data.data(), n);
    search::TrackerOptions opt;
    opt.k = k;
    opt.list_size = 24;
    opt.refresh = search::TrackerRefresh::exact;
    search::ClosestPointTracker tracker(*index, nq, opt);
    std::vector<float> x = q;
    int64_t certified = 0, refreshed = 0;
    for (int it = 0; it < 6; ++it) {
      // Mixed motion: most rows barely move, some move by a fraction or several
      // nearest-neighbour distances.
      std::vector<double> scale(nq);
      for (int64_t i = 0; i < nq; ++i) scale[i] = i % 10 == 0 ? 2.0 : i % 10 == 1 ? 0.3 : 1e-3;
      if (it > 0) x = displaced(x, d, scale, unit, 43 + it);
      search::TrackerStats st;
      const auto r = tracker.assign(x.data(), &st);
      const auto ref = search_test::naive_knn(data, x, d, k);
      for (int64_t i = 0; i < nq; ++i)
        for (int64_t j = 0; j < k; ++j)  // the certificate is a proof: no tolerance on ids
          EXPECT_EQ(r.id(i, j), ref[i][j].second)
              << spec << " iteration " << it << " row " << i << " rank " << j;
      EXPECT_EQ(st.certified + st.refreshed, nq);
      if (it == 0) {
        EXPECT_EQ(st.refreshed, nq);
      }
      if (it > 0) {
        certified += st.certified;
        refreshed += st.refreshed;
      }
    }
    EXPECT_GT(certified, 5 * nq * 7 / 10) << spec;  // the 1e-3 movers certify
    EXPECT_GT(refreshed, 5 * nq / 10) << spec;      // the 2x movers cannot
  }
}

TEST(SearchWarm, tracker_restricted_to_admissible_points_is_exact) {
  const int d = 6;
  const int64_t n = 4000, nq = 200, k = 2;
  const auto data = search_test::random_points(n, d, 44);
  std::vector<float> x = search_test::random_points(nq, d, 45);
  // Fixed for the "load step": data point admissible when its coordinate 0 is at least
  // the material point's initial one (row-dependent, like a dissipation criterion).
  const std::vector<float> x0 = x;
  const search::AdmissibleFn ok = [&](int64_t q, int64_t id) { return data[id * d] >= x0[q * d]; };
  const double unit = median_nn(search_test::naive_knn(data, x, d, 1, ok));
  auto index = search::make_index("hnsw:M=16,efSearch=32", d);
  index->build(data.data(), n);
  search::TrackerOptions opt;
  opt.k = k;
  opt.list_size = 16;
  opt.refresh = search::TrackerRefresh::exact;
  search::ClosestPointTracker tracker(*index, nq, opt);
  int64_t certified = 0;
  for (int it = 0; it < 4; ++it) {
    if (it > 0) x = displaced(x, d, std::vector<double>(nq, it == 2 ? 1.0 : 0.01), unit, 46 + it);
    search::TrackerStats st;
    const auto r = tracker.assign_admissible(x.data(), ok, &st);
    const auto ref = search_test::naive_knn(data, x, d, k, ok);
    for (int64_t i = 0; i < nq; ++i)
      for (int64_t j = 0; j < k; ++j) {
        const int64_t expect = j < static_cast<int64_t>(ref[i].size()) ? ref[i][j].second : -1;
        EXPECT_EQ(r.id(i, j), expect) << "iteration " << it << " row " << i << " rank " << j;
      }
    if (it > 0) certified += st.certified;
  }
  EXPECT_GT(certified, nq);  // the 0.01 moves certify
  // Switching to the unrestricted search drops the admissible lists.
  search::TrackerStats st;
  const auto r = tracker.assign(x.data(), &st);
  EXPECT_EQ(st.refreshed, nq);
  const auto ref = search_test::naive_knn(data, x, d, 1);
  for (int64_t i = 0; i < nq; ++i) EXPECT_EQ(r.id(i), ref[i][0].second);
}

/// Fixed point of y <- P_D(z), z <- P_E(y) for material points with affine constraint
/// sets E_i = {c_i + B_i t} (B_i: orthonormal d x d/2), from z = c_i.
struct FixedPoint {
  int d;
  int m;
  std::vector<double> c, B;
  FixedPoint(int64_t nmp, int dims, uint64_t seed) : d(dims), m(dims / 2) {
    c.resize(static_cast<size_t>(nmp * d));
    B.resize(static_cast<size_t>(nmp * d * m));
    for (int64_t i = 0; i < nmp; ++i) {
      for (int j = 0; j < d; ++j) c[i * d + j] = 0.2 + 0.6 * search_test::uniform01(seed, i * d + j);
      double* b = &B[i * d * m];
      for (int a = 0; a < m; ++a) {
        for (int j = 0; j < d; ++j)
          b[j * m + a] = search_test::uniform01(seed + 1, (i * m + a) * d + j) - 0.5;
        for (int e = 0; e < a; ++e) {
          double dot = 0;
          for (int j = 0; j < d; ++j) dot += b[j * m + a] * b[j * m + e];
          for (int j = 0; j < d; ++j) b[j * m + a] -= dot * b[j * m + e];
        }
        double norm = 0;
        for (int j = 0; j < d; ++j) norm += b[j * m + a] * b[j * m + a];
        for (int j = 0; j < d; ++j) b[j * m + a] /= std::sqrt(norm);
      }
    }
  }
  void project(const std::vector<float>& data, const std::vector<int64_t>& y, std::vector<float>& z) const {
    for (size_t i = 0; i < y.size(); ++i) {
      const double* b = &B[i * d * m];
      std::vector<double> t(static_cast<size_t>(m), 0.0);
      for (int a = 0; a < m; ++a)
        for (int j = 0; j < d; ++j) t[a] += b[j * m + a] * (data[y[i] * d + j] - c[i * d + j]);
      for (int j = 0; j < d; ++j) {
        double v = c[i * d + j];
        for (int a = 0; a < m; ++a) v += b[j * m + a] * t[a];
        z[i * d + j] = static_cast<float>(v);
      }
    }
  }
  /// Iterates with `search(z, previous)` until the assignment repeats; returns it.
  template <class Search>
  std::vector<int64_t> solve(const std::vector<float>& data, int64_t nmp, Search&& search,
                             int& iterations) const {
    std::vector<float> z(c.begin(), c.end());
    std::vector<int64_t> y(static_cast<size_t>(nmp), -1);
    for (iterations = 1; iterations <= 100; ++iterations) {
      const std::vector<int64_t> next = search(z, y);
      if (next == y) break;
      y = next;
      project(data, y, z);
    }
    return y;
  }
};

TEST(SearchWarm, fixed_point_assignments_agree_across_search_modes) {
  const int d = 12;
  const int64_t n = 20000, nmp = 400;
  const auto data = search_test::random_points(n, d, 51);
  auto flat = search::make_index("flat", d);
  flat->build(data.data(), n);
  auto hnsw = search::make_index("hnsw:M=16,efSearch=64,efWarm=32", d);
  hnsw->build(data.data(), n);
  const FixedPoint fp(nmp, d, 52);
  int it_exact = 0, it_cold = 0, it_warm = 0, it_tracked = 0;
  const auto exact = fp.solve(
      data, nmp,
      [&](const std::vector<float>& z, const std::vector<int64_t>&) {
        return flat->query(z.data(), nmp, 1).ids;
      },
      it_exact);
  const auto cold = fp.solve(
      data, nmp,
      [&](const std::vector<float>& z, const std::vector<int64_t>&) {
        return hnsw->query(z.data(), nmp, 1).ids;
      },
      it_cold);
  const auto warm = fp.solve(
      data, nmp,
      [&](const std::vector<float>& z, const std::vector<int64_t>& prev) {
        return hnsw->query_warm(z.data(), nmp, 1, prev.data()).ids;
      },
      it_warm);
  search::TrackerOptions opt;
  opt.refresh = search::TrackerRefresh::exact;
  search::ClosestPointTracker tracker(*hnsw, nmp, opt);
  const auto tracked = fp.solve(
      data, nmp,
      [&](const std::vector<float>& z, const std::vector<int64_t>&) { return tracker.assign(z.data()).ids; },
      it_tracked);
  EXPECT_LE(it_exact, 100);
  auto differ = [&](const std::vector<int64_t>& a) {
    int64_t c = 0;
    for (int64_t i = 0; i < nmp; ++i) c += a[i] != exact[i] ? 1 : 0;
    return double(c) / nmp;
  };
  // The certified tracker with exact refresh is exact: the same fixed point.
  EXPECT_EQ(differ(tracked), 0.0);
  EXPECT_EQ(it_tracked, it_exact);
  // HNSW (efSearch=64) and its warm walk (efWarm=32) miss the exact nearest for a
  // fraction of a percent of queries per iteration on uniform 12-d data; a miss can
  // divert a material point to another fixed point: at most 2% (8 of 400) may differ.
  EXPECT_LE(differ(cold), 0.02);
  EXPECT_LE(differ(warm), 0.02);
}

}  // namespace
