/// \file ScratchDir.hpp
/// \brief Per-process scratch folders of the test executables: created on first use under
///        the system temporary folder, removed with their contents when the process ends
///        unless a test failed (then kept for inspection).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>
#include <system_error>

namespace grainlab {
namespace test {

/// \brief Removes its folder on destruction (process exit) when no test of the process
///        has failed.
struct ScratchDirRemover {
  std::filesystem::path dir;
  ScratchDirRemover() = default;
  ScratchDirRemover(const ScratchDirRemover&) = delete;  // a copy's destructor would remove it
  ScratchDirRemover& operator=(const ScratchDirRemover&) = delete;
  ~ScratchDirRemover() {
    if (dir.empty() || ::testing::UnitTest::GetInstance()->failed_test_count() > 0) return;
    std::error_code ec;  // never throw from a destructor at exit
    std::filesystem::remove_all(dir, ec);
  }
};

/// \brief The folder <tmp>/<stem>_<pid> (one per stem and process: the OpenMP test
///        executables run concurrently with 1 and 2 threads), created on first use.
inline std::filesystem::path process_scratch_dir(const std::string& stem) {
  static std::map<std::string, ScratchDirRemover> dirs;
  auto it = dirs.find(stem);
  if (it == dirs.end()) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / (stem + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    it = dirs.try_emplace(stem).first;  // constructed in place: no temporary to destroy
    it->second.dir = dir;
  }
  return it->second.dir;
}

}  // namespace test
}  // namespace grainlab
