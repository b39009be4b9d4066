/// \file SearchError.hpp
/// \brief Exception type of grainlab::search, a grainlab::Error, and the module's
///        throwing helpers.
#pragma once

#include <sstream>
#include <string>

#include "host/common/Error.hpp"

namespace grainlab {
namespace search {

/// \brief Error raised by the search module: bad index spec or parameter, NaN in the
///        data, unreadable or mismatching index file. The message names the spec, the
///        parameter, the row or the file involved. A failed write of an index file is a
///        grainlab::IoError instead (fail_io).
class SearchError : public grainlab::Error {
 public:
  explicit SearchError(const std::string& what) : grainlab::Error(what) {}
};

namespace detail {
/// \brief Concatenate the arguments with operator<<.
template <class... Args>
std::string concat(const Args&... args) {
  std::ostringstream os;
  os.precision(10);
  (os << ... << args);
  return os.str();
}
}  // namespace detail

/// \brief Throw SearchError with the concatenated message.
template <class... Args>
[[noreturn]] void fail(const Args&... args) {
  throw SearchError(detail::concat(args...));
}

/// \brief Throw SearchError with the concatenated message when cond is false.
template <class... Args>
void check(bool cond, const Args&... args) {
  if (!cond) fail(args...);
}

/// \brief Throw grainlab::IoError (exit code 4, like every writer's failed write) with the
///        concatenated message: an index file that could not be created, written, flushed
///        or renamed into place (full disk, file size limit, missing permission).
template <class... Args>
[[noreturn]] void fail_io(const Args&... args) {
  throw grainlab::IoError(detail::concat(args...));
}

/// \brief fail_io when cond is false.
template <class... Args>
void check_io(bool cond, const Args&... args) {
  if (!cond) fail_io(args...);
}

}  // namespace search
}  // namespace grainlab
