/// \file MicropolarHistory.hpp
/// \brief Energy-based history of the micropolar data-driven solver (thesis section 6.4,
///        Eqs. 6.30-6.32): the phase space is augmented with the free energy A and the
///        dissipation D of every data point; a data point is attainable at step k+1 from a
///        material point's converged state at step k if the discrete Clausius-Planck
///        inequality (Eq. 6.31) holds, with the admissibility rule and tolerances of the
///        Cauchy solver (History.hpp: dissipation_admissible_work).
#pragma once

#include <cstdint>
#include <vector>

#include "ddsolver/core/History.hpp"
#include "ddsolver/micropolar/MicropolarState.hpp"

namespace grainlab {
namespace dd {

/// \brief Work term of Eq. 6.31 between states z0, z1 (layout L):
///        (sigma0 + sigma1)/2 : (eps1 - eps0) + (mu0 + mu1)/2 : (kappa1 - kappa0) [Pa].
double micropolar_work_increment(const MicropolarLayout& L, const double* z0, const double* z1);

/// \brief Converged state of a material point: its assigned data point (state, A, D
///        column) and the dissipation accumulated by Eq. 6.31 along the path.
struct MicropolarHistoryState {
  std::vector<double> z;  ///< layout().state() values; zeros for the virgin state
  double A = 0;
  double D = 0;
  double D_accumulated = 0;
};

/// \brief Per-material-point energy history over a data set with A and D columns.
class MicropolarEnergyHistory {
 public:
  /// \brief `A`, `D`: free energy and dissipation column of each data point [Pa]
  ///        (same length, finite); `points`: number of material points, all starting in
  ///        the virgin state (z = 0, A = 0, D = 0). Throws for inconsistent sizes or a
  ///        spec whose mode is not Energy.
  MicropolarEnergyHistory(const HistorySpec& spec, MicropolarLayout layout, std::vector<double> A,
                          std::vector<double> D, int64_t points);

  /// \brief Whether data point `id` with state y is attainable from point e's converged state.
  bool admissible(int64_t e, const double* y, int64_t id) const;
  /// \brief Make data points `ids` (states `y`, layout().state() values per material point)
  ///        the converged states; accumulates the Eq. 6.31 increments.
  void commit(const std::vector<int64_t>& ids, const std::vector<double>& y);

  const MicropolarHistoryState& state(int64_t e) const { return states_[static_cast<size_t>(e)]; }
  /// \brief Eq. 6.31 increment of each material point at the last commit [Pa].
  const std::vector<double>& last_increment() const { return last_; }
  int64_t points() const { return static_cast<int64_t>(states_.size()); }
  /// \brief Number of data points (length of the A and D columns).
  int64_t data_points() const { return static_cast<int64_t>(A_.size()); }
  /// \brief Dissipation column of data point `id` [Pa].
  double data_dissipation(int64_t id) const { return D_[static_cast<size_t>(id)]; }
  /// \brief Layout of the states.
  MicropolarLayout layout() const { return layout_; }
  const HistorySpec& spec() const { return spec_; }

 private:
  HistorySpec spec_;
  MicropolarLayout layout_;
  std::vector<double> A_, D_;
  std::vector<MicropolarHistoryState> states_;
  std::vector<double> last_;
};

}  // namespace dd
}  // namespace grainlab
