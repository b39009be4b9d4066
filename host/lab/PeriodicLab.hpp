/// \file PeriodicLab.hpp
/// \brief Loading paths of a periodic specimen (docs/lab-periodic.md): a specimen builder
///        (random non-overlapping insertion into a cubic periodic cell), and a driver that
///        steps a DemEngine under mixed cell control (host/dem/PeriodicServo.hpp) with the
///        Love-Weber stress of the periodic assembly from a Homogenizer: isotropic
///        compression / unloading, simple shear cycles at constant normal stress, drained
///        triaxial compression. Every path reports samples (strain from the cell, stress,
///        p, q, void ratio, energies, the stress work) to an observer, with a progress line.
#pragma once

#include <algorithm>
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

namespace grainlab {
namespace lab {

/// \brief Random periodic specimen: grains of random morphology (uniform over the
///        library) and random orientation, inserted one by one at uniformly random points
///        of a cubic periodic cell where their bounding spheres overlap no other grain's
///        (minimum image), at rest.
struct PeriodicSpecimenOptions {
  int grains = 27;
  double solid_fraction = 0.3;  ///< sum of grain volumes / cell volume (random insertion jams near 0.38)
  DemMaterial material;         ///< grain material (thesis Table 3.1 defaults in DemMaterial)
  uint64_t seed = 1;
  int attempts_per_grain = 20000;  ///< random trial points before giving up
  double dt_safety = 0.1;          ///< DemConfig::dt_safety of the setup
};

/// \brief DemSetup of one periodic specimen (cell at the origin, L = 0). Throws naming the
///        grain when no free place is found (lower solid_fraction) or when the cell is
///        thinner than the engine allows.
DemSetup periodic_random_setup(const std::vector<LevelSetGrain>& morphologies,
                               const PeriodicSpecimenOptions& opt);

/// \brief One sample of a periodic loading path.
struct PeriodicSample {
  int64_t step = 0;            ///< engine steps
  double time = 0;             ///< simulated time [s]
  Mat3d strain{};              ///< eps = sym(F) - I since the lab's reference cell
  Mat3d deformation{};         ///< F = h h0^-1
  Mat3d stress{};              ///< Love-Weber stress, full tensor [Pa] (tension positive)
  Mat3d rate{};                ///< cell velocity gradient L of the last step [1/s]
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
  DemEnergyReport energy;  ///< DemEngine::energies() of the specimen
};

/// \brief Called with every sample (every `observe_every` steps and at path ends).
using PeriodicObserver = std::function<void(const PeriodicSample&)>;

/// \brief Settings of a PeriodicLab.
struct PeriodicLabSettings {
  PeriodicServoSettings servo;  ///< gain, inertial-number bound, d, rho
  int specimen = 0;
  int stiffness_interval = 10;     ///< steps between affine-stiffness estimates (host copy of the contacts)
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
  using Engine = DemEngine<ExecSpace>;

  /// \brief Reference cell h0 = the current cell; stress work starts at 0.
  PeriodicLab(Engine& engine, const PeriodicLabSettings& settings)
      : engine_(engine), settings_(settings), homog_(engine, regions_periodic_cells(engine)) {
    const int s = settings.specimen;
    require(s >= 0 && s < engine.n_specimens(), "PeriodicLab: specimen ", s, " out of range (",
            engine.n_specimens(), ")");
    require(engine.cell(s).periodic, "PeriodicLab: specimen ", s, " is not periodic");
    require(settings.stiffness_interval >= 1, "PeriodicLab: stiffness_interval must be >= 1, got ",
            settings.stiffness_interval);
    require(settings.observe_every >= 1, "PeriodicLab: observe_every must be >= 1, got ",
            settings.observe_every);
    const auto vol = grain_volumes(engine);
    const auto gh = engine.grains_to_host();
    mass_.resize(vol.size());
    for (size_t g = 0; g < vol.size(); ++g)
      mass_[g] = vol[g] * engine.setup().materials[gh.material[g]].density;
    law_ = dem_law_table(engine.setup());
    set_reference_cell();
    measure();
    update_stiffness();
    energy0_ = engine.energies()[s];
  }

