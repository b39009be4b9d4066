/// \file FaissHnswIndex.cpp
/// \brief Approximate search through FAISS' IndexHNSWFlat, with points stored in a
///        locality order and a warm start that walks the base layer from the previous
///        assignment.
#include <faiss/IndexFlat.h>
#include <faiss/IndexHNSW.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "search/FaissIo.hpp"
#include "search/GraphWalk.hpp"
#include "search/HostScan.hpp"
#include "search/IndexFile.hpp"
#include "search/IndexKinds.hpp"
#include "search/LocalityOrder.hpp"

namespace grainlab {
namespace search {
namespace {

struct HnswParams {
  int M = 32;
  int ef_construction = 40;
  int ef_search = 64;
  int ef_warm = 16;
  bool reorder = true;
};

/// Rows added to FAISS per call when building from the reordered copy.
constexpr int64_t kAddChunk = int64_t(1) << 20;

class FaissHnswIndex final : public ClosestPointIndex {
 public:
  FaissHnswIndex(int d, const HnswParams& p) : dims_(d), p_(p) { reset_index(); }

  std::string name() const override {
    return detail::concat("hnsw:M=", p_.M, ",efConstruction=", p_.ef_construction, ",efSearch=", p_.ef_search,
                          ",efWarm=", p_.ef_warm, ",reorder=", p_.reorder ? 1 : 0);
  }
  int dims() const override { return dims_; }
  int64_t size() const override { return index_->ntotal; }
  bool is_exact() const override { return false; }

 protected:
  void do_build(const float* points, int64_t n) override {
    reset_index();
    ext_of_int_.clear();
    int_of_ext_.clear();
    if (!p_.reorder) {
      index_->add(n, points);
      return;
    }
    ext_of_int_ = locality_order(points, n, dims_);
    std::vector<float> chunk;
    for (int64_t i0 = 0; i0 < n; i0 += kAddChunk) {
      const int64_t m = std::min(kAddChunk, n - i0);
      chunk.resize(static_cast<size_t>(m * dims_));
#pragma omp parallel for schedule(static)
      for (int64_t i = 0; i < m; ++i)
        std::copy_n(points + ext_of_int_[i0 + i] * dims_, dims_, chunk.data() + i * dims_);
      index_->add(m, chunk.data());
    }
    fill_inverse();
  }

  void do_query(const float* q, int64_t nq, int64_t k, int64_t* ids, float* sqd) const override {
    index_->search(nq, q, k, sqd, ids);
    to_external(ids, nq * k);
  }

  void do_query_exact(const float* q, int64_t nq, int64_t k, int64_t* ids, float* sqd) const override {
    index_->storage->search(nq, q, k, sqd, ids);
    to_external(ids, nq * k);
  }

  void do_query_warm(const float* q, int64_t nq, int64_t k, const int64_t* previous, int64_t* ids, float* sqd,
                     WarmStats& stats) const override {
    check(k <= std::numeric_limits<int>::max(), "search index '", name(), "': k = ", k, " too large");
    const Level0Graph g = level0_graph();
    std::vector<int64_t> cold;
    for (int64_t i = 0; i < nq; ++i)
      if (previous[i] < 0) cold.push_back(i);
    int64_t hops = 0, evals = 0, moved = 0;
    const int ef = p_.ef_warm;
#pragma omp parallel reduction(+ : hops, evals, moved)
    {
      GraphWalker walker;
      WalkCounters c;
#pragma omp for schedule(dynamic, 128)
      for (int64_t i = 0; i < nq; ++i) {
        if (previous[i] < 0) continue;
        walker.search(g, q + i * dims_, to_internal(previous[i]), ef, static_cast<int>(k), ids + i * k,
                      sqd + i * k, c);
        to_external(ids + i * k, k);
        if (ids[i * k] != previous[i]) ++moved;
      }
      hops += c.hops;
      evals += c.distance_evaluations;
    }
    stats.hops += hops;
    stats.distance_evaluations += evals;
    stats.moved += moved;
    stats.warm_started += nq - static_cast<int64_t>(cold.size());
    if (cold.empty()) return;
    std::vector<float> cq(cold.size() * static_cast<size_t>(dims_));
    std::vector<int64_t> cid(cold.size() * static_cast<size_t>(k));
    std::vector<float> cd(cold.size() * static_cast<size_t>(k));
    for (size_t j = 0; j < cold.size(); ++j) std::copy_n(q + cold[j] * dims_, dims_, cq.data() + j * dims_);
    do_query(cq.data(), static_cast<int64_t>(cold.size()), k, cid.data(), cd.data());
    for (size_t j = 0; j < cold.size(); ++j) {
      std::copy_n(cid.data() + j * k, k, ids + cold[j] * k);
      std::copy_n(cd.data() + j * k, k, sqd + cold[j] * k);
    }
  }

