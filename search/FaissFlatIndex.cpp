/// \file FaissFlatIndex.cpp
/// \brief Exact search through FAISS' IndexFlatL2 (BLAS-backed for large batches).
#include <faiss/IndexFlat.h>

#include <algorithm>

#include "search/FaissIo.hpp"
#include "search/HostScan.hpp"
#include "search/IndexKinds.hpp"

namespace grainlab {
namespace search {
namespace {

class FaissFlatIndex final : public ClosestPointIndex {
 public:
  explicit FaissFlatIndex(int d) : index_(std::make_unique<faiss::IndexFlatL2>(d)) {}
  std::string name() const override { return "flat"; }
  int dims() const override { return index_->d; }
  int64_t size() const override { return index_->ntotal; }
  bool is_exact() const override { return true; }

 protected:
  void do_build(const float* points, int64_t n) override {
    index_->reset();
    index_->add(n, points);
  }
  void do_query(const float* q, int64_t nq, int64_t k, int64_t* ids, float* sqd) const override {
    index_->search(nq, q, k, sqd, ids);
  }
  void do_query_exact(const float* q, int64_t nq, int64_t k, int64_t* ids, float* sqd) const override {
    index_->search(nq, q, k, sqd, ids);
  }
  int64_t do_scan_admissible(const float* query, int64_t query_row, int64_t k, const AdmissibleFn& admissible,
                             int64_t* ids, float* sqd) const override {
    return scan_admissible_rows(index_->get_xb(), index_->ntotal, index_->d, nullptr, query, query_row, k,
                                admissible, ids, sqd);
  }
  void do_get_point(int64_t id, float* out) const override {
    std::copy_n(index_->get_xb() + id * index_->d, index_->d, out);
  }
  void write_payload(std::FILE* file, const std::string& path) const override {
    detail::write_faiss_index(*index_, file, path);
  }
  void read_payload(std::FILE* file, const std::string& path, const SavedIndexInfo& info) override {
    auto loaded = detail::read_faiss_index<faiss::IndexFlatL2>(file, path, "IndexFlatL2");
    check(loaded->d == info.dims && loaded->ntotal == info.size, "search index file '", path,
          "': FAISS payload (d=", loaded->d, ", n=", loaded->ntotal,
          ") disagrees with the header (dims=", info.dims, ", size=", info.size, ")");
    index_ = std::move(loaded);
  }

 private:
  std::unique_ptr<faiss::IndexFlatL2> index_;
};

}  // namespace

namespace detail {
std::unique_ptr<ClosestPointIndex> make_flat_index(const IndexSpec& spec, int dims) {
  spec.require_known({});
  return std::make_unique<FaissFlatIndex>(dims);
}
}  // namespace detail

}  // namespace search
}  // namespace grainlab
