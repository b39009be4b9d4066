/// \file DemEngine.hpp
/// \brief The LS-DEM engine: a batch of independent specimens in one set of device
///        arrays, stepped with velocity Verlet / NO_SQUISH, Verlet candidate lists with
///        per-node tangential history, planar walls, periodic cells and per-specimen
///        energy accounting. This header declares the class; the member definitions are
///        in host/dem/detail/ and are compiled once per enabled backend in DemEngine.cpp
///        (explicit instantiation, `extern template` below).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "host/common/Error.hpp"
#include "host/dem/DemEngineState.hpp"
#include "host/dem/DemFailure.hpp"
#include "host/dem/DemHostCopies.hpp"
#include "host/dem/DemSetup.hpp"
#include "host/dem/DemTypes.hpp"
#include "kernels/ContactLaw.hpp"
#include "kernels/ContactLists.hpp"
#include "kernels/DeviceMorphology.hpp"
#include "kernels/EnergyTally.hpp"
#include "kernels/GrainState.hpp"
#include "kernels/Integrator.hpp"
#include "kernels/KokkosCompat.hpp"
#include "kernels/PeriodicCell.hpp"

namespace grainlab {

struct FailureScanValue;

namespace dem {

namespace detail {
class Stopwatch;
}  // namespace detail

/// \brief LS-DEM engine on ExecSpace with the Hookean-Coulomb law.
template <class ExecSpace = Kokkos::DefaultExecutionSpace>
class DemEngine {
 public:
  using execution_space = ExecSpace;
  using memory_space = typename ExecSpace::memory_space;
  using Law = HookeanCoulomb;
  static_assert(Kokkos::SpaceAccessibility<ExecSpace, memory_space>::accessible,
                "grainlab::DemEngine: execution space cannot access its memory space");

  /// \brief Validate `setup`, upload morphologies and state, build the candidate lists
  ///        and evaluate the initial forces.
  DemEngine(const std::vector<morphology::LevelSetGrain>& morphologies, const DemSetup& setup);

  /// \brief Continue a run from a saved state (DemEngine::save_state, a checkpoint):
  ///        re-uploads every array as saved, without rebuilding the lists or
  ///        re-evaluating forces, so that stepping continues bit for bit (fixed backend
  ///        and thread count). `morphologies` must be the library the state was made with.
  DemEngine(const std::vector<morphology::LevelSetGrain>& morphologies, const DemEngineState& st);

  /// \brief Complete host copy of the engine's state: restoring it with
  ///        DemEngine(morphologies, state) continues the run bit for bit.
  DemEngineState save_state() const;

  /// \brief Scan the state (one fused reduction) and throw DemFailure naming the step,
  ///        time, grains and probable cause when a grain is non-finite, moves more than
  ///        config.max_step_fraction x its bounding radius per step, or a node penetrates
  ///        deeper than config.max_penetration_fraction x the pair's smaller radius.
  void check_failure() const;

  /// \brief Advance one time step (then, every config.check_interval steps, check_failure()).
  void step();

  /// \brief Accumulated phase times (all zero unless config.profile).
  const DemPhaseTimes& phase_times() const { return times_; }

  /// \brief Rebuild the candidate lists now (tangential history carried over) and
  ///        re-evaluate the forces at the current configuration without advancing the
  ///        history. Needed after positions were changed outside step().
  void rebuild();

  /// \brief Advance n steps.
  void run(int64_t n);

  /// \brief Energies of every specimen, with the balance residual since t = 0. The work
  ///        of walls and fixed grains is integrated with the trapezoidal rule.
  std::vector<DemEnergyReport> energies() const;

  /// \brief Force exerted by the grains on each wall at the last evaluation [N].
  std::vector<Vec3d> wall_forces() const;
  /// \brief Per wall at the last evaluation: force of the grains on it, contacting nodes
  ///        and contacting grains (EnergyTally::wall_loads).
  std::vector<typename EnergyTally<ExecSpace>::WallLoad> wall_loads() const;

