/// \file Hdf5.hpp
/// \brief Thin RAII layer over the HDF5 C API: files, groups, typed datasets and
///        attributes, with errors that name the file and the object.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include "host/common/Error.hpp"

namespace grainlab {
namespace io {
namespace h5 {

/// \brief Owning HDF5 identifier (file, group, dataset, dataspace, type, attribute).
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// \brief Close without checking (destructors, unwinding); never throws.
  void reset() noexcept;
  /// \brief Close and check: a failed close (of a file: its final flush) throws
  ///        grainlab::IoError("<what>: ..."). The handle is released either way.
  void close(const std::string& what);

 private:
  hid_t id_ = H5I_INVALID_HID;
};

/// \brief An open HDF5 file (or a group inside one); remembers the file name for messages.
class Location {
 public:
  Location(Handle h, std::string file, std::string path)
      : h_(std::move(h)), file_(std::move(file)), path_(std::move(path)) {}
  hid_t id() const { return h_.id(); }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  /// \brief "file:/group/name" for error messages.
  std::string where(const std::string& name = "") const;
  /// \brief Flush and close, checking every step: for a file opened for writing, every
  ///        object of the file is flushed (H5Fflush) and the file closed (H5Fclose); a
  ///        failure (disk full, file size limit) throws grainlab::IoError naming the file.
  ///        A writer must call this before AtomicFile::commit(); the destructor only
  ///        releases the handle without checking.
  void close();

  bool has(const std::string& name) const;
  Location create_group(const std::string& name) const;
  Location open_group(const std::string& name) const;

  /// \brief Write a dataset of shape dims (row-major; product(dims) == data.size()).
  template <class T>
  void write(const std::string& name, const std::vector<T>& data, std::vector<hsize_t> dims = {}) const;
  /// \brief Read a whole dataset; its shape goes to *dims when given.
  template <class T>
  std::vector<T> read(const std::string& name, std::vector<hsize_t>* dims = nullptr) const;
  /// \brief Read rows [first, first + count) of a 2-D dataset of doubles (all columns,
  ///        row-major) into `out` (resized); for streaming large datasets block by block.
  void read_rows(const std::string& name, hsize_t first, hsize_t count, std::vector<double>& out) const;
  /// \brief Shape of a dataset.
  std::vector<hsize_t> shape(const std::string& name) const;

  void write_attr(const std::string& name, const std::string& value) const;
  void write_attr(const std::string& name, int64_t value) const;
  void write_attr(const std::string& name, double value) const;
  std::string read_attr_string(const std::string& name) const;
  int64_t read_attr_int(const std::string& name) const;
  double read_attr_double(const std::string& name) const;
  bool has_attr(const std::string& name) const;

  /// \brief Names of the direct children (groups and datasets), sorted.
  std::vector<std::string> children() const;

 private:
  Handle h_;
  std::string file_;
  std::string path_;
};

/// \brief Read a dataset and require its shape; -1 in `expected` matches any extent.
///        Throws "dataset <file:/path> has shape [..], expected [..]" otherwise.
template <class T>
std::vector<T> read_shaped(const Location& loc, const std::string& name,
                           const std::vector<int64_t>& expected) {
  std::vector<hsize_t> dims;
  std::vector<T> data = loc.read<T>(name, &dims);
  bool ok = dims.size() == expected.size();
  for (size_t a = 0; ok && a < dims.size(); ++a) ok = expected[a] < 0 || int64_t(dims[a]) == expected[a];
  if (!ok) {
    std::string got = "[", want = "[";
    for (size_t a = 0; a < dims.size(); ++a) got += (a ? ", " : "") + std::to_string(dims[a]);
    for (size_t a = 0; a < expected.size(); ++a)
      want +=
          std::string(a ? ", " : "") + (expected[a] < 0 ? std::string("any") : std::to_string(expected[a]));
    throw Error("dataset " + loc.where(name) + " has shape " + got + "], expected " + want + "]");
  }
  return data;
}

/// \brief Create (truncate) a file for writing. Every dataset written through Location::write
///        (and create_extendible_rows) is chunked with the Fletcher32 checksum filter, so a
///        flipped bit is detected on read ("checksum mismatch" naming file and dataset).
///        HDF5's own exit handler is disabled (H5dont_atexit): it crashes on a file whose
///        close failed, and grainlab closes every file it writes explicitly (Location::close).
Location create_file(const std::string& path);
/// \brief Open an existing file read-only; throws a clear error if it is not HDF5.
Location open_file(const std::string& path);

/// \brief Write a list of strings as two datasets: `<name>_chars` (uint8, all strings
///        concatenated) and `<name>_offsets` (int64, n + 1 entries; string m is
///        chars[offsets[m], offsets[m+1])).
void write_strings(const Location& loc, const std::string& name, const std::vector<std::string>& strings);
/// \brief Read n strings written by write_strings; throws naming the dataset when the
///        offsets are missing, of the wrong length, decreasing or beyond the characters.
std::vector<std::string> read_strings(const Location& loc, const std::string& name, int64_t n);

/// \brief Stamp the root with attributes "format" and "schema_version".
void write_schema(const Location& root, const std::string& format, int64_t version);
/// \brief Refuse a file whose "format" differs or whose "schema_version" is not supported.
void check_schema(const Location& root, const std::string& format, int64_t supported_version);
/// \brief Refuse a file whose "format" differs or whose "schema_version" lies outside
///        [oldest, newest]; returns the file's version.
int64_t check_schema(const Location& root, const std::string& format, int64_t oldest, int64_t newest);

}  // namespace h5
}  // namespace io
}  // namespace grainlab
