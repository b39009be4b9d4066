/// \file MaterialDataSet.hpp
/// \brief Material data sets: trajectories (one per unit-cell run or loading path) of
///        local states, rows with NAMED columns (strain and stress in Mandel notation
///        eps_1..eps_6, sig_1..sig_6; optional free energy A, dissipation D, internal
///        variables), with provenance. HDF5 layout "grainlab-material-dataset" version 1
///        (docs/formats/material-dataset.md); trajectories are extendible so that long
///        runs can append rows.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace grainlab {
namespace io {

/// \brief Format name and schema version of material data set files.
constexpr const char* kMaterialDatasetFormat = "grainlab-material-dataset";
constexpr int64_t kMaterialDatasetSchemaVersion = 1;

/// \brief Key/value string attributes (provenance).
using Attributes = std::vector<std::pair<std::string, std::string>>;

/// \brief The Mandel strain and stress column names eps_1..eps_6, sig_1..sig_6.
const std::vector<std::string>& cauchy_state_columns();

/// \brief One trajectory: rows x columns values, row-major.
struct Trajectory {
  std::string name;
  Attributes attributes;
  std::vector<double> values;
};

/// \brief A material data set: column names shared by all trajectories.
struct MaterialDataSet {
  std::vector<std::string> columns;
  Attributes provenance;
  std::vector<Trajectory> trajectories;

  /// \brief Number of columns.
  int64_t column_count() const { return static_cast<int64_t>(columns.size()); }
  /// \brief Rows of trajectory t.
  int64_t rows(size_t t) const;
  /// \brief Total rows over all trajectories.
  int64_t total_rows() const;
  /// \brief Index of a column, -1 when absent.
  int column_index(const std::string& name) const;
  /// \brief Index of a column; throws naming `where`, the column and the available ones.
  int require_column(const std::string& name, const std::string& where) const;
  /// \brief Append a trajectory (values row-major with column_count() per row).
  Trajectory& add_trajectory(const std::string& name, std::vector<double> values = {},
                             Attributes attributes = {});
  /// \brief Check column names (non-empty, [A-Za-z0-9_.] only, unique), that every
  ///        trajectory holds whole rows, and that every value is finite; messages name
  ///        `where`, the trajectory, the row and the column.
  void validate(const std::string& where) const;
};

/// \brief Write a data set (temporary file, then rename); trajectories are written as
///        extendible datasets. Validates first.
void write_material_dataset(const std::string& path, const MaterialDataSet& ds);

/// \brief Writes a data set file trajectory by trajectory and block by block, for data
///        sets larger than the memory: the same file as write_material_dataset (schema
///        version 1, extendible `states`), written to a temporary next to `path` that
///        commit() renames over it; without commit() (an exception) the temporary is
///        removed and `path` is untouched. Memory: the caller's block.
class MaterialDataSetWriter {
 public:
  /// \brief Create the temporary file with the columns (validated) and the provenance.
  MaterialDataSetWriter(const std::string& path, const std::vector<std::string>& columns,
                        const Attributes& provenance);
  ~MaterialDataSetWriter();
  MaterialDataSetWriter(const MaterialDataSetWriter&) = delete;
  MaterialDataSetWriter& operator=(const MaterialDataSetWriter&) = delete;

  /// \brief Start the next trajectory (empty; name and attributes validated as by
  ///        MaterialDataSet::validate).
  void begin_trajectory(const std::string& name, const Attributes& attributes = {});
  /// \brief Append whole rows (row-major, finite; messages name the file, trajectory, row
  ///        and column) to the current trajectory.
  void append_rows(const std::vector<double>& values);
  /// \brief Rows written so far over all trajectories.
  int64_t total_rows() const;
  /// \brief Close the file and rename it over the target.
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// \brief Read and validate a data set file (schema, shapes, names, NaN/inf).
MaterialDataSet read_material_dataset(const std::string& path);

/// \brief What a data set file holds without its values: `layout` has the columns, the
///        provenance and every trajectory's name and attributes (values left empty);
///        `rows[t]` is the row count of trajectory t. Schema and shapes are validated.
struct MaterialDataSetHeader {
  MaterialDataSet layout;
  std::vector<int64_t> rows;
  /// \brief Total rows over all trajectories.
  int64_t total_rows() const;
};

/// \brief Read the header of a data set file (schema, columns, trajectories, shapes).
MaterialDataSetHeader read_material_dataset_header(const std::string& path);

/// \brief Receives one block of rows of trajectory `trajectory`: rows [first_row,
///        first_row + count), all columns, row-major.
using MaterialRowBlock = std::function<void(size_t trajectory, int64_t first_row, int64_t count,
                                            const std::vector<double>& values)>;

/// \brief Stream every trajectory's rows from the file in blocks of at most `block_rows`
///        rows (trajectory order), each validated (finite values; messages name the file,
///        trajectory, row and column) before `sink` sees it. Memory: one block, so a data
///        set larger than the machine's memory can be reduced to the columns a solver needs.
void stream_material_rows(const std::string& path, const MaterialDataSetHeader& header, int64_t block_rows,
                          const MaterialRowBlock& sink);

/// \brief Append rows to trajectory `name` of an existing file, creating the trajectory
///        (with `attributes`) when absent. The file is modified in place (see the format
///        document); rows are validated (whole rows, finite) before anything is written.
///        Returns the new row count of the trajectory.
int64_t append_material_rows(const std::string& path, const std::string& name,
                             const std::vector<double>& values, const Attributes& attributes = {});

}  // namespace io
}  // namespace grainlab