  /// \brief Prescribe the velocity of wall w from now on [m/s].
  void set_wall_velocity(int w, const Vec3d& v);
  /// \brief Move wall w to a point of its plane (takes effect at the next step) [m].
  void set_wall_position(int w, const Vec3d& p);
  /// \brief Change the Coulomb friction coefficient of `material` to `mu` (>= 0; 0 makes
  ///        it frictionless) from the next step on: updates the setup (so save_state and
  ///        checkpoints keep it), the explicit pair laws involving the material, and the
  ///        contact-law table. Pairs that become frictional get history slots on demand
  ///        (the overflow widening of the next step, then the next list rebuild); pairs
  ///        that become frictionless stop using theirs. Not for the hot path (host work
  ///        and one small upload).
  void set_material_friction(int material, double mu);
  /// \brief The contact-law table on the device (index material_a * n_materials +
  ///        material_b), as the force kernels read it: current after set_material_friction.
  Kokkos::View<const Law::Params*, memory_space> law_table() const { return law_table_; }
  /// \brief Gravity of specimen s from the next step on [m/s^2] (kept in the setup).
  void set_gravity(int s, const Vec3d& g);
  /// \brief Background damping rate gamma [1/s] (>= 0) of specimen s from the next step
  ///        on (kept in the setup).
  void set_global_damping(int s, double gamma);
  /// \brief Freeze (or thaw) specimen s (kGrainFrozen on its grains): its grains are not
  ///        integrated and its pairs are not evaluated, so it costs almost nothing. Its
  ///        contact history is dropped while frozen: a frozen specimen's state is its state
  ///        when frozen, not a continuation (the end of a path in a batch).
  void set_specimen_frozen(int s, bool frozen);
  /// \brief Stop specimen s after a failure (DemFailure naming it) so that the others go
  ///        on: its grains go back to their positions at the last list build (finite), at
  ///        rest, orientations kept where finite (else the identity), and the specimen is
  ///        frozen. Its state is no longer physical; take a diagnostic snapshot first.
  void quarantine_specimen(int s);

  /// \brief Prescribe the velocity gradient L [1/s] (row-major) of the periodic cell of
  ///        specimen s from the next step on. The change of the affine velocity field is
  ///        added to the free grains, v += (L_new - L_old) (x - origin), so the imposed
  ///        deformation is homogeneous from the start; the kinetic energy this adds is
  ///        work of the cell (in energies().work_boundary), as is the change of the
  ///        cell's power at the current forces (trapezoidal rule across the change).
  void set_cell_velocity_gradient(int s, const Mat3d& L);
  /// \brief set_cell_velocity_gradient for every specimen at once (L[s] for specimen s;
  ///        a specimen that is not periodic must get L = 0): one kernel for the affine
  ///        velocities of all specimens whose L changes, one upload of the cells and one
  ///        update of the pair shifts, whatever the number of specimens.
  void set_cell_velocity_gradients(const std::vector<Mat3d>& L);
  /// \brief The velocity gradient L of every specimen's cell (row-major; zero when not periodic).
  std::vector<Mat3d> cell_velocity_gradients() const;
  /// \brief Current cell of specimen s (h, h^-1, L, origin, periodic flag).
  const PeriodicCell& cell(int s) const;
  /// \brief Volume det h of the periodic cell of specimen s [m^3] (0 if not periodic).
  double cell_volume(int s) const;
  /// \brief Per-specimen cells on the device.
  const Kokkos::View<PeriodicCell*, memory_space>& cells() const { return cells_d_; }
  /// \brief World-frame shift h n of the second grain of every candidate pair at the last
  ///        force evaluation [m] (pairs x 3; zero in wall-bounded specimens): the branch
  ///        vector of pair p is x_second + shift - x_first (Love-Weber stress of a periodic
  ///        assembly, thesis Eq. 2.38).
  const typename GrainState<memory_space>::Vec3View& pair_shift() const { return pair_shift_; }

  /// \brief Current point of wall w [m].
  Vec3d wall_position(int w) const { return {wall_point_h_(w, 0), wall_point_h_(w, 1), wall_point_h_(w, 2)}; }

  /// \brief Copy the grain state to the host.
  DemHostGrains grains_to_host() const;

  /// \brief Host copy of the grain pairs with at least one contacting node.
  DemHostContacts contacts_to_host() const;

  /// \brief Total number of contacting nodes over all grain pairs and wall pairs.
  int64_t contact_node_count() const;

  /// \brief The setup the engine was built from (initial state; walls, materials,
  ///        specimens and settings).
  const DemSetup& setup() const { return setup_; }
  /// \brief Time step [s].
  double dt() const { return dt_; }
  /// \brief Simulated time [s].
  double time() const { return time_; }
  /// \brief Steps taken.
  int64_t steps() const { return steps_; }
  /// \brief Verlet skin [m].
  double skin() const { return skin_; }
  /// \brief Number of candidate-list builds so far (the first one included).
  int rebuilds() const { return rebuilds_; }
  /// \brief Grains, walls, specimens, candidate grain pairs.
  int n_grains() const { return n_; }
  int n_walls() const { return walls_.size(); }
  int n_specimens() const { return static_cast<int>(spec_off_.size()) - 1; }
  int n_pairs() const { return pairs_.count; }
  /// \brief Tangential-history slots held for the grain pairs (one buffer).
  int64_t history_slots() const { return hist_.slots; }

