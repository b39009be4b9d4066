/// \file BruteForceIndex.cpp
/// \brief "bruteforce" spec: the Kokkos brute force on the default execution space.
#include "search/BruteForceIndex.hpp"

#include "search/IndexKinds.hpp"

namespace grainlab {
namespace search {
namespace detail {

std::unique_ptr<ClosestPointIndex> make_bruteforce_index(const IndexSpec& spec, int dims) {
  spec.require_known({});
  return std::make_unique<BruteForceIndex<Kokkos::DefaultExecutionSpace>>(dims);
}

}  // namespace detail
}  // namespace search
}  // namespace grainlab
