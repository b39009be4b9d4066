/// \file SandGrain.hpp
/// \brief Realistic sand-like grains: a random spherical-harmonic radius field (low
///        degrees: irregularity, high degrees: roughness) stretched affinely to requested
///        aspect ratios, in the spirit of Mollon & Zhao's Fourier-descriptor method;
///        and populations ("granular clones") with requested descriptor statistics.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/morphology/GrainBuilder.hpp"
#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace morphology {

/// \brief One sand grain's targets. elongation = I/L, flatness = S/I of the principal
///        extents (after generation, within ~1%); irregularity and roughness are RMS
///        relative radius deviations of degrees 3-7 and 8-24 before the stretch.
struct SandParameters {
  double d_eq = 1e-3;         ///< volume-equivalent diameter [m]
  double elongation = 0.8;    ///< in [0.3, 1]
  double flatness = 0.8;      ///< in [0.3, 1]
  double irregularity = 0.1;  ///< in [0, 0.3]
  double roughness = 0.02;    ///< in [0, 0.1]
};

/// \brief Population targets: d_eq, elongation and flatness drawn per grain from
///        normal distributions truncated to their valid range (d_eq to [0.25, 4] x mean,
///        elongation and flatness to [0.3, 1]); irregularity and roughness shared.
struct SandPopulation {
  double d_eq_mean = 1e-3, d_eq_std = 0;
  double elongation_mean = 0.8, elongation_std = 0.05;
  double flatness_mean = 0.8, flatness_std = 0.05;
  double irregularity = 0.1, roughness = 0.02;
};

/// \brief One sand grain, reproducible from `seed` (the shape) and opt.seed (the nodes).
LevelSetGrain make_sand_grain(const SandParameters&, uint64_t seed, const BuildOptions&);

/// \brief As make_sand_grain with the name used in error messages (e.g. "grain 17").
LevelSetGrain make_sand_grain(const SandParameters&, uint64_t seed, const BuildOptions&,
                              const std::string& name);

/// \brief Deterministic for any thread count: grain i is seeded from (seed, i) (its node
///        seed from (opt.seed, i)). Generated in parallel with OpenMP over grains.
std::vector<LevelSetGrain> make_sand_population(const SandPopulation&, int count, uint64_t seed,
                                                const BuildOptions&);

/// \brief As above on `threads` OpenMP threads (0: the OpenMP default).
std::vector<LevelSetGrain> make_sand_population(const SandPopulation&, int count, uint64_t seed,
                                                const BuildOptions&, int threads);

/// \brief The per-grain targets make_sand_population draws for grain i (exposed so that
///        tests and provenance can compare requested and obtained descriptors).
SandParameters sand_population_member(const SandPopulation&, uint64_t seed, int index);

}  // namespace morphology
}  // namespace grainlab
