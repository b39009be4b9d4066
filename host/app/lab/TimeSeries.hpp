/// \file TimeSeries.hpp
/// \brief A run's time series: rows of named double columns, each row tagged with the
///        stage it belongs to; written as CSV and as HDF5 (docs/formats/lab-run.md), both
///        atomically (temporary name, then rename).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace grainlab {
namespace lab {

/// \brief Format name and schema version of the HDF5 time-series file.
constexpr const char* kTimeSeriesFormat = "grainlab.lab_timeseries";
constexpr int64_t kTimeSeriesVersion = 1;

/// \brief Rows of named columns, tagged by stage.
class TimeSeries {
 public:
  /// \brief Columns in storage order (names: letters, digits, '_').
  explicit TimeSeries(std::vector<std::string> columns);
  /// \brief Append one row (as many values as columns) of stage `stage`.
  void append(const std::string& stage, const std::vector<double>& row);
  /// \brief Column index by name; throws grainlab::Error naming the column when absent.
  int column(const std::string& name) const;
  /// \brief Values of one column (all rows, or those of one stage when `stage` is given).
  std::vector<double> values(const std::string& name, const std::string& stage = "") const;
  const std::vector<std::string>& columns() const { return columns_; }
  /// \brief Stage names in order of first appearance.
  const std::vector<std::string>& stages() const { return stages_; }
  size_t rows() const { return stage_of_row_.size(); }
  /// \brief CSV: header "stage,<columns>", one line per row, values with 17 significant digits.
  void write_csv(const std::string& path) const;
  /// \brief HDF5: /values [rows, columns] float64, /stage_index [rows] int64, column and stage
  ///        names as string lists, schema attributes.
  void write_hdf5(const std::string& path) const;
  /// \brief Read a file of write_hdf5() (`grainlab run --resume`); throws naming the file
  ///        when it is not a time series of this schema version.
  static TimeSeries read_hdf5(const std::string& path);
  /// \brief Keep the first `n` rows (n <= rows()).
  void truncate(size_t n);

 private:
  std::vector<std::string> columns_;
  std::vector<std::string> stages_;
  std::vector<int64_t> stage_of_row_;
  std::vector<double> data_;
};

}  // namespace lab
}  // namespace grainlab
