/// \file RunFolder.hpp
/// \brief Run folders of `grainlab run` are locked and never silently mixed
///        (docs/formats/lab-run.md "Locking, reuse and resume"): a run holds an exclusive
///        flock(2) on <dir>/.lock, whose text names the holder (pid, host, start time);
///        the kernel drops the lock when the holder dies, so a stale lock of a dead process
///        is simply taken over. A non-empty folder is used only when it is a resumable run
///        of the same recipe, or after clear_run_folder() (`--force`).
#pragma once

#include <string>

namespace grainlab {
namespace lab {

/// \brief The exclusive lock of one run folder, held for the object's lifetime.
class RunFolderLock {
 public:
  /// \brief Create `dir` if needed and lock it; throws grainlab::Error naming the holder
  ///        ("run folder 'DIR' is in use by pid P on host H since T") when another live
  ///        process holds it.
  explicit RunFolderLock(const std::string& dir);
  ~RunFolderLock();
  RunFolderLock(const RunFolderLock&) = delete;
  RunFolderLock& operator=(const RunFolderLock&) = delete;

 private:
  int fd_ = -1;
};

/// \brief Whether `dir` holds nothing but the lock file (or does not exist).
bool run_folder_empty(const std::string& dir);
/// \brief Remove every entry of `dir` except the lock file (`--force`).
void clear_run_folder(const std::string& dir);
/// \brief Remove the temporaries "*.tmp-PID" (host/io/AtomicFile.hpp) under `dir` whose
///        process PID no longer exists; returns how many were removed.
int remove_stale_temporaries(const std::string& dir);
/// \brief Refuse a run name that is not one path component below the output root ("",
///        ".", "..", or containing '/' or '\\'): `runs/..` would be the working directory.
void require_safe_run_name(const std::string& name);

/// \brief The folder of a run: `resume` when given, else `out`, else runs/<name> (the
///        name checked by require_safe_run_name).
std::string run_folder_path(const std::string& resume, const std::string& out, const std::string& name);

/// \brief The text of a file ("" when it cannot be read).
std::string file_text(const std::string& path);

/// \brief What a locked folder holds, for prepare_run_folder.
struct RunFolderState {
  std::string what = "run";          ///< "run" or "campaign" (messages)
  std::string command = "grainlab run";  ///< the sub-command (messages)
  std::string status;                ///< the manifest's status ("" when there is none)
  bool resumable = false;            ///< an unfinished run with a resume point
  bool same_recipe = false;          ///< its recipe is the one given now
};

/// \brief Make the locked folder `dir` ready: a resume needs a resumable run; a new run
///        needs an empty folder, which `force` clears, else it is refused pointing to
///        `--resume` (an unfinished run of the same recipe) or to `--force`. Then the
///        stale temporaries are removed; returns how many.
int prepare_run_folder(const std::string& dir, bool resume, bool force, const RunFolderState& state);

}  // namespace lab
}  // namespace grainlab
