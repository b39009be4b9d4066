#include "host/common/Version.hpp"

#include <hdf5.h>

#include <Eigen/Core>

#include "kernels/KokkosCompat.hpp"

namespace grainlab {

std::string version() { return GRAINLAB_VERSION; }

std::string build_info() {
  unsigned maj = 0, min = 0, rel = 0;
  H5get_libversion(&maj, &min, &rel);
  std::string s;
  s += "grainlab " + version() + "\n";
  s += "Kokkos " + kokkos_version_string() + " (backends: " + enabled_backends() + ")\n";
#if defined(__clang__)
  s += "compiler clang " __clang_version__ "\n";
#elif defined(__GNUC__)
  s += "compiler g++ " __VERSION__ "\n";
#endif
  s += "HDF5 " + std::to_string(maj) + "." + std::to_string(min) + "." + std::to_string(rel) + "\n";
  s += "Eigen " + std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
       std::to_string(EIGEN_MINOR_VERSION) + "\n";
  return s;
}

}  // namespace grainlab
