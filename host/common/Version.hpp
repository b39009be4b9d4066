/// \file Version.hpp
/// \brief Build identification printed by `grainlab --version` and in run manifests.
#pragma once

#include <string>

namespace grainlab {
/// \brief grainlab version (from CMake's project version).
std::string version();
/// \brief One line per component: grainlab, Kokkos (version and backends), compiler, HDF5, Eigen.
std::string build_info();
}  // namespace grainlab
