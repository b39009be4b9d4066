/// \file ClosestPointIndex.hpp
/// \brief Interface of a nearest-neighbour index over material data points
///        (row-major float32 coordinates, plain Euclidean distance): batched k-nearest
///        queries, warm-started queries, queries restricted to an admissible subset,
///        and save/load.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace grainlab {
namespace search {

/// \brief Result of a batched k-nearest query: nq*k ids and squared distances,
///        row per query, nearest first (ties by lower id where the index is exact);
///        id -1 and distance +infinity where fewer than k (admissible) points exist.
struct KnnResult {
  int64_t k = 0;
  std::vector<int64_t> ids;
  std::vector<float> sq_distances;

  /// \brief Number of query rows.
  int64_t queries() const { return k > 0 ? static_cast<int64_t>(ids.size()) / k : 0; }
  /// \brief j-th nearest id of query q.
  int64_t id(int64_t q, int64_t j = 0) const { return ids[static_cast<size_t>(q * k + j)]; }
  /// \brief Squared distance of the j-th nearest point of query q.
  float sq_distance(int64_t q, int64_t j = 0) const { return sq_distances[static_cast<size_t>(q * k + j)]; }
};

/// \brief Counters of a warm-started query (summed over the batch).
struct WarmStats {
  int64_t queries = 0;               ///< queries in the batch
  int64_t warm_started = 0;          ///< queries that had a previous id (>= 0) to start from
  int64_t moved = 0;                 ///< warm-started queries whose nearest id differs from the previous id
  int64_t hops = 0;                  ///< graph nodes expanded by the local searches
  int64_t distance_evaluations = 0;  ///< distances computed by the local searches
};

/// \brief Counters of a restricted (admissible-subset) query.
struct RestrictedStats {
  int64_t queries = 0;         ///< queries in the batch
  int64_t first_pass = 0;      ///< completed from the first candidate list
  int64_t widened = 0;         ///< completed after widening the candidate list
  int64_t exact_fallback = 0;  ///< completed by the exact fallback (full scan or exact widening)
  int64_t incomplete = 0;      ///< fewer than k admissible points exist in the whole data set
};

/// \brief Per-query admissibility: admissible(query_row, data_id) tells whether data
///        point data_id may be assigned to query query_row. It is called concurrently
///        from several threads and must be thread-safe and free of side effects.
using AdmissibleFn = std::function<bool(int64_t query, int64_t point)>;

/// \brief Header of a saved index file (read back by read_index_info / load_index).
struct SavedIndexInfo {
  int schema_version = 0;  ///< file schema version
  std::string spec;        ///< canonical spec of the saved index (make_index argument)
  int dims = 0;            ///< point dimension
  int64_t size = 0;        ///< number of indexed points
  std::string metric;      ///< distance in the stored coordinates ("L2": squared Euclidean)
  std::string transform;   ///< provenance of the coordinates (metric transform), caller-defined
};

/// \brief A closest-point index. Data are in the transformed coordinates in which
///        the data-driven distance is Euclidean (see ddsolver's metric transform).
///        Query methods are const and may be called from one thread at a time per
///        index (they parallelize internally with OpenMP); results are deterministic
///        for a given built index.
class ClosestPointIndex {
 public:
  virtual ~ClosestPointIndex() = default;
  /// \brief Canonical spec with all parameters, e.g. "hnsw:M=32,efConstruction=40,...";
  ///        make_index(name(), dims()) creates an index of the same configuration.
  virtual std::string name() const = 0;
  /// \brief Dimension of the points.
  virtual int dims() const = 0;
  /// \brief Number of indexed points.
  virtual int64_t size() const = 0;
  /// \brief Whether query() returns the exact k nearest (flat, brute force, IVF with nprobe >= nlist).
  virtual bool is_exact() const = 0;

  /// \brief Index n points (row-major n x dims()); replaces any previous content.
  ///        Throws SearchError naming the first row holding a NaN or infinity.
  void build(const float* points, int64_t n);

  /// \brief k nearest neighbours of nq queries (row-major nq x dims()) with the index's
  ///        own accuracy (approximate for HNSW and IVF).
  KnnResult query(const float* queries, int64_t nq, int64_t k) const;

  /// \brief Exact k nearest neighbours over the same data (exhaustive), the reference
  ///        against which approximate results are validated.
  KnnResult query_exact(const float* queries, int64_t nq, int64_t k) const;

  /// \brief k nearest neighbours, starting each query's search at previous[q], the id
  ///        assigned to that query in the previous fixed-point iteration (-1: none,
  ///        search cold). Indices without a warm-start path answer as query().
  KnnResult query_warm(const float* queries, int64_t nq, int64_t k, const int64_t* previous,
                       WarmStats* stats = nullptr) const;

