/// \file ExitCodes.hpp
/// \brief The exit codes of the `grainlab` program and the benchmark programs, one
///        table for every sub-command (docs/cli.md "Exit codes").
#pragma once

#include <exception>
#include <string>

namespace grainlab {

/// \brief Why a grainlab program ended.
enum class ExitCode : int {
  success = 0,            ///< the command did what it was asked
  bad_input = 1,          ///< a file, key, value, option or grain was refused (message names it);
                          ///< also an input too large for this machine's memory (refused up
                          ///< front with the estimate, or an allocation that failed: "out of memory")
  internal_error = 2,     ///< a bug: an exception that is not a grainlab::Error
  numerical_failure = 3,  ///< the computation failed: DEM blow-up, data-driven solve not converged
  io_failure = 4,         ///< a file could not be opened, read, written or replaced
  interrupted_sigint = 130,   ///< stopped cleanly on SIGINT (Ctrl-C) after a checkpoint (128 + 2)
  interrupted_sigterm = 143,  ///< stopped cleanly on SIGTERM after a checkpoint (128 + 15)
  // 100-114 are CLI11's usage errors (unknown option, missing argument, ...); 106 also
  // for an unknown sub-command.
};

/// \brief The integer a process returns for `code`.
constexpr int exit_status(ExitCode code) { return static_cast<int>(code); }

/// \brief The exit code for an exception that ended a command: grainlab::Interrupted ->
///        128 + its signal (130, 143), grainlab::IoError ->
///        io_failure, grainlab::NumericalFailure (DemFailure) -> numerical_failure, any other
///        grainlab::Error (search errors included) -> bad_input, a failed allocation
///        (std::bad_alloc, Kokkos allocation failures, std::length_error) -> bad_input,
///        anything else -> internal_error. Defined in Error.cpp.
ExitCode exit_code_of(const std::exception& e);

/// \brief Whether `e` is a failed allocation (std::bad_alloc or std::length_error).
bool is_out_of_memory(const std::exception& e);

/// \brief The message printed for `e`: its what(), or for a failed allocation "out of
///        memory: ..." with the memory this machine has available.
std::string error_message(const std::exception& e);

}  // namespace grainlab
