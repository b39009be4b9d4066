/// \file ElasticGrid.hpp
/// \brief Linear elastic states sigma = C eps on a regular grid of Mandel strain
///        components, as a function of the row number: the rows of elastic_grid_dataset
///        (Synthetic.hpp) generated block by block, so that a data set larger than the
///        memory can be streamed to a file and the benchmark can fill the solver's
///        arrays without an intermediate material data set.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ddsolver/core/Mandel.hpp"
#include "host/io/MaterialDataSet.hpp"

namespace grainlab {
namespace dd {

/// \brief The grid: n points per component over [lo[i], hi[i]] of the Mandel strain
///        components `components` (others zero); row order: first component fastest.
struct ElasticGrid {
  Mat6 C;
  std::vector<int> components;
  std::vector<double> lo, hi;
  int n = 0;

  /// \brief Validates (1 to 6 components in 0..5, finite ranges with hi >= lo, n >= 1, at
  ///        most 2^31 - 1 rows: the solvers' index limit); throws naming the bad value.
  ElasticGrid(const Mat6& C, const std::vector<int>& components, const std::vector<double>& lo,
              const std::vector<double>& hi, int n);
  /// \brief n^components.size().
  int64_t rows() const { return rows_; }
  /// \brief Strain of row p (0 <= p < rows()).
  Vec6 strain(int64_t p) const;

 private:
  int64_t rows_ = 0;
};

/// \brief Columns of the elastic data sets: eps_1..6, sig_1..6, A (= W(eps)), D (= 0).
const std::vector<std::string>& elastic_columns();

/// \brief The elastic_columns() row of strain e (sigma = C e) into v[0..13].
void elastic_row(const Mat6& C, const Vec6& e, double* v);

/// \brief Append the elastic_columns() row of strain e (sigma = C e) to v.
void push_elastic_row(const Mat6& C, const Vec6& e, std::vector<double>& v);

/// \brief Rows [first, first + count) of the grid, elastic_columns(), row-major, into `out`
///        (resized); parallel over the rows (OpenMP).
void elastic_grid_rows(const ElasticGrid& g, int64_t first, int64_t count, std::vector<double>& out);

/// \brief Provenance of elastic grid data sets (generator, points per dimension).
io::Attributes elastic_grid_provenance(const ElasticGrid& g);

/// \brief Write the grid as a material data set file (one trajectory "grid", the rows,
///        columns and provenance of elastic_grid_dataset followed by `extra_provenance`)
///        in blocks of `block_rows` rows through MaterialDataSetWriter (temporary file,
///        then rename). Memory: one block (block_rows x 14 doubles, 7.3 MB by default),
///        whatever the grid size. Returns the rows written.
int64_t write_elastic_grid_dataset(const std::string& path, const ElasticGrid& g,
                                   const io::Attributes& extra_provenance, int64_t block_rows = 1 << 16);

}  // namespace dd
}  // namespace grainlab
