/// \file Run.hpp
/// \brief Run a sub-command handler inside Kokkos::initialize/finalize; an exception
///        that ends it is printed on stderr and mapped to the exit code of its kind
///        (host/common/ExitCodes.hpp).
#pragma once

#include <Kokkos_Core.hpp>
#include <cstdlib>
#include <exception>
#include <iostream>

#include "host/common/Error.hpp"
#include "host/common/ExitCodes.hpp"
#include "host/common/StopSignal.hpp"
#include "host/common/ThreadBinding.hpp"

namespace grainlab {
namespace cli {

/// \brief Initialize Kokkos, run f() (returns an exit status), finalize, exit with it.
template <class F>
[[noreturn]] void run_in_kokkos(F&& f) {
  int rc = exit_status(ExitCode::success);
  default_thread_binding();
  Kokkos::initialize();
  try {
    rc = f();
  } catch (const std::exception& e) {
    const ExitCode code = exit_code_of(e);
    const char* what = code == ExitCode::internal_error       ? "grainlab: internal error: "
                       : dynamic_cast<const Interrupted*>(&e) ? "grainlab: interrupted: "
                                                              : "grainlab: error: ";
    std::cerr << what << error_message(e) << "\n";
    rc = exit_status(code);
  }
  Kokkos::finalize();
  std::exit(rc);
}

}  // namespace cli
}  // namespace grainlab
