/// \file MicropolarHistory.hpp
/// \brief The two history parametrizations of the micropolar data-driven solver, with the
///        rules of the Cauchy solver (core/History.hpp):
///        - energy-based (thesis section 6.4, Eqs. 6.30-6.32): the phase space is augmented
///          with the free energy A and the dissipation D of every data point; a data point
///          is attainable at step k+1 from a material point's converged state at step k if
///          the discrete Clausius-Planck inequality (Eq. 6.31) holds
///          (dissipation_admissible_work);
///        - internal variables (section 4.4, Eq. 4.17): state variables q of every data
///          point appended to the search coordinates, the query carrying those of the
///          material point's converged state.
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

/// \brief Per-material-point internal-variable history over a data set with internal-variable
///        columns: the data points' q (the columns of HistorySpec::groups, in group order)
///        and every material point's converged q, committed after every load step.
class MicropolarInternalVariables {
 public:
  /// \brief `q`: q.size() / components values per data point (finite); `initial`: the q of
  ///        every material point before the first commit (components values); `weights`:
  ///        one per component, the group weights of the spec (<= 0: the assigner's default,
  ///        sqrt of the metric scale). Throws for inconsistent sizes or a spec whose mode
  ///        is not InternalVariables.
  MicropolarInternalVariables(const HistorySpec& spec, int components, std::vector<double> q,
                              std::vector<double> weights, const std::vector<double>& initial,
                              int64_t points);

  /// \brief Internal-variable components per point.
  int components() const { return nq_; }
  /// \brief Number of data points.
  int64_t data_points() const { return static_cast<int64_t>(q_.size()) / nq_; }
  /// \brief Number of material points.
  int64_t points() const { return static_cast<int64_t>(state_.size()) / nq_; }
  /// \brief q of data point id (components() values).
  const double* data(int64_t id) const { return &q_[static_cast<size_t>(id * nq_)]; }
  /// \brief Converged q of material point e (components() values).
  const double* state(int64_t e) const { return &state_[static_cast<size_t>(e * nq_)]; }
  /// \brief Weight of component c as given by the spec (<= 0: default).
  double weight(int c) const { return weights_[static_cast<size_t>(c)]; }
  /// \brief Make the q of data points `ids` (one per material point) the converged ones.
  void commit(const std::vector<int64_t>& ids);
  const HistorySpec& spec() const { return spec_; }

 private:
  HistorySpec spec_;
  int nq_;
  std::vector<double> q_, weights_, state_;
};

}  // namespace dd
}  // namespace grainlab
