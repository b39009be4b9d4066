/// \file Distance.hpp
/// \brief Squared Euclidean distance between float rows, unrolled for the common
///        data-driven phase-space dimensions (hot path of the graph walks and scans).
#pragma once

#include <type_traits>

namespace grainlab {
namespace search {

/// \brief Squared distance of two rows of compile-time length D (float accumulation,
///        the same precision as FAISS' distance kernels).
template <int D>
inline float squared_distance_fixed(const float* a, const float* b) {
  float s = 0.0f;
  for (int j = 0; j < D; ++j) {
    const float t = a[j] - b[j];
    s += t * t;
  }
  return s;
}

/// \brief Squared distance of two rows of run-time length d.
inline float squared_distance(const float* a, const float* b, int d) {
  float s = 0.0f;
  for (int j = 0; j < d; ++j) {
    const float t = a[j] - b[j];
    s += t * t;
  }
  return s;
}

/// \brief Calls f(std::integral_constant<int, D>) for the dimensions that have an
///        unrolled kernel (6, 9, 12, 18, 24), f(std::integral_constant<int, 0>) otherwise.
template <class F>
inline void dispatch_dims(int d, F&& f) {
  switch (d) {
    case 6:
      f(std::integral_constant<int, 6>{});
      break;
    case 9:
      f(std::integral_constant<int, 9>{});
      break;
    case 12:
      f(std::integral_constant<int, 12>{});
      break;
    case 18:
      f(std::integral_constant<int, 18>{});
      break;
    case 24:
      f(std::integral_constant<int, 24>{});
      break;
    default:
      f(std::integral_constant<int, 0>{});
      break;
  }
}

/// \brief Squared distance with the dimension as template parameter (0: run-time d).
template <int D>
inline float squared_distance_t(const float* a, const float* b, int d) {
  if constexpr (D > 0) {
    (void)d;
    return squared_distance_fixed<D>(a, b);
  } else {
    return squared_distance(a, b, d);
  }
}

}  // namespace search
}  // namespace grainlab
