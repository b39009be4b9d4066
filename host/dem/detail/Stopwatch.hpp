/// \file Stopwatch.hpp
/// \brief Fenced lap timer of the DemEngine phase times (inactive unless profiling).
#pragma once

#include <chrono>

#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace dem {
namespace detail {

/// \brief Lap timer that fences the device before each reading; every lap() is 0 when off.
class Stopwatch {
 public:
  explicit Stopwatch(bool on) : on_(on), last_(on ? now() : 0.0) {}
  /// \brief Seconds since the previous lap (or the construction); 0 when off.
  double lap() {
    if (!on_) return 0.0;
    Kokkos::fence();
    const double t = now(), d = t - last_;
    last_ = t;
    return d;
  }

 private:
  static double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  bool on_;
  double last_;
};

}  // namespace detail
}  // namespace dem
}  // namespace grainlab
