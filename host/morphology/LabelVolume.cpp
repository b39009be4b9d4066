#include "host/morphology/LabelVolume.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/io/Hdf5.hpp"

namespace grainlab {
namespace morphology {
namespace {

constexpr size_t kMaxRawHeaderBytes = 4096;
const char kHdf5Signature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};

std::string dtype_name(int bytes) { return bytes == 1 ? "uint8" : bytes == 2 ? "uint16" : "uint32"; }

uint32_t max_label(const LabelVolume& v) {
  uint32_t m = 0;
  for (uint32_t l : v.labels) m = std::max(m, l);
  return m;
}

void validate_label_geometry(const LabelVolume& volume, const std::string& what) {
  static const char* axis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    require(volume.dims[a] > 0, what, ": dims along ", axis[a], " is ", volume.dims[a], "; must be positive");
    require(std::isfinite(volume.voxel_size[a]) && volume.voxel_size[a] > 0, what, ": voxel_size along ",
            axis[a], " is ", volume.voxel_size[a], "; must be positive");
    require(std::isfinite(volume.origin[a]), what, ": origin along ", axis[a], " is not finite");
  }
  require(volume.size() <= int64_t(1) << 40, what, ": ", volume.size(), " voxels is beyond any sane image");
}

// ---------------------------------------------------------------- raw form

struct RawHeader {
  bool has_dims = false, has_voxel_size = false, has_origin = false, has_dtype = false, has_endian = false;
  int bytes_per_label = 0;
  size_t header_bytes = 0;  // offset of the first label byte
};

template <size_t N, class T>
std::array<T, N> parse_values(std::istringstream& is, const std::string& path, const std::string& key) {
  std::array<T, N> out{};
  for (size_t a = 0; a < N; ++a)
    require(static_cast<bool>(is >> out[a]), "label file '", path, "': header key '", key, "' needs ", N,
            " numbers");
  std::string extra;
  require(!(is >> extra), "label file '", path, "': header key '", key, "' has extra text '", extra, "'");
  return out;
}

RawHeader parse_raw_header(const std::string& path, const std::string& head, LabelVolume& vol) {
  RawHeader h;
  size_t pos = 0;
  int line_no = 0;
  bool ended = false;
  while (!ended) {
    const size_t eol = head.find('\n', pos);
    require(eol != std::string::npos, "label file '", path, "': header has no 'end' line within the first ",
            kMaxRawHeaderBytes, " bytes (truncated or not a grainlab label file)");
    const std::string line = head.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    std::istringstream is(line);
    std::string key;
    is >> key;
    if (line_no == 1) {
      require(key == kLabelRawMagic, "label file '", path, "': first line must start with '", kLabelRawMagic,
              "'");
      std::string token, extra;
      require(static_cast<bool>(is >> token), "label file '", path, "': no version after '", kLabelRawMagic,
              "'");
      require(!(is >> extra), "label file '", path, "': header line 1 has extra text '", extra,
              "' after the version");
      // The whole token as a 64-bit integer, range-checked before any narrowing: neither
      // "1e300" nor "1.5" (whose leading 1 operator>> used to read) nor an integer beyond
      // 32 bits such as 4294967297 can become version 1.
      const int64_t version = parse_int_in(token, 0, std::numeric_limits<int64_t>::max(),
                                           cat("label file '", path, "': header version"));
      require(version == kLabelRawVersion, "label file '", path, "' has header version ", version,
              "; this grainlab reads version ", kLabelRawVersion, " only");
      continue;
    }
    if (key.empty() || key[0] == '#') continue;
    if (key == "end") {
      ended = true;
    } else if (key == "dims") {
      for (int a = 0; a < 3; ++a) {
        std::string token;
        require(static_cast<bool>(is >> token), "label file '", path, "': header key 'dims' needs 3 numbers");
        vol.dims[size_t(a)] =
            static_cast<int>(parse_int_in(token, 1, std::numeric_limits<int>::max(),
                                          cat("label file '", path, "': dims along ", "xyz"[a])));
      }
      std::string extra;
      require(!(is >> extra), "label file '", path, "': header key 'dims' has extra text '", extra, "'");
      h.has_dims = true;
    } else if (key == "voxel_size") {
      vol.voxel_size = parse_values<3, double>(is, path, key);
      h.has_voxel_size = true;
    } else if (key == "origin") {
      vol.origin = parse_values<3, double>(is, path, key);
      h.has_origin = true;
    } else if (key == "dtype") {
      std::string t;
      is >> t;
      h.bytes_per_label = t == "uint8" ? 1 : t == "uint16" ? 2 : t == "uint32" ? 4 : 0;
      require(h.bytes_per_label != 0, "label file '", path, "': header key 'dtype' is '", t,
              "'; expected uint8, uint16 or uint32");
      h.has_dtype = true;
    } else if (key == "endian") {
      std::string e;
      is >> e;
      require(e == "little", "label file '", path, "': header key 'endian' is '", e,
              "'; only 'little' is defined");
      h.has_endian = true;
    } else {
      throw Error(cat("label file '", path, "': unknown header key '", key, "' on line ", line_no));
    }
  }
  const char* missing = !h.has_dims         ? "dims"
                        : !h.has_voxel_size ? "voxel_size"
                        : !h.has_origin     ? "origin"
                        : !h.has_dtype      ? "dtype"
                        : !h.has_endian     ? "endian"
                                            : nullptr;
  if (missing) throw Error(cat("label file '", path, "': header lacks key '", missing, "'"));
  h.header_bytes = pos;
  return h;
}

LabelVolume read_raw(const std::string& path, std::ifstream& in) {
  in.seekg(0, std::ios::end);
  const int64_t file_bytes = static_cast<int64_t>(in.tellg());
  in.seekg(0);
  std::string head(std::min<size_t>(kMaxRawHeaderBytes, size_t(file_bytes)), '\0');
  in.read(&head[0], static_cast<std::streamsize>(head.size()));
  LabelVolume vol;
  const RawHeader h = parse_raw_header(path, head, vol);
  validate_label_geometry(vol, "label file '" + path + "'");
  const int64_t n = vol.size();
  const int64_t expected = n * h.bytes_per_label;
  const int64_t found = file_bytes - int64_t(h.header_bytes);
  require(found >= expected, "label file '", path, "' is truncated: header promises ", n, " ",
          dtype_name(h.bytes_per_label), " labels (", expected, " bytes), only ", found, " bytes follow");
  require(found == expected, "label file '", path, "' has ", found - expected,
          " bytes after the label data (header dims/dtype wrong?)");
  std::vector<unsigned char> raw(static_cast<size_t>(expected));
  in.seekg(static_cast<std::streamoff>(h.header_bytes));
  in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(expected));
  require(static_cast<bool>(in), "label file '", path, "': read error in the label data");
  vol.labels.resize(static_cast<size_t>(n));
  const int b = h.bytes_per_label;
  for (int64_t v = 0; v < n; ++v) {
    uint32_t x = 0;
    for (int byte = b - 1; byte >= 0; --byte) x = (x << 8) | raw[size_t(v * b + byte)];
    vol.labels[size_t(v)] = x;
  }
  return vol;
}

