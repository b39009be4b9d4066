/// \brief Backend selection for the CUDA translation unit of a test.
#pragma once
#include <Kokkos_Core.hpp>
#define TEST_CATEGORY cuda
#define TEST_EXECSPACE Kokkos::Cuda
#define TEST_MEMSPACE Kokkos::CudaSpace
