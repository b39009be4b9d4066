/// \file DemEnginePeriodic.hpp
/// \brief DemEngine members of the periodic cells: setup and upload, the prescribed
///        velocity gradient, cell advance, the list-rebuild bound of the image shifts,
///        the width check, pair shifts and cell power, and the cells' part of the saved
///        state. Included only by host/dem/DemEngine.cpp.
#pragma once

#include <algorithm>
#include <cmath>

#include "host/dem/DemEngine.hpp"

namespace grainlab {
namespace dem {

template <class ExecSpace>
void DemEngine<ExecSpace>::set_cell_velocity_gradient(int s, const Mat3d& L) {
  require(s >= 0 && s < n_specimens(), "DemEngine::set_cell_velocity_gradient: specimen ", s,
          " out of range (", n_specimens(), ")");
  require(cells_h_[s].periodic, "DemEngine::set_cell_velocity_gradient: specimen ", s, " is not periodic");
  std::vector<Mat3d> all = cell_velocity_gradients();
  all[s] = L;
  set_cell_velocity_gradients(all);
}

template <class ExecSpace>
std::vector<Mat3d> DemEngine<ExecSpace>::cell_velocity_gradients() const {
  std::vector<Mat3d> L(cells_h_.size());
  for (size_t q = 0; q < cells_h_.size(); ++q)
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) L[q][3 * r + k] = cells_h_[q].L[r][k];
  return L;
}

template <class ExecSpace>
void DemEngine<ExecSpace>::set_cell_velocity_gradients(const std::vector<Mat3d>& L) {
  const int ns = n_specimens();
  require(static_cast<int>(L.size()) == ns, "DemEngine::set_cell_velocity_gradients: ", L.size(),
          " velocity gradients for ", ns, " specimens");
  if (static_cast<int>(cell_change_d_.extent(0)) != ns) {  // once: a call every step allocates nothing
    cell_change_d_ = Kokkos::View<PeriodicCell*, memory_space>("grainlab::DemEngine::cell_change", ns);
    cell_change_h_ = Kokkos::create_mirror_view(cell_change_d_);
  }
  const auto& change = cell_change_h_;
  bool any = false;
  for (int s = 0; s < ns; ++s) {
    bool zero = true;
    for (int q = 0; q < 9; ++q) {
      require(std::isfinite(L[s][q]), "DemEngine::set_cell_velocity_gradients: specimen ", s,
              ": velocity gradient is not finite");
      zero = zero && L[s][q] == 0.0;
    }
    require(cells_h_[s].periodic || zero, "DemEngine::set_cell_velocity_gradients: specimen ", s,
            " is not periodic but gets a non-zero velocity gradient");
    change(s) = cells_h_[s];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) {
        change(s).L[r][k] = L[s][3 * r + k] - cells_h_[s].L[r][k];
        any = any || change(s).L[r][k] != 0.0;
      }
  }
  if (!any) return;
  Kokkos::deep_copy(cell_change_d_, change);
  const std::vector<double> dk = PeriodicKernels<ExecSpace>::add_affine_velocity(
      cell_change_d_, spec_off_d_, grains_.position, grains_.velocity, grains_.mass, grains_.flags, kGrainFixed,
      affine_work_scratch_);
  const std::vector<double> p_old = cell_power_;
  for (int s = 0; s < ns; ++s) {
    cell_work_[s] += dk[s];
    if (!cells_h_[s].periodic) continue;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) cells_h_[s].L[r][k] = L[s][3 * r + k];
  }
  upload_cells();
  update_pair_shifts();
  for (int s = 0; s < ns; ++s) cell_work_[s] += 0.5 * dt_ * (cell_power_[s] - p_old[s]);
}

template <class ExecSpace>
const PeriodicCell& DemEngine<ExecSpace>::cell(int s) const {
  require(s >= 0 && s < n_specimens(), "DemEngine::cell: specimen ", s, " out of range (", n_specimens(),
          ")");
  return cells_h_[s];
}

template <class ExecSpace>
double DemEngine<ExecSpace>::cell_volume(int s) const {
  return cell(s).periodic ? PeriodicCellOps::det(cell(s)) : 0.0;
}

/// Cells of the setup's specimens (periodic ones validated: no walls, finite, det h > 0),
/// zero cell work, per-specimen largest bounding radius.
template <class ExecSpace>
void DemEngine<ExecSpace>::upload_cells_from_setup() {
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
      require(PeriodicCellOps::det(cells_h_[s]) > 0.0, "DEM setup: specimen ", s,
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

template <class ExecSpace>
void DemEngine<ExecSpace>::upload_cells() {
  auto h = Kokkos::create_mirror_view(cells_d_);
  for (size_t s = 0; s < cells_h_.size(); ++s) h(s) = cells_h_[s];
  Kokkos::deep_copy(cells_d_, h);
}

/// h += dt L h for every periodic specimen with L != 0.
template <class ExecSpace>
void DemEngine<ExecSpace>::advance_cells() {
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

/// Half the largest change since the last build of sum_k |a_k| (cell vectors): the image
/// shift h n (|n_k| <= 1) of a pair moved at most twice this.
template <class ExecSpace>
double DemEngine<ExecSpace>::max_cell_shift() const {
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

/// Every width of a periodic cell must be >= 2 (2 r_max + skin): then the minimum image of
/// a pair is unique and no grain meets its own image.
template <class ExecSpace>
void DemEngine<ExecSpace>::check_cell_widths() const {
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

/// World shifts of the pairs and the cells' power at the current forces.
template <class ExecSpace>
void DemEngine<ExecSpace>::update_pair_shifts() {
  if (!any_periodic_) return;
  if (static_cast<int>(pair_shift_.extent(0)) != pairs_.count)
    pair_shift_ =
        typename GrainState<memory_space>::Vec3View("grainlab::DemEngine::pair_shift", pairs_.count);
  cell_power_ = PeriodicKernels<ExecSpace>::shifts_and_power(cells_d_, spec_off_d_, pairs_, pres_,
                                                             pair_shift_, cell_power_scratch_);
}

/// Per specimen, row-major 3x3 blocks of the cells into the state.
template <class ExecSpace>
void DemEngine<ExecSpace>::save_cells(DemEngineState& st) const {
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

/// The cells of a saved state (inverses recomputed), uploaded.
template <class ExecSpace>
void DemEngine<ExecSpace>::restore_cells(const DemEngineState& st) {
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

}  // namespace dem
}  // namespace grainlab
