/// \file DemEngine.hpp
/// \brief The LS-DEM engine: a batch of independent specimens in one set of device
///        arrays, stepped with velocity Verlet / NO_SQUISH, Verlet candidate lists with
///        per-node tangential history, planar walls and per-specimen energy accounting.
#pragma once

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "host/common/Error.hpp"
#include "host/dem/DemEngineState.hpp"
#include "host/dem/DemFailure.hpp"
#include "host/dem/DemSetup.hpp"
#include "host/dem/DemTypes.hpp"
#include "host/dem/MorphologyUpload.hpp"
#include "host/dem/ViewTransfer.hpp"
#include "kernels/BroadPhase.hpp"
#include "kernels/ContactLaw.hpp"
#include "kernels/EnergyTally.hpp"
#include "kernels/FailureScan.hpp"
#include "kernels/ForceScatter.hpp"
#include "kernels/GrainPairForces.hpp"
#include "kernels/HistoryRemap.hpp"
#include "kernels/Integrator.hpp"
#include "kernels/PeriodicCell.hpp"
#include "kernels/WallForces.hpp"

namespace grainlab {

/// \brief Host copy of the grain state (for tests, output and checkpoints).
struct DemHostGrains {
  std::vector<Vec3d> position, velocity, angular_velocity, force, torque;
  std::vector<std::array<double, 4>> orientation;
  std::vector<int> morphology, material, specimen;
  std::vector<uint32_t> flags;
};

/// \brief Host copy of the candidate grain pairs that are in contact.
struct DemHostContacts {
  std::vector<int> first, second, node_count;
  std::vector<Vec3d> force;   ///< on first [N]
  std::vector<Vec3d> point;   ///< mean contact point [m]
  std::vector<Vec3d> normal;  ///< unit, acting on first
  std::vector<double> elastic_energy;
  /// \brief World-frame periodic shift h n of the second grain [m] (zero in wall-bounded
  ///        specimens): the branch vector is x_second + shift - x_first.
  std::vector<Vec3d> shift;
};

/// \brief Tangential-history slots of candidate pair p (first/second index the material
///        arrays a/b): none for a frictionless material pair, else max(minimum, 2 x the
///        slots its history carries over).
template <class MemorySpace>
struct HistorySlots {
  Kokkos::View<HookeanCoulomb::Params*, MemorySpace> law;
  Kokkos::View<int32_t*, MemorySpace> material_a, material_b;
  Kokkos::View<int32_t*, MemorySpace> first, second;
  int n_materials;
  int min_slots;
  KOKKOS_INLINE_FUNCTION int operator()(const int p, const int carried) const {
    const bool friction = law(material_a(first(p)) * n_materials + material_b(second(p))).mu > 0.0;
    return friction ? (2 * carried > min_slots ? 2 * carried : min_slots) : 0;
  }
};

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
  DemEngine(const std::vector<LevelSetGrain>& morphologies, const DemSetup& setup) : setup_(setup) {
    validate_dem_setup(setup, morphologies);
    validate_failure_config(setup.config);
    morph_ = upload_morphologies<memory_space>(morphologies);
    n_ = static_cast<int>(setup.grains.size());
    n_mat_ = static_cast<int>(setup.materials.size());
    dt_ = dem_time_step(setup, morphologies);
    symmetric_ = setup.config.symmetric_contacts;
    interp_ = setup.config.interpolation;
    profile_ = setup.config.profile;
    upload_state(morphologies);
    upload_walls_and_specimens();
    skin_ = setup.config.skin;
    if (!(skin_ > 0.0)) {
      double rmin = 1e300;
      for (const DemGrain& g : setup.grains)
        rmin = std::min(rmin, morphologies[g.morphology].bounding_radius);
      skin_ = n_ > 0 ? 0.1 * rmin : 0.0;
    }
    upload_cells_from_setup();
    hist_ = ContactHistory<memory_space>::empty();
    whist_ = ContactHistory<memory_space>::empty();
    rebuild_lists();
    evaluate_forces(0.0);
    VerletNoSquish<ExecSpace>::second_half(grains_, loads_, pairs_, pres_, wpairs_, wres_, 0.0, false);
    const auto e0 = EnergyTally<ExecSpace>::specimens(grains_, spec_off_d_, wall_spec_off_d_, pairs_, pres_,
                                                      wpairs_, wres_);
    initial_balance_.resize(e0.size());
    initial_scale_.resize(e0.size());
    initial_power_.resize(e0.size());
    for (size_t s = 0; s < e0.size(); ++s) {
      initial_power_[s] = e0[s].boundary_power + cell_power_[s];
      const DemEnergyReport r = make_energy_report(e0[s], 0.0, 0.0);
      initial_balance_[s] = r.balance();
      initial_scale_[s] = r.kinetic() + r.elastic;
    }
  }

  /// \brief Continue a run from a saved state (DemEngine::save_state, a checkpoint):
  ///        re-uploads every array as saved, without rebuilding the lists or
  ///        re-evaluating forces, so that stepping continues bit for bit (fixed backend
  ///        and thread count). `morphologies` must be the library the state was made with.
  DemEngine(const std::vector<LevelSetGrain>& morphologies, const DemEngineState& st) : setup_(st.setup) {
    validate_dem_setup(setup_, morphologies);
    validate_dem_state(st, "DemEngine restore");
    validate_failure_config(setup_.config);
    morph_ = upload_morphologies<memory_space>(morphologies);
    n_ = static_cast<int>(setup_.grains.size());
    n_mat_ = static_cast<int>(setup_.materials.size());
    dt_ = st.dt;
    skin_ = st.skin;
    symmetric_ = setup_.config.symmetric_contacts;
    interp_ = setup_.config.interpolation;
    profile_ = setup_.config.profile;
    upload_state(morphologies);  // static per-grain data (mass, inertia, radius, laws) from setup
    upload_walls_and_specimens();
    upload_cells_from_setup();
    restore_cells(st);
    const auto up = [](const char* name, auto& view, const auto& data) {
      view = vector_to_view<std::decay_t<decltype(view)>>(std::string("grainlab::DemEngine::") + name, data);
    };
    visit_grain_arrays(grains_, st.grains, up);
    visit_pair_list(pairs_, st.pairs, up);
    pairs_.count = static_cast<int>(st.pairs.first.size());
    pair_shift_ =
        typename GrainState<memory_space>::Vec3View("grainlab::DemEngine::pair_shift", pairs_.count);
    visit_wall_pair_list(wpairs_, st.wall_pairs, up);
    wpairs_.count = static_cast<int>(st.wall_pairs.wall.size());
    hist_ = history_from(st.pair_history, up);
    whist_ = history_from(st.wall_history, up);
    hist_next_ = ContactHistory<memory_space>(hist_.offset);
    whist_next_ = ContactHistory<memory_space>(whist_.offset);
    visit_results(pres_, st.pair_results, up);
    visit_results(wres_, st.wall_results, up);
    copy_vector_into("state/walls/point", st.wall_point, walls_.point);
    copy_vector_into("state/walls/velocity", st.wall_velocity, walls_.velocity);
    Kokkos::deep_copy(wall_point_h_, walls_.point);
    Kokkos::deep_copy(wall_vel_h_, walls_.velocity);
    wall_point_at_build_ = st.wall_point_at_build;
    initial_balance_ = st.initial_balance;
    initial_scale_ = st.initial_scale;
    initial_power_ = st.initial_power;
    rebuilds_ = st.rebuilds;
    time_ = st.time;
    steps_ = st.steps;
    update_pair_shifts();  // shifts and cell power of the saved forces (deterministic, as saved)
  }