// ---------------------------------------------------------------- HDF5 form

LabelVolume read_h5(const std::string& path) {
  const io::h5::Location root = io::h5::open_file(path);
  io::h5::check_schema(root, kLabelH5Format, kLabelH5Version);
  LabelVolume vol;
  const std::vector<hsize_t> shape = root.shape("labels");
  require(shape.size() == 3, "dataset ", root.where("labels"), " has rank ", shape.size(),
          "; expected 3 (nz, ny, nx)");
  {
    io::h5::Handle ds(H5Dopen2(root.id(), "labels", H5P_DEFAULT));
    require(ds.valid(), "cannot open dataset ", root.where("labels"));
    io::h5::Handle type(H5Dget_type(ds.id()));
    const bool ok = H5Tget_class(type.id()) == H5T_INTEGER && H5Tget_sign(type.id()) == H5T_SGN_NONE &&
                    H5Tget_size(type.id()) <= 4;
    require(ok, "dataset ", root.where("labels"), " must hold unsigned integers of 1, 2 or 4 bytes");
  }
  for (int a = 0; a < 3; ++a) {
    require(shape[2 - a] <= hsize_t(std::numeric_limits<int>::max()), "dataset ", root.where("labels"),
            " is too large along axis ", a);
    vol.dims[a] = static_cast<int>(shape[2 - a]);
  }
  auto read_vec3 = [&](const char* name) {
    std::vector<hsize_t> d;
    const std::vector<double> v = root.read<double>(name, &d);
    require(d.size() == 1 && d[0] == 3, "dataset ", root.where(name), " must have shape [3] (x, y, z)");
    return Vec3d{v[0], v[1], v[2]};
  };
  vol.voxel_size = read_vec3("voxel_size");
  vol.origin = read_vec3("origin");
  vol.labels = root.read<uint32_t>("labels");
  validate_label_volume(vol, "label file '" + path + "'");
  return vol;
}

}  // namespace

