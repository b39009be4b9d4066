/// \file host_SearchIndex.cpp
/// \brief Index specs, errors, and the k-nearest answers of the FAISS indices (flat,
///        HNSW, IVF) against an independent double-precision scan.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "search/ClosestPointIndex.hpp"
#include "search/IndexSpec.hpp"
#include "search/LocalityOrder.hpp"
#include "search/SearchError.hpp"
#include "support/SearchTestSupport.hpp"

namespace {

using namespace grainlab;
using search::SearchError;

/// Expects `f` to throw SearchError whose message contains `part`.
template <class F>
void expect_error(F&& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no SearchError; expected one mentioning '" << part << "'";
  } catch (const SearchError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

/// Float rounding of FAISS' squared distances, computed as |x|^2 + |y|^2 - 2 x.y in
/// float: a few ulp of |x|^2 + |y|^2 <= 2d for points in the unit cube, below 1e-5.
constexpr double kFaissDistanceTolerance = 1e-5;

/// Fraction of queries whose nearest id is the exact one, or at the exact distance
/// within FAISS' float rounding (an exact tie).
double recall_at_1(const search::KnnResult& r,
                   const std::vector<std::vector<std::pair<double, int64_t>>>& ref) {
  int64_t ok = 0;
  for (size_t q = 0; q < ref.size(); ++q)
    ok += (r.id(q) == ref[q][0].second ||
           std::fabs(r.sq_distance(q) - ref[q][0].first) <= kFaissDistanceTolerance)
              ? 1
              : 0;
  return double(ok) / double(ref.size());
}

TEST(SearchSpec, parses_kind_and_parameters) {
  const auto s = search::IndexSpec::parse("hnsw:M=16, efSearch=32");
  EXPECT_EQ(s.kind, "hnsw");
  ASSERT_EQ(s.params.size(), 2u);
  EXPECT_EQ(s.get_int("M", 0, 1, 100), 16);
  EXPECT_EQ(s.get_int("efSearch", 0, 1, 100), 32);
  EXPECT_EQ(s.get_int("efWarm", 7, 1, 100), 7);
  EXPECT_EQ(search::IndexSpec::parse("flat").params.size(), 0u);
}

TEST(SearchSpec, errors_name_the_kind_or_parameter) {
  expect_error([] { search::make_index("annoy", 3); },
               "unknown index kind 'annoy' (known: flat, hnsw, ivf, bruteforce, kdtree)");
  expect_error([] { search::make_index("hnsw:ef=3", 3); },
               "unknown parameter 'ef' for index 'hnsw' (known: M, efConstruction");
  expect_error([] { search::make_index("flat:nprobe=3", 3); },
               "unknown parameter 'nprobe' for index 'flat' (known: none)");
  expect_error([] { search::make_index("ivf:nprobe=abc", 3); },
               "parameter 'nprobe' must be an integer, got 'abc'");
  expect_error([] { search::make_index("hnsw:M=1", 3); }, "parameter 'M' = 1 is out of range [2, 512]");
  expect_error([] { search::make_index("hnsw:M=8,M=9", 3); }, "parameter 'M' given twice");
  expect_error([] { search::make_index("hnsw:M", 3); }, "parameter 'M' is not of the form key=value");
  expect_error([] { search::make_index("flat", 0); }, "dimension must be positive");
}

TEST(SearchSpec, names_are_canonical_and_round_trip) {
  for (const char* spec : {"flat", "hnsw:M=8,efSearch=20", "ivf:nlist=10,nprobe=2", "bruteforce"}) {
    const auto a = search::make_index(spec, 4);
    const auto b = search::make_index(a->name(), 4);
    EXPECT_EQ(a->name(), b->name()) << spec;
  }
  EXPECT_EQ(search::make_index("hnsw:M=8", 4)->name(),
            "hnsw:M=8,efConstruction=40,efSearch=64,efWarm=16,reorder=1");
}

TEST(SearchIndex, non_finite_data_and_queries_are_refused_naming_the_row) {
  auto data = search_test::random_points(10, 3, 5);
  data[3 * 3 + 1] = std::numeric_limits<float>::quiet_NaN();
  auto index = search::make_index("flat", 3);
  expect_error([&] { index->build(data.data(), 10); },
               "data row 3 holds a non-finite value (nan in column 1)");
  data[3 * 3 + 1] = 0.5f;
  index->build(data.data(), 10);
  std::vector<float> q = {0.1f, std::numeric_limits<float>::infinity(), 0.2f};
  expect_error([&] { index->query(q.data(), 1, 1); }, "query row 0 holds a non-finite value");
  expect_error([&] { index->query(data.data(), 1, 0); }, "k must be at least 1");
  expect_error([&] { index->build(data.data(), 0); }, "build needs at least one data point");
}

TEST(SearchIndex, flat_is_exact_and_pads_beyond_n) {
  const int d = 6;
  const auto data = search_test::random_points(2000, d, 7);
  const auto queries = search_test::random_points(100, d, 8);
  auto index = search::make_index("flat", d);
  index->build(data.data(), 2000);
  const auto r = index->query(queries.data(), 100, 5);
  const auto ref = search_test::naive_knn(data, queries, d, 5);
  for (int64_t q = 0; q < 100; ++q)
    for (int j = 0; j < 5; ++j)
      EXPECT_NEAR(r.sq_distance(q, j), ref[q][j].first, kFaissDistanceTolerance) << q << "," << j;
  EXPECT_EQ(recall_at_1(r, ref), 1.0);
  float p[d];
  index->get_point(17, p);
  for (int j = 0; j < d; ++j) EXPECT_EQ(p[j], data[17 * d + j]);

  auto small = search::make_index("flat", d);
  small->build(data.data(), 3);
  const auto s = small->query(queries.data(), 2, 5);
  EXPECT_EQ(s.id(0, 3), -1);
  EXPECT_TRUE(std::isinf(s.sq_distance(0, 4)));
}

TEST(SearchIndex, hnsw_recall_and_exact_query) {
  const int d = 12;
  const auto data = search_test::random_points(5000, d, 9);
  const auto queries = search_test::random_points(300, d, 10);
  auto index = search::make_index("hnsw:M=16,efConstruction=40,efSearch=64", d);
  index->build(data.data(), 5000);
  EXPECT_FALSE(index->is_exact());
  EXPECT_EQ(index->size(), 5000);
  const auto ref = search_test::naive_knn(data, queries, d, 1);
  // FAISS HNSW (M=16, efSearch=64) on 5000 uniform 12-d points finds the nearest for
  // about 99.5% of queries; 0.97 leaves room for the thread-dependent graph build.
  EXPECT_GE(recall_at_1(index->query(queries.data(), 300, 1), ref), 0.97);
  EXPECT_EQ(recall_at_1(index->query_exact(queries.data(), 300, 1), ref), 1.0);
  // Ids are the caller's row numbers although the points are stored reordered.
  float p[d];
  index->get_point(1234, p);
  for (int j = 0; j < d; ++j) EXPECT_EQ(p[j], data[1234 * d + j]);
  const auto self = index->query(data.data() + 1234 * d, 1, 1);
  EXPECT_EQ(self.id(0), 1234);
  EXPECT_EQ(self.sq_distance(0), 0.0f);
}

TEST(SearchIndex, ivf_probing_every_cell_is_exact) {
  const int d = 8;
  const auto data = search_test::random_points(3000, d, 11);
  const auto queries = search_test::random_points(200, d, 12);
  const auto ref = search_test::naive_knn(data, queries, d, 3);
  auto all = search::make_index("ivf:nlist=20,nprobe=20", d);
  all->build(data.data(), 3000);
  EXPECT_TRUE(all->is_exact());
  EXPECT_EQ(recall_at_1(all->query(queries.data(), 200, 3), ref), 1.0);
  auto some = search::make_index("ivf:nlist=20,nprobe=4", d);
  some->build(data.data(), 3000);
  EXPECT_FALSE(some->is_exact());
  // 4 of 20 cells in 8-d: most nearest neighbours share or border the query's cell.
  EXPECT_GE(recall_at_1(some->query(queries.data(), 200, 3), ref), 0.8);
  EXPECT_EQ(recall_at_1(some->query_exact(queries.data(), 200, 3), ref), 1.0);
  float p[d];
  some->get_point(2999, p);
  for (int j = 0; j < d; ++j) EXPECT_EQ(p[j], data[2999 * d + j]);
  auto auto_nlist = search::make_index("ivf", d);
  auto_nlist->build(data.data(), 3000);
  EXPECT_EQ(auto_nlist->name(), "ivf:nlist=219,nprobe=16");  // 4 sqrt(3000) = 219.1
  expect_error([&] { search::make_index("ivf:nlist=50", d)->build(data.data(), 10); },
               "nlist = 50 cells need at least as many data points, got 10");
}

TEST(SearchIndex, locality_order_is_a_deterministic_local_permutation) {
  const int d = 12;
  const int64_t n = 20000;
  const auto x = search_test::random_points(n, d, 13);
  const auto p = search::locality_order(x.data(), n, d);
  std::vector<char> seen(n, 0);
  for (const int64_t i : p) {
    ASSERT_TRUE(i >= 0 && i < n);
    EXPECT_FALSE(seen[i]);
    seen[i] = 1;
  }
  EXPECT_EQ(search::locality_order(x.data(), n, d), p);
  // Consecutive rows of the order lie in the same k-d leaf (32 rows) most of the time:
  // their mean distance is well below that of random pairs (about 1.41 here).
  double consecutive = 0.0, random_pairs = 0.0;
  for (int64_t i = 0; i + 1 < n; ++i) {
    consecutive += std::sqrt(search_test::sq_dist(&x[p[i] * d], &x[p[i + 1] * d], d));
    random_pairs += std::sqrt(search_test::sq_dist(&x[i * d], &x[(i + 1) * d], d));
  }
  EXPECT_LT(consecutive, 0.75 * random_pairs);
}

TEST(SearchIndex, query_on_empty_index_returns_padding) {
  auto index = search::make_index("hnsw", 3);
  const float q[3] = {0, 0, 0};
  const auto r = index->query(q, 1, 2);
  EXPECT_EQ(r.id(0, 0), -1);
  EXPECT_EQ(r.id(0, 1), -1);
}

}  // namespace
