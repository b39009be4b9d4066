/// \file IndexSpec.cpp
/// \brief Index spec string parsing and parameter validation.
#include "search/IndexSpec.hpp"

#include <cerrno>
#include <cstdlib>

#include "search/SearchError.hpp"

namespace grainlab {
namespace search {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

}  // namespace

IndexSpec IndexSpec::parse(const std::string& text) {
  IndexSpec spec;
  spec.text = text;
  const auto colon = text.find(':');
  spec.kind = trim(text.substr(0, colon));
  check(!spec.kind.empty(), "search index spec '", text, "': missing index kind before ':'");
  if (colon == std::string::npos) return spec;
  const std::string rest = text.substr(colon + 1);
  size_t pos = 0;
  while (pos <= rest.size()) {
    const auto comma = rest.find(',', pos);
    const std::string item =
        trim(rest.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
    const auto eq = item.find('=');
    check(eq != std::string::npos && eq > 0 && eq + 1 < item.size(), "search index spec '", text,
          "': parameter '", item, "' is not of the form key=value");
    const std::string key = trim(item.substr(0, eq));
    const std::string value = trim(item.substr(eq + 1));
    for (const auto& kv : spec.params)
      check(kv.first != key, "search index spec '", text, "': parameter '", key, "' given twice");
    spec.params.emplace_back(key, value);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return spec;
}

void IndexSpec::require_known(std::initializer_list<const char*> known) const {
  for (const auto& kv : params) {
    bool ok = false;
    for (const char* k : known) ok = ok || kv.first == k;
    if (ok) continue;
    std::string list;
    for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    fail("search index spec '", text, "': unknown parameter '", kv.first, "' for index '", kind,
         "' (known: ", list.empty() ? "none" : list, ")");
  }
}

int64_t IndexSpec::get_int(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) const {
  for (const auto& kv : params) {
    if (kv.first != key) continue;
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(kv.second.c_str(), &end, 10);
    check(errno == 0 && end != kv.second.c_str() && *end == '\0', "search index spec '", text,
          "': parameter '", key, "' must be an integer, got '", kv.second, "'");
    check(v >= lo && v <= hi, "search index spec '", text, "': parameter '", key, "' = ", v,
          " is out of range [", lo, ", ", hi, "]");
    return static_cast<int64_t>(v);
  }
  return fallback;
}

}  // namespace search
}  // namespace grainlab
