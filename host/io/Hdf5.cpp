#include "host/io/Hdf5.hpp"

#include <algorithm>
#include <numeric>

#include "host/common/Error.hpp"

namespace grainlab {
namespace io {
namespace h5 {
namespace {

struct SilenceHdf5 {
  SilenceHdf5() {
    // Before any other HDF5 call: HDF5's atexit handler (H5close) dereferences freed memory
    // when it meets a file whose close failed (a write error, e.g. a full disk), so the
    // process would end in SIGSEGV. Every file grainlab writes is closed explicitly
    // (Location::close); files left open at exit (read-only, or failed) need no flush.
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
};
const SilenceHdf5 silence_hdf5_once;

template <class T>
hid_t native_type();
template <>
hid_t native_type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
hid_t native_type<float>() {
  return H5T_NATIVE_FLOAT;
}
template <>
hid_t native_type<int32_t>() {
  return H5T_NATIVE_INT32;
}
template <>
hid_t native_type<int64_t>() {
  return H5T_NATIVE_INT64;
}
template <>
hid_t native_type<uint8_t>() {
  return H5T_NATIVE_UINT8;
}
template <>
hid_t native_type<uint16_t>() {
  return H5T_NATIVE_UINT16;
}
template <>
hid_t native_type<uint32_t>() {
  return H5T_NATIVE_UINT32;
}
template <>
hid_t native_type<uint64_t>() {
  return H5T_NATIVE_UINT64;
}

Handle checked(hid_t id, const std::string& what) {
  if (id < 0) throw Error(what);
  return Handle(id);
}

}  // namespace

namespace {
/// Close an identifier of any kind; the HDF5 status (negative: failed).
herr_t close_id(hid_t id) {
  switch (H5Iget_type(id)) {
    case H5I_FILE:
      return H5Fclose(id);
    case H5I_GROUP:
      return H5Gclose(id);
    case H5I_DATASET:
      return H5Dclose(id);
    case H5I_DATASPACE:
      return H5Sclose(id);
    case H5I_DATATYPE:
      return H5Tclose(id);
    case H5I_ATTR:
      return H5Aclose(id);
    case H5I_GENPROP_LST:
      return H5Pclose(id);
    default:
      return 0;  // already closed (e.g. by a strong file close)
  }
}

/// The description of the innermost HDF5 error on the current error stack (empty: none).
std::string hdf5_error_detail() {
  std::string detail;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
        auto& d = *static_cast<std::string*>(out);
        if (!d.empty() || !e->desc || !*e->desc) return 0;
        // The file driver's message carries the system error as "error message = '...'".
        const std::string desc = e->desc, key = "error message = '";
        const size_t at = desc.find(key);
        if (at != std::string::npos) {
          const size_t end = desc.find('\'', at + key.size());
          d = desc.substr(at + key.size(), end == std::string::npos ? std::string::npos : end - at - key.size());
        } else {
          d = desc.substr(0, desc.find('\n'));
        }
        return 0;
      },
      &detail);
  return detail;
}

/// Whether the HDF5 error stack reports a failed checksum (Fletcher32).
bool hdf5_checksum_error() {
  bool found = false;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
        const std::string d = e->desc ? e->desc : "";
        if (d.find("checksum") != std::string::npos || d.find("Fletcher32") != std::string::npos ||
            d.find("fletcher32") != std::string::npos)
          *static_cast<bool*>(out) = true;
        return 0;
      },
      &found);
  return found;
}
}  // namespace

void Handle::reset() noexcept {
  if (id_ < 0) return;
  close_id(id_);
  id_ = H5I_INVALID_HID;
}

void Handle::close(const std::string& what) {
  if (id_ < 0) return;
  const hid_t id = id_;
  id_ = H5I_INVALID_HID;
  if (close_id(id) < 0) {
    const std::string detail = hdf5_error_detail();
    throw IoError(what + (detail.empty() ? "" : " (" + detail + ")"));
  }
}

void Location::close() {
  if (!h_.valid()) return;
  if (H5Iget_type(h_.id()) == H5I_FILE) {
    unsigned intent = 0;
    if (H5Fget_intent(h_.id(), &intent) >= 0 && (intent & H5F_ACC_RDWR) &&
        H5Fflush(h_.id(), H5F_SCOPE_GLOBAL) < 0) {
      const std::string detail = hdf5_error_detail();
      h_.reset();  // fails again: the file stays open inside HDF5 (see SilenceHdf5)
      throw IoError("cannot write HDF5 file '" + file_ + "': flushing it to disk failed" +
                    (detail.empty() ? "" : " (" + detail + ")") + " (disk full or file size limit?)");
    }
    h_.close("cannot write HDF5 file '" + file_ + "': closing it failed (disk full or file size limit?)");
  } else {
    h_.close("cannot close group " + where());
  }
}

