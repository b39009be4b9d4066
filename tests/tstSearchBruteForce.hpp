/// \file tstSearchBruteForce.hpp
/// \brief The Kokkos brute-force k-nearest kernel, the exact reference of the search
///        module, against an independent double-precision scan, on every backend.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

#include "search/BruteForceIndex.hpp"
#include "search/BruteForceKnn.hpp"
#include "support/SearchTestSupport.hpp"

namespace {

using namespace grainlab;
using Knn = search::BruteForceKnn<TEST_EXECSPACE, TEST_MEMSPACE>;

/// Runs the kernel on host rows and returns (ids, squared distances) on the host.
void run_knn(const std::vector<float>& data, const std::vector<float>& queries, int d, int k,
             std::vector<int64_t>& ids, std::vector<float>& sqd) {
  const int64_t n = static_cast<int64_t>(data.size()) / d;
  const int64_t nq = static_cast<int64_t>(queries.size()) / d;
  Knn::points_type points("points", n, d), q("queries", nq, d);
  auto hp = Kokkos::create_mirror_view(points);
  auto hq = Kokkos::create_mirror_view(q);
  for (int64_t i = 0; i < n * d; ++i) hp.data()[i] = data[i];
  for (int64_t i = 0; i < nq * d; ++i) hq.data()[i] = queries[i];
  Kokkos::deep_copy(points, hp);
  Kokkos::deep_copy(q, hq);
  Knn::ids_type did("ids", nq, k);
  Knn::dist_type dd("sqd", nq, k);
  Knn(points).query(q, k, did, dd);
  auto hid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), did);
  auto hd = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), dd);
  ids.assign(hid.data(), hid.data() + nq * k);
  sqd.assign(hd.data(), hd.data() + nq * k);
}

TEST(TEST_CATEGORY, search_bruteforce_matches_double_scan) {
  const int d = 5, k = 7;
  const auto data = search_test::random_points(600, d, 1);
  const auto queries = search_test::random_points(40, d, 2);
  std::vector<int64_t> ids;
  std::vector<float> sqd;
  run_knn(data, queries, d, k, ids, sqd);
  const auto ref = search_test::naive_knn(data, queries, d, k);
  for (size_t q = 0; q < ref.size(); ++q)
    for (int j = 0; j < k; ++j) {
      // Both accumulate in double over the same float inputs in the same order: the
      // ids agree exactly and the float distance is the rounded double one.
      EXPECT_EQ(ids[q * k + j], ref[q][j].second) << "query " << q << " rank " << j;
      EXPECT_FLOAT_EQ(sqd[q * k + j], static_cast<float>(ref[q][j].first)) << "query " << q << " rank " << j;
    }
}

TEST(TEST_CATEGORY, search_bruteforce_breaks_ties_by_lower_index_and_pads) {
  // Points 0..3 coincide, point 4 is farther: ties come in index order; k > n pads with -1.
  const int d = 2, k = 7;
  const std::vector<float> data = {1, 1, 1, 1, 1, 1, 1, 1, 3, 3};
  const std::vector<float> queries = {0, 0};
  std::vector<int64_t> ids;
  std::vector<float> sqd;
  run_knn(data, queries, d, k, ids, sqd);
  const std::vector<int64_t> expect = {0, 1, 2, 3, 4, -1, -1};
  EXPECT_EQ(ids, expect);
  EXPECT_FLOAT_EQ(sqd[0], 2.0f);
  EXPECT_FLOAT_EQ(sqd[4], 18.0f);
}

TEST(TEST_CATEGORY, search_bruteforce_index_interface_restricted_and_saved) {
  const int d = 4, k = 3;
  const auto data = search_test::random_points(300, d, 3);
  const auto queries = search_test::random_points(25, d, 4);
  search::BruteForceIndex<TEST_EXECSPACE> index(d);
  index.build(data.data(), 300);
  EXPECT_TRUE(index.is_exact());
  const auto r = index.query(queries.data(), 25, k);
  const auto ref = search_test::naive_knn(data, queries, d, k);
  for (int64_t q = 0; q < 25; ++q)
    for (int j = 0; j < k; ++j) EXPECT_EQ(r.id(q, j), ref[q][j].second);

  // Admissible: data ids congruent to the query row modulo 7 (about 43 of 300 points).
  auto ok = [](int64_t q, int64_t id) { return id % 7 == q % 7; };
  search::RestrictedStats st;
  const auto rr = index.query_admissible(queries.data(), 25, k, ok, nullptr, &st);
  const auto rref = search_test::naive_knn(data, queries, d, k, ok);
  for (int64_t q = 0; q < 25; ++q)
    for (int j = 0; j < k; ++j) EXPECT_EQ(rr.id(q, j), rref[q][j].second) << "query " << q;
  EXPECT_EQ(st.queries, 25);
  EXPECT_EQ(st.first_pass + st.widened + st.exact_fallback, 25);

  const std::string path = ::testing::TempDir() + "grainlab_bruteforce_" + TEST_EXECSPACE::name() + ".idx";
  index.save(path, "test transform");
  search::SavedIndexInfo info;
  const auto loaded = search::load_index(path, d, &info);
  EXPECT_EQ(info.spec, "bruteforce");
  EXPECT_EQ(info.transform, "test transform");
  const auto lr = loaded->query(queries.data(), 25, k);
  EXPECT_EQ(lr.ids, r.ids);
  std::remove(path.c_str());
}

}  // namespace
