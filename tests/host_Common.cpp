/// \file host_Common.cpp
/// \brief Error formatting, require(), duration formatting and version strings; checked
///        narrowing, ranges, step counts and memory limits (host/common/Limits.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <new>
#include <stdexcept>

#include "host/common/Error.hpp"
#include "host/common/ExitCodes.hpp"
#include "host/common/Limits.hpp"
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

// Issue #24 items 3-5: checked narrowing, ranges, step counts and memory estimates.

namespace {
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(Limits, checked_int_refuses_what_would_wrap_naming_key_value_and_range) {
  EXPECT_EQ(checked_int(20, 1, 100, "grains"), 20);
  // 4294967316 = 2^32 + 20: a cast to int would give 20.
  EXPECT_EQ(message_of([] { checked_int(4294967316LL, 1, 2147483647, "[[stage]] #1 key 'grains'"); }),
            "[[stage]] #1 key 'grains' = 4294967316 is out of range [1, 2147483647]");
  // The range is clipped to the target type.
  EXPECT_EQ(message_of([] { checked_int<int>(4294967316LL, 1, INT64_MAX, "k"); }),
            "k = 4294967316 is out of range [1, 2147483647]");
  EXPECT_EQ(message_of([] { checked_int<uint64_t>(-1, INT64_MIN, INT64_MAX, "seed"); }),
            "seed = -1 is out of range [0, 9223372036854775807]");
}

TEST(Limits, parse_int_in_refuses_junk_overflow_and_range) {
  EXPECT_EQ(parse_int_in("64", 1, 64, "n"), 64);
  EXPECT_NE(message_of([] {
              parse_int_in("4294967298", 1, 64, "--regions count x");
            }).find("--regions count x = 4294967298 is out of range [1, 64]"),
            std::string::npos);
  EXPECT_NE(
      message_of([] { parse_int_in("99999999999999999999999", 1, 64, "n"); }).find("out of range [1, 64]"),
      std::string::npos);
  EXPECT_NE(message_of([] { parse_int_in("2x", 1, 64, "n"); }).find("'2x' is not an integer"),
            std::string::npos);
  EXPECT_NE(message_of([] { parse_int_in("", 1, 64, "n"); }).find("is not an integer"), std::string::npos);
}

TEST(Limits, parse_number_in_refuses_junk_non_finite_and_range) {
  EXPECT_EQ(parse_number_in("0.25", 0, 1, "--fraction"), 0.25);
  EXPECT_EQ(parse_number_in("1e6", 1, 1e7, "--data"), 1e6);
  EXPECT_EQ(message_of([] { parse_number_in("0.6x", 0, 1, "bench_dem: --fraction"); }),
            "bench_dem: --fraction = '0.6x' is not a number (expected one in [0, 1])");
  EXPECT_EQ(message_of([] { parse_number_in("", 4, 400, "--cells"); }),
            "--cells = '' is not a number (expected one in [4, 400])");
  EXPECT_NE(message_of([] { parse_number_in(" 3", 0, 10, "--x"); }).find("is not a number"),
            std::string::npos);
  EXPECT_EQ(message_of([] { parse_number_in("1e400", 0, 1e9, "--move", "m"); }),
            "--move = inf is out of range [0, 1000000000] m");
  EXPECT_NE(message_of([] { parse_number_in("nan", 0, 1, "--ratio"); }).find("--ratio = nan is out of range"),
            std::string::npos);
  EXPECT_EQ(message_of([] { parse_number_in("-2", 0, 1, "--ratio"); }),
            "--ratio = -2 is out of range [0, 1]");
}

TEST(Limits, ranges_and_step_counts_refuse_huge_finite_values) {
  EXPECT_NO_THROW(require_in_range(2500, 1, 1e5, "density", "kg/m^3"));
  EXPECT_EQ(message_of([] { require_in_range(1e300, 1, 1e5, "[material] key 'density'", "kg/m^3"); }),
            "[material] key 'density' = 1e+300 is out of range [1, 100000] kg/m^3");
  EXPECT_NE(message_of([] { require_in_range(std::nan(""), 0, 1, "mu"); }).find("mu = nan"),
            std::string::npos);
  EXPECT_EQ(checked_count(12.9, 100, "steps"), 12);
  // 1e300 s / 1e-5 s: never an undefined cast.
  EXPECT_NE(message_of([] {
              checked_count(1e300 / 1e-5, kMaxSteps, "hold steps", "the most steps a stage may take");
            }).find("hold steps = 1e+305 exceeds 1e+10 (the most steps a stage may take)"),
            std::string::npos);
  EXPECT_THROW(checked_count(-1, 10, "n"), Error);
  EXPECT_THROW(checked_count(INFINITY, 10, "n"), Error);
}

TEST(Limits, memory_estimates_are_refused_with_the_machine_figure) {
  EXPECT_GT(available_memory_bytes(), 0.0);
  ::setenv("GRAINLAB_MEMORY_LIMIT", "1048576", 1);
  EXPECT_EQ(available_memory_bytes(), 1048576.0);
  EXPECT_NO_THROW(require_memory(1000, "a small thing"));
  EXPECT_EQ(message_of([] { require_memory(3.0 * 1024 * 1024 * 1024, "--grains = 2e9"); }),
            "--grains = 2e9 needs about 3.0 GiB of memory; this machine has 1.0 MiB available");
  ::unsetenv("GRAINLAB_MEMORY_LIMIT");
  EXPECT_EQ(format_memory(1536), "1.5 KiB");
}

TEST(Limits, failed_allocations_are_bad_input_not_internal_errors) {
  const std::bad_alloc oom;
  const std::length_error len("vector::_M_default_append");
  EXPECT_EQ(exit_code_of(oom), ExitCode::bad_input);
  EXPECT_EQ(exit_code_of(len), ExitCode::bad_input);
  EXPECT_EQ(exit_code_of(std::runtime_error("bug")), ExitCode::internal_error);
  // A DEM blow-up (dem::DemFailure derives from NumericalFailure) is 3 in every sub-command.
  EXPECT_EQ(exit_code_of(NumericalFailure("DEM run failed")), ExitCode::numerical_failure);
  EXPECT_NE(error_message(oom).find("out of memory: an allocation failed"), std::string::npos);
  EXPECT_NE(error_message(len).find("available"), std::string::npos);
  EXPECT_EQ(error_message(Error("x")), "x");
}
