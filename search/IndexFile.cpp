/// \file IndexFile.cpp
/// \brief Header format and atomic writing of saved index files.
#include "search/IndexFile.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>

#include "search/SearchError.hpp"

namespace grainlab {
namespace search {
namespace detail {
namespace {

constexpr const char* kMagic = "grainlab-search-index";

std::string read_line(std::FILE* file, const std::string& path) {
  std::string line;
  for (;;) {
    const int c = std::fgetc(file);
    check(c != EOF, "search index file '", path, "': truncated header");
    if (c == '\n') return line;
    line.push_back(static_cast<char>(c));
    check(line.size() < 65536, "search index file '", path, "': header line too long (not an index file?)");
  }
}

int64_t parse_int(const std::string& value, const std::string& key, const std::string& path) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(value.c_str(), &end, 10);
  check(errno == 0 && end != value.c_str() && *end == '\0', "search index file '", path, "': header key '",
        key, "' is not an integer: '", value, "'");
  return static_cast<int64_t>(v);
}

}  // namespace

AtomicOutputFile::AtomicOutputFile(std::string path)
    : path_(std::move(path)), temp_(path_ + ".tmp-" + std::to_string(static_cast<long long>(::getpid()))) {
  file_ = std::fopen(temp_.c_str(), "wb");
  check_io(file_ != nullptr, "search index file '", path_, "': cannot create temporary '", temp_,
           "': ", std::strerror(errno));
}

AtomicOutputFile::~AtomicOutputFile() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::remove(temp_.c_str());
  }
}

void AtomicOutputFile::commit() {
  check(file_ != nullptr, "search index file '", path_, "': already committed");
  const bool flushed = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  const int err = errno;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed) {
    std::remove(temp_.c_str());
    fail_io("search index file '", path_, "': writing failed: ", std::strerror(err));
  }
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
    const int rerr = errno;
    std::remove(temp_.c_str());
    fail_io("search index file '", path_, "': cannot rename temporary into place: ", std::strerror(rerr));
  }
}

InputFile::InputFile(const std::string& path) {
  file_ = std::fopen(path.c_str(), "rb");
  check(file_ != nullptr, "search index file '", path, "': cannot open: ", std::strerror(errno));
}

InputFile::~InputFile() {
  if (file_ != nullptr) std::fclose(file_);
}

void write_bytes(std::FILE* file, const std::string& path, const void* data, size_t bytes) {
  if (bytes == 0) return;
  check_io(std::fwrite(data, 1, bytes, file) == bytes, "search index file '", path,
           "': write failed: ", std::strerror(errno));
}

void read_bytes(std::FILE* file, const std::string& path, void* data, size_t bytes) {
  if (bytes == 0) return;
  check(std::fread(data, 1, bytes, file) == bytes, "search index file '", path, "': truncated payload");
}

void write_index_header(std::FILE* file, const std::string& path, const SavedIndexInfo& info) {
  for (const std::string* s : {&info.spec, &info.metric, &info.transform})
    check(s->find('\n') == std::string::npos, "search index file '", path,
          "': header values must be single lines, got '", *s, "'");
  const std::string text =
      concat(kMagic, "\nschema_version=", info.schema_version, "\nspec=", info.spec, "\ndims=", info.dims,
             "\nsize=", info.size, "\nmetric=", info.metric, "\ntransform=", info.transform, "\nend\n");
  write_bytes(file, path, text.data(), text.size());
}

SavedIndexInfo read_index_header(std::FILE* file, const std::string& path) {
  char magic[32] = {};
  const size_t len = std::strlen(kMagic) + 1;
  const bool ok = std::fread(magic, 1, len, file) == len && std::memcmp(magic, kMagic, len - 1) == 0 &&
                  magic[len - 1] == '\n';
  check(ok, "search index file '", path, "': not a grainlab search index (missing '", kMagic, "' header)");
  std::map<std::string, std::string> kv;
  for (;;) {
    const std::string line = read_line(file, path);
    if (line == "end") break;
    const auto eq = line.find('=');
    check(eq != std::string::npos, "search index file '", path, "': malformed header line '", line, "'");
    kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  auto get = [&](const char* key) -> const std::string& {
    const auto it = kv.find(key);
    check(it != kv.end(), "search index file '", path, "': header lacks key '", key, "'");
    return it->second;
  };
  SavedIndexInfo info;
  info.schema_version = static_cast<int>(parse_int(get("schema_version"), "schema_version", path));
  check(info.schema_version == kIndexFileSchemaVersion, "search index file '", path, "': schema version ",
        info.schema_version, " is not supported (this build reads version ", kIndexFileSchemaVersion, ")");
  info.spec = get("spec");
  info.dims = static_cast<int>(parse_int(get("dims"), "dims", path));
  info.size = parse_int(get("size"), "size", path);
  info.metric = get("metric");
  info.transform = get("transform");
  check(info.dims > 0 && info.size >= 0, "search index file '", path, "': invalid dims ", info.dims,
        " or size ", info.size);
  check(info.metric == "L2", "search index file '", path, "': metric '", info.metric,
        "' is not supported (this build reads L2)");
  return info;
}

}  // namespace detail
}  // namespace search
}  // namespace grainlab
