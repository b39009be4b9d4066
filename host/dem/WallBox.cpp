/// \file WallBox.cpp
/// \brief Box walls and boundary measures (see WallBox.hpp).
#include "host/dem/WallBox.hpp"

#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dem {

WallBox find_wall_box(const DemSetup& setup, int specimen) {
  require(specimen >= 0 && specimen < static_cast<int>(setup.specimens.size()), "lab wall box: specimen ",
          specimen, " does not exist (", setup.specimens.size(), " specimens)");
  WallBox b;
  b.specimen = specimen;
  int count = 0;
  for (int w = 0; w < static_cast<int>(setup.walls.size()); ++w) {
    const DemWall& wl = setup.walls[w];
    if (wl.specimen != specimen) continue;
    ++count;
    bool matched = false;
    for (int a = 0; a < 3; ++a)
      for (int sign = -1; sign <= 1; sign += 2) {
        double err = 0.0;
        for (int d = 0; d < 3; ++d) err += std::fabs(wl.normal[d] - (d == a ? double(sign) : 0.0));
        if (err > 1e-9) continue;
        int& slot = sign > 0 ? b.lo[a] : b.hi[a];
        require(slot<0, "lab wall box: specimen ", specimen, " has two walls with inward normal ", sign> 0
                    ? "+"
                    : "-",
                "xyz"[a], " (walls ", slot, " and ", w, ")");
        slot = w;
        matched = true;
      }
    require(matched, "lab wall box: specimen ", specimen, " is not a box: wall ", w, " has normal (",
            wl.normal[0], ", ", wl.normal[1], ", ", wl.normal[2], "), not one of +-x, +-y, +-z");
  }
  for (int a = 0; a < 3; ++a)
    require(b.lo[a] >= 0 && b.hi[a] >= 0, "lab wall box: specimen ", specimen,
            " is not a closed box: no wall with inward normal ", b.lo[a] < 0 ? "+" : "-", "xyz"[a], " (",
            count, " walls)");
  return b;
}

BoxState measure_box(const WallBox& box, const std::vector<DemWall>& walls, const std::vector<Vec3d>& points,
                     const std::vector<Vec3d>& forces) {
  BoxState s;
  for (int a = 0; a < 3; ++a) s.length[a] = points[box.hi[a]][a] - points[box.lo[a]][a];
  for (int a = 0; a < 3; ++a) s.area[a] = s.length[(a + 1) % 3] * s.length[(a + 2) % 3];
  s.volume = s.length[0] * s.length[1] * s.length[2];
  for (int a = 0; a < 3; ++a) {
    double fn = 0.0;
    for (int w : {box.lo[a], box.hi[a]})
      for (int d = 0; d < 3; ++d) fn += forces[w][d] * walls[w].normal[d];
    s.wall_stress[a] = s.area[a] > 0 ? 0.5 * fn / s.area[a] : 0.0;
    s.wall_force[a] = -0.5 * fn;
  }
  return s;
}

Vec3d boundary_strain(const Vec3d& length, const Vec3d& reference) {
  Vec3d e{0, 0, 0};
  for (int a = 0; a < 3; ++a) e[a] = (length[a] - reference[a]) / reference[a];
  return e;
}

double mean_pressure(const Vec3d& s) { return -(s[0] + s[1] + s[2]) / 3.0; }

double deviator_stress(const Vec3d& s) {
  const double m = (s[0] + s[1] + s[2]) / 3.0;
  double ss = 0.0;
  for (int a = 0; a < 3; ++a) ss += (s[a] - m) * (s[a] - m);
  return std::sqrt(1.5 * ss);
}

double void_ratio(double box_volume, double grain_volume) { return box_volume / grain_volume - 1.0; }

}  // namespace dem
}  // namespace grainlab
