/// \file PeriodicLab.hpp
/// \brief Loading paths of a periodic specimen (docs/lab-periodic.md): a specimen builder
///        (random non-overlapping insertion into a cubic periodic cell), and a driver that
///        steps a DemEngine under mixed cell control (host/dem/PeriodicServo.hpp) with the
///        Love-Weber stress of the periodic assembly from a Homogenizer: isotropic
///        compression / unloading, simple shear cycles at constant normal stress, drained
///        triaxial compression. Every path reports samples (strain from the cell, stress,
///        p, q, void ratio, energies, the stress work) to an observer, with a progress line.
///        The templates are defined in host/lab/detail/PeriodicLab*.hpp and compiled once
///        per enabled backend in host/lab/PeriodicLab.cpp (explicit instantiation;
///        `extern template` below).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "host/common/Error.hpp"
#include "host/common/Progress.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/dem/DemSetup.hpp"
#include "host/dem/PeriodicServo.hpp"
#include "host/dem/PeriodicStrain.hpp"
#include "host/homog/Homogenizer.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace lab {

/// \brief Random periodic specimen: grains of random morphology (uniform over the
///        library) and random orientation, inserted one by one at uniformly random points
///        of a cubic periodic cell where they overlap no other grain (minimum image;
///        insertion_place_free, host/lab/Preparation.hpp), at rest.
struct PeriodicSpecimenOptions {
  int grains = 27;
  double solid_fraction = 0.3;  ///< sum of grain volumes / cell volume (random insertion jams near 0.38)
  dem::DemMaterial material;         ///< grain material (thesis Table 3.1 defaults in DemMaterial)
  uint64_t seed = 1;
  int attempts_per_grain = 20000;  ///< random trial points before giving up
  double dt_safety = 0.1;          ///< DemConfig::dt_safety of the setup
};

/// \brief DemSetup of one periodic specimen (cell at the origin, L = 0). Throws naming the
///        grain when no free place is found (lower solid_fraction) or when the cell is
///        thinner than the engine allows.
dem::DemSetup periodic_random_setup(const std::vector<morphology::LevelSetGrain>& morphologies,
                               const PeriodicSpecimenOptions& opt);

/// \brief One sample of a periodic loading path.
struct PeriodicSample {
  int64_t step = 0;            ///< engine steps
  double time = 0;             ///< simulated time [s]
  dem::Mat3d strain{};              ///< eps = sym(F) - I since the lab's reference cell
  dem::Mat3d deformation{};         ///< F = h h0^-1
  dem::Mat3d stress{};              ///< Love-Weber stress, full tensor [Pa] (tension positive)
  dem::Mat3d rate{};                ///< cell velocity gradient L of the last step [1/s]
  double pressure = 0;         ///< p = -tr(sigma)/3 [Pa]
  double deviatoric = 0;       ///< q [Pa]
  double void_ratio = 0;       ///< V / V_solid - 1
  double volume = 0;           ///< det h [m^3]
  double coordination = 0;     ///< Z
  double inertial_number = 0;  ///< max_ij |L_ij| d sqrt(rho / p)
  /// \brief Cumulative stress work sum V sigma : L dt since the lab was made
  ///        (trapezoidal over steps) [J].
  double stress_work = 0;
  /// \brief Thermodynamic residual since the lab was made (thesis Eq. 4.23):
  ///        stress_work - (dA + dD + dK), with dA the change of the stored contact energy,
  ///        dD of the frictional, contact- and background-damping dissipation, dK of the
  ///        kinetic energy [J] (docs/lab-periodic.md, "Thermodynamic check").
  double work_residual = 0;
  dem::DemEnergyReport energy;  ///< DemEngine::energies() of the specimen
};

/// \brief Called with every sample (every `observe_every` steps and at path ends).
using PeriodicObserver = std::function<void(const PeriodicSample&)>;

/// \brief Settings of a PeriodicLab.
struct PeriodicLabSettings {
  dem::PeriodicServoSettings servo;  ///< gain, inertial-number bound, d, rho
  int specimen = 0;
  int stiffness_interval = 10;     ///< steps between affine-stiffness estimates (dem::cell_response)
  double stress_tolerance = 0.01;  ///< relative tolerance of "target reached" (of the largest |target|)
  int settle_steps = 200;          ///< consecutive steps within tolerance that end a stress-target stage
  int observe_every = 1;           ///< sample interval for the observer [steps]
  bool progress = true;            ///< progress line on stderr
};

/// \brief Outcome of a path stage.
struct PeriodicPathResult {
  int64_t steps = 0;               ///< steps taken in the stage
  bool reached = false;            ///< its end criterion was met (else max_steps ran out)
  double max_inertial_number = 0;  ///< largest I over the stage
  PeriodicSample last;             ///< state at the end
};

/// \brief Drives the periodic specimen `settings.specimen` of an engine (the other
///        specimens of a batch are stepped with their L unchanged). Needs every specimen
///        of the engine to be periodic (regions_periodic_cells).
template <class ExecSpace>
class PeriodicLab {
 public:
  using Engine = dem::DemEngine<ExecSpace>;

  /// \brief Reference cell h0 = the current cell; stress work starts at 0.
  PeriodicLab(Engine& engine, const PeriodicLabSettings& settings);