  /// \brief Make the current cell the strain reference h0.
  void set_reference_cell() {
    const PeriodicCell& c = engine_.cell(settings_.specimen);
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) h0_[3 * r + k] = c.h[r][k];
  }
  /// \brief Re-read the contact laws of the engine's setup after a change of the
  ///        engine's material friction (DemEngine::set_material_friction): the affine
  ///        stiffness (K_t is 0 without friction). The homogenizer reads the engine's laws
  ///        itself. Reference cell and stress work are kept.
  void reload_contact_laws() {
    law_ = dem_law_table(engine_.setup());
    measure();
    update_stiffness();
  }
  /// \brief Settings (mutable: e.g. a faster inertial-number bound for preparation).
  PeriodicLabSettings& settings() { return settings_; }
  /// \brief Homogenized state of the specimen at the engine's last evaluation.
  const MicroState& micro_state() const { return state_; }
  /// \brief Cumulative stress work sum V sigma : L dt [J].
  double stress_work() const { return work_; }
  /// \brief Current affine stiffness estimate.
  const CellStiffness& stiffness() const { return stiff_; }

  /// \brief The current sample (energies included).
  PeriodicSample sample() const {
    PeriodicSample p = light_sample();
    p.energy = engine_.energies()[settings_.specimen];
    const auto change = [](const DemEnergyReport& a, const DemEnergyReport& b) {
      return (b.elastic - a.elastic) + (b.kinetic() - a.kinetic()) + (b.friction - a.friction) +
             (b.contact_damping - a.contact_damping) + (b.global_damping - a.global_damping);
    };
    p.work_residual = work_ - change(energy0_, p.energy);
    return p;
  }

  /// \brief Inertial number max_ij |L_ij| d sqrt(rho / p) (p floored at 1e-12 Pa).
  double inertial_number(const Mat3d& L, double pressure) const {
    double m = 0;
    for (double x : L) m = std::max(m, std::fabs(x));
    return m * settings_.servo.diameter * std::sqrt(settings_.servo.density / std::max(pressure, 1e-12));
  }

  /// \brief One controlled step: servo command from the current stress, L set on the
  ///        engine, one engine step, new stress, stress work (trapezoidal). Returns the command.
  PeriodicServoCommand step(const CellControl& control) {
    const int s = settings_.specimen;
    if (since_stiffness_ >= settings_.stiffness_interval) update_stiffness();
    PeriodicServoInput in;
    in.stress = to_mat(symmetric_part(state_.stress));
    in.stiffness = stiff_;
    in.dt = engine_.dt();
    const PeriodicServoCommand cmd = periodic_servo_command(control, settings_.servo, in);
    engine_.set_cell_velocity_gradient(s, cmd.rate);
    const double p0 = stress_power(cmd.rate);
    engine_.step();
    measure();
    work_ += 0.5 * engine_.dt() * (p0 + stress_power(cmd.rate));
    ++since_stiffness_;
    return cmd;
  }

  /// \brief Run `control` until `stop(sample)` (checked every step on a sample without
  ///        energies) or max_steps; observer every observe_every steps and at the end.
  PeriodicPathResult run(const CellControl& control, int64_t max_steps,
                         const std::function<bool(const PeriodicSample&)>& stop, const std::string& label,
                         const PeriodicObserver& observer = {}) {
    require(max_steps >= 0, "PeriodicLab::run: max_steps must be >= 0, got ", max_steps);
    PeriodicPathResult res;
    Progress progress(label, max_steps);
    if (observer) observer(sample());
    for (int64_t k = 0; k < max_steps; ++k) {
      step(control);
      ++res.steps;
      const PeriodicSample quick = light_sample();
      res.max_inertial_number = std::max(res.max_inertial_number, quick.inertial_number);
      if (observer && res.steps % settings_.observe_every == 0) observer(sample());
      if (settings_.progress) progress.update(res.steps, engine_.time(), status_line(quick));
      if (stop && stop(quick)) {
        res.reached = true;
        break;
      }
    }
    res.last = sample();
    if (observer && res.steps % settings_.observe_every != 0) observer(res.last);
    if (settings_.progress) progress.finish(status_line(res.last));
    return res;
  }

