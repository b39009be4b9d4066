/// \file DataPoints.hpp
/// \brief A material data set flattened for the solvers: every row of every
///        trajectory as one data point with strain, stress and the history columns the
///        chosen parametrization needs, read by column name.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ddsolver/core/History.hpp"
#include "ddsolver/core/Metric.hpp"
#include "host/io/MaterialDataSet.hpp"

namespace grainlab {
namespace dd {

/// \brief Data points in row order (trajectory by trajectory).
struct DataPoints {
  int64_t n = 0;
  std::vector<double> eps;          ///< 6 per point (Mandel)
  std::vector<double> sig;          ///< 6 per point (Mandel) [Pa]
  std::vector<double> A;            ///< free energy density per point [Pa] (energy mode)
  std::vector<double> D;            ///< dissipation density per point [Pa] (energy mode)
  int nq = 0;                       ///< internal-variable components per point
  std::vector<double> q;            ///< nq per point (internal-variable mode)
  std::vector<double> q_weight;     ///< weight of each q component [sqrt(Pa)]
  std::vector<int32_t> trajectory;  ///< trajectory index of each point
  std::vector<int64_t> row;         ///< row within its trajectory
  std::vector<std::string> trajectory_names;

  Vec6 strain(int64_t i) const { return Eigen::Map<const Vec6>(&eps[static_cast<size_t>(6 * i)]); }
  Vec6 stress(int64_t i) const { return Eigen::Map<const Vec6>(&sig[static_cast<size_t>(6 * i)]); }
  bool has_energy() const { return !A.empty(); }
};

/// \brief Flatten a validated data set. Requires eps_1..eps_6 and sig_1..sig_6, plus A and
///        D (energy mode) or every internal-variable column (internal-variable mode);
///        throws naming `where` and the missing column, or if the data set has no rows.
DataPoints gather_data_points(const io::MaterialDataSet& ds, const HistorySpec& history, const Metric& metric,
                              const std::string& where);

/// \brief The same data points read straight from a data set file, streaming it in blocks
///        of `block_rows` rows: only the needed columns are kept, so a file of any number of
///        columns costs 8 bytes per needed value (12 for the Cauchy state, plus A, D or the
///        internal variables) and one block. Same validation and messages as reading the
///        file and calling gather_data_points.
DataPoints read_data_points(const std::string& path, const HistorySpec& history, const Metric& metric,
                            int64_t block_rows = 1 << 16);

/// \brief Initial history state of every material point: zero strain, stress, free energy
///        and dissipation; internal variables = the mean of the first rows of all
///        trajectories (the unloaded initial state of each unit-cell run).
HistoryState initial_history_state(const DataPoints& data);

/// \brief History state of data point i (strain, stress, A, D, q), keeping D_accumulated.
HistoryState history_state_of(const DataPoints& data, int64_t i, double D_accumulated);

}  // namespace dd
}  // namespace grainlab
