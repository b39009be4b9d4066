/// \file SearchTestSupport.hpp
/// \brief Shared helpers of the search tests: reproducible random points and an
///        independent exact k-nearest reference computed in double precision.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace grainlab {
namespace search_test {

/// \brief Uniform in [0, 1) from a counter (splitmix64), reproducible on every platform.
inline double uniform01(uint64_t seed, uint64_t i) {
  uint64_t x = seed * 0x9E3779B97F4A7C15ull + i + 1;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  x ^= x >> 31;
  return double(x >> 11) * 0x1.0p-53;
}

/// \brief n x d points uniform in [0, 1)^d.
inline std::vector<float> random_points(int64_t n, int d, uint64_t seed) {
  std::vector<float> x(static_cast<size_t>(n * d));
  for (int64_t i = 0; i < n * d; ++i) x[i] = static_cast<float>(uniform01(seed, static_cast<uint64_t>(i)));
  return x;
}

/// \brief Squared distance in double.
inline double sq_dist(const float* a, const float* b, int d) {
  double s = 0.0;
  for (int j = 0; j < d; ++j) {
    const double t = double(a[j]) - double(b[j]);
    s += t * t;
  }
  return s;
}

/// \brief Exact reference: for each query the (squared distance, id) pairs of the k
///        nearest admissible points, ordered by (distance, id), in double precision.
inline std::vector<std::vector<std::pair<double, int64_t>>> naive_knn(
    const std::vector<float>& data, const std::vector<float>& queries, int d, int64_t k,
    const std::function<bool(int64_t, int64_t)>& admissible = {}) {
  const int64_t n = static_cast<int64_t>(data.size()) / d;
  const int64_t nq = static_cast<int64_t>(queries.size()) / d;
  std::vector<std::vector<std::pair<double, int64_t>>> out(static_cast<size_t>(nq));
  for (int64_t q = 0; q < nq; ++q) {
    std::vector<std::pair<double, int64_t>> all;
    for (int64_t i = 0; i < n; ++i)
      if (!admissible || admissible(q, i)) all.emplace_back(sq_dist(&queries[q * d], &data[i * d], d), i);
    const size_t m = std::min(all.size(), static_cast<size_t>(k));
    std::partial_sort(all.begin(), all.begin() + m, all.end());
    all.resize(m);
    out[q] = all;
  }
  return out;
}

}  // namespace search_test
}  // namespace grainlab
