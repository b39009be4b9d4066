/// \file Error.hpp
/// \brief grainlab's exception type: every message names what is wrong and where.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace grainlab {

/// \brief Base of every exception grainlab throws: bad input unless a derived type says
///        otherwise. The message always names the file, key, grain or step involved; the
///        CLI prints it and exits with the code of host/common/ExitCodes.hpp.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// \brief A file could not be opened, read, written, flushed, closed or renamed (a full
///        disk, a missing folder, no permission). The message names the file.
class IoError : public Error {
 public:
  explicit IoError(const std::string& what) : Error(what) {}
};

/// \brief The computation itself failed on valid input (an unstable DEM run, a solver
///        that does not converge). The message names the step and the cause.
class NumericalFailure : public Error {
 public:
  explicit NumericalFailure(const std::string& what) : Error(what) {}
};

namespace detail {
inline void format_into(std::ostringstream&) {}
template <class T, class... Rest>
void format_into(std::ostringstream& os, const T& first, const Rest&... rest) {
  os << first;
  format_into(os, rest...);
}
}  // namespace detail

/// \brief Concatenate the arguments with operator<< into one string.
template <class... Args>
std::string cat(const Args&... args) {
  std::ostringstream os;
  os.precision(10);
  detail::format_into(os, args...);
  return os.str();
}

/// \brief Throw grainlab::Error with the concatenated message when cond is false.
template <class... Args>
void require(bool cond, const Args&... args) {
  if (!cond) throw Error(cat(args...));
}

}  // namespace grainlab