  /// \brief Complete host copy of the engine's state: restoring it with
  ///        DemEngine(morphologies, state) continues the run bit for bit.
  DemEngineState save_state() const {
    DemEngineState st;
    st.setup = setup_;
    const auto down = [](const char*, const auto& view, auto& data) { data = view_to_vector(view); };
    visit_grain_arrays(grains_, st.grains, down);
    visit_pair_list(pairs_, st.pairs, down);
    visit_wall_pair_list(wpairs_, st.wall_pairs, down);
    history_to(hist_, st.pair_history);
    history_to(whist_, st.wall_history);
    visit_results(pres_, st.pair_results, down);
    visit_results(wres_, st.wall_results, down);
    upload_walls();
    st.wall_point = view_to_vector(walls_.point);
    st.wall_velocity = view_to_vector(walls_.velocity);
    st.wall_point_at_build = wall_point_at_build_;
    st.initial_balance = initial_balance_;
    st.initial_scale = initial_scale_;
    st.initial_power = initial_power_;
    save_cells(st);
    st.rebuilds = rebuilds_;
    st.steps = steps_;
    st.time = time_;
    st.dt = dt_;
    st.skin = skin_;
    return st;
  }

  /// \brief Scan the state (one fused reduction) and throw DemFailure naming the step,
  ///        time, grains and probable cause when a grain is non-finite, moves more than
  ///        config.max_step_fraction x its bounding radius per step, or a node penetrates
  ///        deeper than config.max_penetration_fraction x the pair's smaller radius.
  void check_failure() const {
    ProfilingRegion region("grainlab::DemEngine::check_failure");
    FailureScan<ExecSpace> scan{grains_, radius_, pairs_, pres_,        wpairs_,
                                wres_,   dt_,     n_,     pairs_.count, wpairs_.count};
    const FailureScanValue v = scan.run();
    const double step_bound = setup_.config.max_step_fraction;
    const double overlap_bound = setup_.config.max_penetration_fraction;
    if (v.nonfinite_grain == INT_MAX && !(v.step_ratio > step_bound) && !(v.overlap_ratio > overlap_bound))
      return;
    throw_failure(v);
  }

  /// \brief Advance one time step (then, every config.check_interval steps, check_failure()).
  void step() {
    ProfilingRegion region("grainlab::DemEngine::step");
    Stopwatch sw(profile_);
    const double max_d2 = VerletNoSquish<ExecSpace>::first_half(grains_, loads_, dt_);
    move_walls();
    upload_walls();
    if (any_periodic_) advance_cells();
    times_.integrate_first += sw.lap();
    const double half = 0.5 * skin_;
    if (max_d2 > half * half || max_wall_shift() > half ||
        (any_periodic_ && std::sqrt(max_d2) + max_cell_shift() > half))
      rebuild_lists();
    times_.rebuild += sw.lap();
    evaluate_forces(dt_, &sw);
    VerletNoSquish<ExecSpace>::second_half(grains_, loads_, pairs_, pres_, wpairs_, wres_, dt_, true);
    if (any_periodic_)
      for (size_t s = 0; s < cell_power_.size(); ++s) cell_work_[s] += dt_ * cell_power_[s];
    times_.integrate_second += sw.lap();
    time_ += dt_;
    ++steps_;
    const int every = setup_.config.check_interval;
    if (every > 0 && steps_ % every == 0) check_failure();
  }

  /// \brief Accumulated phase times (all zero unless config.profile).
  const DemPhaseTimes& phase_times() const { return times_; }

  /// \brief Rebuild the candidate lists now (tangential history carried over) and
  ///        re-evaluate the forces at the current configuration without advancing the
  ///        history. Needed after positions were changed outside step().
  void rebuild() {
    upload_walls();
    rebuild_lists();
    evaluate_forces(0.0);
    VerletNoSquish<ExecSpace>::second_half(grains_, loads_, pairs_, pres_, wpairs_, wres_, 0.0, false);
  }

  /// \brief Advance n steps.
  void run(int64_t n) {
    for (int64_t k = 0; k < n; ++k) step();
  }

  /// \brief Energies of every specimen, with the balance residual since t = 0. The work
  ///        of walls and fixed grains is integrated with the trapezoidal rule.
  std::vector<DemEnergyReport> energies() const {
    auto e = EnergyTally<ExecSpace>::specimens(grains_, spec_off_d_, wall_spec_off_d_, pairs_, pres_, wpairs_,
                                               wres_);
    for (size_t s = 0; s < e.size(); ++s) {
      e[s].boundary_power += cell_power_[s];
      e[s].work_boundary += cell_work_[s];
      e[s].work_boundary -= 0.5 * dt_ * (e[s].boundary_power - initial_power_[s]);
    }
    std::vector<DemEnergyReport> out(e.size());
    for (size_t s = 0; s < e.size(); ++s)
      out[s] = make_energy_report(e[s], initial_balance_[s], initial_scale_[s]);
    return out;
  }

  /// \brief Force exerted by the grains on each wall at the last evaluation [N].
  std::vector<Vec3d> wall_forces() const {
    const auto f = wall_loads();
    std::vector<Vec3d> out(f.size());
    for (size_t w = 0; w < f.size(); ++w) out[w] = {f[w].force.x, f[w].force.y, f[w].force.z};
    return out;
  }
  /// \brief Per wall at the last evaluation: force of the grains on it, contacting nodes
  ///        and contacting grains (EnergyTally::wall_loads).
  std::vector<typename EnergyTally<ExecSpace>::WallLoad> wall_loads() const {
    return EnergyTally<ExecSpace>::wall_loads(n_walls(), wpairs_, wres_, wall_load_scratch_);
  }

