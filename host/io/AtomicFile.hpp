/// \file AtomicFile.hpp
/// \brief Write-to-temporary-then-rename, so a crash never leaves a truncated file.
#pragma once

#include <string>

namespace grainlab {
namespace io {

/// \brief Owns a temporary path next to a target path. Write everything to
///        temp_path(), then call commit() to rename it over the target atomically
///        (same directory, same filesystem). If commit() is never reached (an
///        exception, a kill), the previous target file is untouched and the
///        destructor removes the temporary.
class AtomicFile {
 public:
  explicit AtomicFile(std::string target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// \brief The temporary path to write to ("<target>.tmp-<pid>").
  const std::string& temp_path() const { return temp_; }
  /// \brief The final path.
  const std::string& target() const { return target_; }
  /// \brief fsync the temporary and rename it to the target. Call it only after the writer
  ///        closed the temporary with every status checked (h5::Location::close(), a
  ///        checked std::ofstream close): a failed write must throw before commit. A failed
  ///        fsync, close or rename throws grainlab::IoError naming the target; the
  ///        temporary is then removed (destructor) and the previous target left untouched.
  void commit();

 private:
  std::string target_;
  std::string temp_;
  bool committed_ = false;
};

/// \brief Write a whole text file atomically.
void write_text_file_atomic(const std::string& path, const std::string& contents);

/// \brief Create `directory` (and parents) if missing; throws grainlab::Error naming it.
void ensure_directory(const std::string& directory);

}  // namespace io
}  // namespace grainlab
