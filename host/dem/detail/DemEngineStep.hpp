/// \file DemEngineStep.hpp
/// \brief DemEngine members of the step loop: step(), run(), rebuild(), the candidate
///        list rebuild with the history remap, the force evaluation (grain pairs, walls,
///        scatter), the energies and the failure check. Included only by
///        host/dem/DemEngine.cpp.
#pragma once

#include <climits>
#include <cmath>
#include <utility>

#include "host/dem/DemEngine.hpp"
#include "host/dem/DemFailureDiagnosis.hpp"
#include "host/dem/ViewTransfer.hpp"
#include "host/dem/detail/Stopwatch.hpp"
#include "kernels/BroadPhase.hpp"
#include "kernels/FailureScan.hpp"
#include "kernels/ForceScatter.hpp"
#include "kernels/GrainPairForces.hpp"
#include "kernels/HistoryRemap.hpp"
#include "kernels/Integrator.hpp"
#include "kernels/WallForces.hpp"

namespace grainlab {
namespace dem {
namespace detail {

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

}  // namespace detail

template <class ExecSpace>
void DemEngine<ExecSpace>::check_failure() const {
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

/// Host copies of the state for the diagnosis (host/dem/DemFailureDiagnosis.cpp), which
/// throws DemFailure.
template <class ExecSpace>
void DemEngine<ExecSpace>::throw_failure(const FailureScanValue& v) const {
  DemFailureEvidence e;
  e.nonfinite_grain = v.nonfinite_grain;
  e.step_ratio = v.step_ratio;
  e.step_grain = v.step_grain;
  e.overlap_ratio = v.overlap_ratio;
  if (v.nonfinite_grain == INT_MAX && !(v.step_ratio > setup_.config.max_step_fraction)) {
    // An overlap: the grains of the worst grain pair, or the grain of the worst wall pair.
    if (v.overlap_item < pairs_.count) {
      auto first = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(),
                                                       Kokkos::subview(pairs_.first, v.overlap_item));
      auto second = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(),
                                                        Kokkos::subview(pairs_.second, v.overlap_item));
      e.overlap_first = first();
      e.overlap_second = second();
    } else {
      auto g = Kokkos::create_mirror_view_and_copy(
          Kokkos::HostSpace(), Kokkos::subview(wpairs_.grain, v.overlap_item - pairs_.count));
      e.overlap_first = g();
    }
  }
  e.n_grains = n_;
  e.position = view_to_vector(grains_.position);
  e.orientation = view_to_vector(grains_.orientation);
  e.velocity = view_to_vector(grains_.velocity);
  e.angular_velocity = view_to_vector(grains_.angular_velocity);
  e.mass = view_to_vector(grains_.mass);
  e.radius = view_to_vector(radius_);
  e.specimen = view_to_vector(grains_.specimen);
  e.material = view_to_vector(grains_.material);
  e.n_materials = n_mat_;
  const auto laws = view_to_vector(law_table_);
  for (const Law::Params& p : laws) e.law_kn.push_back(p.kn);
  e.steps = steps_;
  e.time = time_;
  e.dt = dt_;
  e.config = setup_.config;
  throw_dem_failure(e);
}

template <class ExecSpace>
void DemEngine<ExecSpace>::step() {
  ProfilingRegion region("grainlab::DemEngine::step");
  detail::Stopwatch sw(profile_);
  const double max_d2 = VerletNoSquish<ExecSpace>::first_half(grains_, loads_, dt_);
  move_walls();
  upload_walls();
  if (any_periodic_) advance_cells();
  times_.integrate_first += sw.lap();
  const double half = 0.5 * skin_;
  // Periodic grains are wrapped into their cells at fixed steps, not at the rebuilds a
  // batch shares: every specimen of a batch is wrapped where it would be alone.
  if (any_periodic_ && steps_ % setup_.config.wrap_interval == 0)
    rebuild_lists(true);
  else if (max_d2 > half * half || max_wall_shift() > half ||
           (any_periodic_ && std::sqrt(max_d2) + max_cell_shift() > half))
    rebuild_lists(false);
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

template <class ExecSpace>
void DemEngine<ExecSpace>::rebuild() {
  upload_walls();
  rebuild_lists(true);
  evaluate_forces(0.0);
  VerletNoSquish<ExecSpace>::second_half(grains_, loads_, pairs_, pres_, wpairs_, wres_, 0.0, false);
}

template <class ExecSpace>
void DemEngine<ExecSpace>::run(int64_t n) {
  for (int64_t k = 0; k < n; ++k) step();
}

template <class ExecSpace>
std::vector<DemEnergyReport> DemEngine<ExecSpace>::energies() const {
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

template <class ExecSpace>
void DemEngine<ExecSpace>::rebuild_lists(bool wrap) {
  ProfilingRegion region("grainlab::DemEngine::rebuild_lists");
  if (any_periodic_) {
    check_cell_widths();
    // A wrap rounds positions: only at the fixed wrap steps (step()), construction and
    // rebuild(). The lists do not need it (the broadphase bins modulo the cell).
    if (wrap) PeriodicKernels<ExecSpace>::wrap(cells_d_, grains_.position, grains_.velocity, grains_.specimen,
                                                grains_.flags);
    cells_at_build_ = cells_h_;
  }
  auto np = any_periodic_
                ? BroadPhase<ExecSpace>::build_pairs(grains_.position, radius_, volume_, grains_.morphology,
                                                     morph_.size(), spec_off_, skin_, cells_d_, cells_h_)
                : BroadPhase<ExecSpace>::build_pairs(grains_.position, radius_, volume_, grains_.morphology,
                                                     morph_.size(), spec_off_, skin_);
  if (np.nonfinite_specimen >= 0)
    throw NumericalFailure(cat("DemEngine: at step ", steps_, " a grain position of specimen ",
                               np.nonfinite_specimen,
                               " is not finite (the run became unstable: reduce the time step)"));
  auto nwp = BroadPhase<ExecSpace>::build_wall_pairs(grains_.position, radius_, walls_, wall_spec_, spec_off_,
                                                     skin_);
  // History slots: none for frictionless material pairs, else max(minimum, 2 x carried).
  using Slots = detail::HistorySlots<memory_space>;
  const int min_slots = setup_.config.history_slots;
  const int nm = n_mat_;
  auto lt = law_table_;
  auto gmat = grains_.material;
  auto wmat = walls_.material;
  auto pf = np.first;
  auto ps = np.second;
  auto wg = nwp.grain;
  auto ww = nwp.wall;
  hist_ =
      HistoryRemap<ExecSpace>::grain_pairs(pairs_, hist_, np, Slots{lt, gmat, gmat, pf, ps, nm, min_slots});
  whist_ =
      HistoryRemap<ExecSpace>::wall_pairs(wpairs_, whist_, nwp, Slots{lt, gmat, wmat, wg, ww, nm, min_slots});
  pairs_ = np;
  wpairs_ = nwp;
  hist_next_ = ContactHistory<memory_space>(hist_.offset);
  whist_next_ = ContactHistory<memory_space>(whist_.offset);
  pres_ = PairResults<memory_space>(pairs_.count, false);
  wres_ = PairResults<memory_space>(wpairs_.count, true);
  pair_shift_ = typename GrainState<memory_space>::Vec3View("grainlab::DemEngine::pair_shift", pairs_.count);
  Kokkos::deep_copy(grains_.position_at_build, grains_.position);
  for (int w = 0; w < n_walls(); ++w)
    for (int d = 0; d < 3; ++d) wall_point_at_build_[size_t(w) * 3 + d] = wall_point_h_(w, d);
  ++rebuilds_;
}

template <class ExecSpace>
template <bool Symmetric, ContactInterpolation Interp>
int DemEngine<ExecSpace>::launch_pairs(double dt_inc) {
  if (any_periodic_) {
    GrainPairForces<ExecSpace, Law, Symmetric, Interp, true> k{
        grains_, morph_, pairs_, hist_, hist_next_, pres_, law_table_, n_mat_, dt_inc, cells_d_};
    return k.launch();
  }
  GrainPairForces<ExecSpace, Law, Symmetric, Interp> k{grains_, morph_,     pairs_, hist_,  hist_next_,
                                                       pres_,   law_table_, n_mat_, dt_inc, cells_d_};
  return k.launch();
}

template <class ExecSpace>
template <bool Symmetric>
int DemEngine<ExecSpace>::launch_pairs_for(double dt_inc) {
  switch (interp_) {
    case ContactInterpolation::Trilinear:
      return launch_pairs<Symmetric, ContactInterpolation::Trilinear>(dt_inc);
    case ContactInterpolation::TrilinearSmoothGradient:
      return launch_pairs<Symmetric, ContactInterpolation::TrilinearSmoothGradient>(dt_inc);
    default:
      return launch_pairs<Symmetric, ContactInterpolation::Cubic>(dt_inc);
  }
}

/// Contact forces at the current configuration; the tangential history advances by dt_inc
/// (0: initial evaluation). Redone with wider history on overflow.
template <class ExecSpace>
void DemEngine<ExecSpace>::evaluate_forces(double dt_inc, detail::Stopwatch* sw) {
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

}  // namespace dem
}  // namespace grainlab
