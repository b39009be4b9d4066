/// \file BenchArgs.hpp
/// \brief Checked parsing of the option values of the benchmark programs, on top of
///        host/common/Limits.hpp (parse_int_in, parse_number_in): the whole value must be
///        an integer (a number) in the option's range, else a grainlab::Error names the
///        option, the value and the range ("--steps = 'ten' is not an integer (expected
///        one in [1, 2147483647])"); the programs print it and exit 1 (bad input), never
///        run with a silently wrapped or zeroed value as atoi/atof gave.
#pragma once

#include <cmath>
#include <cstdint>
#include <exception>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "host/common/Error.hpp"
#include "host/common/ExitCodes.hpp"
#include "host/common/Limits.hpp"

namespace grainlab {
namespace bench {

constexpr int64_t kIntMax = std::numeric_limits<int>::max();
constexpr int64_t kInt64Max = std::numeric_limits<int64_t>::max();

/// \brief An int option in [lo, hi].
inline int int_arg(const std::string& option, const std::string& text, int64_t lo = 1, int64_t hi = kIntMax) {
  return checked_int<int>(parse_int_in(text, lo, hi, option), lo, hi, option);
}

/// \brief A 64-bit integer option in [lo, hi].
inline int64_t int64_arg(const std::string& option, const std::string& text, int64_t lo = 1,
                         int64_t hi = kInt64Max) {
  return parse_int_in(text, lo, hi, option);
}

/// \brief A seed in [0, 2^63 - 1] (a negative seed is refused, never wrapped).
inline uint64_t seed_arg(const std::string& option, const std::string& text) {
  return static_cast<uint64_t>(parse_int_in(text, 0, kInt64Max, option));
}

/// \brief A number option in [lo, hi] `unit`.
inline double number_arg(const std::string& option, const std::string& text, double lo, double hi,
                         const std::string& unit = "") {
  return parse_number_in(text, lo, hi, option, unit);
}

/// \brief A count that may be written as a number ("1e7" as well as "10000000"): an integer
///        value in [lo, hi]; a fractional value ("2.5") is refused.
inline int64_t count_arg(const std::string& option, const std::string& text, int64_t lo, int64_t hi) {
  const double x = parse_number_in(text, static_cast<double>(lo), static_cast<double>(hi), option);
  require(x == std::floor(x), option, " = '", text, "' is not an integer");
  return static_cast<int64_t>(x);
}

/// \brief A comma-separated list of int options, each in [lo, hi] ("1000,10000").
inline std::vector<int> int_list_arg(const std::string& option, const std::string& text, int64_t lo = 1,
                                     int64_t hi = kIntMax) {
  std::vector<int> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    v.push_back(int_arg(cat(option, " entry ", v.size() + 1), item, lo, hi));
  require(!v.empty(), option, " = '", text, "' names no value");
  return v;
}

/// \brief Exit status of a benchmark program after a usage error (bad input; the
///        benchmarks have no CLI11 usage codes).
constexpr int kUsageExit = exit_status(ExitCode::bad_input);

/// \brief Print "<program>: <message>" for the exception `e` that ended a benchmark
///        program and return its exit status (docs/cli.md "Exit codes": a DEM failure 3,
///        a failed write 4, bad input 1, anything else 2).
inline int bench_failure(const char* program, const std::exception& e) {
  std::cerr << program << ": " << error_message(e) << "\n";
  return exit_status(exit_code_of(e));
}

}  // namespace bench
}  // namespace grainlab
