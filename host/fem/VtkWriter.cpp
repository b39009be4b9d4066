#include "host/fem/VtkWriter.hpp"

#include <iomanip>
#include <sstream>

#include "host/common/Error.hpp"
#include "host/io/AtomicFile.hpp"

namespace grainlab {
namespace fem {
namespace {

int vtk_cell_type(ElementType t) {
  switch (t) {
    case ElementType::Tri3:
      return 5;
    case ElementType::Quad4:
      return 9;
    case ElementType::Tet4:
      return 10;
    case ElementType::Hex8:
      return 12;
  }
  return 0;
}

void write_fields(std::ostringstream& os, const char* tag, const std::vector<VtkField>& fields, int64_t n,
                  const std::string& path) {
  if (fields.empty()) return;
  os << "      <" << tag << ">\n";
  for (const VtkField& f : fields) {
    require(f.components >= 1 && static_cast<int64_t>(f.values.size()) == n * f.components, "VTK output '",
            path, "': field '", f.name, "' has ", f.values.size(), " values for ", n, " entities x ",
            f.components, " components");
    os << "        <DataArray type=\"Float64\" Name=\"" << f.name << "\" NumberOfComponents=\""
       << f.components << "\" format=\"ascii\">\n";
    for (size_t i = 0; i < f.values.size(); ++i)
      os << f.values[i] << ((i + 1) % static_cast<size_t>(f.components) == 0 ? "\n" : " ");
    os << "        </DataArray>\n";
  }
  os << "      </" << tag << ">\n";
}

std::ostringstream header() {
  std::ostringstream os;
  os << std::setprecision(12);
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
        "byte_order=\"LittleEndian\">\n"
     << "  <UnstructuredGrid>\n";
  return os;
}

void write_points(std::ostringstream& os, const std::vector<double>& xyz) {
  os << "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (size_t i = 0; i < xyz.size(); i += 3) os << xyz[i] << " " << xyz[i + 1] << " " << xyz[i + 2] << "\n";
  os << "        </DataArray>\n      </Points>\n";
}

}  // namespace

void write_vtu_mesh(const std::string& path, const Mesh& mesh, const std::vector<VtkField>& point_data,
                    const std::vector<VtkField>& cell_data) {
  std::ostringstream os = header();
  const int64_t nn = mesh.node_count(), ne = mesh.element_count();
  os << "    <Piece NumberOfPoints=\"" << nn << "\" NumberOfCells=\"" << ne << "\">\n";
  write_fields(os, "PointData", point_data, nn, path);
  write_fields(os, "CellData", cell_data, ne, path);
  std::vector<double> xyz;
  for (int64_t n = 0; n < nn; ++n)
    for (int c = 0; c < 3; ++c) xyz.push_back(c < mesh.dim ? mesh.x(n, c) : 0.0);
  write_points(os, xyz);
  os << "      <Cells>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (int64_t e = 0; e < ne; ++e) {
    for (int64_t k = mesh.offsets[static_cast<size_t>(e)]; k < mesh.offsets[static_cast<size_t>(e) + 1]; ++k)
      os << mesh.conn[static_cast<size_t>(k)] << " ";
    os << "\n";
  }
  os << "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (int64_t e = 0; e < ne; ++e) os << mesh.offsets[static_cast<size_t>(e) + 1] << "\n";
  os << "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (int64_t e = 0; e < ne; ++e) os << vtk_cell_type(mesh.types[static_cast<size_t>(e)]) << "\n";
  os << "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  io::write_text_file_atomic(path, os.str());
}

void write_vtu_points(const std::string& path, const std::vector<double>& xyz,
                      const std::vector<VtkField>& point_data) {
  require(xyz.size() % 3 == 0, "VTK output '", path, "': point coordinates are not triples");
  const int64_t n = static_cast<int64_t>(xyz.size() / 3);
  std::ostringstream os = header();
  os << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n";
  write_fields(os, "PointData", point_data, n, path);
  write_points(os, xyz);
  os << "      <Cells>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (int64_t i = 0; i < n; ++i) os << i << "\n";
  os << "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (int64_t i = 0; i < n; ++i) os << i + 1 << "\n";
  os << "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (int64_t i = 0; i < n; ++i) os << "1\n";
  os << "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  io::write_text_file_atomic(path, os.str());
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries,
               const std::vector<int>& parts) {
  std::ostringstream os;
  os << std::setprecision(12);
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (size_t i = 0; i < entries.size(); ++i)
    os << "    <DataSet timestep=\"" << entries[i].first << "\" part=\"" << (i < parts.size() ? parts[i] : 0)
       << "\" file=\"" << entries[i].second << "\"/>\n";
  os << "  </Collection>\n</VTKFile>\n";
  io::write_text_file_atomic(path, os.str());
}

}  // namespace fem
}  // namespace grainlab