  /// \brief k nearest neighbours among the points with admissible(q, id) true.
  ///        Candidates first (warm-started from previous when given), then widened
  ///        candidate lists, then an exact fallback for queries that still lack k
  ///        admissible points, so the answer is exact whenever the index is exact, and
  ///        every returned point is admissible in any case. Approximate candidate lists
  ///        are trusted only when the k admissible points lie in their first half.
  KnnResult query_admissible(const float* queries, int64_t nq, int64_t k, const AdmissibleFn& admissible,
                             const int64_t* previous = nullptr, RestrictedStats* stats = nullptr) const;

  /// \brief Exact k nearest admissible neighbours whatever the index kind (exact
  ///        candidate lists, then the exact fallback).
  KnnResult query_admissible_exact(const float* queries, int64_t nq, int64_t k,
                                   const AdmissibleFn& admissible, RestrictedStats* stats = nullptr) const;

  /// \brief Copy the coordinates of data point `id` (dims() floats) to `out`.
  void get_point(int64_t id, float* out) const;

  /// \brief Save to `path` (written to a temporary next to it, then renamed). `transform`
  ///        is a one-line description of the coordinate transform, stored as provenance.
  void save(const std::string& path, const std::string& transform = "") const;

 protected:
  /// \brief Build from validated points.
  virtual void do_build(const float* points, int64_t n) = 0;
  /// \brief Approximate (or exact) search; ids -1 where nothing was found.
  virtual void do_query(const float* queries, int64_t nq, int64_t k, int64_t* ids, float* sqd) const = 0;
  /// \brief Exact search.
  virtual void do_query_exact(const float* queries, int64_t nq, int64_t k, int64_t* ids,
                              float* sqd) const = 0;
  /// \brief Warm-started search; previous ids validated (in range or -1). Default: do_query.
  virtual void do_query_warm(const float* queries, int64_t nq, int64_t k, const int64_t* previous,
                             int64_t* ids, float* sqd, WarmStats& stats) const;
  /// \brief Exact restricted search of one query (k nearest admissible points, written
  ///        to ids/sqd, rest -1/+inf); returns the number found. Default: exact
  ///        candidate lists widened x4 up to size().
  virtual int64_t do_scan_admissible(const float* query, int64_t query_row, int64_t k,
                                     const AdmissibleFn& admissible, int64_t* ids, float* sqd) const;
  /// \brief Coordinates of a valid id.
  virtual void do_get_point(int64_t id, float* out) const = 0;
  /// \brief Write the index content after the grainlab header.
  virtual void write_payload(std::FILE* file, const std::string& path) const = 0;
  /// \brief Read the content written by write_payload; `info` is the already-read header.
  virtual void read_payload(std::FILE* file, const std::string& path, const SavedIndexInfo& info) = 0;

  /// \brief The restricted search behind query_admissible(_exact).
  KnnResult restricted_search(const float* queries, int64_t nq, int64_t k, const AdmissibleFn& admissible,
                              const int64_t* previous, RestrictedStats* stats, bool exact_candidates) const;

  friend std::unique_ptr<ClosestPointIndex> load_index(const std::string& path, int expected_dims,
                                                       SavedIndexInfo* info);
};

/// \brief Create an index by spec: "flat" (exact, FAISS IndexFlatL2),
///        "hnsw[:M=32,efConstruction=40,efSearch=64,efWarm=16,reorder=1]" (FAISS
///        IndexHNSWFlat, warm start by a level-0 graph search from the previous id),
///        "ivf[:nlist=0,nprobe=16]" (FAISS IndexIVFFlat, nlist=0: 4 sqrt(n) at build),
///        "bruteforce" (Kokkos, default execution space; exact reference),
///        "kdtree[:leaf=32]" (exact k-d tree with per-node bounding boxes; warm start
///        bounds the search by the previous id's distance).
///        Throws SearchError naming an unknown kind or parameter.
std::unique_ptr<ClosestPointIndex> make_index(const std::string& spec, int dims);

/// \brief make_index(spec, dims) built over `points` (row-major n x dims floats), which it
///        consumes: the k-d tree adopts and permutes the vector in place (no second copy,
///        build_kdtree_index), the other kinds copy it in build() and the vector is freed
///        on return. For data sets of 10^8 points, where two copies would not fit.
std::unique_ptr<ClosestPointIndex> build_index(const std::string& spec, int dims,
                                               std::vector<float>&& points);

/// \brief Read only the header of a saved index file.
SavedIndexInfo read_index_info(const std::string& path);

/// \brief Load an index saved by ClosestPointIndex::save. Throws SearchError when the
///        file is not an index, has an unknown schema version, or its dimension differs
///        from expected_dims (pass 0 to accept any). Fills *info when given.
std::unique_ptr<ClosestPointIndex> load_index(const std::string& path, int expected_dims,
                                              SavedIndexInfo* info = nullptr);

}  // namespace search
}  // namespace grainlab
