/// \brief Backend selection for the Serial translation unit of a test.
#pragma once
#include <Kokkos_Core.hpp>
#define TEST_CATEGORY serial
#define TEST_EXECSPACE Kokkos::Serial
#define TEST_MEMSPACE Kokkos::HostSpace
