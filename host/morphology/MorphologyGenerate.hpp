/// \file MorphologyGenerate.hpp
/// \brief One description of a generated morphology library (kind, count, seed, size
///        and shape parameters), its validation and the generator shared by
///        `grainlab grains generate` and the lab recipes' [morphology] table.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace morphology {

/// \brief What to generate. Defaults: 100 sand grains, 1 mm, 40 cells per diameter, 500 nodes.
struct MorphologySpec {
  std::string kind = "sand";  ///< sphere | ellipsoid | superellipsoid | polyhedron | sand
  int count = 100;
  uint64_t seed = 1;
  double cells_per_diameter = 40;
  int nodes = 500;
  double diameter = 1e-3;         ///< volume-equivalent diameter [m]
  double diameter_std = 0;        ///< [m]
  std::vector<double> radii;      ///< ellipsoid / superellipsoid semi-axes (rescaled to diameter)
  std::vector<double> exponents;  ///< superellipsoid e1, e2
  int vertices = 20;              ///< random convex polyhedron
  double elongation = 0.8, elongation_std = 0.05;
  double flatness = 0.8, flatness_std = 0.05;
  double irregularity = 0.1, roughness = 0.02;
};

/// \brief Names a key of the spec in error messages, given its snake_case name
///        (the CLI says "--cells-per-diameter", a recipe "[morphology] key 'cells_per_diameter'").
using SpecKeyName = std::function<std::string(const std::string& snake_case)>;

/// \brief The most morphologies one library may be generated with.
constexpr int kMaxMorphologies = 1000000;

/// \brief Throw grainlab::Error naming the key (through `key`) of the first value out of
///        its range (the range in the message), or refusing a spec whose estimated memory
///        exceeds what this machine has available.
void validate_morphology_spec(const MorphologySpec& spec, const SpecKeyName& key);

/// \brief Validate, then generate spec.count morphologies (deterministic in the seed).
std::vector<LevelSetGrain> generate_morphologies(const MorphologySpec& spec, const SpecKeyName& key);

}  // namespace morphology
}  // namespace grainlab
