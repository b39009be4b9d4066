/// \file PeriodicStress.hpp
/// \brief Love-Weber stress of a periodic assembly from host copies of the contacts and
///        grains (thesis Eqs. 2.27 / 2.38): sigma = (1/V) sum_pairs f_first (x) l with the
///        branch vector l = x_second + h n - x_first (DemHostContacts::shift = h n).
#pragma once

#include <vector>

#include "host/dem/DemEngine.hpp"

namespace grainlab {
namespace dem {

/// \brief Love-Weber stress [Pa] of specimen `specimen` over volume `volume` [m^3]
///        (DemEngine::cell_volume for a periodic cell): sigma[3 r + k] = (1/V) sum f_r l_k
///        over the contacts whose first grain belongs to the specimen; f the force on the
///        first grain, l its branch vector to the second grain's image. Tension positive.
inline Mat3d love_weber_stress(const DemHostContacts& contacts, const DemHostGrains& grains, int specimen,
                               double volume) {
  require(volume > 0.0, "love_weber_stress: volume must be > 0, got ", volume);
  Mat3d s{0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (size_t c = 0; c < contacts.first.size(); ++c) {
    const int a = contacts.first[c], b = contacts.second[c];
    if (grains.specimen[size_t(a)] != specimen) continue;
    const Vec3d sh = c < contacts.shift.size() ? contacts.shift[c] : Vec3d{0, 0, 0};
    double l[3];
    for (int d = 0; d < 3; ++d) l[d] = grains.position[size_t(b)][d] + sh[d] - grains.position[size_t(a)][d];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) s[3 * r + k] += contacts.force[c][r] * l[k];
  }
  for (double& x : s) x /= volume;
  return s;
}

}  // namespace dem
}  // namespace grainlab
