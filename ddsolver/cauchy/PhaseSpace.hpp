/// \file PhaseSpace.hpp
/// \brief Search coordinates of the local phase space: the metric transform
///        (eps' = C^{1/2} eps, sigma' = C^{-1/2} sigma) followed by the history
///        coordinates, so that the squared Euclidean distance in these coordinates is
///        the data-driven distance (Eq. 4.5) plus the history terms:
///          [eps' (6)] [sigma' (6)] [w D/sqrt(c)  (energy)] [w_g q_g (internal variables)]
///        with c the metric scale (mean eigenvalue of C). The query's history
///        coordinates are those of the material point's converged state, so that among
///        mechanically equidistant candidates the one whose dissipation (or internal
///        variables) is closest to the current one wins.
#pragma once

#include <string>
#include <vector>

#include "ddsolver/core/DataPoints.hpp"

namespace grainlab {
namespace dd {

/// \brief Which parts of the mechanical state enter the search: the full state (the
///        boundary-value solver), only the strain (strain-driven material point, Eq.
///        4.21) or only the stress (stress-driven material point).
enum class StateCoordinates { StrainStress, Strain, Stress };

/// \brief The coordinate map of one solver.
class PhaseSpace {
 public:
  PhaseSpace(const Metric& metric, const HistorySpec& history, const DataPoints& data,
             StateCoordinates state);

  /// \brief Dimension of the search coordinates.
  int dims() const { return dims_; }
  /// \brief Row-major n x dims() float coordinates of all data points.
  std::vector<float> data_coordinates(const DataPoints& data) const;
  /// \brief Coordinates (double) of a query: mechanical state (eps, sig) and the history
  ///        coordinates taken from the material point's converged state h.
  void query(const Vec6& eps, const Vec6& sig, const HistoryState& h, double* out) const;
  /// \brief Squared distance in search coordinates (double) between a query and data point i.
  double squared_distance(const double* query, const DataPoints& data, int64_t i) const;
  /// \brief One-line description of the coordinates (stored with saved indices).
  std::string describe() const;
  /// \brief Coordinates (double) of data point i (dims() values).
  void point(const DataPoints& data, int64_t i, double* out) const;
  /// \brief Number of mechanical coordinates (12, or 6 for one half), before the history ones.
  int mechanical_dims() const { return state_ == StateCoordinates::StrainStress ? 12 : 6; }
  /// \brief Squared distance of the history coordinates alone (dissipation coordinate,
  ///        internal variables; 0 without) between a query and data point i [Pa].
  double history_squared_distance(const double* query, const DataPoints& data, int64_t i) const;
  /// \brief Which parts of the mechanical state enter the search.
  StateCoordinates state() const { return state_; }
  /// \brief The metric of the coordinates.
  const Metric& metric() const { return metric_; }

 private:
  Metric metric_;
  StateCoordinates state_;
  bool energy_ = false;
  double energy_scale_ = 0;  ///< w / sqrt(c)
  int nq_ = 0;
  std::vector<double> q_weight_;
  int dims_ = 0;
  std::string history_;
};

}  // namespace dd
}  // namespace grainlab