std::string Location::where(const std::string& name) const {
  std::string p = path_;
  if (!name.empty()) p += (p == "/" ? "" : "/") + name;
  return file_ + ":" + p;
}

bool Location::has(const std::string& name) const { return H5Lexists(id(), name.c_str(), H5P_DEFAULT) > 0; }

Location Location::create_group(const std::string& name) const {
  Handle g = checked(H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     "cannot create group " + where(name));
  return Location(std::move(g), file_, where(name).substr(file_.size() + 1));
}

Location Location::open_group(const std::string& name) const {
  if (!has(name)) throw Error("missing group " + where(name));
  Handle g = checked(H5Gopen2(id(), name.c_str(), H5P_DEFAULT), "cannot open group " + where(name));
  return Location(std::move(g), file_, where(name).substr(file_.size() + 1));
}

template <class T>
void Location::write(const std::string& name, const std::vector<T>& data, std::vector<hsize_t> dims) const {
  if (dims.empty()) dims = {static_cast<hsize_t>(data.size())};
  const hsize_t n = std::accumulate(dims.begin(), dims.end(), hsize_t(1), std::multiplies<hsize_t>());
  require(n == data.size(), "internal: dataset ", where(name), " has ", data.size(), " values for shape of ",
          n);
  Handle space = checked(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                         "cannot create dataspace for " + where(name));
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  // Every non-empty dataset is chunked and carries a Fletcher32 checksum per chunk; large
  // arrays are also shuffled + deflated (level-set grids compress well). Empty datasets
  // (no data to check) stay contiguous: a chunk cannot be larger than a fixed extent of 0.
  if (n > 0) {
    std::vector<hsize_t> chunk = dims;
    hsize_t total = n;
    for (size_t i = 0; i < chunk.size() && total > (1u << 18); ++i) {
      while (chunk[i] > 1 && total > (1u << 18)) {
        total /= chunk[i];
        chunk[i] = (chunk[i] + 1) / 2;
        total *= chunk[i];
      }
    }
    if (H5Pset_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data()) < 0)
      throw Error("cannot set the chunk shape of " + where(name));
    if (n >= 4096 && (H5Pset_shuffle(dcpl.id()) < 0 || H5Pset_deflate(dcpl.id(), 1) < 0))
      throw Error("cannot set compression of " + where(name));
    if (H5Pset_fletcher32(dcpl.id()) < 0) throw Error("cannot set the checksum of " + where(name));
  }
  Handle ds = checked(
      H5Dcreate2(id(), name.c_str(), native_type<T>(), space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
      "cannot create dataset " + where(name));
  if (n > 0 && H5Dwrite(ds.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0) {
    const std::string detail = hdf5_error_detail();
    throw IoError("cannot write dataset " + where(name) + (detail.empty() ? "" : " (" + detail + ")") +
                  " (disk full or file size limit?)");
  }
  ds.close("cannot write dataset " + where(name) + ": closing it failed (disk full or file size limit?)");
}

namespace {
/// The message for a failed H5Dread of dataset `where`.
std::string read_failure(const std::string& where) {
  if (hdf5_checksum_error())
    return "dataset " + where + " fails its checksum (Fletcher32): the file is corrupt (flipped bits)";
  return "cannot read dataset " + where + " (file truncated or corrupt?)";
}
}  // namespace

std::vector<hsize_t> Location::shape(const std::string& name) const {
  if (!has(name)) throw Error("missing dataset " + where(name));
  Handle ds = checked(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), "cannot open dataset " + where(name));
  Handle space = checked(H5Dget_space(ds.id()), "cannot read shape of " + where(name));
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0) throw Error("cannot read shape of " + where(name));
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr);
  return dims;
}

template <class T>
std::vector<T> Location::read(const std::string& name, std::vector<hsize_t>* dims_out) const {
  std::vector<hsize_t> dims = shape(name);
  const hsize_t n = std::accumulate(dims.begin(), dims.end(), hsize_t(1), std::multiplies<hsize_t>());
  Handle ds = checked(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), "cannot open dataset " + where(name));
  std::vector<T> out(n);
  if (n > 0 && H5Dread(ds.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw Error(read_failure(where(name)));
  if (dims_out) *dims_out = dims;
  return out;
}

void Location::read_rows(const std::string& name, hsize_t first, hsize_t count,
                         std::vector<double>& out) const {
  const std::vector<hsize_t> dims = shape(name);
  require(dims.size() == 2, "dataset ", where(name), " has rank ", dims.size(),
          ", expected 2 (rows x columns)");
  require(first + count <= dims[0], "internal: rows ", first, "..", first + count, " of dataset ",
          where(name), " with ", dims[0], " rows");
  out.resize(static_cast<size_t>(count * dims[1]));
  if (count == 0 || dims[1] == 0) return;
  Handle ds = checked(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), "cannot open dataset " + where(name));
  Handle file_space = checked(H5Dget_space(ds.id()), "cannot get the dataspace of " + where(name));
  const hsize_t start[2] = {first, 0}, block[2] = {count, dims[1]};
  if (H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start, nullptr, block, nullptr) < 0)
    throw Error("cannot select rows of " + where(name));
  Handle mem_space =
      checked(H5Screate_simple(2, block, nullptr), "cannot create dataspace for " + where(name));
  if (H5Dread(ds.id(), H5T_NATIVE_DOUBLE, mem_space.id(), file_space.id(), H5P_DEFAULT, out.data()) < 0)
    throw Error("rows " + std::to_string(first) + ".." + std::to_string(first + count) + ": " +
                read_failure(where(name)));
}