  /// \brief Make the current cell the strain reference h0.
  void set_reference_cell();
  /// \brief Measure the stress and the affine stiffness again after a change of the
  ///        engine's material friction (DemEngine::set_material_friction: K_t is 0 without
  ///        friction). Reference cell and stress work are kept.
  void reload_contact_laws();
  /// \brief Settings (mutable: e.g. a faster inertial-number bound for preparation).
  PeriodicLabSettings& settings() { return settings_; }
  /// \brief Homogenized state of the specimen at the engine's last evaluation.
  const homog::MicroState& micro_state() const { return state_; }
  /// \brief Cumulative stress work sum V sigma : L dt [J].
  double stress_work() const { return work_; }
  /// \brief Current affine stiffness estimate.
  const dem::CellStiffness& stiffness() const { return stiff_; }

  /// \brief The current sample (energies included).
  PeriodicSample sample() const;

  /// \brief Inertial number max_ij |L_ij| d sqrt(rho / p) (p floored at 1e-12 Pa).
  double inertial_number(const dem::Mat3d& L, double pressure) const;

  /// \brief One controlled step: servo command from the current stress, L set on the
  ///        engine, one engine step, new stress, stress work (trapezoidal). Returns the command.
  dem::PeriodicServoCommand step(const dem::CellControl& control);

  /// \brief Run `control` until `stop(sample)` (checked every step on a sample without
  ///        energies) or max_steps; observer every observe_every steps and at the end.
  PeriodicPathResult run(const dem::CellControl& control, int64_t max_steps,
                         const std::function<bool(const PeriodicSample&)>& stop, const std::string& label,
                         const PeriodicObserver& observer = {});

  /// \brief Servo `control` until every stress-controlled component is within
  ///        stress_tolerance (of the largest |target|) of its target for settle_steps
  ///        consecutive steps, or max_steps.
  PeriodicPathResult hold(const dem::CellControl& control, int64_t max_steps, const std::string& label,
                          const PeriodicObserver& observer = {});

  /// \brief Isotropic compression (or unloading) to `pressure` [Pa], then hold (hold()).
  PeriodicPathResult isotropic(double pressure, int64_t max_steps, const PeriodicObserver& observer = {});

  /// \brief Simple shear cycle at constant normal stress sigma_yy = -normal_pressure:
  ///        shear rate L_xy = +rate until F_xy >= gamma_max, then -rate back to F_xy <= 0.
  ///        rate <= 0: the inertial-number cap. Returns the result of the return half.
  PeriodicPathResult simple_shear_cycle(double gamma_max, double normal_pressure, double rate,
                                        int64_t max_steps, const PeriodicObserver& observer = {});

  /// \brief Periodic drained triaxial compression: L_zz = -rate (rate <= 0: the cap)
  ///        until -eps_zz >= axial_strain, lateral stresses held at -lateral_pressure.
  PeriodicPathResult triaxial(double lateral_pressure, double axial_strain, double rate, int64_t max_steps,
                              const PeriodicObserver& observer = {});

 private:
  static dem::Mat3d to_mat(const homog::Sym6& s) { return {s[0], s[5], s[4], s[5], s[1], s[3], s[4], s[3], s[2]}; }
  static std::string fmt(double x);
  std::string status_line(const PeriodicSample& p) const;
  /// \brief Sample without the energy reduction (for stop criteria and progress).
  PeriodicSample light_sample() const;
  /// \brief V sigma : L at the current state [W].
  double stress_power(const dem::Mat3d& L) const;
  void measure();
  void update_stiffness();

  Engine& engine_;
  PeriodicLabSettings settings_;
  homog::Homogenizer<ExecSpace> homog_;
  homog::MicroState state_;
  dem::CellStiffness stiff_;
  dem::DemEnergyReport energy0_;
  dem::Mat3d h0_{};
  double work_ = 0;
  int since_stiffness_ = 0;
};

/// \brief Isotropic consolidation of a (freshly inserted) periodic specimen to `pressure`:
///        first with the faster bound `preparation_inertial_number` and the rate cap's
///        pressure floor raised to `pressure` (a loose specimen has no pressure to scale
///        the cap with), then with `settings.servo` (I <= 1e-3 by default) until the
///        stresses are within settings.stress_tolerance for settings.settle_steps steps.
///        Each stage runs at most max_steps. Returns the second stage's result (steps: both).
template <class ExecSpace>
PeriodicPathResult consolidate_periodic_specimen(dem::DemEngine<ExecSpace>& engine,
                                                 const PeriodicLabSettings& settings, double pressure,
                                                 double preparation_inertial_number, int64_t max_steps,
                                                 const PeriodicObserver& observer = {});

#define GRAINLAB_PERIODIC_LAB_EXTERN(Space)                                \
  extern template class PeriodicLab<Space>;                                \
  extern template PeriodicPathResult consolidate_periodic_specimen<Space>( \
      dem::DemEngine<Space>&, const PeriodicLabSettings&, double, double, int64_t, const PeriodicObserver&);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_PERIODIC_LAB_EXTERN)
#undef GRAINLAB_PERIODIC_LAB_EXTERN

}  // namespace lab
}  // namespace grainlab