  /// \brief Servo `control` until every stress-controlled component is within
  ///        stress_tolerance (of the largest |target|) of its target for settle_steps
  ///        consecutive steps, or max_steps.
  PeriodicPathResult hold(const CellControl& control, int64_t max_steps, const std::string& label,
                          const PeriodicObserver& observer = {}) {
    double scale = 0;
    for (const auto& c : control)
      if (c.mode == CellControlMode::Stress) scale = std::max(scale, std::fabs(c.target));
    int inside = 0;
    const auto stop = [&](const PeriodicSample& p) {
      const Sym6 sym = symmetric_part(p.stress);
      const Mat3d m = to_mat(sym);
      bool ok = true;
      for (int q = 0; q < 9; ++q)
        if (control[q].mode == CellControlMode::Stress)
          ok = ok && std::fabs(m[q] - control[q].target) <= settings_.stress_tolerance * scale;
      inside = ok ? inside + 1 : 0;
      return inside >= settings_.settle_steps;
    };
    return run(control, max_steps, stop, label, observer);
  }

  /// \brief Isotropic compression (or unloading) to `pressure` [Pa], then hold (hold()).
  PeriodicPathResult isotropic(double pressure, int64_t max_steps, const PeriodicObserver& observer = {}) {
    require(pressure > 0 && std::isfinite(pressure), "PeriodicLab::isotropic: pressure must be > 0, got ",
            pressure);
    return hold(cell_control_isotropic(pressure), max_steps, "isotropic p=" + fmt(pressure), observer);
  }

  /// \brief Simple shear cycle at constant normal stress sigma_yy = -normal_pressure:
  ///        shear rate L_xy = +rate until F_xy >= gamma_max, then -rate back to F_xy <= 0.
  ///        rate <= 0: the inertial-number cap. Returns the result of the return half.
  PeriodicPathResult simple_shear_cycle(double gamma_max, double normal_pressure, double rate,
                                        int64_t max_steps, const PeriodicObserver& observer = {}) {
    require(gamma_max > 0 && std::isfinite(gamma_max),
            "PeriodicLab::simple_shear_cycle: gamma_max must be > 0");
    require(normal_pressure > 0, "PeriodicLab::simple_shear_cycle: normal_pressure must be > 0");
    require(rate > 0 || settings_.servo.cap_prescribed,
            "PeriodicLab::simple_shear_cycle: rate <= 0 (run at the cap) needs servo.cap_prescribed");
    const double g0 = cell_deformation_gradient(engine_.cell(settings_.specimen), h0_)[1];
    const double r = rate > 0 ? rate : 1e300;  // scaled down to the cap by the servo
    const auto forward = run(
        cell_control_simple_shear(r, normal_pressure), max_steps,
        [&](const PeriodicSample& p) { return p.deformation[1] - g0 >= gamma_max; },
        "simple shear to " + fmt(gamma_max), observer);
    PeriodicPathResult back = run(
        cell_control_simple_shear(-r, normal_pressure), max_steps,
        [&](const PeriodicSample& p) { return p.deformation[1] - g0 <= 0.0; }, "simple shear back", observer);
    back.reached = back.reached && forward.reached;
    back.max_inertial_number = std::max(back.max_inertial_number, forward.max_inertial_number);
    back.steps += forward.steps;
    return back;
  }

  /// \brief Periodic drained triaxial compression: L_zz = -rate (rate <= 0: the cap)
  ///        until -eps_zz >= axial_strain, lateral stresses held at -lateral_pressure.
  PeriodicPathResult triaxial(double lateral_pressure, double axial_strain, double rate, int64_t max_steps,
                              const PeriodicObserver& observer = {}) {
    require(lateral_pressure > 0, "PeriodicLab::triaxial: lateral_pressure must be > 0");
    require(axial_strain > 0 && axial_strain < 1, "PeriodicLab::triaxial: axial_strain must be in (0, 1)");
    require(rate > 0 || settings_.servo.cap_prescribed,
            "PeriodicLab::triaxial: rate <= 0 (run at the cap) needs servo.cap_prescribed");
    const double e0 = cell_strain(engine_.cell(settings_.specimen), h0_)[8];
    const double r = rate > 0 ? rate : 1e300;
    return run(
        cell_control_triaxial(-r, lateral_pressure), max_steps,
        [&](const PeriodicSample& p) { return e0 - p.strain[8] >= axial_strain; },
        "triaxial to " + fmt(axial_strain), observer);
  }

