/// \brief Backend selection for the OpenMP translation unit of a test.
#pragma once
#include <Kokkos_Core.hpp>
#define TEST_CATEGORY openmp
#define TEST_EXECSPACE Kokkos::OpenMP
#define TEST_MEMSPACE Kokkos::HostSpace
