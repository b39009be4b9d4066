/// \file FaissFlatIndex.cpp
/// \brief Exact search through FAISS' IndexFlatL2 (BLAS-backed for large batches).
#include <faiss/IndexFlat.h>

#include "host/common/Error.hpp"
#include "search/ClosestPointIndex.hpp"

namespace grainlab {
namespace search {
namespace {

class FaissFlatIndex final : public ClosestPointIndex {
 public:
  explicit FaissFlatIndex(int d) : index_(d) {}
  std::string name() const override { return "flat"; }
  int dims() const override { return static_cast<int>(index_.d); }
  int64_t size() const override { return index_.ntotal; }
  void build(const float* points, int64_t n) override {
    index_.reset();
    index_.add(n, points);
  }
  KnnResult query(const float* queries, int64_t nq, int64_t k) const override {
    KnnResult r;
    r.k = k;
    r.ids.resize(static_cast<size_t>(nq * k));
    r.sq_distances.resize(static_cast<size_t>(nq * k));
    index_.search(nq, queries, k, r.sq_distances.data(), r.ids.data());
    return r;
  }

 private:
  faiss::IndexFlatL2 index_;
};

}  // namespace

std::unique_ptr<ClosestPointIndex> make_index(const std::string& spec, int dims) {
  require(dims > 0, "search index: dimension must be positive, got ", dims);
  if (spec == "flat") return std::make_unique<FaissFlatIndex>(dims);
  throw Error("search index: unknown index '" + spec + "' (known: flat)");
}

}  // namespace search
}  // namespace grainlab
