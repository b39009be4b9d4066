/// \file host_Common.cpp
/// \brief Error formatting, require(), duration formatting and version strings.
#include <gtest/gtest.h>

#include "host/common/Error.hpp"
#include "host/common/Progress.hpp"
#include "host/common/Version.hpp"

using namespace grainlab;

TEST(Error, require_throws_with_the_concatenated_message) {
  EXPECT_NO_THROW(require(true, "never"));
  try {
    require(false, "key 'mu' must be in [0, 10], got ", -0.5);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "key 'mu' must be in [0, 10], got -0.5");
  }
}

TEST(Progress, durations_are_human_readable) {
  EXPECT_EQ(format_duration(12.34), "12.3s");
  EXPECT_EQ(format_duration(185), "3m05s");
  EXPECT_EQ(format_duration(3720), "1h02m");
  EXPECT_EQ(format_duration(-1), "?");
}

TEST(Version, build_info_names_kokkos_and_backends) {
  const std::string s = build_info();
  EXPECT_NE(s.find("grainlab " + version()), std::string::npos);
  EXPECT_NE(s.find("Kokkos 3."), std::string::npos);
  EXPECT_NE(s.find("Serial"), std::string::npos);
}