 private:
  static Mat3d to_mat(const Sym6& s) { return {s[0], s[5], s[4], s[5], s[1], s[3], s[4], s[3], s[2]}; }
  static std::string fmt(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", x);
    return b;
  }
  std::string status_line(const PeriodicSample& p) const {
    char b[160];
    std::snprintf(b, sizeof b, "p=%.4g q=%.4g e=%.4f eps_v=%.3g I=%.2g", p.pressure, p.deviatoric,
                  p.void_ratio, p.strain[0] + p.strain[4] + p.strain[8], p.inertial_number);
    return b;
  }
  /// \brief Sample without the energy reduction (for stop criteria and progress).
  PeriodicSample light_sample() const {
    PeriodicSample p;
    const PeriodicCell& c = engine_.cell(settings_.specimen);
    p.step = engine_.steps();
    p.time = engine_.time();
    p.strain = cell_strain(c, h0_);
    p.deformation = cell_deformation_gradient(c, h0_);
    p.stress = state_.stress;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) p.rate[3 * r + k] = c.L[r][k];
    p.pressure = state_.pressure;
    p.deviatoric = state_.deviatoric;
    p.void_ratio = state_.void_ratio;
    p.volume = state_.volume;
    p.coordination = state_.coordination;
    p.inertial_number = inertial_number(p.rate, p.pressure);
    p.stress_work = work_;
    return p;
  }
  /// \brief V sigma : L at the current state [W].
  double stress_power(const Mat3d& L) const {
    double s = 0;
    for (int q = 0; q < 9; ++q) s += state_.stress[q] * L[q];
    return state_.volume * s;
  }
  void measure() {
    const auto geo = periodic_cell_geometry(engine_, settings_.specimen);
    homog_.set_region_geometry(settings_.specimen, geo.first, geo.second);
    state_ = homog_.compute(engine_)[settings_.specimen];
  }
  void update_stiffness() {
    stiff_ = cell_stiffness(engine_.contacts_to_host(), engine_.grains_to_host(), settings_.specimen,
                            engine_.cell_volume(settings_.specimen), law_,
                            static_cast<int>(engine_.setup().materials.size()), mass_);
    since_stiffness_ = 0;
  }

  Engine& engine_;
  PeriodicLabSettings settings_;
  Homogenizer<ExecSpace> homog_;
  MicroState state_;
  CellStiffness stiff_;
  std::vector<double> mass_;
  std::vector<HookeanCoulomb::Params> law_;
  DemEnergyReport energy0_;
  Mat3d h0_{};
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
PeriodicPathResult consolidate_periodic_specimen(DemEngine<ExecSpace>& engine,
                                                 const PeriodicLabSettings& settings, double pressure,
                                                 double preparation_inertial_number, int64_t max_steps,
                                                 const PeriodicObserver& observer = {}) {
  require(preparation_inertial_number > 0,
          "consolidate_periodic_specimen: preparation_inertial_number must be > 0");
  PeriodicLabSettings fast = settings;
  fast.servo.inertial_number = preparation_inertial_number;
  fast.servo.pressure_floor = std::max(settings.servo.pressure_floor, pressure);
  PeriodicLab<ExecSpace> lab(engine, fast);
  const PeriodicPathResult first = lab.isotropic(pressure, max_steps, observer);
  lab.settings().servo = settings.servo;
  PeriodicPathResult second = lab.isotropic(pressure, max_steps, observer);
  second.steps += first.steps;
  second.max_inertial_number = std::max(second.max_inertial_number, first.max_inertial_number);
  return second;
}

}  // namespace lab
}  // namespace grainlab
