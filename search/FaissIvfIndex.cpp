/// \file FaissIvfIndex.cpp
/// \brief Approximate search through FAISS' IndexIVFFlat (k-means cells, nprobe cells
///        scanned per query); exact when nprobe >= nlist.
#include <faiss/IndexFlat.h>
#include <faiss/IndexIVFFlat.h>

#include <algorithm>
#include <cmath>

#include "search/FaissIo.hpp"
#include "search/IndexKinds.hpp"

namespace grainlab {
namespace search {
namespace {

class FaissIvfIndex final : public ClosestPointIndex {
 public:
  FaissIvfIndex(int d, int64_t nlist, int64_t nprobe) : dims_(d), nlist_param_(nlist), nprobe_(nprobe) {}

  std::string name() const override {
    return detail::concat("ivf:nlist=", index_ ? static_cast<int64_t>(index_->nlist) : nlist_param_,
                          ",nprobe=", nprobe_);
  }
  int dims() const override { return dims_; }
  int64_t size() const override { return index_ ? index_->ntotal : 0; }
  bool is_exact() const override { return index_ && nprobe_ >= static_cast<int64_t>(index_->nlist); }

 protected:
  void do_build(const float* points, int64_t n) override {
    const int64_t nlist =
        nlist_param_ > 0
            ? nlist_param_
            : std::max<int64_t>(1, static_cast<int64_t>(std::lround(4.0 * std::sqrt(double(n)))));
    check(nlist <= n, "search index '", name(), "': nlist = ", nlist,
          " cells need at least as many data points, got ", n);
    auto quantizer = std::make_unique<faiss::IndexFlatL2>(dims_);
    auto index = std::make_unique<faiss::IndexIVFFlat>(quantizer.get(), dims_, static_cast<size_t>(nlist));
    quantizer.release();
    index->own_fields = true;
    index->cp.seed = 1234;  // deterministic k-means
    index->train(n, points);
    index->add(n, points);
    index->make_direct_map(true);  // id -> (list, offset), for get_point
    index_ = std::move(index);
  }

  void do_query(const float* q, int64_t nq, int64_t k, int64_t* ids, float* sqd) const override {
    search_with(q, nq, k, ids, sqd, static_cast<size_t>(nprobe_));
  }

  void do_query_exact(const float* q, int64_t nq, int64_t k, int64_t* ids, float* sqd) const override {
    search_with(q, nq, k, ids, sqd, index_->nlist);
  }

  void write_payload(std::FILE* file, const std::string& path) const override {
    detail::write_faiss_index(*index_, file, path);
  }

  void read_payload(std::FILE* file, const std::string& path, const SavedIndexInfo& info) override {
    auto loaded = detail::read_faiss_index<faiss::IndexIVFFlat>(file, path, "IndexIVFFlat");
    check(loaded->d == info.dims && loaded->ntotal == info.size, "search index file '", path,
          "': FAISS payload (d=", loaded->d, ", n=", loaded->ntotal,
          ") disagrees with the header (dims=", info.dims, ", size=", info.size, ")");
    if (loaded->direct_map.type == faiss::DirectMap::NoMap) loaded->make_direct_map(true);
    index_ = std::move(loaded);
  }

  void do_get_point(int64_t id, float* out) const override { index_->reconstruct(id, out); }

 private:
  void search_with(const float* q, int64_t nq, int64_t k, int64_t* ids, float* sqd, size_t nprobe) const {
    faiss::SearchParametersIVF params;
    params.nprobe = std::min(nprobe, index_->nlist);
    index_->search(nq, q, k, sqd, ids, &params);
  }

  int dims_;
  int64_t nlist_param_;
  int64_t nprobe_;
  std::unique_ptr<faiss::IndexIVFFlat> index_;
};

}  // namespace

namespace detail {
std::unique_ptr<ClosestPointIndex> make_ivf_index(const IndexSpec& spec, int dims) {
  spec.require_known({"nlist", "nprobe"});
  const int64_t nlist = spec.get_int("nlist", 0, 0, int64_t(1) << 30);
  const int64_t nprobe = spec.get_int("nprobe", 16, 1, int64_t(1) << 30);
  return std::make_unique<FaissIvfIndex>(dims, nlist, nprobe);
}
}  // namespace detail

}  // namespace search
}  // namespace grainlab