  /// \brief Prescribe the velocity of wall w from now on [m/s].
  void set_wall_velocity(int w, const Vec3d& v) {
    require(w >= 0 && w < n_walls(), "DemEngine::set_wall_velocity: wall ", w, " out of range (", n_walls(),
            ")");
    for (int d = 0; d < 3; ++d) wall_vel_h_(w, d) = v[d];
    walls_stale_ = true;  // uploaded once before the next device use (a servo sets six per step)
  }
  /// \brief Move wall w to a point of its plane (takes effect at the next step) [m].
  void set_wall_position(int w, const Vec3d& p) {
    require(w >= 0 && w < n_walls(), "DemEngine::set_wall_position: wall ", w, " out of range (", n_walls(),
            ")");
    for (int d = 0; d < 3; ++d) wall_point_h_(w, d) = p[d];
    walls_stale_ = true;
  }
  /// \brief Change the Coulomb friction coefficient of `material` to `mu` (>= 0; 0 makes
  ///        it frictionless) from the next step on: updates the setup (so save_state and
  ///        checkpoints keep it), the explicit pair laws involving the material, and the
  ///        contact-law table. Pairs that become frictional get history slots on demand
  ///        (the overflow widening of the next step, then the next list rebuild); pairs
  ///        that become frictionless stop using theirs. Not for the hot path (host work
  ///        and one small upload).
  void set_material_friction(int material, double mu) {
    require(material >= 0 && material < n_mat_, "DemEngine::set_material_friction: material ", material,
            " out of range (", n_mat_, " materials)");
    require(std::isfinite(mu) && mu >= 0.0, "DemEngine::set_material_friction: mu of material ", material,
            " ('", setup_.materials[material].name, "') must be finite and >= 0, got ", mu);
    setup_.materials[material].mu = mu;
    setup_.materials[material].friction = mu > 0.0;
    for (DemPairLaw& pl : setup_.pair_laws)
      if (pl.material_a == material || pl.material_b == material) pl.mu = mu;
    const auto table = dem_law_table(setup_);
    auto lt = Kokkos::create_mirror_view(law_table_);
    for (size_t k = 0; k < table.size(); ++k) lt(k) = table[k];
    Kokkos::deep_copy(law_table_, lt);
  }
  /// \brief The contact-law table on the device (index material_a * n_materials +
  ///        material_b), as the force kernels read it: current after set_material_friction.
  Kokkos::View<const Law::Params*, memory_space> law_table() const { return law_table_; }
  /// \brief Gravity of specimen s from the next step on [m/s^2] (kept in the setup).
  void set_gravity(int s, const Vec3d& g) {
    require(s >= 0 && s < n_specimens(), "DemEngine::set_gravity: specimen ", s, " out of range (",
            n_specimens(), ")");
    setup_.specimens[s].gravity = g;
    upload_loads();
  }
  /// \brief Background damping rate gamma [1/s] (>= 0) of specimen s from the next step
  ///        on (kept in the setup).
  void set_global_damping(int s, double gamma) {
    require(s >= 0 && s < n_specimens(), "DemEngine::set_global_damping: specimen ", s, " out of range (",
            n_specimens(), ")");
    require(std::isfinite(gamma) && gamma >= 0.0, "DemEngine::set_global_damping: specimen ", s,
            ": damping must be finite and >= 0, got ", gamma);
    setup_.specimens[s].global_damping = gamma;
    upload_loads();
  }
  /// \brief Prescribe the velocity gradient L [1/s] (row-major) of the periodic cell of
  ///        specimen s from the next step on. The change of the affine velocity field is
  ///        added to the free grains, v += (L_new - L_old) (x - origin), so the imposed
  ///        deformation is homogeneous from the start; the kinetic energy this adds is
  ///        work of the cell (in energies().work_boundary), as is the change of the
  ///        cell's power at the current forces (trapezoidal rule across the change).
  void set_cell_velocity_gradient(int s, const Mat3d& L) {
    require(s >= 0 && s < n_specimens(), "DemEngine::set_cell_velocity_gradient: specimen ", s,
            " out of range (", n_specimens(), ")");
    require(cells_h_[s].periodic, "DemEngine::set_cell_velocity_gradient: specimen ", s, " is not periodic");
    for (double x : L)
      require(std::isfinite(x), "DemEngine::set_cell_velocity_gradient: specimen ", s,
              ": velocity gradient is not finite");
    double dL[3][3];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) dL[r][k] = L[3 * r + k] - cells_h_[s].L[r][k];
    cell_work_[s] += PeriodicKernels<ExecSpace>::add_affine_velocity(
        cells_h_[s], dL, spec_off_[s], spec_off_[s + 1], grains_.position, grains_.velocity, grains_.mass,
        grains_.flags, kGrainFixed);
    const double p_old = cell_power_[s];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) cells_h_[s].L[r][k] = L[3 * r + k];
    upload_cells();
    update_pair_shifts();
    cell_work_[s] += 0.5 * dt_ * (cell_power_[s] - p_old);
  }
  /// \brief Current cell of specimen s (h, h^-1, L, origin, periodic flag).
  const PeriodicCell& cell(int s) const {
    require(s >= 0 && s < n_specimens(), "DemEngine::cell: specimen ", s, " out of range (", n_specimens(),
            ")");
    return cells_h_[s];
  }
  /// \brief Volume det h of the periodic cell of specimen s [m^3] (0 if not periodic).
  double cell_volume(int s) const { return cell(s).periodic ? PeriodicCellOps::det(cell(s)) : 0.0; }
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
  DemHostGrains grains_to_host() const {
    DemHostGrains h;
    auto cp = [&](const typename GrainState<memory_space>::Vec3View& v, std::vector<Vec3d>& out) {
      auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
      out.resize(n_);
      for (int g = 0; g < n_; ++g) out[g] = {m(g, 0), m(g, 1), m(g, 2)};
    };
    cp(grains_.position, h.position);
    cp(grains_.velocity, h.velocity);
    cp(grains_.angular_velocity, h.angular_velocity);
    cp(grains_.force, h.force);
    cp(grains_.torque, h.torque);
    auto q = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grains_.orientation);
    h.orientation.resize(n_);
    for (int g = 0; g < n_; ++g) h.orientation[g] = {q(g, 0), q(g, 1), q(g, 2), q(g, 3)};
    auto ids = [&](const typename GrainState<memory_space>::IntView& v, std::vector<int>& out) {
      auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
      out.assign(m.data(), m.data() + n_);
    };
    ids(grains_.morphology, h.morphology);
    ids(grains_.material, h.material);
    ids(grains_.specimen, h.specimen);
    auto fl = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grains_.flags);
    h.flags.assign(fl.data(), fl.data() + n_);
    return h;
  }

  /// \brief Host copy of the grain pairs with at least one contacting node.
  DemHostContacts contacts_to_host() const {
    DemHostContacts c;
    if (pairs_.count == 0) return c;
    auto first = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pairs_.first);
    auto second = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pairs_.second);
    auto cnt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pres_.node_count);
    auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pres_.force);
    auto pt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pres_.point);
    auto nr = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pres_.normal);
    auto el = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pres_.elastic_energy);
    auto sh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pair_shift_);
    for (int p = 0; p < pairs_.count; ++p) {
      if (cnt(p) == 0) continue;
      c.first.push_back(first(p));
      c.second.push_back(second(p));
      c.node_count.push_back(cnt(p));
      c.force.push_back({f(p, 0), f(p, 1), f(p, 2)});
      c.point.push_back({pt(p, 0), pt(p, 1), pt(p, 2)});
      c.normal.push_back({nr(p, 0), nr(p, 1), nr(p, 2)});
      c.elastic_energy.push_back(el(p));
      c.shift.push_back({sh(p, 0), sh(p, 1), sh(p, 2)});
    }
    return c;
  }

  /// \brief Total number of contacting nodes over all grain pairs and wall pairs.
  int64_t contact_node_count() const {
    int64_t total = 0;
    auto pc = pres_.node_count;
    auto wc = wres_.node_count;
    int64_t a = 0, b = 0;
    if (pairs_.count > 0)
      Kokkos::parallel_reduce(
          "grainlab::DemEngine::count_pair_nodes", Kokkos::RangePolicy<ExecSpace>(0, pairs_.count),
          KOKKOS_LAMBDA(const int p, int64_t& s) { s += pc(p); }, a);
    if (wpairs_.count > 0)
      Kokkos::parallel_reduce(
          "grainlab::DemEngine::count_wall_nodes", Kokkos::RangePolicy<ExecSpace>(0, wpairs_.count),
          KOKKOS_LAMBDA(const int p, int64_t& s) { s += wc(p); }, b);
    total = a + b;
    return total;
  }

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
  const WallSet<memory_space>& walls() const {
    upload_walls();
    return walls_;
  }

  /// \brief Device bytes held by the engine (state, morphology, lists, history, results).
  size_t device_bytes() const {
    size_t b = size_t(n_) * GrainState<memory_space>::bytes_per_grain() +
               2 * sizeof(double) * n_;  // + radius, volume
    b += bytes(morph_.phi) + bytes(morph_.grid) + bytes(morph_.node) + bytes(morph_.node_offset) +
         bytes(morph_.cluster_center) + bytes(morph_.cluster_radius) + bytes(morph_.cluster_node_offset) +
         bytes(morph_.cluster_offset) + bytes(morph_.volume) + bytes(morph_.inertia) +
         bytes(morph_.bounding_radius);
    b += list_bytes(pairs_) + 2 * hist_.bytes() +
         size_t(pairs_.count) * PairResults<memory_space>::bytes_per_pair(false);
    b += 4 * sizeof(int32_t) * wpairs_.count + 2 * sizeof(int32_t) * (n_walls() + n_ + 2) +
         2 * whist_.bytes() + size_t(wpairs_.count) * PairResults<memory_space>::bytes_per_pair(true);
    b += bytes(morph_.cull) + bytes(morph_.coarse_min);
    return b;
  }

 private:
  /// \brief Fenced lap timer (inactive unless profiling).
  class Stopwatch {
   public:
    explicit Stopwatch(bool on) : on_(on), last_(on ? now() : 0.0) {}
    double lap() {
      if (!on_) return 0.0;
      Kokkos::fence();
      const double t = now(), d = t - last_;
      last_ = t;
      return d;
    }

   private:
    static double now() {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    }
    bool on_;
    double last_;
  };

  template <class V>
  static size_t bytes(const V& v) {
    return v.span() * sizeof(typename V::value_type);
  }
  static size_t list_bytes(const PairList<memory_space>& l) {
    return bytes(l.first) + bytes(l.second) + bytes(l.nodes_from_second) + bytes(l.row_offset) +
           bytes(l.col_offset) + bytes(l.col_pair) + bytes(l.order) + bytes(l.image);
  }

  /// \brief Throw grainlab::Error naming the key when the failure-check settings are invalid.
  static void validate_failure_config(const DemConfig& c) {
    require(c.check_interval >= 0, "DEM setup: config.check_interval must be >= 0 (0: no checks), got ",
            c.check_interval);
    require(c.max_step_fraction > 0.0, "DEM setup: config.max_step_fraction must be > 0, got ",
            c.max_step_fraction);
    require(c.max_penetration_fraction > 0.0, "DEM setup: config.max_penetration_fraction must be > 0, got ",
            c.max_penetration_fraction);
  }

  /// \brief Pair each GrainState view with its DemGrainArrays vector: f(name, view, vector).
  template <class Views, class Arrays, class F>
  static void visit_grain_arrays(Views& v, Arrays& a, const F& f) {
    f("position", v.position, a.position);
    f("orientation", v.orientation, a.orientation);
    f("velocity", v.velocity, a.velocity);
    f("angular_velocity", v.angular_velocity, a.angular_velocity);
    f("force", v.force, a.force);
    f("torque", v.torque, a.torque);
    f("position_at_build", v.position_at_build, a.position_at_build);
    f("morphology", v.morphology, a.morphology);
    f("material", v.material, a.material);
    f("specimen", v.specimen, a.specimen);
    f("flags", v.flags, a.flags);
    f("work_body", v.work_body, a.work_body);
    f("work_boundary", v.work_boundary, a.work_boundary);
    f("dissipated_friction", v.dissipated_friction, a.dissipated_friction);
    f("dissipated_contact_damping", v.dissipated_contact_damping, a.dissipated_contact_damping);
    f("dissipated_global_damping", v.dissipated_global_damping, a.dissipated_global_damping);
  }
  template <class Views, class Arrays, class F>
  static void visit_pair_list(Views& v, Arrays& a, const F& f) {
    f("pair_first", v.first, a.first);
    f("pair_second", v.second, a.second);
    f("pair_nodes_from_second", v.nodes_from_second, a.nodes_from_second);
    f("pair_row_offset", v.row_offset, a.row_offset);
    f("pair_col_offset", v.col_offset, a.col_offset);
    f("pair_col_pair", v.col_pair, a.col_pair);
    f("pair_order", v.order, a.order);
    f("pair_image", v.image, a.image);
  }
  template <class Views, class Arrays, class F>
  static void visit_wall_pair_list(Views& v, Arrays& a, const F& f) {
    f("wall_pair_wall", v.wall, a.wall);
    f("wall_pair_grain", v.grain, a.grain);
    f("wall_pair_wall_offset", v.wall_offset, a.wall_offset);
    f("wall_pair_grain_offset", v.grain_offset, a.grain_offset);
    f("wall_pair_grain_pair", v.grain_pair, a.grain_pair);
  }
  template <class Views, class Arrays, class F>
  static void visit_results(Views& v, Arrays& a, const F& f) {
    f("result_force", v.force, a.force);
    f("result_torque_first", v.torque_first, a.torque_first);
    f("result_torque_second", v.torque_second, a.torque_second);
    f("result_point", v.point, a.point);
    f("result_normal", v.normal, a.normal);
    f("result_node_count", v.node_count, a.node_count);
    f("result_elastic_energy", v.elastic_energy, a.elastic_energy);
    f("result_friction_increment", v.friction_increment, a.friction_increment);
    f("result_damping_increment", v.damping_increment, a.damping_increment);
    f("result_max_penetration", v.max_penetration, a.max_penetration);
    f("result_boundary_power", v.boundary_power, a.boundary_power);
  }
  template <class F>
  static ContactHistory<memory_space> history_from(const DemHistoryArrays& a, const F& up) {
    ContactHistory<memory_space> h;
    up("history_offset", h.offset, a.offset);
    up("history_count", h.count, a.count);
    up("history_node", h.node, a.node);
    up("history_shear", h.shear, a.shear);
    h.pairs = static_cast<int>(a.count.size());
    h.slots = a.offset.back();
    return h;
  }
  /// \brief Host copy of a history; unused slots (past min(count, capacity)) get node -1
  ///        and zero shear so that saved states do not carry uninitialised memory.
  static void history_to(const ContactHistory<memory_space>& h, DemHistoryArrays& a) {
    a.offset = view_to_vector(h.offset);
    a.count = view_to_vector(h.count);
    a.node = view_to_vector(h.node);
    a.shear = view_to_vector(h.shear);
    for (size_t p = 0; p < a.count.size(); ++p) {
      const int64_t used = std::min<int64_t>(a.count[p], a.offset[p + 1] - a.offset[p]);
      for (int64_t k = a.offset[p] + used; k < a.offset[p + 1]; ++k) {
        a.node[size_t(k)] = -1;
        for (int d = 0; d < 3; ++d) a.shear[size_t(k) * 3 + d] = 0.0;
      }
    }
  }

  /// \brief Describe a detected failure (second, host-side pass: which grains, how far
  ///        past the bound, the time step against the stability limit) and throw it.
  [[noreturn]] void throw_failure(const FailureScanValue& v) const {
    const DemConfig& cfg = setup_.config;
    auto pos = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grains_.position);
    auto ori = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grains_.orientation);
    auto vel = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grains_.velocity);
    auto om = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grains_.angular_velocity);
    auto spec = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grains_.specimen);
    auto mass = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grains_.mass);
    auto mat = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grains_.material);
    auto rad = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), radius_);
    constexpr size_t kListed = 5;
    std::vector<DemFailureGrain> grains;
    auto add = [&](int g) {
      for (const DemFailureGrain& x : grains)
        if (x.grain == g) return;
      grains.push_back({g, spec(g)});
    };
    DemFailureCause cause;
    std::ostringstream what;
    what.precision(3);
    int n_bad = 0;
    if (v.nonfinite_grain != INT_MAX) {
      cause = DemFailureCause::NonFinite;
      for (int g = 0; g < n_; ++g) {
        bool ok = true;
        for (int d = 0; d < 3; ++d)
          ok = ok && finite_value(pos(g, d)) && finite_value(vel(g, d)) && finite_value(om(g, d)) &&
               finite_value(ori(g, d));
        if (ok && finite_value(ori(g, 3))) continue;
        ++n_bad;
        if (grains.size() < kListed) add(g);
      }
      what << "non-finite position, orientation or velocity";
    } else if (v.step_ratio > cfg.max_step_fraction) {
      cause = DemFailureCause::Runaway;
      add(v.step_grain);
      for (int g = 0; g < n_; ++g) {
        const double vv = std::sqrt(vel(g, 0) * vel(g, 0) + vel(g, 1) * vel(g, 1) + vel(g, 2) * vel(g, 2));
        const double ww = std::sqrt(om(g, 0) * om(g, 0) + om(g, 1) * om(g, 1) + om(g, 2) * om(g, 2));
        if (std::max(vv * dt_ / rad(g), ww * dt_) <= cfg.max_step_fraction) continue;
        ++n_bad;
        if (grains.size() < kListed) add(g);
      }
      what << "runaway velocity: grain " << v.step_grain << " moves " << v.step_ratio
           << " x its bounding radius per step (bound " << cfg.max_step_fraction << ")";
    } else {
      cause = DemFailureCause::Overlap;
      int a, b = -1;
      if (v.overlap_item < pairs_.count) {
        auto first = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(),
                                                         Kokkos::subview(pairs_.first, v.overlap_item));
        auto second = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(),
                                                          Kokkos::subview(pairs_.second, v.overlap_item));
        a = first();
        b = second();
      } else {
        auto g = Kokkos::create_mirror_view_and_copy(
            Kokkos::HostSpace(), Kokkos::subview(wpairs_.grain, v.overlap_item - pairs_.count));
        a = g();
      }
      add(a);
      if (b >= 0) add(b);
      n_bad = static_cast<int>(grains.size());
      what << "overlap beyond bound: a node of " << (b >= 0 ? "grain pair (" : "grain ") << a;
      if (b >= 0)
        what << ", " << b << ")";
      else
        what << " against a wall";
      what << " penetrates " << v.overlap_ratio << " x the bounding radius (bound "
           << cfg.max_penetration_fraction << ")";
    }
    // Stability limit of the listed grains: sqrt(m / k_n) with their lightest mass and
    // the stiffest law of their materials.
    auto lt = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), law_table_);
    double m_min = 1e300, k_max = 0.0;
    for (const DemFailureGrain& x : grains) {
      m_min = std::min(m_min, mass(x.grain));
      for (int o = 0; o < n_mat_; ++o) k_max = std::max(k_max, lt(mat(x.grain) * n_mat_ + o).kn);
    }
    const double limit = std::sqrt(m_min / k_max);
    std::ostringstream msg;
    msg.precision(3);
    msg << "DEM run failed at step " << steps_ << " (t = " << time_ << " s): " << what.str() << "; grains";
    for (size_t k = 0; k < grains.size(); ++k)
      msg << (k ? ", " : " ") << grains[k].grain << " (specimen " << grains[k].specimen << ")";
    if (n_bad > static_cast<int>(grains.size()))
      msg << " and " << (n_bad - static_cast<int>(grains.size())) << " more";
    msg << ". Probable cause: ";
    const double ratio = dt_ / limit;
    if (cause == DemFailureCause::Overlap)
      msg << "stiffness too low for the loads (k_n = " << k_max << " N/m per node) or time step too large: ";
    else
      msg << "time step too large (or stiffness too high for dt): ";
    msg << "time step " << dt_ << " s is " << ratio << "x the stability limit sqrt(m_min/k_n) = " << limit
        << " s of these grains; pairs with many contacting nodes are stiffer still. Lower config.dt_safety "
           "(now "
        << cfg.dt_safety << ") or config.dt";
    if (cause == DemFailureCause::Overlap) msg << ", or raise the materials' kn";
    msg << ".";
    throw DemFailure(cause, steps_, time_, std::move(grains), msg.str());
  }

  void upload_state(const std::vector<LevelSetGrain>& morph) {
    grains_.allocate(n_);
    radius_ = Kokkos::View<double*, memory_space>("grainlab::DemEngine::radius", n_);
    volume_ = Kokkos::View<double*, memory_space>("grainlab::DemEngine::volume", n_);
    auto pos = Kokkos::create_mirror_view(grains_.position);
    auto ori = Kokkos::create_mirror_view(grains_.orientation);
    auto vel = Kokkos::create_mirror_view(grains_.velocity);
    auto om = Kokkos::create_mirror_view(grains_.angular_velocity);
    auto mo = Kokkos::create_mirror_view(grains_.morphology);
    auto ma = Kokkos::create_mirror_view(grains_.material);
    auto sp = Kokkos::create_mirror_view(grains_.specimen);
    auto fl = Kokkos::create_mirror_view(grains_.flags);
    auto mass = Kokkos::create_mirror_view(grains_.mass);
    auto inr = Kokkos::create_mirror_view(grains_.inertia);
    auto rad = Kokkos::create_mirror_view(radius_);
    auto vol = Kokkos::create_mirror_view(volume_);
    auto br = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), morph_.bounding_radius);
    for (int g = 0; g < n_; ++g) {
      const DemGrain& gr = setup_.grains[g];
      const LevelSetGrain& m = morph[gr.morphology];
      const double rho = setup_.materials[gr.material].density;
      for (int d = 0; d < 3; ++d) {
        pos(g, d) = gr.position[d];
        vel(g, d) = gr.velocity[d];
        om(g, d) = gr.angular_velocity[d];
        inr(g, d) = rho * m.principal_inertia[d];
      }
      for (int d = 0; d < 4; ++d) ori(g, d) = gr.orientation[d];
      mo(g) = gr.morphology;
      ma(g) = gr.material;
      sp(g) = gr.specimen;
      fl(g) = gr.flags;
      mass(g) = rho * m.volume;
      rad(g) = br(gr.morphology);
      vol(g) = m.volume;
    }
    Kokkos::deep_copy(grains_.position, pos);
    Kokkos::deep_copy(grains_.orientation, ori);
    Kokkos::deep_copy(grains_.velocity, vel);
    Kokkos::deep_copy(grains_.angular_velocity, om);
    Kokkos::deep_copy(grains_.morphology, mo);
    Kokkos::deep_copy(grains_.material, ma);
    Kokkos::deep_copy(grains_.specimen, sp);
    Kokkos::deep_copy(grains_.flags, fl);
    Kokkos::deep_copy(grains_.mass, mass);
    Kokkos::deep_copy(grains_.inertia, inr);
    Kokkos::deep_copy(radius_, rad);
    Kokkos::deep_copy(volume_, vol);
    const auto table = dem_law_table(setup_);
    law_table_ = Kokkos::View<Law::Params*, memory_space>("grainlab::DemEngine::law_table", table.size());
    auto lt = Kokkos::create_mirror_view(law_table_);
    for (size_t k = 0; k < table.size(); ++k) lt(k) = table[k];
    Kokkos::deep_copy(law_table_, lt);
  }

  void upload_walls_and_specimens() {
    const int ns = static_cast<int>(setup_.specimens.size());
    const int nw = static_cast<int>(setup_.walls.size());
    spec_off_.assign(ns + 1, 0);
    for (const DemGrain& g : setup_.grains) ++spec_off_[g.specimen + 1];
    for (int s = 0; s < ns; ++s) spec_off_[s + 1] += spec_off_[s];
    std::vector<int> wso(ns + 1, 0);
    wall_spec_.resize(nw);
    for (int w = 0; w < nw; ++w) {
      ++wso[setup_.walls[w].specimen + 1];
      wall_spec_[w] = setup_.walls[w].specimen;
    }
    for (int s = 0; s < ns; ++s) wso[s + 1] += wso[s];
    spec_off_d_ = Kokkos::View<int32_t*, memory_space>("grainlab::DemEngine::specimen_offset", ns + 1);
    wall_spec_off_d_ =
        Kokkos::View<int32_t*, memory_space>("grainlab::DemEngine::wall_specimen_offset", ns + 1);
    auto so = Kokkos::create_mirror_view(spec_off_d_);
    auto wo = Kokkos::create_mirror_view(wall_spec_off_d_);
    for (int s = 0; s <= ns; ++s) {
      so(s) = spec_off_[s];
      wo(s) = wso[s];
    }
    Kokkos::deep_copy(spec_off_d_, so);
    Kokkos::deep_copy(wall_spec_off_d_, wo);

    loads_.gravity = decltype(loads_.gravity)("grainlab::DemEngine::gravity", ns);
    loads_.global_damping = decltype(loads_.global_damping)("grainlab::DemEngine::global_damping", ns);
    upload_loads();

    walls_.point = typename WallSet<memory_space>::Vec3View("grainlab::DemEngine::wall_point", nw);
    walls_.normal = typename WallSet<memory_space>::Vec3View("grainlab::DemEngine::wall_normal", nw);
    walls_.velocity = typename WallSet<memory_space>::Vec3View("grainlab::DemEngine::wall_velocity", nw);
    walls_.specimen = Kokkos::View<int32_t*, memory_space>("grainlab::DemEngine::wall_specimen", nw);
    walls_.material = Kokkos::View<int32_t*, memory_space>("grainlab::DemEngine::wall_material", nw);
    wall_point_h_ = Kokkos::create_mirror_view(walls_.point);
    wall_vel_h_ = Kokkos::create_mirror_view(walls_.velocity);
    wall_point_at_build_.assign(size_t(nw) * 3, 0.0);
    auto nh = Kokkos::create_mirror_view(walls_.normal);
    auto sh = Kokkos::create_mirror_view(walls_.specimen);
    auto mh = Kokkos::create_mirror_view(walls_.material);
    for (int w = 0; w < nw; ++w) {
      const DemWall& wl = setup_.walls[w];
      for (int d = 0; d < 3; ++d) {
        wall_point_h_(w, d) = wl.point[d];
        wall_vel_h_(w, d) = wl.velocity[d];
        nh(w, d) = wl.normal[d];
      }
      sh(w) = wl.specimen;
      mh(w) = wl.material;
    }
    Kokkos::deep_copy(walls_.point, wall_point_h_);
    Kokkos::deep_copy(walls_.velocity, wall_vel_h_);
    Kokkos::deep_copy(walls_.normal, nh);
    Kokkos::deep_copy(walls_.specimen, sh);
    Kokkos::deep_copy(walls_.material, mh);
  }

  /// \brief Copy the per-specimen gravity and background damping of setup_ to the device.
  void upload_loads() {
    const int ns = static_cast<int>(setup_.specimens.size());
    auto gh = Kokkos::create_mirror_view(loads_.gravity);
    auto dh = Kokkos::create_mirror_view(loads_.global_damping);
    for (int s = 0; s < ns; ++s) {
      for (int d = 0; d < 3; ++d) gh(s, d) = setup_.specimens[s].gravity[d];
      dh(s) = setup_.specimens[s].global_damping;
    }
    Kokkos::deep_copy(loads_.gravity, gh);
    Kokkos::deep_copy(loads_.global_damping, dh);
  }

  /// \brief Cells of the setup's specimens (periodic ones validated: no walls, finite,
  ///        det h > 0), zero cell work, per-specimen largest bounding radius.
  void upload_cells_from_setup() {
    const int ns = static_cast<int>(setup_.specimens.size());
    cells_h_.resize(ns);
    cell_work_.assign(ns, 0.0);
    cell_power_.assign(ns, 0.0);
    any_periodic_ = false;
    for (int s = 0; s < ns; ++s) {
      const DemSpecimen& sp = setup_.specimens[s];
      if (sp.periodic) {
        for (const DemWall& w : setup_.walls)
          require(w.specimen != s, "DEM setup: specimen ", s,
                  " is periodic in all three directions and cannot have walls (wall of specimen ", s, ")");
        for (int k = 0; k < 9; ++k)
          require(std::isfinite(sp.cell[k]) && std::isfinite(sp.velocity_gradient[k]), "DEM setup: specimen ",
                  s, ": cell matrix or velocity gradient is not finite");
      }
      cells_h_[s] = PeriodicCellOps::make(sp.periodic, sp.cell.data(), sp.velocity_gradient.data(),
                                          sp.cell_origin.data());
      if (sp.periodic) {
        any_periodic_ = true;
        require(
            PeriodicCellOps::det(cells_h_[s]) > 0.0, "DEM setup: specimen ", s,
            ": the cell matrix must have a positive determinant (right-handed cell vectors), got det h = ",
            PeriodicCellOps::det(cells_h_[s]));
      }
    }
    cells_at_build_ = cells_h_;
    spec_rmax_.assign(ns, 0.0);
    auto rad = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), radius_);
    for (int g = 0; g < n_; ++g) {
      const int s = setup_.grains[g].specimen;
      spec_rmax_[s] = std::max(spec_rmax_[s], rad(g));
    }
    cells_d_ = Kokkos::View<PeriodicCell*, memory_space>("grainlab::DemEngine::cells", ns);
    upload_cells();
  }
  void upload_cells() {
    auto h = Kokkos::create_mirror_view(cells_d_);
    for (size_t s = 0; s < cells_h_.size(); ++s) h(s) = cells_h_[s];
    Kokkos::deep_copy(cells_d_, h);
  }
  /// \brief h += dt L h for every periodic specimen with L != 0.
  void advance_cells() {
    bool moved = false;
    for (PeriodicCell& c : cells_h_) {
      if (!c.periodic) continue;
      bool zero = true;
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) zero = zero && c.L[r][k] == 0.0;
      if (zero) continue;
      PeriodicCellOps::advance(c, dt_);
      moved = true;
    }
    if (moved) upload_cells();
  }
  /// \brief Half the largest change since the last build of sum_k |a_k| (cell vectors):
  ///        the image shift h n (|n_k| <= 1) of a pair moved at most twice this.
  double max_cell_shift() const {
    double m = 0.0;
    for (size_t s = 0; s < cells_h_.size(); ++s) {
      if (!cells_h_[s].periodic) continue;
      double sum = 0.0;
      for (int k = 0; k < 3; ++k) {
        double e2 = 0.0;
        for (int r = 0; r < 3; ++r) {
          const double e = cells_h_[s].h[r][k] - cells_at_build_[s].h[r][k];
          e2 += e * e;
        }
        sum += std::sqrt(e2);
      }
      m = std::max(m, 0.5 * sum);
    }
    return m;
  }
  /// \brief Every width of a periodic cell must be >= 2 (2 r_max + skin): then the
  ///        minimum image of a pair is unique and no grain meets its own image.
  void check_cell_widths() const {
    for (size_t s = 0; s < cells_h_.size(); ++s) {
      if (!cells_h_[s].periodic) continue;
      double w[3];
      PeriodicCellOps::widths(cells_h_[s], w);
      const double need = 2.0 * (2.0 * spec_rmax_[s] + skin_);
      for (int k = 0; k < 3; ++k)
        require(w[k] >= need, "DemEngine: periodic cell of specimen ", s, " is too thin: width ", w[k],
                " m along cell direction ", k, " is below 2 (2 r_max + skin) = ", need,
                " m (r_max = ", spec_rmax_[s], " m, skin = ", skin_, " m); use a larger cell");
    }
  }
  /// \brief World shifts of the pairs and the cells' power at the current forces.
  void update_pair_shifts() {
    if (!any_periodic_) return;
    if (static_cast<int>(pair_shift_.extent(0)) != pairs_.count)
      pair_shift_ =
          typename GrainState<memory_space>::Vec3View("grainlab::DemEngine::pair_shift", pairs_.count);
    cell_power_ = PeriodicKernels<ExecSpace>::shifts_and_power(cells_d_, spec_off_d_, pairs_, pres_,
                                                               pair_shift_, cell_power_scratch_);
  }
  /// \brief Per specimen, row-major 3x3 blocks of the cells into the state and back.
  void save_cells(DemEngineState& st) const {
    const size_t ns = cells_h_.size();
    st.cell_h.assign(9 * ns, 0.0);
    st.cell_velocity_gradient.assign(9 * ns, 0.0);
    st.cell_h_at_build.assign(9 * ns, 0.0);
    st.cell_work = cell_work_;
    for (size_t s = 0; s < ns; ++s)
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) {
          st.cell_h[9 * s + 3 * r + k] = cells_h_[s].h[r][k];
          st.cell_velocity_gradient[9 * s + 3 * r + k] = cells_h_[s].L[r][k];
          st.cell_h_at_build[9 * s + 3 * r + k] = cells_at_build_[s].h[r][k];
        }
  }
  void restore_cells(const DemEngineState& st) {
    const size_t ns = cells_h_.size();
    for (size_t s = 0; s < ns; ++s) {
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) {
          cells_h_[s].h[r][k] = st.cell_h[9 * s + 3 * r + k];
          cells_h_[s].L[r][k] = st.cell_velocity_gradient[9 * s + 3 * r + k];
          cells_at_build_[s].h[r][k] = st.cell_h_at_build[9 * s + 3 * r + k];
        }
      PeriodicCellOps::invert(cells_h_[s]);
      PeriodicCellOps::invert(cells_at_build_[s]);
      cell_work_[s] = st.cell_work[s];
    }
    upload_cells();
  }

  void move_walls() {
    bool moved = false;
    for (int w = 0; w < n_walls(); ++w)
      for (int d = 0; d < 3; ++d)
        if (wall_vel_h_(w, d) != 0.0) {
          wall_point_h_(w, d) += dt_ * wall_vel_h_(w, d);
          moved = true;
        }
    if (moved) walls_stale_ = true;
  }

  /// \brief Upload the walls' points and velocities if the host copies changed since the
  ///        last upload (set_wall_velocity, set_wall_position, move_walls): one copy each
  ///        per step instead of one per setter call (each a synchronising copy on a GPU).
  void upload_walls() const {
    if (!walls_stale_) return;
    Kokkos::deep_copy(walls_.point, wall_point_h_);
    Kokkos::deep_copy(walls_.velocity, wall_vel_h_);
    walls_stale_ = false;
  }

  double max_wall_shift() const {
    double m = 0.0;
    for (int w = 0; w < n_walls(); ++w) {
      double s = 0.0;
      for (int d = 0; d < 3; ++d) {
        const double e = wall_point_h_(w, d) - wall_point_at_build_[size_t(w) * 3 + d];
        s += e * e;
      }
      m = std::max(m, std::sqrt(s));
    }
    return m;
  }

  void rebuild_lists() {
    ProfilingRegion region("grainlab::DemEngine::rebuild_lists");
    if (any_periodic_) {
      check_cell_widths();
      PeriodicKernels<ExecSpace>::wrap(cells_d_, grains_.position, grains_.velocity, grains_.specimen);
      cells_at_build_ = cells_h_;
    }
    auto np = any_periodic_
                  ? BroadPhase<ExecSpace>::build_pairs(grains_.position, radius_, volume_, grains_.morphology,
                                                       morph_.size(), spec_off_, skin_, cells_d_, cells_h_)
                  : BroadPhase<ExecSpace>::build_pairs(grains_.position, radius_, volume_, grains_.morphology,
                                                       morph_.size(), spec_off_, skin_);
    auto nwp = BroadPhase<ExecSpace>::build_wall_pairs(grains_.position, radius_, walls_, wall_spec_,
                                                       spec_off_, skin_);
    // History slots: none for frictionless material pairs, else max(minimum, 2 x carried).
    const int min_slots = setup_.config.history_slots;
    const int nm = n_mat_;
    auto lt = law_table_;
    auto gmat = grains_.material;
    auto wmat = walls_.material;
    auto pf = np.first;
    auto ps = np.second;
    auto wg = nwp.grain;
    auto ww = nwp.wall;
    hist_ = HistoryRemap<ExecSpace>::grain_pairs(
        pairs_, hist_, np, HistorySlots<memory_space>{lt, gmat, gmat, pf, ps, nm, min_slots});
    whist_ = HistoryRemap<ExecSpace>::wall_pairs(
        wpairs_, whist_, nwp, HistorySlots<memory_space>{lt, gmat, wmat, wg, ww, nm, min_slots});
    pairs_ = np;
    wpairs_ = nwp;
    hist_next_ = ContactHistory<memory_space>(hist_.offset);
    whist_next_ = ContactHistory<memory_space>(whist_.offset);
    pres_ = PairResults<memory_space>(pairs_.count, false);
    wres_ = PairResults<memory_space>(wpairs_.count, true);
    pair_shift_ =
        typename GrainState<memory_space>::Vec3View("grainlab::DemEngine::pair_shift", pairs_.count);
    Kokkos::deep_copy(grains_.position_at_build, grains_.position);
    for (int w = 0; w < n_walls(); ++w)
      for (int d = 0; d < 3; ++d) wall_point_at_build_[size_t(w) * 3 + d] = wall_point_h_(w, d);
    ++rebuilds_;
  }

  template <bool Symmetric, ContactInterpolation Interp>
  int launch_pairs(double dt_inc) {
    if (any_periodic_) {
      GrainPairForces<ExecSpace, Law, Symmetric, Interp, true> k{
          grains_, morph_, pairs_, hist_, hist_next_, pres_, law_table_, n_mat_, dt_inc, cells_d_};
      return k.launch();
    }
    GrainPairForces<ExecSpace, Law, Symmetric, Interp> k{grains_, morph_,     pairs_, hist_,  hist_next_,
                                                         pres_,   law_table_, n_mat_, dt_inc, cells_d_};
    return k.launch();
  }

  template <bool Symmetric>
  int launch_pairs_for(double dt_inc) {
    switch (interp_) {
      case ContactInterpolation::Trilinear:
        return launch_pairs<Symmetric, ContactInterpolation::Trilinear>(dt_inc);
      case ContactInterpolation::TrilinearSmoothGradient:
        return launch_pairs<Symmetric, ContactInterpolation::TrilinearSmoothGradient>(dt_inc);
      default:
        return launch_pairs<Symmetric, ContactInterpolation::Cubic>(dt_inc);
    }
  }

  /// \brief Contact forces at the current configuration; the tangential history
  ///        advances by dt_inc (0: initial evaluation). Redone with wider history on overflow.
  void evaluate_forces(double dt_inc, Stopwatch* sw = nullptr) {
    ProfilingRegion region("grainlab::DemEngine::evaluate_forces");
    for (;;) {
      const int need = symmetric_ ? launch_pairs_for<true>(dt_inc) : launch_pairs_for<false>(dt_inc);
      if (need <= 0) break;
      hist_ = HistoryRemap<ExecSpace>::widen(hist_, hist_next_.count);
      hist_next_ = ContactHistory<memory_space>(hist_.offset);
    }
    if (any_periodic_) update_pair_shifts();
    if (sw) times_.grain_pairs += sw->lap();
    for (;;) {
      WallForces<ExecSpace, Law> k{grains_,     morph_, walls_,     wpairs_, whist_,
                                   whist_next_, wres_,  law_table_, n_mat_,  dt_inc};
      const int need = k.launch();
      if (need <= 0) break;
      whist_ = HistoryRemap<ExecSpace>::widen(whist_, whist_next_.count);
      whist_next_ = ContactHistory<memory_space>(whist_.offset);
    }
    if (sw) times_.walls += sw->lap();
    std::swap(hist_, hist_next_);
    std::swap(whist_, whist_next_);
    if (ForceAccumulationTraits<ExecSpace>::use_atomics) {
      Kokkos::deep_copy(grains_.force, 0.0);
      Kokkos::deep_copy(grains_.torque, 0.0);
      ForceScatter<ExecSpace>::scatter(grains_, pairs_, pres_, wpairs_, wres_, dt_inc);
    }
  }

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
  Kokkos::View<double*, memory_space> cell_power_scratch_;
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

}  // namespace grainlab