#define GRAINLAB_H5_INSTANTIATE(T)                                                                         \
  template void Location::write<T>(const std::string&, const std::vector<T>&, std::vector<hsize_t>) const; \
  template std::vector<T> Location::read<T>(const std::string&, std::vector<hsize_t>*) const;
GRAINLAB_H5_INSTANTIATE(double)
GRAINLAB_H5_INSTANTIATE(float)
GRAINLAB_H5_INSTANTIATE(int32_t)
GRAINLAB_H5_INSTANTIATE(int64_t)
GRAINLAB_H5_INSTANTIATE(uint8_t)
GRAINLAB_H5_INSTANTIATE(uint16_t)
GRAINLAB_H5_INSTANTIATE(uint32_t)
GRAINLAB_H5_INSTANTIATE(uint64_t)
#undef GRAINLAB_H5_INSTANTIATE

namespace {
template <class Writer>
void replace_attr(hid_t loc, const std::string& name, hid_t type, const std::string& where, Writer&& w) {
  if (H5Aexists(loc, name.c_str()) > 0) H5Adelete(loc, name.c_str());
  Handle space(H5Screate(H5S_SCALAR));
  Handle a = checked(H5Acreate2(loc, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                     "cannot create attribute " + where);
  if (w(a.id()) < 0) throw IoError("cannot write attribute " + where);
}
}  // namespace

void Location::write_attr(const std::string& name, const std::string& value) const {
  Handle t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.id(), std::max<size_t>(1, value.size()));
  H5Tset_strpad(t.id(), H5T_STR_NULLTERM);
  replace_attr(id(), name, t.id(), where() + "@" + name,
               [&](hid_t a) { return H5Awrite(a, t.id(), value.c_str()); });
}
void Location::write_attr(const std::string& name, int64_t value) const {
  replace_attr(id(), name, H5T_NATIVE_INT64, where() + "@" + name,
               [&](hid_t a) { return H5Awrite(a, H5T_NATIVE_INT64, &value); });
}
void Location::write_attr(const std::string& name, double value) const {
  replace_attr(id(), name, H5T_NATIVE_DOUBLE, where() + "@" + name,
               [&](hid_t a) { return H5Awrite(a, H5T_NATIVE_DOUBLE, &value); });
}

bool Location::has_attr(const std::string& name) const { return H5Aexists(id(), name.c_str()) > 0; }

namespace {
Handle open_attr(const Location& l, const std::string& name) {
  if (!l.has_attr(name)) throw Error("missing attribute " + l.where() + "@" + name);
  return checked(H5Aopen(l.id(), name.c_str(), H5P_DEFAULT),
                 "cannot open attribute " + l.where() + "@" + name);
}
}  // namespace

std::string Location::read_attr_string(const std::string& name) const {
  Handle a = open_attr(*this, name);
  Handle t(H5Aget_type(a.id()));
  if (H5Tget_class(t.id()) != H5T_STRING)
    throw Error("attribute " + where() + "@" + name + " is not a string");
  if (H5Tis_variable_str(t.id()) > 0) {
    char* s = nullptr;
    Handle mt(H5Tcopy(H5T_C_S1));
    H5Tset_size(mt.id(), H5T_VARIABLE);
    if (H5Aread(a.id(), mt.id(), &s) < 0) throw Error("cannot read attribute " + where() + "@" + name);
    std::string out = s ? s : "";
    H5free_memory(s);
    return out;
  }
  const size_t n = H5Tget_size(t.id());
  std::string buf(n, '\0');
  if (H5Aread(a.id(), t.id(), &buf[0]) < 0) throw Error("cannot read attribute " + where() + "@" + name);
  buf.erase(std::find(buf.begin(), buf.end(), '\0'), buf.end());
  return buf;
}

