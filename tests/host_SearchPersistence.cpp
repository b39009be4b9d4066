/// \file host_SearchPersistence.cpp
/// \brief Saving and loading indices: identical answers after a round trip, the
///        grainlab header (schema version, provenance), clear refusals of wrong
///        dimensions, foreign, truncated or newer files, and failed writes as I/O errors
///        that leave the previous file.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "search/ClosestPointIndex.hpp"
#include "search/SearchError.hpp"
#include "support/SearchTestSupport.hpp"

namespace {

using namespace grainlab;

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "grainlab_search_" + name; }

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_all(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

template <class F>
void expect_error(F&& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no SearchError; expected one mentioning '" << part << "'";
  } catch (const search::SearchError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(SearchPersistence, every_kind_round_trips_with_identical_answers) {
  const int d = 5;
  const int64_t n = 3000, nq = 60;
  const auto data = search_test::random_points(n, d, 61);
  const auto queries = search_test::random_points(nq, d, 62);
  for (const char* spec :
       {"flat", "hnsw:M=12,efSearch=40", "hnsw:M=8,reorder=0", "ivf:nlist=30,nprobe=3", "bruteforce"}) {
    auto index = search::make_index(spec, d);
    index->build(data.data(), n);
    const std::string path = temp_path("roundtrip.idx");
    index->save(path, "mandel-6+6 C=1e8 Pa");
    EXPECT_FALSE(std::ifstream(path + ".tmp-" + std::to_string(::getpid())).good())
        << "temporary left behind";
    const auto info = search::read_index_info(path);
    EXPECT_EQ(info.schema_version, 1);
    EXPECT_EQ(info.spec, index->name());
    EXPECT_EQ(info.dims, d);
    EXPECT_EQ(info.size, n);
    EXPECT_EQ(info.metric, "L2");
    EXPECT_EQ(info.transform, "mandel-6+6 C=1e8 Pa");
    const auto loaded = search::load_index(path, d);
    EXPECT_EQ(loaded->name(), index->name()) << spec;
    EXPECT_EQ(loaded->size(), n);
    const auto a = index->query(queries.data(), nq, 4);
    const auto b = loaded->query(queries.data(), nq, 4);
    EXPECT_EQ(a.ids, b.ids) << spec;
    EXPECT_EQ(a.sq_distances, b.sq_distances) << spec;
    std::vector<int64_t> prev1(nq);
    for (int64_t q = 0; q < nq; ++q) prev1[q] = a.id(q);
    EXPECT_EQ(index->query_warm(queries.data(), nq, 2, prev1.data()).ids,
              loaded->query_warm(queries.data(), nq, 2, prev1.data()).ids)
        << spec;
    std::remove(path.c_str());
  }
}

TEST(SearchPersistence, refuses_wrong_dimension_foreign_truncated_and_newer_files) {
  const int d = 4;
  const auto data = search_test::random_points(500, d, 63);
  auto index = search::make_index("hnsw:M=8", d);
  index->build(data.data(), 500);
  const std::string path = temp_path("refuse.idx");
  index->save(path);
  expect_error([&] { search::load_index(path, 12); }, "index has 4 dimensions, expected 12");
  EXPECT_NO_THROW(search::load_index(path, 0));

  const std::string bytes = read_all(path);
  const std::string bad = temp_path("bad.idx");
  write_all(bad, "hello, not an index\n");
  expect_error([&] { search::load_index(bad, d); }, "not a grainlab search index");
  write_all(bad, bytes.substr(0, bytes.size() / 2));
  expect_error([&] { search::load_index(bad, d); }, bad);
  std::string newer = bytes;
  newer.replace(newer.find("schema_version=1"), 16, "schema_version=7");
  write_all(bad, newer);
  expect_error([&] { search::load_index(bad, d); },
               "schema version 7 is not supported (this build reads version 1)");
  std::string unknown = bytes;
  unknown.replace(unknown.find("spec=hnsw"), 9, "spec=xnsw");
  write_all(bad, unknown);
  expect_error([&] { search::load_index(bad, d); }, "unknown index kind 'xnsw'");
  expect_error([&] { search::load_index(temp_path("missing.idx"), d); }, "cannot open");
  expect_error([&] { index->save(path, "two\nlines"); }, "header values must be single lines");
  EXPECT_NO_THROW(search::load_index(path, d));  // a failed save leaves the old file intact
  std::remove(path.c_str());
  std::remove(bad.c_str());
}

TEST(SearchPersistence, failed_writes_are_io_errors_and_leave_the_previous_file) {
  // Issue #24: a failed write of an index file is a grainlab::IoError (exit code 4, as
  // for every other writer), never a SearchError (exit 1), and the file it would have
  // replaced stays byte-identical, with no temporary left behind.
  const int d = 6;
  const auto data = search_test::random_points(4000, d, 64);
  for (const char* spec : {"flat", "hnsw:M=8", "bruteforce", "kdtree"}) {
    SCOPED_TRACE(spec);
    auto index = search::make_index(spec, d);
    index->build(data.data(), 4000);
    auto small = search::make_index(spec, d);
    small->build(data.data(), 10);
    const std::string path = temp_path(std::string("fail_") + spec + ".idx");
    small->save(path);
    const std::string before = read_all(path);
    auto expect_io_error = [&](const std::function<void()>& f, const std::string& part) {
      try {
        f();
        ADD_FAILURE() << "no IoError; expected one mentioning '" << part << "'";
      } catch (const search::SearchError& e) {
        ADD_FAILURE() << "a SearchError (exit 1), expected an IoError: " << e.what();
      } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
      }
    };
    // A file size limit below the index (SIGXFSZ ignored: write() returns EFBIG, as on a
    // full disk), restored afterwards.
    struct rlimit old_limit {};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
    struct rlimit limit = old_limit;
    limit.rlim_cur = 16384;
    void (*old_handler)(int) = std::signal(SIGXFSZ, SIG_IGN);
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
    expect_io_error([&] { index->save(path); }, "search index file '" + path + "'");
    ::setrlimit(RLIMIT_FSIZE, &old_limit);
    std::signal(SIGXFSZ, old_handler);
    EXPECT_EQ(read_all(path), before) << "the previous file changed";
    EXPECT_EQ(search::load_index(path, d)->size(), 10);
    // A folder that does not exist: the temporary cannot be created.
    expect_io_error([&] { index->save(temp_path("no-such-folder/x.idx")); }, "cannot create temporary");
    std::remove(path.c_str());
  }
  // No temporary is left behind.
  for (const auto& e : std::filesystem::directory_iterator(::testing::TempDir()))
    EXPECT_EQ(e.path().filename().string().find(".idx.tmp-"), std::string::npos) << e.path();
}

}  // namespace
