#include "host/io/Hdf5Append.hpp"

#include <algorithm>
#include <cstdio>

#include "host/common/Error.hpp"

namespace grainlab {
namespace io {
namespace h5 {
namespace {

Handle checked(hid_t id, const std::string& what) {
  if (id < 0) throw Error(what);
  return Handle(id);
}

}  // namespace

Location open_file_rw(const std::string& path) {
  FILE* probe = std::fopen(path.c_str(), "rb");
  if (!probe) throw Error("cannot open '" + path + "': no such file or not readable");
  std::fclose(probe);
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw Error("'" + path + "' is not an HDF5 file (or it is truncated/corrupt)");
  Handle f = checked(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT),
                     "cannot open HDF5 file '" + path + "' for appending (read-only, locked or corrupt?)");
  return Location(std::move(f), path, "/");
}

void create_extendible_rows(const Location& loc, const std::string& name, int64_t cols,
                            const std::vector<double>& values, int64_t chunk_rows) {
  require(cols > 0, "internal: extendible dataset ", loc.where(name), " needs at least one column");
  require(values.size() % static_cast<size_t>(cols) == 0, "internal: ", values.size(),
          " values are not whole rows of ", cols, " columns for ", loc.where(name));
  const hsize_t rows = values.size() / static_cast<size_t>(cols);
  const hsize_t dims[2] = {rows, static_cast<hsize_t>(cols)};
  const hsize_t maxdims[2] = {H5S_UNLIMITED, static_cast<hsize_t>(cols)};
  const hsize_t chunk[2] = {static_cast<hsize_t>(std::max<int64_t>(1, chunk_rows)),
                            static_cast<hsize_t>(cols)};
  Handle space =
      checked(H5Screate_simple(2, dims, maxdims), "cannot create dataspace for " + loc.where(name));
  Handle dcpl = checked(H5Pcreate(H5P_DATASET_CREATE), "cannot create property list for " + loc.where(name));
  if (H5Pset_chunk(dcpl.id(), 2, chunk) < 0 || H5Pset_shuffle(dcpl.id()) < 0 ||
      H5Pset_deflate(dcpl.id(), 1) < 0 || H5Pset_fletcher32(dcpl.id()) < 0)
    throw Error("cannot set chunks, compression and checksum of " + loc.where(name));
  Handle ds = checked(
      H5Dcreate2(loc.id(), name.c_str(), H5T_NATIVE_DOUBLE, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
      "cannot create dataset " + loc.where(name));
  if (rows > 0 && H5Dwrite(ds.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    throw IoError("cannot write dataset " + loc.where(name) + " (disk full or file size limit?)");
  ds.close("cannot write dataset " + loc.where(name) + ": closing it failed (disk full or file size limit?)");
}

bool is_extendible(const Location& loc, const std::string& name) {
  if (!loc.has(name)) throw Error("missing dataset " + loc.where(name));
  Handle ds =
      checked(H5Dopen2(loc.id(), name.c_str(), H5P_DEFAULT), "cannot open dataset " + loc.where(name));
  Handle space = checked(H5Dget_space(ds.id()), "cannot read shape of " + loc.where(name));
  if (H5Sget_simple_extent_ndims(space.id()) != 2) return false;
  hsize_t dims[2], maxdims[2];
  H5Sget_simple_extent_dims(space.id(), dims, maxdims);
  return maxdims[0] == H5S_UNLIMITED;
}

int64_t append_rows(const Location& loc, const std::string& name, const std::vector<double>& values) {
  if (!loc.has(name)) throw Error("missing dataset " + loc.where(name));
  Handle ds =
      checked(H5Dopen2(loc.id(), name.c_str(), H5P_DEFAULT), "cannot open dataset " + loc.where(name));
  hsize_t dims[2], maxdims[2];
  {
    Handle space = checked(H5Dget_space(ds.id()), "cannot read shape of " + loc.where(name));
    require(H5Sget_simple_extent_ndims(space.id()) == 2, "dataset ", loc.where(name),
            " is not two-dimensional");
    H5Sget_simple_extent_dims(space.id(), dims, maxdims);
  }
  require(maxdims[0] == H5S_UNLIMITED, "dataset ", loc.where(name),
          " is not extendible (fixed row count); it cannot be appended to");
  const hsize_t cols = dims[1];
  require(cols > 0 && values.size() % cols == 0, "cannot append ", values.size(), " values to ",
          loc.where(name), ": not whole rows of ", cols, " columns");
  const hsize_t add = values.size() / cols;
  if (add == 0) return static_cast<int64_t>(dims[0]);
  const hsize_t newdims[2] = {dims[0] + add, cols};
  if (H5Dset_extent(ds.id(), newdims) < 0) throw IoError("cannot extend dataset " + loc.where(name));
  Handle fspace = checked(H5Dget_space(ds.id()), "cannot read shape of " + loc.where(name));
  const hsize_t start[2] = {dims[0], 0}, count[2] = {add, cols};
  if (H5Sselect_hyperslab(fspace.id(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0)
    throw Error("cannot select rows of " + loc.where(name));
  Handle mspace =
      checked(H5Screate_simple(2, count, nullptr), "cannot create dataspace for " + loc.where(name));
  if (H5Dwrite(ds.id(), H5T_NATIVE_DOUBLE, mspace.id(), fspace.id(), H5P_DEFAULT, values.data()) < 0)
    throw IoError("cannot append rows to " + loc.where(name) + " (disk full or file size limit?)");
  if (H5Fflush(ds.id(), H5F_SCOPE_LOCAL) < 0)
    throw IoError("cannot append rows to " + loc.where(name) + ": flushing the file failed (disk full or file size limit?)");
  return static_cast<int64_t>(newdims[0]);
}

}  // namespace h5
}  // namespace io
}  // namespace grainlab
