/// \file Limits.hpp
/// \brief Checked conversions and up-front size limits, in one place for every recipe
///        parser and CLI option parser: integers range-checked before they are narrowed,
///        physical values checked against a documented plausible range, double -> integer
///        casts (step counts) guarded against overflow, and memory estimates compared with
///        the memory this machine has available before anything is allocated. Every
///        refusal is a grainlab::Error (exit 1) whose message names the key, the value and
///        the range (or the estimate and the memory available).
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "host/common/Error.hpp"

namespace grainlab {

/// \brief `value` as a T when lo <= value <= hi (and it fits T); otherwise throws
///        "<what> = <value> is out of range [lo, hi]".
template <class T = int>
T checked_int(int64_t value, int64_t lo, int64_t hi, const std::string& what) {
  static_assert(std::numeric_limits<T>::is_integer, "checked_int narrows to an integer type");
  const int64_t tlo =
      std::numeric_limits<T>::is_signed ? static_cast<int64_t>(std::numeric_limits<T>::min()) : 0;
  const int64_t thi = static_cast<uint64_t>(std::numeric_limits<T>::max()) >
                              static_cast<uint64_t>(std::numeric_limits<int64_t>::max())
                          ? std::numeric_limits<int64_t>::max()
                          : static_cast<int64_t>(std::numeric_limits<T>::max());
  if (lo < tlo) lo = tlo;
  if (hi > thi) hi = thi;
  require(value >= lo && value <= hi, what, " = ", value, " is out of range [", lo, ", ", hi, "]");
  return static_cast<T>(value);
}

/// \brief Parse the whole of `text` as a decimal integer in [lo, hi] (an option's value,
///        a count inside a spec such as "boxes:2x2x2"); refuses junk, overflow and values
///        out of range, naming `what`.
int64_t parse_int_in(const std::string& text, int64_t lo, int64_t hi, const std::string& what);

/// \brief Parse the whole of `text` as a finite decimal number in [lo, hi] (an option's
///        value: "0.25", "1e6"); refuses junk, trailing text, NaN, infinities, overflow and
///        values out of range: "<what> = '<text>' is not a number ..." or
///        "<what> = <value> is out of range [lo, hi] <unit>".
double parse_number_in(const std::string& text, double lo, double hi, const std::string& what,
                       const std::string& unit = "");

/// \brief Refuses a non-finite `value` or one outside [lo, hi]:
///        "<what> = <value> is out of range [lo, hi] <unit>" (the documented plausible range).
void require_in_range(double value, double lo, double hi, const std::string& what,
                      const std::string& unit = "");

/// \brief `x` truncated to an integer count like static_cast (a number of steps =
///        duration / dt, of grid cells, ...; std::ceil it first to round up), refused when it is not finite,
///        negative or above `max` (never an undefined cast): "<what> = <x> exceeds <max> (<why>)".
int64_t checked_count(double x, int64_t max, const std::string& what, const std::string& why = "");

/// \brief The largest number of steps one stage or run may take (1e10).
constexpr int64_t kMaxSteps = 10000000000LL;

/// \brief Bytes of memory available to a new allocation on this machine: MemAvailable of
///        /proc/meminfo, else sysconf(_SC_AVPHYS_PAGES) x page size; 0 when unknown. The
///        environment variable GRAINLAB_MEMORY_LIMIT (bytes) lowers it (tests, batch jobs).
double available_memory_bytes();

/// \brief "1.5 GiB" for a byte count.
std::string format_memory(double bytes);

/// \brief Refuses an input whose estimated memory `bytes` exceeds the memory available:
///        "<what> needs about X of memory; this machine has Y available". A no-op when the
///        available memory is unknown.
void require_memory(double bytes, const std::string& what);

}  // namespace grainlab
