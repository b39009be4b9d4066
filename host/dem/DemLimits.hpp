/// \file DemLimits.hpp
/// \brief Up-front memory estimate of a DEM batch from its inputs (grains, surface nodes,
///        history slots), checked against the memory available before anything is
///        allocated (host/common/Limits.hpp). The estimate is an order of magnitude, meant
///        to refuse absurd sizes (2e9 grains) with a clear message rather than to budget a
///        run: per grain its state, neighbour lists and broad phase (kDemBytesPerGrain), and
///        about kDemPairsPerGrain candidate pairs each with `history_slots` tangential
///        history slots.
#pragma once

#include <cstdint>
#include <string>

#include "host/common/Limits.hpp"

namespace grainlab {
namespace dem {

constexpr double kDemBytesPerGrain = 1024.0;
constexpr double kDemPairsPerGrain = 16.0;
constexpr double kDemBytesPerHistorySlot = 48.0;

/// \brief Estimated bytes of a batch of `grains` grains with `history_slots` slots per pair.
inline double estimate_dem_bytes(double grains, double history_slots) {
  return grains * (kDemBytesPerGrain + kDemPairsPerGrain * (16.0 + history_slots * kDemBytesPerHistorySlot));
}

/// \brief Refuses `grains` grains when their estimate exceeds the memory available:
///        "<what> = N grains needs about X of memory; this machine has Y available".
inline void require_dem_memory(double grains, double history_slots, const std::string& what) {
  require_memory(estimate_dem_bytes(grains, history_slots), cat(what, " = ", grains, " grains"));
}

}  // namespace dem
}  // namespace grainlab
