/// \file LabStages.hpp
/// \brief The in-silico laboratory's stage descriptions (specimen preparation and loading
///        paths on a cubical specimen in six frictionless servo-controlled walls) and the
///        per-sample record a stage hands to its observer. Parsed from recipes
///        (host/app/lab/LabRecipe.hpp, docs/formats/lab-recipe.md); executed by
///        host/lab/LabSession.hpp (LabSession::run).
///
/// Conventions: SI units; stress tension positive inside the code, but every key named
/// `*pressure*` is a compressive magnitude (> 0); strain extension positive, but
/// `axial_strain` of a compression stage is the compressive (shortening) magnitude (> 0).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "host/morphology/VecMath.hpp"

namespace grainlab {
namespace lab {

/// \brief When a specimen counts as in static equilibrium (checked every `check_every`
///        steps): unbalanced-force ratio (mean |net force on a grain| over mean |contact
///        force|) and kinetic-energy ratio (kinetic energy over stored elastic energy)
///        both below their bounds, and, under stress control, every controlled axis within
///        `stress_tolerance` (relative) of its target.
struct EquilibriumCriteria {
  double unbalanced_force_ratio = 1e-2;
  double kinetic_energy_ratio = 1e-4;
  double stress_tolerance = 1e-2;
  int check_every = 200;   ///< steps
  double max_time = 0.05;  ///< simulated seconds before the stage gives up (reported, not fatal)
};

/// \brief Random non-overlapping insertion (bounding spheres) of `grains` grains with
///        random orientations and morphologies into a box of side lengths `box` [m]
///        (0 entries: a cube sized for `solid_fraction`), then a settle under the walls.
struct InsertStage {
  int grains = 0;
  std::array<double, 3> box{0, 0, 0};
  double solid_fraction = 0.2;  ///< of the insertion box when `box` is not given
  int max_attempts = 100000;
};

/// \brief Dry pluviation (thesis Fig. 3.3): grains rain into a square container of
///        lateral size `width` [m] (0: sized for `grains` at a 0.6 final packing fraction
///        and a height/width ratio 1). They start from random non-overlapping places in a
///        column above the container with the downward velocity sqrt(2 g drop_height) of a
///        fall from `drop_height` [m]; `rate` [grains/s] sets how fast the column is fed
///        (the column's spacing). Gravity g along -z. Ends when the deposit satisfies
///        `equilibrium`.
struct PluviateStage {
  int grains = 0;
  double width = 0;
  double drop_height = 0.0;  ///< [m], 0: pluviation from zero height (loosest)
  double rate = 0;           ///< [grains/s], 0: all at once
  double gravity = 9.81;     ///< [m/s^2]
  double friction = -1;      ///< inter-particle mu during the stage (< 0: the material's)
  /// \brief Background damping [1/s] switched on once the column has landed, to settle
  ///        the deposit quickly (< 0: 0.01 sqrt(k_n / m) of the mean grain).
  double settle_damping = -1;
  EquilibriumCriteria equilibrium;
};

/// \brief Isotropic consolidation (or unloading) to `pressure` [Pa, > 0] on all six walls
///        by the servo, then hold until `equilibrium`. Gravity is switched off. A
///        temporary `friction` (>= 0, not the material's) holds only during the first
///        hold: the material's friction is then restored and the specimen held to
///        `equilibrium` again, and the stage reports that state.
///        Target void ratio (`target_void_ratio` > 0, wall-bounded and periodic runs): the
///        inter-particle friction of the consolidation is searched (bracketing secant,
///        Illinois variant, on `friction_range`, by default [0, material mu]: a higher
///        consolidation friction lets the structure collapse when the material's is
///        restored, so the void ratio after it no longer grows) over repeated consolidations from the
///        same start state, each followed by the restore of the material's friction and
///        a hold to `equilibrium`, until the void ratio after it is within
///        `void_ratio_tolerance` of the target (void ratio grows monotonically with the
///        friction of the consolidation: frictional contacts hold a looser structure).
///        The closest trial is then run again as the stage's result (docs/lab.md).
struct ConsolidateStage {
  double pressure = 0;
  double friction = -1;  ///< inter-particle mu during the stage (< 0: the material's)
  double inertial_number = 1e-3;
  EquilibriumCriteria equilibrium;
  double target_void_ratio = 0;        ///< > 0: search the friction for this void ratio
  double void_ratio_tolerance = 0.01;  ///< |e - target| accepted (absolute)
  std::array<double, 2> friction_range{
      0, -1};          ///< friction bracket of the search (upper < 0: the material's mu)
  int max_trials = 8;  ///< consolidations of the search (at least the 2 ends)
};

/// \brief Axisymmetric compression along z at a strain rate from the inertial-number bound
///        until `axial_strain` (compressive magnitude) is reached. Drained: both lateral
///        axes servo-held at `lateral_pressure` [Pa] (0: the mean lateral pressure at the
///        start). Constant volume ("undrained"): lateral walls move so that the box
///        volume stays constant. `unload_to` >= 0: afterwards unload the axial stress to
///        this stress ratio q/p (0: isotropic) at the same rate.
struct TriaxialStage {
  double axial_strain = 0.1;
  double lateral_pressure = 0;
  bool constant_volume = false;
  double inertial_number = 1e-3;
  int64_t sample_every = 0;  ///< steps between observer samples (0: every 1e-4 of axial strain)
  double unload_to = -1;     ///< stress ratio q/p to unload to after loading (< 0: no unloading)
};

/// \brief Stress probe from the current state: servo the three principal wall stresses
///        along the direction `direction` (dsigma_xx, dsigma_yy, dsigma_zz; normalised; a
///        compressive increment is negative, tension-positive convention) by `magnitude`
///        [Pa] of Euclidean stress-increment norm, hold to `equilibrium`, then, when
///        `unload`, return along the same path to the start stress and hold again.
struct ProbeStage {
  std::array<double, 3> direction{0, 0, -1};
  double magnitude = 0;
  bool unload = true;
  double inertial_number = 1e-3;
  EquilibriumCriteria equilibrium;
};

/// \brief Simple shear of a periodic cell in the x-y plane (L_xy prescribed at the
///        inertial-number cap) at constant normal stress sigma_yy = -normal_pressure [Pa]
///        (0: the current sigma_yy) to the shear strain F_xy = `shear_strain`, then, when
///        `reverse`, back to F_xy = 0 (host/lab/PeriodicLab.hpp). Periodic runs only.
struct SimpleShearStage {
  double shear_strain = 0.01;
  double normal_pressure = 0;
  bool reverse = false;
  double inertial_number = 1e-3;
  int64_t sample_every = 0;  ///< steps between observer samples (0: every 1e-4 of shear strain)
};

/// \brief Hold the current wall stresses (or positions) for `time` [s] of simulated time.
struct HoldStage {
  double time = 0;
  bool stress_control = true;  ///< false: walls fixed
  double pressure = 0;  ///< > 0: hold this isotropic pressure [Pa] instead of the current wall stresses
};

/// \brief One stage of a recipe.
using Stage = std::variant<InsertStage, PluviateStage, ConsolidateStage, TriaxialStage, ProbeStage, HoldStage,
                           SimpleShearStage>;

/// \brief What a stage reports at every sample (boundary measures from the walls).
struct LabSample {
  std::string stage;           ///< stage name (recipe's `name`, else the type)
  int64_t step = 0;            ///< engine step
  double time = 0;             ///< simulated time [s]
  Vec3d box{0, 0, 0};          ///< current wall-to-wall lengths x, y, z [m]
  Vec3d strain{0, 0, 0};       ///< boundary strain eps_ii = (L - L_ref) / L_ref, extension +
  Vec3d wall_stress{0, 0, 0};  ///< sigma_ii from wall forces / current areas [Pa], tension +
  double p = 0, q = 0;         ///< from wall_stress (p = -tr/3, q = sqrt(3/2 s:s))
  double void_ratio = 0;       ///< box volume / grain volume - 1
  double inertial_number = 0;  ///< current |eps_dot| d sqrt(rho / p)
  double unbalanced_force_ratio = 0;
  double kinetic_energy_ratio = 0;
};

/// \brief How a stage ended.
struct StageReport {
  std::string stage;
  int64_t steps = 0;
  double sim_time = 0, wall_seconds = 0;
  bool equilibrium_met = false;  ///< for stages with EquilibriumCriteria
  LabSample final_sample;
  std::string summary;             ///< one line: what was reached (and, if not, how far off)
  double max_inertial_number = 0;  ///< largest inertial number of the stage's steps
  std::vector<LabSample>
      milestones;  ///< ProbeStage: end of loading, end of unloading; TriaxialStage: peak q/p
};

}  // namespace lab
}  // namespace grainlab
