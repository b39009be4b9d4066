/// \file Hdf5Append.hpp
/// \brief Extendible (chunked, unlimited rows) 2D float64 datasets for files that grow
///        during long runs, and opening an existing HDF5 file for appending.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/io/Hdf5.hpp"

namespace grainlab {
namespace io {
namespace h5 {

/// \brief Open an existing grainlab HDF5 file read-write (for appending rows); throws a
///        clear error if it is missing, not HDF5, or not writable.
Location open_file_rw(const std::string& path);

/// \brief Create a 2D float64 dataset of shape (rows, cols) with an unlimited first
///        dimension, chunked by `chunk_rows` rows and deflate-compressed, holding the
///        given row-major values (rows = values.size() / cols, may be 0).
void create_extendible_rows(const Location& loc, const std::string& name, int64_t cols,
                            const std::vector<double>& values, int64_t chunk_rows = 1024);

/// \brief Append rows (row-major, values.size() a multiple of the column count) to an
///        extendible dataset; returns the new row count. Throws naming the dataset if it
///        is not extendible or the column count differs.
int64_t append_rows(const Location& loc, const std::string& name, const std::vector<double>& values);

/// \brief Whether a dataset has an unlimited first dimension.
bool is_extendible(const Location& loc, const std::string& name);

}  // namespace h5
}  // namespace io
}  // namespace grainlab