int64_t Location::read_attr_int(const std::string& name) const {
  Handle a = open_attr(*this, name);
  int64_t v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_INT64, &v) < 0) throw Error("cannot read attribute " + where() + "@" + name);
  return v;
}

double Location::read_attr_double(const std::string& name) const {
  Handle a = open_attr(*this, name);
  double v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v) < 0)
    throw Error("cannot read attribute " + where() + "@" + name);
  return v;
}

std::vector<std::string> Location::children() const {
  std::vector<std::string> names;
  H5Literate(
      id(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* n, const H5L_info_t*, void* op) -> herr_t {
        static_cast<std::vector<std::string>*>(op)->push_back(n);
        return 0;
      },
      &names);
  return names;
}

Location create_file(const std::string& path) {
  // Strong close degree: H5Fclose closes every object of the file that is still open, so
  // Location::close() releases the file even while group Locations are alive.
  Handle fapl = checked(H5Pcreate(H5P_FILE_ACCESS), "cannot create a file access list for '" + path + "'");
  H5Pset_fclose_degree(fapl.id(), H5F_CLOSE_STRONG);
  // The HDF5 1.10 file format: the superblock, object headers, group links and the chunk
  // indexes (fixed and extensible arrays) carry checksums of their own, so a corrupt file
  // is refused by the library instead of being parsed; the Fletcher32 filter of every
  // dataset covers the data. The compact chunk indexes also keep a small chunked dataset
  // small. Readable by HDF5 >= 1.10.
  if (H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_V110, H5F_LIBVER_LATEST) < 0)
    throw IoError("cannot select the HDF5 1.10 file format for '" + path + "'");
  Handle f = checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id()),
                     "cannot create HDF5 file '" + path + "'");
  return Location(std::move(f), path, "/");
}

Location open_file(const std::string& path) {
  FILE* probe = std::fopen(path.c_str(), "rb");
  if (!probe) throw Error("cannot open '" + path + "': no such file or not readable");
  std::fclose(probe);
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw Error("'" + path + "' is not an HDF5 file (or it is truncated/corrupt)");
  Handle f = checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT),
                     "cannot open HDF5 file '" + path + "' (truncated or corrupt?)");
  return Location(std::move(f), path, "/");
}

void write_schema(const Location& root, const std::string& format, int64_t version) {
  root.write_attr("format", format);
  root.write_attr("schema_version", version);
}

void check_schema(const Location& root, const std::string& format, int64_t supported_version) {
  check_schema(root, format, supported_version, supported_version);
}

int64_t check_schema(const Location& root, const std::string& format, int64_t oldest, int64_t newest) {
  if (!root.has_attr("format") || !root.has_attr("schema_version"))
    throw Error("'" + root.file() + "' is not a grainlab " + format +
                " file (no format/schema_version attributes)");
  const std::string f = root.read_attr_string("format");
  if (f != format) throw Error("'" + root.file() + "' holds '" + f + "', expected '" + format + "'");
  const int64_t v = root.read_attr_int("schema_version");
  if (v < oldest || v > newest) {
    if (oldest == newest)
      throw Error(cat("'", root.file(), "' has ", format, " schema version ", v, "; this grainlab reads version ",
                      newest, " only"));
    throw Error(cat("'", root.file(), "' has ", format, " schema version ", v, "; this grainlab reads versions ",
                    oldest, " to ", newest));
  }
  return v;
}

void write_strings(const Location& loc, const std::string& name, const std::vector<std::string>& strings) {
  std::vector<uint8_t> chars;
  std::vector<int64_t> offsets = {0};
  for (const std::string& str : strings) {
    chars.insert(chars.end(), str.begin(), str.end());
    offsets.push_back(int64_t(chars.size()));
  }
  loc.write(name + "_chars", chars);
  loc.write(name + "_offsets", offsets);
}

std::vector<std::string> read_strings(const Location& loc, const std::string& name, int64_t n) {
  const std::vector<uint8_t> chars = loc.read<uint8_t>(name + "_chars");
  const std::vector<int64_t> off = loc.read<int64_t>(name + "_offsets");
  require(int64_t(off.size()) == n + 1, "dataset ", loc.where(name + "_offsets"), " has ", off.size(),
          " entries, expected ", n + 1);
  std::vector<std::string> out(static_cast<size_t>(n));
  for (int64_t k = 0; k < n; ++k) {
    require(off[k] >= 0 && off[k] <= off[k + 1] && off[k + 1] <= int64_t(chars.size()), "dataset ",
            loc.where(name + "_offsets"), " is inconsistent at entry ", k);
    out[static_cast<size_t>(k)].assign(chars.begin() + off[k], chars.begin() + off[k + 1]);
  }
  return out;
}

}  // namespace h5
}  // namespace io
}  // namespace grainlab