  int64_t do_scan_admissible(const float* query, int64_t query_row, int64_t k, const AdmissibleFn& admissible,
                             int64_t* ids, float* sqd) const override {
    return scan_admissible_rows(storage_rows(), index_->ntotal, dims_,
                                ext_of_int_.empty() ? nullptr : ext_of_int_.data(), query, query_row, k,
                                admissible, ids, sqd);
  }

  void do_get_point(int64_t id, float* out) const override {
    std::copy_n(storage_rows() + static_cast<int64_t>(to_internal(id)) * dims_, dims_, out);
  }

  void write_payload(std::FILE* file, const std::string& path) const override {
    detail::write_faiss_index(*index_, file, path);
    const uint8_t has_order = ext_of_int_.empty() ? 0 : 1;
    detail::write_bytes(file, path, &has_order, 1);
    detail::write_bytes(file, path, ext_of_int_.data(), ext_of_int_.size() * sizeof(int64_t));
  }

  void read_payload(std::FILE* file, const std::string& path, const SavedIndexInfo& info) override {
    auto loaded = detail::read_faiss_index<faiss::IndexHNSWFlat>(file, path, "IndexHNSWFlat");
    check(loaded->d == info.dims && loaded->ntotal == info.size, "search index file '", path,
          "': FAISS payload (d=", loaded->d, ", n=", loaded->ntotal,
          ") disagrees with the header (dims=", info.dims, ", size=", info.size, ")");
    check(dynamic_cast<const faiss::IndexFlat*>(loaded->storage) != nullptr, "search index file '", path,
          "': HNSW storage is not a flat index");
    uint8_t has_order = 0;
    detail::read_bytes(file, path, &has_order, 1);
    check(has_order == (p_.reorder ? 1 : 0), "search index file '", path, "': stored order flag ",
          int(has_order), " disagrees with spec '", name(), "'");
    ext_of_int_.assign(has_order ? static_cast<size_t>(info.size) : 0, 0);
    detail::read_bytes(file, path, ext_of_int_.data(), ext_of_int_.size() * sizeof(int64_t));
    for (const int64_t e : ext_of_int_)
      check(e >= 0 && e < info.size, "search index file '", path, "': corrupt point order (id ", e, ")");
    index_ = std::move(loaded);
    index_->hnsw.efSearch = p_.ef_search;
    fill_inverse();
  }

 private:
  void reset_index() {
    index_ = std::make_unique<faiss::IndexHNSWFlat>(dims_, p_.M);
    index_->hnsw.efConstruction = p_.ef_construction;
    index_->hnsw.efSearch = p_.ef_search;
  }

  void fill_inverse() {
    int_of_ext_.assign(ext_of_int_.size(), -1);
    for (size_t i = 0; i < ext_of_int_.size(); ++i) {
      check(int_of_ext_[static_cast<size_t>(ext_of_int_[i])] < 0, "search index '", name(),
            "': point order is not a permutation");
      int_of_ext_[static_cast<size_t>(ext_of_int_[i])] = static_cast<int32_t>(i);
    }
  }

  const float* storage_rows() const {
    return static_cast<const faiss::IndexFlat*>(index_->storage)->get_xb();
  }

  Level0Graph level0_graph() const {
    Level0Graph g;
    g.data = storage_rows();
    g.dims = dims_;
    g.neighbors = index_->hnsw.neighbors.data();
    g.offsets = index_->hnsw.offsets.data();
    g.degree = index_->hnsw.nb_neighbors(0);
    return g;
  }

  int32_t to_internal(int64_t external) const {
    return int_of_ext_.empty() ? static_cast<int32_t>(external) : int_of_ext_[static_cast<size_t>(external)];
  }

  void to_external(int64_t* ids, int64_t count) const {
    if (ext_of_int_.empty()) return;
    for (int64_t i = 0; i < count; ++i)
      if (ids[i] >= 0) ids[i] = ext_of_int_[static_cast<size_t>(ids[i])];
  }

  int dims_;
  HnswParams p_;
  std::unique_ptr<faiss::IndexHNSWFlat> index_;
  std::vector<int64_t> ext_of_int_;  // internal (storage) row -> caller's id
  std::vector<int32_t> int_of_ext_;  // caller's id -> internal row
};

}  // namespace

namespace detail {
std::unique_ptr<ClosestPointIndex> make_hnsw_index(const IndexSpec& spec, int dims) {
  spec.require_known({"M", "efConstruction", "efSearch", "efWarm", "reorder"});
  HnswParams p;
  p.M = static_cast<int>(spec.get_int("M", p.M, 2, 512));
  p.ef_construction = static_cast<int>(spec.get_int("efConstruction", p.ef_construction, 1, 1 << 20));
  p.ef_search = static_cast<int>(spec.get_int("efSearch", p.ef_search, 1, 1 << 20));
  p.ef_warm = static_cast<int>(spec.get_int("efWarm", p.ef_warm, 1, 1 << 20));
  p.reorder = spec.get_int("reorder", 1, 0, 1) == 1;
  return std::make_unique<FaissHnswIndex>(dims, p);
}
}  // namespace detail

}  // namespace search
}  // namespace grainlab
