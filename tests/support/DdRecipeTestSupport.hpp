/// \file DdRecipeTestSupport.hpp
/// \brief Helpers of the `dd solve` recipe tests: a per-process temporary folder and text
///        files written and read back (error-message checks: MicropolarTestSupport.hpp).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace grainlab {
namespace test {

/// \brief A fresh folder "<gtest temp>grainlab_<tag>_<pid>" (created).
inline std::string recipe_tmp_dir(const std::string& tag) {
  const std::string d = ::testing::TempDir() + "grainlab_" + tag + "_" + std::to_string(::getpid());
  std::filesystem::create_directories(d);
  return d;
}

/// \brief The whole content of a file ("" when it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream is(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(is), {});
}

/// \brief Write `text` to `path` (replacing it).
inline void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

/// \brief Write `base` with its first `from` replaced by `to` to `path` (a failure when
///        `from` does not occur: the variant would silently equal the base).
inline void write_replaced(const std::string& path, std::string base, const std::string& from,
                           const std::string& to) {
  const auto at = base.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) base.replace(at, from.size(), to);
  write_text(path, base);
}

}  // namespace test
}  // namespace grainlab
