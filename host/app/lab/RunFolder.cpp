#include "host/app/lab/RunFolder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "host/common/Error.hpp"
#include "host/io/AtomicFile.hpp"

namespace grainlab {
namespace lab {
namespace fs = std::filesystem;

namespace {
constexpr const char* kLockName = ".lock";

std::string read_fd(int fd) {
  std::string s;
  char buf[256];
  if (::lseek(fd, 0, SEEK_SET) < 0) return s;
  ssize_t n;
  while ((n = ::read(fd, buf, sizeof buf)) > 0) s.append(buf, static_cast<size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}
}  // namespace

RunFolderLock::RunFolderLock(const std::string& dir) {
  io::ensure_directory(dir);
  const std::string path = dir + "/" + kLockName;
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(cat("cannot open the lock file '", path, "': ", std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string holder = read_fd(fd_);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw Error(cat("run folder '", dir, "' is in use by another run (",
                      holder.empty() ? std::string("holder unknown") : holder,
                      "); wait for it to end or choose another --out"));
    throw IoError(cat("cannot lock '", path, "': ", std::strerror(err)));
  }
  char host[256] = "unknown";
  ::gethostname(host, sizeof host - 1);
  const std::time_t t = std::time(nullptr);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  const std::string text = cat("pid ", ::getpid(), " on host ", host, " since ", when, "\n");
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
    throw IoError(cat("cannot write the lock file '", path, "': ", std::strerror(errno)));
}

RunFolderLock::~RunFolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock; the file stays (removing it would race)
}

bool run_folder_empty(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return true;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != kLockName) return false;
  return true;
}

void clear_run_folder(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename() == kLockName) continue;
    std::error_code ec;
    fs::remove_all(e.path(), ec);
    if (ec) throw IoError(cat("--force: cannot remove '", e.path().string(), "': ", ec.message()));
  }
}

int remove_stale_temporaries(const std::string& dir) {
  int removed = 0;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return 0;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_regular_file()) continue;
    const std::string name = it->path().filename().string();
    const auto pos = name.rfind(".tmp-");
    if (pos == std::string::npos || pos + 5 >= name.size()) continue;
    const std::string digits = name.substr(pos + 5);
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid == ::getpid()) continue;
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to judge)
    std::error_code rm;
    if (fs::remove(it->path(), rm)) ++removed;
  }
  return removed;
}

void require_safe_run_name(const std::string& name) {
  const bool only_dots = name.find_first_not_of('.') == std::string::npos;
  require(!name.empty() && !only_dots && name.find('/') == std::string::npos &&
              name.find('\\') == std::string::npos,
          "run name '", name,
          "' would not be a folder below the output root 'runs/' (\"..\" is the working directory); choose "
          "another [run] name or give --out");
}

std::string run_folder_path(const std::string& resume, const std::string& out, const std::string& name) {
  if (!resume.empty()) return resume;
  if (!out.empty()) return out;
  require_safe_run_name(name);
  return "runs/" + name;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int prepare_run_folder(const std::string& dir, bool resume, bool force, const RunFolderState& st) {
  if (resume) {
    require(st.resumable, "--resume: '", dir, "' holds no unfinished ", st.what, " to continue (status '", st.status,
            "'); start a new ", st.what, " with RECIPE --out DIR --force");
  } else if (!run_folder_empty(dir)) {
    if (force) {
      clear_run_folder(dir);
    } else {
      require(false, "run folder '", dir, "' is not empty",
              st.resumable && st.same_recipe
                  ? cat(": it holds an unfinished ", st.what, " of this recipe (status '", st.status,
                        "'); continue it with `", st.command, " --resume ", dir, "` or start over with --force")
                  : std::string(" (a previous run's files); start over there with --force (clears it) or choose "
                                "another --out"));
    }
  }
  return remove_stale_temporaries(dir);
}

}  // namespace lab
}  // namespace grainlab
