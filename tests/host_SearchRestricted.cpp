/// \file host_SearchRestricted.cpp
/// \brief k nearest among admissible points (the energy-based history's restricted
///        search): every kind returns only admissible points, exact kinds return the
///        exact restricted answer, and the widening / exact fallback paths are taken.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "search/ClosestPointIndex.hpp"
#include "search/SearchError.hpp"
#include "support/SearchTestSupport.hpp"

namespace {

using namespace grainlab;

constexpr int kDims = 6;
constexpr int64_t kPoints = 4000;
constexpr int64_t kQueries = 120;
constexpr int64_t kK = 3;

struct Fixture {
  std::vector<float> data = search_test::random_points(kPoints, kDims, 21);
  std::vector<float> queries = search_test::random_points(kQueries, kDims, 22);
};

/// Dissipation-like criterion: a data point is admissible for a material point when
/// its "internal variable" (coordinate 0) has not decreased below the query's.
search::AdmissibleFn monotone(const Fixture& f) {
  return [&f](int64_t q, int64_t id) { return f.data[id * kDims] >= f.queries[q * kDims]; };
}

/// Compares with the exact restricted answer; ties within FAISS' float rounding of
/// |x|^2 + |y|^2 - 2 x.y (a few ulp of 2d = 12 for unit-cube points: 1e-5) count as equal.
void expect_exact(const search::KnnResult& r, const Fixture& f, const search::AdmissibleFn& ok,
                  const char* what) {
  const auto ref = search_test::naive_knn(f.data, f.queries, kDims, kK, ok);
  for (int64_t q = 0; q < kQueries; ++q)
    for (int64_t j = 0; j < kK; ++j) {
      if (j >= static_cast<int64_t>(ref[q].size())) {
        EXPECT_EQ(r.id(q, j), -1) << what << " query " << q;
        continue;
      }
      const double rd = ref[q][j].first;
      EXPECT_TRUE(r.id(q, j) == ref[q][j].second || std::fabs(r.sq_distance(q, j) - rd) <= 1e-5)
          << what << " query " << q << " rank " << j << ": got " << r.id(q, j) << ", exact "
          << ref[q][j].second;
    }
}

void expect_admissible(const search::KnnResult& r, const search::AdmissibleFn& ok, const char* what) {
  for (int64_t q = 0; q < r.queries(); ++q)
    for (int64_t j = 0; j < r.k; ++j)
      if (r.id(q, j) >= 0) {
        EXPECT_TRUE(ok(q, r.id(q, j))) << what << " query " << q << " id " << r.id(q, j);
      }
}

TEST(SearchRestricted, exact_kinds_give_the_exact_restricted_answer) {
  const Fixture f;
  const auto ok = monotone(f);
  for (const char* spec : {"flat", "bruteforce", "ivf:nlist=16,nprobe=16"}) {
    auto index = search::make_index(spec, kDims);
    index->build(f.data.data(), kPoints);
    search::RestrictedStats st;
    const auto r = index->query_admissible(f.queries.data(), kQueries, kK, ok, nullptr, &st);
    expect_admissible(r, ok, spec);
    expect_exact(r, f, ok, spec);
    EXPECT_EQ(st.first_pass + st.widened + st.exact_fallback, kQueries) << spec;
    EXPECT_EQ(st.widened, 0) << spec;  // exact kinds go straight to the exact fallback
  }
}

TEST(SearchRestricted, hnsw_results_are_admissible_and_the_exact_variant_is_exact) {
  const Fixture f;
  auto index = search::make_index("hnsw:M=16,efSearch=64", kDims);
  index->build(f.data.data(), kPoints);
  const auto ok = monotone(f);
  search::RestrictedStats st;
  const auto r = index->query_admissible(f.queries.data(), kQueries, kK, ok, nullptr, &st);
  expect_admissible(r, ok, "hnsw");
  // Queries with a large coordinate 0 admit few points and need the widened lists.
  EXPECT_GT(st.first_pass, 0);
  EXPECT_GT(st.widened + st.exact_fallback, 0);
  int64_t exact_nearest = 0;
  const auto ref = search_test::naive_knn(f.data, f.queries, kDims, 1, ok);
  for (int64_t q = 0; q < kQueries; ++q) exact_nearest += r.id(q) == ref[q][0].second ? 1 : 0;
  // HNSW candidates at efSearch=64 in 6-d miss the nearest admissible point rarely.
  EXPECT_GE(exact_nearest, kQueries * 95 / 100);

  // Admitting 1 point in 500 (8 of 4000): the first lists cannot hold 3, most rows
  // need the exact scan; the few completed from widened approximate lists (k-th
  // admissible point in the first half of a 1024-list) may miss one.
  const search::AdmissibleFn rare = [](int64_t, int64_t id) { return id % 500 == 7; };
  const auto rr = index->query_admissible(f.queries.data(), kQueries, kK, rare, nullptr, &st);
  EXPECT_GT(st.exact_fallback, kQueries / 2);
  expect_admissible(rr, rare, "hnsw rare");
  const auto rref = search_test::naive_knn(f.data, f.queries, kDims, kK, rare);
  int64_t rows_exact = 0;
  for (int64_t q = 0; q < kQueries; ++q) {
    bool all = true;
    for (int64_t j = 0; j < kK; ++j) all = all && rr.id(q, j) == rref[q][j].second;
    rows_exact += all ? 1 : 0;
  }
  EXPECT_GE(rows_exact, kQueries * 95 / 100);
  // The exact variant is exact for every row, whatever the index kind.
  const auto re = index->query_admissible_exact(f.queries.data(), kQueries, kK, rare, &st);
  expect_exact(re, f, rare, "hnsw rare exact");
  EXPECT_EQ(st.widened, 0);
  const auto me = index->query_admissible_exact(f.queries.data(), kQueries, kK, ok, &st);
  expect_exact(me, f, ok, "hnsw monotone exact");
}

TEST(SearchRestricted, no_admissible_point_gives_padding_and_counts_incomplete) {
  const Fixture f;
  const search::AdmissibleFn none = [](int64_t, int64_t) { return false; };
  const search::AdmissibleFn two = [](int64_t, int64_t id) { return id == 5 || id == 9; };
  for (const char* spec : {"flat", "hnsw:M=8", "ivf:nlist=8,nprobe=2", "bruteforce"}) {
    auto index = search::make_index(spec, kDims);
    index->build(f.data.data(), kPoints);
    search::RestrictedStats st;
    const auto r = index->query_admissible(f.queries.data(), 10, kK, none, nullptr, &st);
    for (const int64_t id : r.ids) EXPECT_EQ(id, -1) << spec;
    EXPECT_EQ(st.incomplete, 10) << spec;
    // Only two admissible points: both found (in distance order), third slot empty.
    const auto r2 = index->query_admissible(f.queries.data(), 10, kK, two, nullptr, &st);
    for (int64_t q = 0; q < 10; ++q) {
      EXPECT_TRUE((r2.id(q, 0) == 5 && r2.id(q, 1) == 9) || (r2.id(q, 0) == 9 && r2.id(q, 1) == 5)) << spec;
      EXPECT_LE(r2.sq_distance(q, 0), r2.sq_distance(q, 1));
      EXPECT_EQ(r2.id(q, 2), -1) << spec;
    }
    EXPECT_EQ(st.incomplete, 10) << spec;
  }
}

TEST(SearchRestricted, warm_started_candidates_and_previous_validation) {
  const Fixture f;
  auto index = search::make_index("hnsw:M=16,efSearch=64", kDims);
  index->build(f.data.data(), kPoints);
  const auto ok = monotone(f);
  const auto cold = index->query(f.queries.data(), kQueries, 1);
  const auto r = index->query_admissible(f.queries.data(), kQueries, kK, ok, cold.ids.data());
  expect_admissible(r, ok, "hnsw warm");
  std::vector<int64_t> bad(kQueries, 0);
  bad[7] = kPoints;
  EXPECT_THROW(index->query_admissible(f.queries.data(), kQueries, kK, ok, bad.data()), search::SearchError);
}

}  // namespace
