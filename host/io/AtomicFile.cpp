#include "host/io/AtomicFile.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "host/common/Error.hpp"

namespace grainlab {
namespace io {

AtomicFile::AtomicFile(std::string target)
    : target_(std::move(target)), temp_(target_ + ".tmp-" + std::to_string(::getpid())) {
  std::remove(temp_.c_str());
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicFile::commit() {
  // Only a temporary whose writer closed it successfully reaches this point; its data must
  // also reach the disk (fsync reports delayed write errors) before it may replace the
  // target. On any failure the temporary is removed (destructor) and the target untouched.
  const int fd = ::open(temp_.c_str(), O_RDONLY);
  if (fd < 0)
    throw IoError(cat("cannot write '", target_, "': cannot reopen its temporary '", temp_,
                      "': ", std::strerror(errno), "; the previous file is unchanged"));
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    throw IoError(cat("cannot write '", target_, "': fsync of '", temp_, "' failed: ", std::strerror(err),
                      "; the previous file is unchanged"));
  }
  if (::close(fd) != 0)
    throw IoError(cat("cannot write '", target_, "': closing '", temp_, "' failed: ", std::strerror(errno),
                      "; the previous file is unchanged"));
  if (std::rename(temp_.c_str(), target_.c_str()) != 0)
    throw IoError(cat("cannot rename '", temp_, "' to '", target_, "': ", std::strerror(errno),
                      "; the previous file is unchanged"));
  committed_ = true;
}

void write_text_file_atomic(const std::string& path, const std::string& contents) {
  AtomicFile f(path);
  {
    std::ofstream os(f.temp_path(), std::ios::binary);
    if (!os) throw IoError(cat("cannot write '", path, "': cannot create '", f.temp_path(), "'"));
    os << contents;
    os.flush();
    os.close();
    if (!os)
      throw IoError(cat("cannot write '", path, "': writing '", f.temp_path(),
                        "' failed (disk full or file size limit?); the previous file is unchanged"));
  }
  f.commit();
}

void ensure_directory(const std::string& directory) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec || !std::filesystem::is_directory(directory))
    throw IoError(cat("cannot create directory '", directory, "': ", ec ? ec.message() : "a file of that name exists"));
}

}  // namespace io
}  // namespace grainlab
