/// \file TestData.hpp
/// \brief Path of a file of tests/data/ (recipes, meshes, small data sets of the tests).
#pragma once

#include <cstdlib>
#include <string>

namespace grainlab {
namespace test {

/// \brief tests/data/`name`: from the environment variable GRAINLAB_TEST_DATA_DIR when set
///        (CTest sets it, and scripts/device_run_binaries.sh points it at the copy of the
///        repository on the machine that runs the tests), else from this header's own path
///        at compile time (tests/support/).
inline std::string test_data_file(const std::string& name) {
  if (const char* dir = std::getenv("GRAINLAB_TEST_DATA_DIR"); dir && *dir)
    return std::string(dir) + "/" + name;
  const std::string here = __FILE__;
  const std::string support = here.substr(0, here.find_last_of('/'));
  return support.substr(0, support.find_last_of('/')) + "/data/" + name;
}

}  // namespace test
}  // namespace grainlab