  /// \brief Device state (views are shallow handles: reading is fine, writing position
  ///        or velocity between steps is allowed, the lists adapt on the next rebuild).
  const GrainState<memory_space>& grains() const { return grains_; }
  const DeviceMorphology<memory_space>& morphology() const { return morph_; }
  const PairList<memory_space>& pairs() const { return pairs_; }
  const PairResults<memory_space>& pair_results() const { return pres_; }
  const ContactHistory<memory_space>& pair_history() const { return hist_; }
  const WallPairList<memory_space>& wall_pairs() const { return wpairs_; }
  const PairResults<memory_space>& wall_pair_results() const { return wres_; }
  /// \brief The walls on the device (pending host-side wall changes uploaded first).
  const WallSet<memory_space>& walls() const;

  /// \brief Device bytes held by the engine (state, morphology, lists, history, results).
  size_t device_bytes() const;

 private:
  // Upload of the setup (detail/DemEngineUpload.hpp).
  void upload_state(const std::vector<morphology::LevelSetGrain>& morph);
  void upload_walls_and_specimens();
  void upload_loads();
  // Periodic cells (detail/DemEnginePeriodic.hpp).
  void upload_cells_from_setup();
  void upload_cells();
  void advance_cells();
  double max_cell_shift() const;
  void check_cell_widths() const;
  void update_pair_shifts();
  void save_cells(DemEngineState& st) const;
  void restore_cells(const DemEngineState& st);
  // Walls (detail/DemEngineWalls.hpp).
  void move_walls();
  void upload_walls() const;
  double max_wall_shift() const;
  // Candidate lists and forces (detail/DemEngineStep.hpp).
  void rebuild_lists(bool wrap);
  template <bool Symmetric, ContactInterpolation Interp>
  int launch_pairs(double dt_inc);
  template <bool Symmetric>
  int launch_pairs_for(double dt_inc);
  void evaluate_forces(double dt_inc, detail::Stopwatch* sw = nullptr);
  // Failure report (detail/DemEngineStep.hpp, host/dem/DemFailureDiagnosis.cpp).
  [[noreturn]] void throw_failure(const FailureScanValue& v) const;

  DemSetup setup_;
  DeviceMorphology<memory_space> morph_;
  GrainState<memory_space> grains_;
  Kokkos::View<double*, memory_space> radius_, volume_;
  Kokkos::View<Law::Params*, memory_space> law_table_;
  SpecimenLoads<memory_space> loads_;
  WallSet<memory_space> walls_;
  mutable bool walls_stale_ = false;  ///< wall_point_h_ / wall_vel_h_ changed since the upload
  typename WallSet<memory_space>::Vec3View::HostMirror wall_point_h_, wall_vel_h_;
  std::vector<double> wall_point_at_build_;
  std::vector<int> spec_off_, wall_spec_;
  Kokkos::View<int32_t*, memory_space> spec_off_d_, wall_spec_off_d_;
  PairList<memory_space> pairs_;
  WallPairList<memory_space> wpairs_;
  ContactHistory<memory_space> hist_, hist_next_, whist_, whist_next_;
  PairResults<memory_space> pres_, wres_;
  std::vector<double> initial_balance_, initial_scale_, initial_power_;
  // Device scratch of per-step reductions (allocated once, not every step).
  mutable typename EnergyTally<ExecSpace>::WallLoadScratch wall_load_scratch_;
  Kokkos::View<double*, memory_space> cell_power_scratch_, affine_work_scratch_;
  Kokkos::View<PeriodicCell*, memory_space> cell_change_d_;  ///< per specimen dL of a velocity-gradient change
  typename Kokkos::View<PeriodicCell*, memory_space>::HostMirror cell_change_h_;
  // Periodic cells (one per specimen; periodic == 0 for wall-bounded ones).
  std::vector<PeriodicCell> cells_h_, cells_at_build_;
  Kokkos::View<PeriodicCell*, memory_space> cells_d_;
  std::vector<double> cell_work_, cell_power_, spec_rmax_;
  typename GrainState<memory_space>::Vec3View pair_shift_;
  bool any_periodic_ = false;
  int n_ = 0, n_mat_ = 0, rebuilds_ = 0;
  double dt_ = 0, skin_ = 0, time_ = 0;
  int64_t steps_ = 0;
  bool symmetric_ = false, profile_ = false;
  ContactInterpolation interp_ = ContactInterpolation::Cubic;
  DemPhaseTimes times_;
};

#define GRAINLAB_DEM_ENGINE_EXTERN(Space) extern template class DemEngine<Space>;
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_DEM_ENGINE_EXTERN)
#undef GRAINLAB_DEM_ENGINE_EXTERN

}  // namespace dem
}  // namespace grainlab
