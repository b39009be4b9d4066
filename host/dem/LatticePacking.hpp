/// \file LatticePacking.hpp
/// \brief Initial DEM states on a cubic lattice: grains of a morphology library with
///        random orientations at the nodes of a cubic lattice inside a box of six walls
///        (used by `grainlab dem pack` and the DEM benchmark).
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "host/dem/DemTypes.hpp"
#include "host/morphology/LevelSetGrain.hpp"

namespace grainlab {
namespace dem {

/// \brief How a lattice packing picks the morphology of grain k.
enum class LatticeMorphologyChoice {
  Random,  ///< uniform random morphology id (from the seed)
  Cyclic   ///< morphology k mod (number of morphologies)
};

/// \brief Settings of lattice_packing_setup(). Material defaults: the thesis' Table 3.1
///        (k_n 3e4 N/m, k_t 2.7e4 N/m per node, mu 0.4, e 0.6) with quartz-sand density.
struct LatticePackingOptions {
  int grains = 1;  ///< number of grains (>= 1)
  /// \brief Grains per lattice row in x and y; 0: the smallest s with s^3 >= grains
  ///        (27 grains: 3 x 3 x 3). Layers in z: as many as needed.
  int side = 0;
  /// \brief Solid fraction of the initial lattice (mean grain volume / spacing^3). 0: the
  ///        densest lattice whose bounding spheres do not overlap (spacing 2 r_max).
  double fraction = 0;
  /// \brief Accept a fraction whose lattice spacing is below 2 r_max (bounding spheres,
  ///        and possibly grains, overlapping: a compressed start that must be relaxed).
  bool allow_overlap = false;
  uint64_t seed = 1;  ///< orientations (and morphology ids when Random)
  LatticeMorphologyChoice morphology_choice = LatticeMorphologyChoice::Random;
  bool walls = true;           ///< six walls half a spacing outside the outer lattice planes
  Vec3d gravity{0, 0, -9.81};  ///< [m/s^2]
  double global_damping = 0;   ///< [1/s], for settling
  double density = 2500.0;     ///< [kg/m^3]
  double kn = 3.0e4;           ///< [N/m] per node
  double kt = 2.7e4;           ///< [N/m] per node
  double mu = 0.4;             ///< Coulomb friction coefficient
  double restitution = 0.6;    ///< coefficient of restitution
};

/// \brief Lattice geometry of a packing: spacing, grains per side, layers.
struct LatticeGeometry {
  double spacing = 0;   ///< [m]
  int side = 0;         ///< grains per row in x and y
  int layers = 0;       ///< rows in z
  double r_max = 0;     ///< largest bounding radius of the morphologies [m]
  double fraction = 0;  ///< mean grain volume / spacing^3
};

/// \brief Throw grainlab::Error naming the first option out of range (or, without
///        allow_overlap, a fraction too dense for non-overlapping bounding spheres).
LatticeGeometry lattice_geometry(const std::vector<morphology::LevelSetGrain>& morphologies,
                                 const LatticePackingOptions& options);

/// \brief Unit quaternion (w, x, y, z) uniform on SO(3) (normalised 4D Gaussian).
std::array<double, 4> random_unit_quaternion(std::mt19937_64& rng);

/// \brief One specimen of options.grains grains, row by row (x fastest, then y, then z)
///        on a cubic lattice with origin at 0, one material "sand", optional box walls
///        (material 0), gravity and global damping on specimen 0. Orientations are drawn
///        from std::mt19937_64(seed), one random_unit_quaternion per grain in order;
///        Random morphology ids from a second generator std::mt19937_64(seed + 1).
///        Without allow_overlap, asserts that no two bounding spheres and no bounding
///        sphere and wall overlap (throws grainlab::Error naming the grains otherwise).
DemSetup lattice_packing_setup(const std::vector<morphology::LevelSetGrain>& morphologies,
                               const LatticePackingOptions& options);

}  // namespace dem
}  // namespace grainlab
