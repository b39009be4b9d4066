/// \file IndexSpec.hpp
/// \brief Parsing of index spec strings such as "hnsw:M=32,efSearch=64".
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace grainlab {
namespace search {

/// \brief An index kind with its key=value parameters, as written by the user:
///        "<kind>[:<key>=<value>[,<key>=<value>...]]".
struct IndexSpec {
  std::string text;  ///< the string as given (for error messages)
  std::string kind;  ///< "flat", "hnsw", "ivf", "bruteforce"
  std::vector<std::pair<std::string, std::string>> params;

  /// \brief Parse a spec string; throws SearchError on malformed text or a repeated key.
  static IndexSpec parse(const std::string& text);

  /// \brief Throw SearchError naming the first parameter not in `known`.
  void require_known(std::initializer_list<const char*> known) const;

  /// \brief Integer parameter `key`, or `fallback` when absent; throws when the value is
  ///        not an integer or lies outside [lo, hi].
  int64_t get_int(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) const;
};

}  // namespace search
}  // namespace grainlab
