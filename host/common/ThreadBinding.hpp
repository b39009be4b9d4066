/// \file ThreadBinding.hpp
/// \brief The default OpenMP thread binding of grainlab's programs (the CLI and the
///        benchmarks), applied before Kokkos::initialize.
#pragma once

#include <stdlib.h>

namespace grainlab {

/// \brief Set OMP_PROC_BIND=false unless the user set it. Unbound threads suit several
///        grainlab processes sharing a machine (batch sampling, CI); set
///        OMP_PROC_BIND=spread OMP_PLACES=threads for a dedicated machine. Without any
///        binding variable Kokkos' OpenMP backend prints a warning on stdout, which would
///        break the JSON of the benchmarks.
inline void default_thread_binding() { ::setenv("OMP_PROC_BIND", "false", 0); }

}  // namespace grainlab
