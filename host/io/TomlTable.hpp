/// \file TomlTable.hpp
/// \brief Read access to one table of a TOML recipe (toml11) with error messages that name
///        the file section and the key: unknown keys refused with the list of known ones,
///        typed getters with defaults, nested tables and arrays of tables.
#pragma once

#include <cmath>
#include <initializer_list>
#include <set>
#include <sstream>
#include <string>
#include <toml.hpp>
#include <vector>

#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"

namespace grainlab {
namespace io {

/// \brief One TOML table and where it is in the recipe ("recipe", "[mesh]", "[[stage]] #2").
class TomlTable {
 public:
  TomlTable(const toml::value& v, std::string where) : v_(v), where_(std::move(where)) {
    require(v.is_table(), where_, " must be a table");
  }
  const std::string& where() const { return where_; }
  bool has(const std::string& k) const { return v_.contains(k); }
  std::string key(const std::string& k) const { return where_ + " key '" + k + "'"; }

  void allow(std::initializer_list<const char*> keys) const {
    std::set<std::string> ok(keys.begin(), keys.end());
    for (const auto& kv : v_.as_table()) {
      if (ok.count(kv.first)) continue;
      std::string known;
      for (const auto& s : ok) known += (known.empty() ? "" : ", ") + s;
      throw Error(cat(where_, ": unknown key '", kv.first, "' (known: ", known, ")"));
    }
  }
  const toml::value& at(const std::string& k) const {
    require(has(k), where_, ": missing key '", k, "'");
    return v_.at(k);
  }
  static double as_number(const toml::value& x, const std::string& what) {
    if (x.is_integer()) return static_cast<double>(x.as_integer());
    require(x.is_floating(), what, " must be a number");
    return x.as_floating();
  }
  double number(const std::string& k) const {
    const double d = as_number(at(k), key(k));
    require(std::isfinite(d), key(k), " is not finite");
    return d;
  }
  double number_or(const std::string& k, double d) const { return has(k) ? number(k) : d; }
  int64_t integer(const std::string& k) const {
    require(at(k).is_integer(), key(k), " must be an integer");
    return at(k).as_integer();
  }
  int64_t integer_or(const std::string& k, int64_t d) const { return has(k) ? integer(k) : d; }
  /// \brief Integer key k range-checked in [lo, hi] before it is narrowed to T (never a
  ///        silent wrap of a 64-bit TOML integer): "<where> key 'k' = v is out of range [lo, hi]".
  template <class T = int>
  T int_in(const std::string& k, int64_t lo, int64_t hi) const {
    return checked_int<T>(integer(k), lo, hi, key(k));
  }
  template <class T = int>
  T int_in_or(const std::string& k, T d, int64_t lo, int64_t hi) const {
    return has(k) ? int_in<T>(k, lo, hi) : d;
  }
  /// \brief Number key k in its plausible range [lo, hi] (docs/formats): refused with the
  ///        range and the unit otherwise.
  double number_in(const std::string& k, double lo, double hi, const std::string& unit = "") const {
    const double d = number(k);
    require_in_range(d, lo, hi, key(k), unit);
    return d;
  }
  double number_in_or(const std::string& k, double d, double lo, double hi,
                      const std::string& unit = "") const {
    return has(k) ? number_in(k, lo, hi, unit) : d;
  }
  /// \brief Array of integers, each in [lo, hi]; a float entry is refused unless it is
  ///        integral (4.0), never truncated: "<key> entry 2 = 4.5 is not an integer".
  std::vector<int> integers_in(const std::string& k, int64_t lo, int64_t hi) const {
    require(at(k).is_array(), key(k), " must be an array of integers");
    std::vector<int> out;
    int i = 0;
    for (const auto& x : at(k).as_array()) {
      ++i;
      const std::string what = cat(key(k), " entry ", i);
      int64_t v = 0;
      if (x.is_integer()) {
        v = x.as_integer();
      } else {
        require(x.is_floating(), what, " must be an integer");
        const double d = x.as_floating();
        require(std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9.0e15, what, " = ", d,
                " is not an integer");
        v = static_cast<int64_t>(d);
      }
      out.push_back(checked_int<int>(v, lo, hi, what));
    }
    return out;
  }
  std::string string(const std::string& k) const {
    require(at(k).is_string(), key(k), " must be a string");
    return at(k).as_string().str;
  }
  std::string string_or(const std::string& k, const std::string& d) const { return has(k) ? string(k) : d; }
  bool boolean_or(const std::string& k, bool d) const {
    if (!has(k)) return d;
    require(at(k).is_boolean(), key(k), " must be true or false");
    return at(k).as_boolean();
  }
  std::vector<double> numbers(const std::string& k) const {
    require(at(k).is_array(), key(k), " must be an array of numbers");
    std::vector<double> out;
    for (const auto& x : at(k).as_array()) {
      out.push_back(as_number(x, key(k) + " entry"));
      require(std::isfinite(out.back()), key(k), " has a non-finite entry");
    }
    return out;
  }
  std::vector<std::string> strings(const std::string& k) const {
    require(at(k).is_array(), key(k), " must be an array of strings");
    std::vector<std::string> out;
    for (const auto& x : at(k).as_array()) {
      require(x.is_string(), key(k), " entries must be strings");
      out.push_back(x.as_string().str);
    }
    return out;
  }
  TomlTable table(const std::string& k) const {
    return TomlTable(at(k), where_ == "recipe" ? cat("[", k, "]") : where_ + "." + k);
  }
  std::vector<TomlTable> tables(const std::string& k, const std::string& label) const {
    std::vector<TomlTable> out;
    if (!has(k)) return out;
    require(at(k).is_array(), where_, ": '", k, "' must be an array of tables ([[", label, "]])");
    int i = 0;
    for (const auto& x : at(k).as_array()) out.emplace_back(x, cat("[[", label, "]] #", ++i));
    return out;
  }

 private:
  const toml::value& v_;
  std::string where_;
};

/// \brief Parse `text`, the contents of the file `path`, as TOML; a syntax error throws
///        grainlab::Error "<what> '<path>': <the parser's message>".
inline toml::value parse_toml_text(const std::string& text, const std::string& path, const std::string& what) {
  try {
    std::istringstream in(text);
    return toml::parse(in, path);
  } catch (const std::exception& e) {
    throw Error(cat(what, " '", path, "': ", e.what()));
  }
}

/// \brief Require the key 'version' of `top` to be `version`, the one this grainlab reads.
inline void require_version(const TomlTable& top, int64_t version) {
  require(top.has("version"), "missing key 'version' (this grainlab reads version ", version, ")");
  require(top.integer("version") == version, "version ", top.integer("version"),
          " is not supported; this grainlab reads version ", version, " only");
}

}  // namespace io
}  // namespace grainlab
