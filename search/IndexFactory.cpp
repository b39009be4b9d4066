/// \file IndexFactory.cpp
/// \brief make_index / build_index (spec string -> index kind) and loading of saved indices.
#include "search/IndexFile.hpp"
#include "search/IndexKinds.hpp"
#include "search/KdTreeIndex.hpp"
#include "search/SearchError.hpp"

namespace grainlab {
namespace search {

std::unique_ptr<ClosestPointIndex> make_index(const std::string& spec_text, int dims) {
  const IndexSpec spec = IndexSpec::parse(spec_text);
  check(dims > 0, "search index '", spec_text, "': dimension must be positive, got ", dims);
  if (spec.kind == "flat") return detail::make_flat_index(spec, dims);
  if (spec.kind == "hnsw") return detail::make_hnsw_index(spec, dims);
  if (spec.kind == "ivf") return detail::make_ivf_index(spec, dims);
  if (spec.kind == "bruteforce") return detail::make_bruteforce_index(spec, dims);
  if (spec.kind == "kdtree") return detail::make_kdtree_index(spec, dims);
  fail("search index spec '", spec_text, "': unknown index kind '", spec.kind,
       "' (known: flat, hnsw, ivf, bruteforce, kdtree)");
}

std::unique_ptr<ClosestPointIndex> build_index(const std::string& spec_text, int dims,
                                               std::vector<float>&& points) {
  const IndexSpec spec = IndexSpec::parse(spec_text);
  if (spec.kind == "kdtree") {
    spec.require_known({"leaf"});
    return build_kdtree_index(std::move(points), dims, spec.get_int("leaf", kKdTreeDefaultLeaf, 1, 1 << 20));
  }
  std::unique_ptr<ClosestPointIndex> index = make_index(spec_text, dims);
  const std::vector<float> owned = std::move(points);
  check(dims > 0 && owned.size() % static_cast<size_t>(dims) == 0, "search index '", spec_text,
        "': ", owned.size(), " coordinates are not a multiple of the dimension ", dims);
  index->build(owned.data(), static_cast<int64_t>(owned.size()) / dims);
  return index;
}

SavedIndexInfo read_index_info(const std::string& path) {
  detail::InputFile in(path);
  return detail::read_index_header(in.get(), path);
}

std::unique_ptr<ClosestPointIndex> load_index(const std::string& path, int expected_dims,
                                              SavedIndexInfo* info) {
  detail::InputFile in(path);
  const SavedIndexInfo header = detail::read_index_header(in.get(), path);
  check(expected_dims <= 0 || header.dims == expected_dims, "search index file '", path, "': index has ",
        header.dims, " dimensions, expected ", expected_dims);
  std::unique_ptr<ClosestPointIndex> index;
  try {
    index = make_index(header.spec, header.dims);
  } catch (const SearchError& e) {
    fail("search index file '", path, "': ", e.what());
  }
  index->read_payload(in.get(), path, header);
  check(index->size() == header.size, "search index file '", path, "': loaded ", index->size(),
        " points, header says ", header.size);
  if (info != nullptr) *info = header;
  return index;
}

}  // namespace search
}  // namespace grainlab
