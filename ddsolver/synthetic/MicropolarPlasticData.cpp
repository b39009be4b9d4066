#include "ddsolver/synthetic/MicropolarPlasticData.hpp"

#include <cmath>

#include "ddsolver/micropolar/MicropolarData.hpp"
#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {

double plastic_strain_step(const MicropolarPlasticLaw& law) {
  return law.strain_step * law.young / (law.young + law.hardening);
}

io::MaterialDataSet micropolar_plastic_dataset(const MicropolarPlasticLaw& law) {
  require(law.young > 0 && law.yield_stress > 0 && law.hardening >= 0 && law.strain_step > 0,
          "micropolar plastic data: need E > 0, yield stress > 0, hardening >= 0, strain step > 0; got E = ",
          law.young, ", yield stress = ", law.yield_stress, ", hardening = ", law.hardening,
          ", strain step = ", law.strain_step);
  require(law.strain_hi >= law.strain_lo && law.plastic_levels >= 0 && law.branch_every >= 1,
          "micropolar plastic data: empty strain range [", law.strain_lo, ", ", law.strain_hi,
          "], negative plastic levels ", law.plastic_levels, " or branch_every ", law.branch_every, " < 1");
  const double dep = plastic_strain_step(law);
  io::MaterialDataSet ds;
  ds.columns = micropolar_columns(MicropolarDimension::Plane);
  for (const char* c : {"A", "D", "ep"}) ds.columns.push_back(c);
  std::vector<double> v;
  for (int j = 0; j <= law.plastic_levels; ++j) {
    const double ep = j * dep;
    const double limit = law.yield_stress + law.hardening * ep;
    for (int i = law.strain_lo; i <= law.strain_hi; ++i) {
      const double e = i * law.strain_step;
      const double s = law.young * (e - ep);
      // Relative 1e-9: the hardening-branch points sit on the yield surface up to round-off.
      if (std::abs(s) > limit * (1 + 1e-9)) continue;
      if (j % law.branch_every != 0 && s < limit * (1 - 1e-9)) continue;  // hardening point only
      const double row[15] = {e,
                              0,
                              0,
                              0,
                              0,
                              0,
                              s,
                              0,
                              0,
                              0,
                              0,
                              0,
                              0.5 * law.young * (e - ep) * (e - ep) + 0.5 * law.hardening * ep * ep,
                              law.yield_stress * ep,
                              ep};
      v.insert(v.end(), row, row + 15);
    }
  }
  ds.provenance = {{"generator", "micropolar_plastic"}, {"dimension", "2"},
                   {"young", cat(law.young)},           {"yield_stress", cat(law.yield_stress)},
                   {"hardening", cat(law.hardening)},   {"strain_step", cat(law.strain_step)},
                   {"plastic_strain_step", cat(dep)},   {"branch_every", cat(law.branch_every)}};
  ds.add_trajectory("grid", std::move(v));
  return ds;
}

}  // namespace dd
}  // namespace grainlab
