#include "host/common/Limits.hpp"

#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace grainlab {

int64_t parse_int_in(const std::string& text, int64_t lo, int64_t hi, const std::string& what) {
  const size_t b = text.find_first_not_of(" \t");
  const bool digits = b != std::string::npos &&
                      text.find_first_not_of("0123456789", text[b] == '-' || text[b] == '+' ? b + 1 : b) ==
                          std::string::npos &&
                      text.size() > (text[b] == '-' || text[b] == '+' ? b + 1 : b);
  require(digits, what, " = '", text, "' is not an integer (expected one in [", lo, ", ", hi, "])");
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  require(errno != ERANGE, what, " = ", text, " is out of range [", lo, ", ", hi, "]");
  return checked_int<int64_t>(v, lo, hi, what);
}

double parse_number_in(const std::string& text, double lo, double hi, const std::string& what,
                       const std::string& unit) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  const bool whole =
      !text.empty() && end != begin && *end == '\0' && !std::isspace(static_cast<unsigned char>(text[0]));
  require(whole, what, " = '", text, "' is not a number (expected one in [", lo, ", ", hi, "]",
          unit.empty() ? "" : " ", unit, ")");
  require_in_range(v, lo, hi, what, unit);
  return v;
}

void require_in_range(double value, double lo, double hi, const std::string& what, const std::string& unit) {
  require(std::isfinite(value) && value >= lo && value <= hi, what, " = ", value, " is out of range [", lo,
          ", ", hi, "]", unit.empty() ? "" : " ", unit);
}

int64_t checked_count(double x, int64_t max, const std::string& what, const std::string& why) {
  require(std::isfinite(x) && x >= 0 && x <= static_cast<double>(max), what, " = ", x, " exceeds ",
          static_cast<double>(max), why.empty() ? "" : " (", why, why.empty() ? "" : ")");
  return static_cast<int64_t>(x);
}

double available_memory_bytes() {
  double bytes = 0;
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (in >> key >> kib) {
    std::getline(in, unit);
    if (key == "MemAvailable:") {
      bytes = kib * 1024.0;
      break;
    }
  }
  if (bytes <= 0) {
    const long pages = ::sysconf(_SC_AVPHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
    if (pages > 0 && page > 0) bytes = static_cast<double>(pages) * static_cast<double>(page);
  }
  if (const char* lim = std::getenv("GRAINLAB_MEMORY_LIMIT")) {
    const double l = std::strtod(lim, nullptr);
    if (l > 0 && (bytes <= 0 || l < bytes)) bytes = l;
  }
  return bytes;
}

std::string format_memory(double b) {
  const char* unit[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (b >= 1024 && u < 6) {
    b /= 1024;
    ++u;
  }
  std::ostringstream os;
  if (b >= 1e6) {
    os << std::scientific << std::setprecision(2) << b << " " << unit[u];
  } else {
    os << std::fixed << std::setprecision(u ? 1 : 0) << b << " " << unit[u];
  }
  return os.str();
}

void require_memory(double bytes, const std::string& what) {
  const double avail = available_memory_bytes();
  if (avail <= 0) return;
  require(std::isfinite(bytes) && bytes <= avail, what, " needs about ",
          std::isfinite(bytes) ? format_memory(bytes) : std::string("an unbounded amount"),
          " of memory; this machine has ", format_memory(avail), " available");
}

}  // namespace grainlab
