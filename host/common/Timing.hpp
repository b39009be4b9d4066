/// \file Timing.hpp
/// \brief Wall-clock helper for the per-phase timings that solvers and benchmarks report.
#pragma once

#include <chrono>

namespace grainlab {

/// \brief Milliseconds elapsed since t0 (steady clock).
inline double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace grainlab
