#include "host/io/SurfaceExport.hpp"

#include <fstream>
#include <iomanip>

#include "host/common/Error.hpp"
#include "host/io/AtomicFile.hpp"

namespace grainlab {
namespace io {

void write_surfaces(const std::string& path, const std::string& format,
                    const std::vector<SurfacePatch>& patches) {
  require(format == "obj" || format == "vtk", "surface export: unknown format '", format, "' (obj, vtk)");
  AtomicFile file(path);
  std::ofstream os(file.temp_path());
  if (!os) throw IoError(cat("cannot write '", path, "': cannot create '", file.temp_path(), "'"));
  os << std::setprecision(9);
  size_t nv = 0, nt = 0;
  for (const auto& p : patches) {
    nv += p.vertices.size();
    nt += p.triangles.size();
  }
  if (format == "obj") {
    os << "# grainlab grain surfaces: " << patches.size() << " grains, units m\n";
    size_t base = 1;
    for (const auto& p : patches) {
      os << "o grain_" << p.id << "\n";
      for (const auto& v : p.vertices) os << "v " << v[0] << " " << v[1] << " " << v[2] << "\n";
      for (const auto& t : p.triangles)
        os << "f " << base + t[0] << " " << base + t[1] << " " << base + t[2] << "\n";
      base += p.vertices.size();
    }
  } else {
    os << "# vtk DataFile Version 3.0\ngrainlab grain surfaces (m)\nASCII\nDATASET POLYDATA\n";
    os << "POINTS " << nv << " double\n";
    for (const auto& p : patches)
      for (const auto& v : p.vertices) os << v[0] << " " << v[1] << " " << v[2] << "\n";
    os << "POLYGONS " << nt << " " << 4 * nt << "\n";
    size_t base = 0;
    for (const auto& p : patches) {
      for (const auto& t : p.triangles)
        os << "3 " << base + t[0] << " " << base + t[1] << " " << base + t[2] << "\n";
      base += p.vertices.size();
    }
    os << "CELL_DATA " << nt << "\nSCALARS grain_id int 1\nLOOKUP_TABLE default\n";
    for (const auto& p : patches)
      for (size_t i = 0; i < p.triangles.size(); ++i) os << p.id << "\n";
  }
  os.flush();
  os.close();
  if (!os)
    throw IoError(cat("cannot write '", path, "': writing '", file.temp_path(),
                      "' failed (disk full or file size limit?); the previous file is unchanged"));
  file.commit();
}

}  // namespace io
}  // namespace grainlab
