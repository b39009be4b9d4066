/// \file IndexFile.hpp
/// \brief The grainlab header of saved index files and atomic (temp + rename) writing.
///        File layout: text header lines "key=value" framed by a magic first line and
///        an "end" line, then the binary payload of the index kind.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "search/ClosestPointIndex.hpp"

namespace grainlab {
namespace search {
namespace detail {

/// \brief Schema version written by this build (readers refuse others).
constexpr int kIndexFileSchemaVersion = 1;

/// \brief An output file written to "<path>.tmp-<pid>" and renamed over path by
///        commit(); the temporary is removed when commit() is never reached.
class AtomicOutputFile {
 public:
  explicit AtomicOutputFile(std::string path);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;
  /// \brief The open temporary file.
  std::FILE* get() const { return file_; }
  /// \brief Flush, fsync, close and rename to the target path; throws on failure.
  void commit();

 private:
  std::string path_;
  std::string temp_;
  std::FILE* file_ = nullptr;
};

/// \brief RAII input file; throws SearchError naming the path when it cannot be opened.
class InputFile {
 public:
  explicit InputFile(const std::string& path);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  /// \brief The open file.
  std::FILE* get() const { return file_; }

 private:
  std::FILE* file_ = nullptr;
};

/// \brief Write the grainlab header.
void write_index_header(std::FILE* file, const std::string& path, const SavedIndexInfo& info);
/// \brief Read and check the grainlab header (magic, schema version, required keys).
SavedIndexInfo read_index_header(std::FILE* file, const std::string& path);
/// \brief fwrite that throws SearchError naming the path on a short write.
void write_bytes(std::FILE* file, const std::string& path, const void* data, size_t bytes);
/// \brief fread that throws SearchError naming the path on a short read (truncated file).
void read_bytes(std::FILE* file, const std::string& path, void* data, size_t bytes);

}  // namespace detail
}  // namespace search
}  // namespace grainlab
