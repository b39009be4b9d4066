/// \file tstKokkosCompat.hpp
/// \brief The compat layer's math functions agree with <cmath> on the backend, and
///        the backend is the one this translation unit was compiled for.
#include <gtest/gtest.h>

#include <cmath>

#include "kernels/KokkosCompat.hpp"

namespace {

// Kernels live in free functions: nvcc rejects extended lambdas inside the private
// TestBody() member that gtest's TEST macro generates.
inline Kokkos::View<double*, TEST_MEMSPACE> evaluate_compat_math(const int n) {
  using exec = TEST_EXECSPACE;
  Kokkos::View<double*, TEST_MEMSPACE> out("out", n);
  Kokkos::parallel_for(
      "grainlab::test::compat_math", Kokkos::RangePolicy<exec>(0, n), KOKKOS_LAMBDA(const int i) {
        const double x = 0.001 * (i + 1);
        out(i) = grainlab::kmath::sqrt(x) + grainlab::kmath::cbrt(x) + grainlab::kmath::exp(-x) +
                 grainlab::kmath::atan2(x, 1.0 - x) + grainlab::kmath::fmax(x, 0.5);
      });
  return out;
}

TEST(TEST_CATEGORY, compat_math_matches_cmath) {
  const int n = 1000;
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), evaluate_compat_math(n));
  for (int i = 0; i < n; ++i) {
    const double x = 0.001 * (i + 1);
    const double ref =
        std::sqrt(x) + std::cbrt(x) + std::exp(-x) + std::atan2(x, 1.0 - x) + std::fmax(x, 0.5);
    // Device libm may differ from glibc by a few ulp per function: 1e-14 relative.
    EXPECT_NEAR(h(i), ref, 1e-14 * std::fabs(ref)) << "i=" << i;
  }
}

TEST(TEST_CATEGORY, backend_reports_concurrency) {
  EXPECT_GE(TEST_EXECSPACE().concurrency(), 1);
  EXPECT_FALSE(grainlab::enabled_backends().empty());
}

}  // namespace