void validate_label_volume(const LabelVolume& volume, const std::string& what) {
  validate_label_geometry(volume, what);
  require(int64_t(volume.labels.size()) == volume.size(), what, ": ", volume.labels.size(),
          " labels for dims ", volume.dims[0], "x", volume.dims[1], "x", volume.dims[2], " (", volume.size(),
          " voxels)");
}

LabelVolume read_label_volume(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  require(static_cast<bool>(in), "cannot open label file '", path, "': no such file or not readable");
  char first[16] = {0};
  in.read(first, sizeof(first));
  const std::streamsize got = in.gcount();
  in.clear();
  if (got >= 8 && std::memcmp(first, kHdf5Signature, 8) == 0) {
    in.close();
    return read_h5(path);
  }
  const size_t magic_len = std::strlen(kLabelRawMagic);
  if (got >= std::streamsize(magic_len) && std::memcmp(first, kLabelRawMagic, magic_len) == 0)
    return read_raw(path, in);
  throw Error(cat("'", path, "' is neither a raw grainlab label file (starting with '", kLabelRawMagic,
                  "') nor an HDF5 file"));
}

void write_label_volume_raw(const std::string& path, const LabelVolume& volume, int bytes_per_label) {
  validate_label_volume(volume, "label volume for '" + path + "'");
  require(bytes_per_label == 1 || bytes_per_label == 2 || bytes_per_label == 4, "label volume for '", path,
          "': bytes per label is ", bytes_per_label, "; must be 1, 2 or 4");
  const uint32_t top = max_label(volume);
  require(bytes_per_label == 4 || top < (uint32_t(1) << (8 * bytes_per_label)), "label volume for '", path,
          "': label ", top, " does not fit in ", dtype_name(bytes_per_label));
  std::ostringstream header;
  header.precision(std::numeric_limits<double>::max_digits10);
  header << kLabelRawMagic << ' ' << kLabelRawVersion << '\n'
         << "dims " << volume.dims[0] << ' ' << volume.dims[1] << ' ' << volume.dims[2] << '\n'
         << "voxel_size " << volume.voxel_size[0] << ' ' << volume.voxel_size[1] << ' '
         << volume.voxel_size[2] << '\n'
         << "origin " << volume.origin[0] << ' ' << volume.origin[1] << ' ' << volume.origin[2] << '\n'
         << "dtype " << dtype_name(bytes_per_label) << '\n'
         << "endian little\n"
         << "end\n";
  std::vector<unsigned char> raw(volume.labels.size() * size_t(bytes_per_label));
  for (size_t v = 0; v < volume.labels.size(); ++v)
    for (int byte = 0; byte < bytes_per_label; ++byte)
      raw[v * size_t(bytes_per_label) + size_t(byte)] =
          static_cast<unsigned char>(volume.labels[v] >> (8 * byte));
  io::AtomicFile file(path);
  {
    std::ofstream os(file.temp_path(), std::ios::binary);
    if (!os) throw IoError(cat("cannot write '", path, "': cannot create '", file.temp_path(), "'"));
    const std::string h = header.str();
    os.write(h.data(), static_cast<std::streamsize>(h.size()));
    os.write(reinterpret_cast<const char*>(raw.data()), static_cast<std::streamsize>(raw.size()));
    os.flush();
    os.close();
    if (!os)
      throw IoError(cat("cannot write '", path, "': writing '", file.temp_path(),
                        "' failed (disk full or file size limit?); the previous file is unchanged"));
  }
  file.commit();
}

void write_label_volume_h5(const std::string& path, const LabelVolume& volume) {
  validate_label_volume(volume, "label volume for '" + path + "'");
  const uint32_t top = max_label(volume);
  const std::vector<hsize_t> shape = {hsize_t(volume.dims[2]), hsize_t(volume.dims[1]),
                                      hsize_t(volume.dims[0])};
  io::AtomicFile file(path);
  {
    io::h5::Location root = io::h5::create_file(file.temp_path());
    io::h5::write_schema(root, kLabelH5Format, kLabelH5Version);
    if (top <= std::numeric_limits<uint8_t>::max())
      root.write("labels", std::vector<uint8_t>(volume.labels.begin(), volume.labels.end()), shape);
    else if (top <= std::numeric_limits<uint16_t>::max())
      root.write("labels", std::vector<uint16_t>(volume.labels.begin(), volume.labels.end()), shape);
    else
      root.write("labels", volume.labels, shape);
    root.write("voxel_size", std::vector<double>(volume.voxel_size.begin(), volume.voxel_size.end()));
    root.write("origin", std::vector<double>(volume.origin.begin(), volume.origin.end()));
    root.close();
  }
  file.commit();
}

}  // namespace morphology
}  // namespace grainlab
