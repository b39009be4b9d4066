// Uses the installed headers and libraries: Kokkos, the HDF5 layer, FAISS search.
#include <cstdio>

#include "host/common/Version.hpp"
#include "kernels/KokkosCompat.hpp"
#include "search/ClosestPointIndex.hpp"

int main(int argc, char** argv) {
  Kokkos::ScopeGuard guard(argc, argv);
  auto index = grainlab::search::make_index("flat", 2);
  const float pts[] = {0, 0, 1, 1, 2, 2};
  index->build(pts, 3);
  const float q[] = {0.9f, 1.2f};
  const auto r = index->query(q, 1, 1);
  std::printf("%s nearest=%lld\n", grainlab::version().c_str(), static_cast<long long>(r.ids[0]));
  return r.ids[0] == 1 ? 0 : 1;
}
