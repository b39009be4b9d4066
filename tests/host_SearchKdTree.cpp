/// \file host_SearchKdTree.cpp
/// \brief The exact k-d tree index ("kdtree"): answers equal an independent
///        double-precision scan and the Kokkos brute force bit for bit (ids and squared
///        distances, ties by lower id) on random data and on a low-dimensional
///        manifold with duplicates, for tiny data sets, warm-started and admissible
///        queries; FAISS flat agrees on the ids; save/load round trip; NaN refusal.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include "search/ClosestPointIndex.hpp"
#include "search/KdTreeIndex.hpp"
#include "search/SearchError.hpp"
#include "support/SearchTestSupport.hpp"

namespace {

using namespace grainlab;
using search::KnnResult;
using Reference = std::vector<std::vector<std::pair<double, int64_t>>>;

/// Both the tree and the reference sum (q_j - x_j)^2 in double in dimension order from
/// the same float inputs, so distances must be identical after rounding to float, and
/// ties resolve to the lower id in both: the comparison is exact (no tolerance).
void expect_equal_to_reference(const KnnResult& r, const Reference& ref, int64_t k, const std::string& what) {
  ASSERT_EQ(r.k, k) << what;
  ASSERT_EQ(r.queries(), static_cast<int64_t>(ref.size())) << what;
  int64_t mismatches = 0;
  for (size_t q = 0; q < ref.size(); ++q)
    for (int64_t j = 0; j < k; ++j) {
      const bool filled = j < static_cast<int64_t>(ref[q].size());
      const int64_t id = filled ? ref[q][static_cast<size_t>(j)].second : -1;
      const float d = filled ? static_cast<float>(ref[q][static_cast<size_t>(j)].first)
                             : std::numeric_limits<float>::infinity();
      if (r.id(static_cast<int64_t>(q), j) != id || r.sq_distance(static_cast<int64_t>(q), j) != d) {
        if (++mismatches <= 5)
          ADD_FAILURE() << what << ": query " << q << " rank " << j << " got (" << r.id(q, j) << ", "
                        << r.sq_distance(q, j) << "), exact (" << id << ", " << d << ")";
      }
    }
  EXPECT_EQ(mismatches, 0) << what;
}

void expect_identical(const KnnResult& a, const KnnResult& b, const std::string& what) {
  EXPECT_EQ(a.ids, b.ids) << what;
  EXPECT_EQ(a.sq_distances, b.sq_distances) << what;
}

std::unique_ptr<search::ClosestPointIndex> built(const std::string& spec, const std::vector<float>& x,
                                                 int d) {
  auto index = search::make_index(spec, d);
  index->build(x.data(), static_cast<int64_t>(x.size()) / d);
  return index;
}

/// Elastic-like data: 3 strain parameters on a regular grid (many equal coordinates),
/// eps' = A e, sigma' = B e in 12 dimensions (intrinsic dimension 3), every 7th point
/// repeated (exact duplicate rows: ties that must go to the lower id).
std::vector<float> elastic_manifold(int grid, int d) {
  const double A[6][3] = {{1.3, 0.2, 0}, {0.2, 1.1, 0}, {0.4, 0.4, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0.8}};
  std::vector<float> x;
  int64_t count = 0;
  for (int a = 0; a < grid; ++a)
    for (int b = 0; b < grid; ++b)
      for (int c = 0; c < grid; ++c) {
        const double e[3] = {a / double(grid), b / double(grid), c / double(grid)};
        const int reps = (count++ % 7 == 0) ? 2 : 1;
        for (int r = 0; r < reps; ++r)
          for (int j = 0; j < d; ++j) {
            const double* row = A[j % 6];
            const double s = j < 6 ? 1.0 : 0.5;
            x.push_back(static_cast<float>(s * (row[0] * e[0] + row[1] * e[1] + row[2] * e[2])));
          }
      }
  return x;
}

TEST(SearchKdTree, random_data_equals_exact_scan_brute_force_and_flat) {
  const int d = 12;
  const auto data = search_test::random_points(20000, d, 71);
  const auto queries = search_test::random_points(200, d, 72);
  const auto tree = built("kdtree", data, d);
  EXPECT_TRUE(tree->is_exact());
  EXPECT_EQ(tree->name(), "kdtree:leaf=32");
  EXPECT_EQ(tree->size(), 20000);
  const auto brute = built("bruteforce", data, d);
  const auto flat = built("flat", data, d);
  for (const int64_t k : {int64_t(1), int64_t(5)}) {
    const KnnResult r = tree->query(queries.data(), 200, k);
    expect_equal_to_reference(r, search_test::naive_knn(data, queries, d, k), k, "kdtree vs scan");
    expect_identical(r, brute->query(queries.data(), 200, k), "kdtree vs bruteforce");
    expect_identical(r, tree->query_exact(queries.data(), 200, k), "query vs query_exact");
    // FAISS flat ranks by float |x|^2 + |y|^2 - 2 x.y: same ids (random data has no
    // near-ties at this size), distances within its float rounding (a few ulp of 2d).
    const KnnResult f = flat->query(queries.data(), 200, k);
    EXPECT_EQ(r.ids, f.ids);
    for (size_t i = 0; i < r.sq_distances.size(); ++i)
      EXPECT_NEAR(r.sq_distances[i], f.sq_distances[i], 1e-5);
  }
}

TEST(SearchKdTree, manifold_with_duplicates_and_grid_ties) {
  const int d = 12, grid = 14;
  const auto data = elastic_manifold(grid, d);
  // Queries: data points themselves (distance 0, duplicates tie), midpoints between grid
  // neighbours (equidistant pairs), and random points near and off the manifold.
  std::vector<float> queries;
  const int64_t n = static_cast<int64_t>(data.size()) / d;
  for (int64_t i = 0; i < 40; ++i)
    queries.insert(queries.end(), &data[(i * 97) % n * d], &data[(i * 97) % n * d + d]);
  for (int64_t i = 0; i < 40; ++i)
    for (int j = 0; j < d; ++j)
      queries.push_back(0.5f * (data[(i * 131) % n * d + j] + data[((i * 131) % n + 1) * d + j]));
  const auto noise = search_test::random_points(60, d, 73);
  for (int64_t i = 0; i < 60; ++i)
    for (int j = 0; j < d; ++j)
      queries.push_back(data[(i * 53) % n * d + j] + 0.05f * (noise[i * d + j] - 0.5f));
  const int64_t nq = static_cast<int64_t>(queries.size()) / d;
  for (const char* spec : {"kdtree", "kdtree:leaf=1", "kdtree:leaf=5"}) {
    const auto tree = built(spec, data, d);
    for (const int64_t k : {int64_t(1), int64_t(5)})
      expect_equal_to_reference(tree->query(queries.data(), nq, k),
                                search_test::naive_knn(data, queries, d, k), k,
                                std::string(spec) + " manifold");
  }
}

TEST(SearchKdTree, tiny_and_degenerate_data_sets) {
  const int d = 3;
  const auto queries = search_test::random_points(10, d, 74);
  for (const int64_t n : {int64_t(1), int64_t(5), int64_t(31), int64_t(33)}) {
    const auto data = search_test::random_points(n, d, 75);
    const auto tree = built("kdtree", data, d);
    expect_equal_to_reference(tree->query(queries.data(), 10, 8), search_test::naive_knn(data, queries, d, 8),
                              8, "n=" + std::to_string(n));
  }
  // All rows identical: one leaf whatever the leaf size; ranks by id.
  const std::vector<float> same(100 * d, 0.25f);
  const auto tree = built("kdtree:leaf=4", same, d);
  expect_equal_to_reference(tree->query(queries.data(), 10, 3), search_test::naive_knn(same, queries, d, 3),
                            3, "identical rows");
}

TEST(SearchKdTree, warm_queries_equal_cold_and_do_not_depend_on_threads) {
  const int d = 12;
  const auto data = search_test::random_points(20000, d, 76);
  auto queries = search_test::random_points(300, d, 77);
  const auto tree = built("kdtree:leaf=16", data, d);
  const KnnResult first = tree->query(queries.data(), 300, 1);
  // Move the queries a little (a fixed-point iteration) and warm-start from the old ids,
  // some of them replaced by arbitrary far ids and -1 (cold).
  const auto shift = search_test::random_points(300, d, 78);
  for (size_t i = 0; i < queries.size(); ++i) queries[i] += 0.05f * (shift[i] - 0.5f);
  std::vector<int64_t> previous = first.ids;
  for (size_t q = 0; q < previous.size(); q += 10) previous[q] = static_cast<int64_t>((q * 7919) % 20000);
  for (size_t q = 5; q < previous.size(); q += 10) previous[q] = -1;
  for (const int64_t k : {int64_t(1), int64_t(5)}) {
    search::WarmStats st;
    const KnnResult warm = tree->query_warm(queries.data(), 300, k, previous.data(), &st);
    const KnnResult cold = tree->query(queries.data(), 300, k);
    expect_identical(warm, cold, "warm vs cold k=" + std::to_string(k));
    EXPECT_EQ(st.queries, 300);
    EXPECT_EQ(st.warm_started, 270);
    EXPECT_GT(st.moved, 0);
    EXPECT_GT(st.distance_evaluations, 0);
  }
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const KnnResult one = tree->query(queries.data(), 300, 5);
  omp_set_num_threads(3);
  const auto rebuilt = built("kdtree:leaf=16", data, d);
  const KnnResult three = rebuilt->query(queries.data(), 300, 5);
  omp_set_num_threads(threads);
  expect_identical(one, three, "1 vs 3 threads (build and query)");
}

TEST(SearchKdTree, admissible_queries_equal_exact_restricted_scan) {
  const int d = 6;
  const auto data = search_test::random_points(6000, d, 79);
  const auto queries = search_test::random_points(100, d, 80);
  const auto tree = built("kdtree:leaf=8", data, d);
  // Dissipation-like monotone criterion, and a very selective one (forces the fallback).
  const search::AdmissibleFn monotone = [&](int64_t q, int64_t id) { return data[id * d] >= queries[q * d]; };
  const search::AdmissibleFn rare = [](int64_t, int64_t id) { return id % 997 == 3; };
  for (const auto& ok : {monotone, rare}) {
    search::RestrictedStats st;
    const KnnResult r = tree->query_admissible(queries.data(), 100, 3, ok, nullptr, &st);
    expect_equal_to_reference(r, search_test::naive_knn(data, queries, d, 3, ok), 3, "admissible");
    expect_identical(r, tree->query_admissible_exact(queries.data(), 100, 3, ok), "admissible vs _exact");
  }
  search::RestrictedStats st;
  tree->query_admissible(queries.data(), 100, 3, rare, nullptr, &st);
  EXPECT_GT(st.exact_fallback, 0);  // the tree scan with the predicate ran
}

TEST(SearchKdTree, save_load_round_trip_and_in_place_build) {
  const int d = 12;
  const auto data = search_test::random_points(5000, d, 81);
  const auto queries = search_test::random_points(100, d, 82);
  const auto tree = built("kdtree:leaf=12", data, d);
  const std::string path = testing::TempDir() + "kdtree-" + std::to_string(getpid()) + ".idx";
  tree->save(path, "test coordinates");
  search::SavedIndexInfo info;
  const auto loaded = search::load_index(path, d, &info);
  EXPECT_EQ(info.spec, "kdtree:leaf=12");
  EXPECT_EQ(loaded->name(), "kdtree:leaf=12");
  EXPECT_EQ(loaded->size(), 5000);
  expect_identical(loaded->query(queries.data(), 100, 4), tree->query(queries.data(), 100, 4), "loaded");
  std::vector<float> p(d), p2(d);
  tree->get_point(1234, p.data());
  loaded->get_point(1234, p2.data());
  EXPECT_EQ(p, std::vector<float>(&data[1234 * d], &data[1234 * d + d]));
  EXPECT_EQ(p2, p);
  // Truncated payload: refused naming the file.
  {
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(path + ".cut", std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  try {
    search::load_index(path + ".cut", d);
    ADD_FAILURE() << "truncated k-d tree file accepted";
  } catch (const search::SearchError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ".cut"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
  std::remove((path + ".cut").c_str());
  // Taking over the caller's array gives the same index as build().
  const auto adopted = search::build_kdtree_index(std::vector<float>(data), d, 12);
  expect_identical(adopted->query(queries.data(), 100, 4), tree->query(queries.data(), 100, 4), "in place");
}

TEST(SearchKdTree, refuses_non_finite_rows_and_bad_parameters) {
  const int d = 4;
  auto data = search_test::random_points(100, d, 83);
  data[17 * d + 2] = std::numeric_limits<float>::quiet_NaN();
  const auto expect_error = [](auto&& f, const std::string& part) {
    try {
      f();
      ADD_FAILURE() << "no SearchError; expected one mentioning '" << part << "'";
    } catch (const search::SearchError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_error([&] { built("kdtree", data, d); }, "data row 17 holds a non-finite value");
  expect_error([&] { search::build_kdtree_index(std::vector<float>(data), d); }, "data row 17");
  expect_error([] { search::make_index("kdtree:leaf=0", d); }, "leaf");
  expect_error([] { search::make_index("kdtree:depth=3", d); },
               "unknown parameter 'depth' for index 'kdtree'");
  data[17 * d + 2] = 0.5f;
  const auto tree = built("kdtree", data, d);
  std::vector<float> q(d, 0.5f);
  q[1] = std::numeric_limits<float>::infinity();
  expect_error([&] { tree->query(q.data(), 1, 1); }, "query row 0");
}

}  // namespace
