/// \file MicroState.cpp
/// \brief Host finalization of the per-region homogenization sums.
#include "host/homog/MicroState.hpp"

#include <Kokkos_Core.hpp>
#include <cmath>
#include <limits>

#include "kernels/HomogContact.hpp"
#include "kernels/HomogenizationKinematics.hpp"

namespace grainlab {
namespace homog {

namespace {

double ratio(double a, double b) { return b != 0.0 ? a / b : 0.0; }

Sym6 sym6_from(const double* s, double scale) {
  Sym6 t;
  for (int k = 0; k < 6; ++k) t[k] = scale * s[k];
  return t;
}

Tensor9 tensor9_from(const double* s, double scale) {
  Tensor9 t;
  for (int k = 0; k < 9; ++k) t[k] = scale * s[k];
  return t;
}

Sym6 deviator(const Sym6& t) {
  const double m = (t[0] + t[1] + t[2]) / 3.0;
  return {t[0] - m, t[1] - m, t[2] - m, t[3], t[4], t[5]};
}

Sym6 scaled(const Sym6& t, double s) {
  Sym6 o;
  for (int k = 0; k < 6; ++k) o[k] = s * t[k];
  return o;
}

}  // namespace

std::array<double, 6> mandel(const Sym6& t) {
  const double r2 = std::sqrt(2.0);
  return {t[0], t[1], t[2], r2 * t[3], r2 * t[4], r2 * t[5]};
}

Sym6 symmetric_part(const Tensor9& t) {
  return {t[0], t[4], t[8], 0.5 * (t[5] + t[7]), 0.5 * (t[2] + t[6]), 0.5 * (t[1] + t[3])};
}

std::array<double, 7> homog_reference(const double* pre) {
  const double n = pre[homog::kPreContacts];
  std::array<double, 7> r{};
  r[0] = ratio(pre[homog::kPreNormalForce], n);
  const Sym6 a = scaled(deviator(sym6_from(pre + homog::kPreFabric, n > 0 ? 1.0 / n : 0.0)), 7.5);
  for (int k = 0; k < 6; ++k) r[1 + k] = a[k];
  return r;
}

MicroState finish_micro_state(int region, double volume, const Vec3d& centroid, const double* pre,
                              const double* main) {
  using namespace homog;
  MicroState s;
  s.region = region;
  s.volume = volume;
  s.centroid = centroid;
  const double inv_v = 1.0 / volume;
  s.grains = static_cast<int>(main[kGrains]);
  s.contacts = main[kContacts];
  s.wall_contacts = main[kWallContacts];
  s.coordination = ratio(2.0 * s.contacts, main[kGrains]);
  s.mechanical_coordination = ratio(main[kNonRattlerContacts], main[kNonRattlers]);
  s.rattler_fraction = ratio(main[kGrains] - main[kNonRattlers], main[kGrains]);
  s.stress = tensor9_from(main + kStress, inv_v);
  s.stress_sym = symmetric_part(s.stress);
  s.pressure = -(s.stress_sym[0] + s.stress_sym[1] + s.stress_sym[2]) / 3.0;
  const Sym6 dev = deviator(s.stress_sym);
  const double ss = dev[0] * dev[0] + dev[1] * dev[1] + dev[2] * dev[2] +
                    2.0 * (dev[3] * dev[3] + dev[4] * dev[4] + dev[5] * dev[5]);
  s.deviatoric = std::sqrt(1.5 * ss);
  s.strong_stress = tensor9_from(main + kStrongStress, inv_v);
  for (int k = 0; k < 9; ++k) s.weak_stress[k] = s.stress[k] - s.strong_stress[k];
  s.couple_stress = tensor9_from(main + kCouple, 0.5 * inv_v);
  s.couple_stress_boundary = tensor9_from(main + kBoundaryCouple, inv_v);
  s.free_energy = main[kElastic] * inv_v;
  s.dissipation_increment = main[kFrictionIncrement] * inv_v;
  s.dissipation = main[kFrictionCumulative] * inv_v;
  s.solid_volume = main[kSolidVolume];
  s.void_ratio = s.solid_volume > 0 ? volume / s.solid_volume - 1.0 : std::numeric_limits<double>::infinity();
  s.packing_fraction = s.solid_volume * inv_v;
  s.sliding_fraction = ratio(main[kSliding], s.contacts);
  s.mobilized_friction = ratio(main[kMobilized], main[kMobilizedCount]);
  s.strong_fraction = ratio(main[kStrong], s.contacts);
  const double npre = pre[kPreContacts];
  s.mean_normal_force = ratio(pre[kPreNormalForce], npre);
  s.fabric = sym6_from(pre + kPreFabric, npre > 0 ? 1.0 / npre : 0.0);
  s.alpha_n = scaled(deviator(s.fabric), 7.5);
  const Sym6 chi_n = sym6_from(main + kChiNormal, s.contacts > 0 ? 1.0 / s.contacts : 0.0);
  const Sym6 chi_t = sym6_from(main + kChiTangential, s.contacts > 0 ? 1.0 / s.contacts : 0.0);
  s.force_scale = chi_n[0] + chi_n[1] + chi_n[2];
  const double inv_f = s.force_scale != 0.0 ? 1.0 / s.force_scale : 0.0;
  s.alpha_fn = scaled(deviator(chi_n), 7.5 * inv_f);
  s.alpha_ft = scaled(deviator(chi_t), 5.0 * inv_f);
  return s;
}

void finish_kinematics(MicroState& s, double reference_volume, const double* kin) {
  s.kinematics = true;
  const double iv = 1.0 / reference_volume;
  s.kinematic_strain = tensor9_from(kin + homog::kKinDisplacement, iv);
  s.curvature = tensor9_from(kin + homog::kKinRotationArea, iv);
  const double vs = kin[homog::kKinVolume];
  for (int k = 0; k < 3; ++k) s.mean_rotation[k] = ratio(kin[homog::kKinRotation + k], vs);
  // + e_ijk theta_k: (1,2) += theta_3, (2,1) -= theta_3, (2,3) += theta_1, ...
  const double* t = s.mean_rotation.data();
  s.kinematic_strain[1] += t[2];
  s.kinematic_strain[3] -= t[2];
  s.kinematic_strain[5] += t[0];
  s.kinematic_strain[7] -= t[0];
  s.kinematic_strain[6] += t[1];
  s.kinematic_strain[2] -= t[1];
}

}  // namespace homog
}  // namespace grainlab
