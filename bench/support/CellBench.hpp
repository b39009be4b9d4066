/// \file CellBench.hpp
/// \brief The periodic unit cell of the batch benchmarks (bench/bench_cells,
///        bench/bench_campaign): sand-like grains inserted at random into a periodic cell
///        (solid fraction 0.1) and compressed isotropically at a constant cell strain rate
///        to a given solid fraction with background damping, then left to settle.
#pragma once

#include <cstdint>
#include <vector>

#include "host/dem/DemEngineState.hpp"
#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace bench {

/// \brief Options of the prepared cell.
struct CellBenchSpecimen {
  int grains = 500;           ///< grains of the cell
  double fraction = 0.5;      ///< solid fraction after the compression
  int compress_steps = 4000;  ///< steps of the compression (then a quarter of them to settle)
  uint64_t seed = 1;          ///< insertion seed
};

/// \brief The prepared cell, on Kokkos' default execution space.
dem::DemEngineState prepared_periodic_cell(const CellBenchSpecimen& o,
                                           const std::vector<morphology::LevelSetGrain>& morphologies);

}  // namespace bench
}  // namespace grainlab
