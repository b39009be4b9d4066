/// \file Run.hpp
/// \brief Run a sub-command handler inside Kokkos::initialize/finalize and map
///        grainlab::Error and grainlab::search::SearchError (bad input) to a message on
///        stderr and exit code 1; any other exception is an internal error (exit code 2).
#pragma once

#include <Kokkos_Core.hpp>
#include <cstdlib>
#include <exception>
#include <iostream>

#include "host/common/Error.hpp"
#include "host/common/ThreadBinding.hpp"
#include "search/SearchError.hpp"

namespace grainlab {
namespace cli {

/// \brief Initialize Kokkos, run f() (returns an exit code), finalize, exit with that code.
template <class F>
[[noreturn]] void run_in_kokkos(F&& f) {
  int rc = 0;
  default_thread_binding();
  Kokkos::initialize();
  try {
    rc = f();
  } catch (const grainlab::Error& e) {
    std::cerr << "grainlab: error: " << e.what() << "\n";
    rc = 1;
  } catch (const grainlab::search::SearchError& e) {  // bad index spec, NaN data, bad index file
    std::cerr << "grainlab: error: " << e.what() << "\n";
    rc = 1;
  } catch (const std::exception& e) {
    std::cerr << "grainlab: internal error: " << e.what() << "\n";
    rc = 2;
  }
  Kokkos::finalize();
  std::exit(rc);
}

}  // namespace cli
}  // namespace grainlab
