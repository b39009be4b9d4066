/// \file IndexKinds.hpp
/// \brief Constructors of the concrete index kinds, used by make_index (the classes
///        themselves live in their .cpp files, except the templated brute force).
#pragma once

#include <memory>

#include "search/ClosestPointIndex.hpp"
#include "search/IndexSpec.hpp"

namespace grainlab {
namespace search {
namespace detail {

/// \brief "flat": FAISS IndexFlatL2 (exact). No parameters.
std::unique_ptr<ClosestPointIndex> make_flat_index(const IndexSpec& spec, int dims);
/// \brief "hnsw": FAISS IndexHNSWFlat with a warm-started level-0 search.
std::unique_ptr<ClosestPointIndex> make_hnsw_index(const IndexSpec& spec, int dims);
/// \brief "ivf": FAISS IndexIVFFlat over a flat coarse quantizer.
std::unique_ptr<ClosestPointIndex> make_ivf_index(const IndexSpec& spec, int dims);
/// \brief "bruteforce": Kokkos exhaustive search on the default execution space.
std::unique_ptr<ClosestPointIndex> make_bruteforce_index(const IndexSpec& spec, int dims);
/// \brief "kdtree": exact k-d tree (median splits, float32 points in leaf order), warm
///        start by the previous id's distance as the initial bound. Parameter: leaf.
std::unique_ptr<ClosestPointIndex> make_kdtree_index(const IndexSpec& spec, int dims);

}  // namespace detail
}  // namespace search
}  // namespace grainlab
