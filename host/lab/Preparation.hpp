/// \file Preparation.hpp
/// \brief Initial DEM setups of the lab's preparation stages: random non-overlapping
///        insertion into a wall box (InsertStage) and the pluviation column above a square
///        container (PluviateStage). Both give one specimen in a closed box of six
///        frictionless walls (docs/lab.md, "Preparation").
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "host/dem/DemTypes.hpp"
#include "host/lab/LabStages.hpp"
#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace lab {

/// \brief What a lab specimen is made of.
struct LabInputs {
  std::vector<morphology::LevelSetGrain> morphologies;  ///< the library (grains draw morphologies uniformly)
  dem::DemMaterial material;  ///< grain material (material 0); walls: material 1, its frictionless copy
  uint64_t seed = 1;     ///< positions, orientations, morphology choice
  dem::DemConfig config;      ///< engine settings (time step, skin, interpolation, ...)
};

/// \brief Index of the grain material and of the (frictionless) wall material in lab setups.
constexpr int kLabGrainMaterial = 0;
constexpr int kLabWallMaterial = 1;

/// \brief Mean volume-equivalent diameter cbrt(6 V / pi) of the grains of a setup [m]
///        (of specimen `specimen` only when >= 0).
double mean_grain_diameter(const dem::DemSetup& setup, const std::vector<morphology::LevelSetGrain>& morphologies,
                           int specimen = -1);

/// \brief Total grain volume of a setup [m^3] (of specimen `specimen` only when >= 0).
double total_grain_volume(const dem::DemSetup& setup, const std::vector<morphology::LevelSetGrain>& morphologies,
                          int specimen = -1);

/// \brief Random sequential insertion: grains (uniform random morphology and orientation
///        from `in.seed`) at uniformly random centres at least their bounding radius inside
///        the box, rejected while they overlap an earlier one (insertion_place_free:
///        bounding spheres, and level sets for elongated grains, whose centres are inset
///        by half their short extent with every surface node inside the box). Six walls on
///        the box faces (box from 0 to `stage.box`, or a cube of volume N V_mean /
///        solid_fraction). No gravity. Throws grainlab::Error naming the stage when
///        `max_attempts` are used up (with the number placed) or the box is too small.
dem::DemSetup insertion_setup(const LabInputs& in, const InsertStage& stage, const std::string& name);

/// \brief Whether a grain of morphology `m` at `x` is free of the grains placed so far
///        (random sequential insertion, wall-bounded and periodic): bounding spheres first,
///        which decide alone for two grains that fill them (spheres); where an elongated
///        grain's bounding sphere overlaps a placed grain's, the level sets decide
///        (morphology::level_sets_overlap) at `orientation` when `oriented` is set, else
///        at one drawn by `draw` into `orientation` (and `oriented` set). `image` maps a centre difference to the one
///        tested (identity in a box, the minimum image in a periodic cell).
bool insertion_place_free(const std::vector<morphology::LevelSetGrain>& morphologies,
                          const std::vector<dem::DemGrain>& placed, int m, const Vec3d& x,
                          const std::function<Vec3d(const Vec3d&)>& image,
                          const std::function<std::array<double, 4>()>& draw, std::array<double, 4>& orientation,
                          bool& oriented);

/// \brief Pluviation column: a square container [0, W]^2 in x, y (W = stage.width, or
///        cbrt(N V_mean / 0.6)) with its floor at z = 0; grains on staggered layers of
///        m x m sites (2.1 r_max apart, every other layer shifted by half a site, layers
///        1.6 r_max apart, random offsets up to 0.05 r_max: bounding spheres never overlap;
///        random morphology and orientation) from the floor up, with velocity
///        -sqrt(2 g h) e_z (h = drop_height: the fall from that height is not simulated,
///        its impact speed is); layer spacing max(1.6 r_max, v_feed m^2 / rate) with
///        v_feed = max(sqrt(2 g h), sqrt(2 g r_max)) (rate 0: the smallest, all grains at
///        once). Lateral walls on the container sides, the top wall 2 r_max above the
///        highest grain centre; gravity -g e_z.
dem::DemSetup pluviation_setup(const LabInputs& in, const PluviateStage& stage, const std::string& name);

}  // namespace lab
}  // namespace grainlab
