/// \file DemSetup.cpp
#include "host/dem/DemSetup.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dem {

double damping_ratio_from_restitution(double e) {
  require(e > 0.0 && e <= 1.0, "DEM material: restitution must be in (0, 1], got ", e);
  if (e == 1.0) return 0.0;
  const double l = -std::log(e);
  return l / std::sqrt(M_PI * M_PI + l * l);
}

namespace {
double series(double a, double b) { return (a > 0.0 && b > 0.0) ? 2.0 * a * b / (a + b) : 0.0; }
}  // namespace

HookeanCoulomb::Params dem_pair_law(const DemMaterial& a, const DemMaterial& b) {
  HookeanCoulomb::Params p;
  p.kn = series(a.kn, b.kn);
  p.kt = series(a.kt, b.kt);
  p.mu = (a.friction && b.friction) ? std::min(a.mu, b.mu) : 0.0;
  p.damping_ratio = damping_ratio_from_restitution(std::min(a.restitution, b.restitution));
  return p;
}

std::vector<HookeanCoulomb::Params> dem_law_table(const DemSetup& setup) {
  const int n = static_cast<int>(setup.materials.size());
  std::vector<HookeanCoulomb::Params> t(size_t(n) * n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) t[size_t(a) * n + b] = dem_pair_law(setup.materials[a], setup.materials[b]);
  for (size_t k = 0; k < setup.pair_laws.size(); ++k) {
    const DemPairLaw& l = setup.pair_laws[k];
    require(l.material_a >= 0 && l.material_a < n && l.material_b >= 0 && l.material_b < n,
            "DEM setup: pair_laws[", k, "] names material ", l.material_a, "/", l.material_b,
            " but there are ", n, " materials");
    require(l.kn > 0.0 && l.kt >= 0.0 && l.mu >= 0.0, "DEM setup: pair_laws[", k,
            "] needs kn > 0, kt >= 0, mu >= 0 (kn=", l.kn, ", kt=", l.kt, ", mu=", l.mu, ")");
    HookeanCoulomb::Params p{l.kn, l.kt, l.mu, damping_ratio_from_restitution(l.restitution)};
    t[size_t(l.material_a) * n + l.material_b] = p;
    t[size_t(l.material_b) * n + l.material_a] = p;
  }
  return t;
}

namespace {
bool finite3(const Vec3d& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
}  // namespace

void validate_dem_setup(const DemSetup& setup, const std::vector<morphology::LevelSetGrain>& morphologies) {
  const int nm = static_cast<int>(setup.materials.size());
  const int ns = static_cast<int>(setup.specimens.size());
  const int nmorph = static_cast<int>(morphologies.size());
  require(nm > 0, "DEM setup: no materials");
  require(ns > 0, "DEM setup: no specimens");
  for (int k = 0; k < nm; ++k) {
    const DemMaterial& m = setup.materials[k];
    require(m.density > 0.0 && std::isfinite(m.density), "DEM setup: material ", k, " (", m.name,
            "): density must be positive, got ", m.density);
    require(m.kn > 0.0 && m.kt >= 0.0 && m.mu >= 0.0, "DEM setup: material ", k, " (", m.name,
            "): needs kn > 0, kt >= 0, mu >= 0 (kn=", m.kn, ", kt=", m.kt, ", mu=", m.mu, ")");
    require(m.restitution > 0.0 && m.restitution <= 1.0, "DEM setup: material ", k, " (", m.name,
            "): restitution must be in (0, 1], got ", m.restitution);
  }
  for (int s = 0; s < ns; ++s) {
    require(finite3(setup.specimens[s].gravity), "DEM setup: specimen ", s, ": gravity is not finite");
    require(setup.specimens[s].global_damping >= 0.0, "DEM setup: specimen ", s,
            ": global_damping must be >= 0, got ", setup.specimens[s].global_damping);
  }
  for (size_t g = 0; g < setup.grains.size(); ++g) {
    const DemGrain& gr = setup.grains[g];
    require(gr.morphology >= 0 && gr.morphology < nmorph, "DEM setup: grain ", g, ": morphology ",
            gr.morphology, " out of range (library has ", nmorph, ")");
    require(gr.material >= 0 && gr.material < nm, "DEM setup: grain ", g, ": material ", gr.material,
            " out of range (", nm, " materials)");
    require(gr.specimen >= 0 && gr.specimen < ns, "DEM setup: grain ", g, ": specimen ", gr.specimen,
            " out of range (", ns, " specimens)");
    require(g == 0 || setup.grains[g - 1].specimen <= gr.specimen, "DEM setup: grain ", g, ": specimen ",
            gr.specimen, " after specimen ", setup.grains[g - 1].specimen,
            " (grains must be listed specimen by specimen)");
    require(finite3(gr.position) && finite3(gr.velocity) && finite3(gr.angular_velocity), "DEM setup: grain ",
            g, ": position, velocity or angular_velocity is not finite");
    const auto& q = gr.orientation;
    const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    require(std::fabs(qn - 1.0) < 1e-6, "DEM setup: grain ", g, ": orientation quaternion has norm ", qn,
            " (must be 1 within 1e-6)");
  }
  for (size_t w = 0; w < setup.walls.size(); ++w) {
    const DemWall& wl = setup.walls[w];
    require(wl.specimen >= 0 && wl.specimen < ns, "DEM setup: wall ", w, ": specimen ", wl.specimen,
            " out of range (", ns, " specimens)");
    require(w == 0 || setup.walls[w - 1].specimen <= wl.specimen, "DEM setup: wall ", w,
            ": walls must be listed specimen by specimen");
    require(wl.material >= 0 && wl.material < nm, "DEM setup: wall ", w, ": material ", wl.material,
            " out of range (", nm, " materials)");
    const double nn =
        std::sqrt(wl.normal[0] * wl.normal[0] + wl.normal[1] * wl.normal[1] + wl.normal[2] * wl.normal[2]);
    require(std::fabs(nn - 1.0) < 1e-9, "DEM setup: wall ", w, ": normal has length ", nn, " (must be unit)");
    require(finite3(wl.point) && finite3(wl.velocity), "DEM setup: wall ", w,
            ": point or velocity is not finite");
  }
  require(setup.config.dt >= 0.0 && setup.config.dt_safety > 0.0, "DEM setup: config.dt must be >= 0 and ",
          "config.dt_safety > 0 (dt=", setup.config.dt, ", dt_safety=", setup.config.dt_safety, ")");
  require(setup.config.skin >= 0.0, "DEM setup: config.skin must be >= 0, got ", setup.config.skin);
  require(setup.config.history_slots >= 1, "DEM setup: config.history_slots must be >= 1");
  dem_law_table(setup);  // validates pair_laws
}

double dem_time_step(const DemSetup& setup, const std::vector<morphology::LevelSetGrain>& morphologies) {
  if (setup.config.dt > 0.0) return setup.config.dt;
  const auto table = dem_law_table(setup);
  const int nm = static_cast<int>(setup.materials.size());
  std::vector<char> used(nm, 0);
  double m_min = std::numeric_limits<double>::infinity();
  for (const DemGrain& g : setup.grains) {
    used[g.material] = 1;
    if (!(g.flags & 1u))
      m_min = std::min(m_min, setup.materials[g.material].density * morphologies[g.morphology].volume);
  }
  for (const DemWall& w : setup.walls) used[w.material] = 1;
  double k_max = 0.0;
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b)
      if (used[a] && used[b])
        k_max = std::max(k_max, HookeanCoulomb::max_stiffness(table[size_t(a) * nm + b]));
  require(std::isfinite(m_min) && k_max > 0.0,
          "DEM setup: cannot derive a time step (no free grains or no stiffness); set config.dt");
  return setup.config.dt_safety * std::sqrt(m_min / k_max);
}

DemEnergyReport make_energy_report(const SpecimenEnergySums& s, double initial_balance,
                                   double initial_scale) {
  DemEnergyReport r;
  r.kinetic_translational = s.kinetic_translational;
  r.kinetic_rotational = s.kinetic_rotational;
  r.elastic = s.elastic;
  r.friction = s.friction;
  r.contact_damping = s.contact_damping;
  r.global_damping = s.global_damping;
  r.work_body = s.work_body;
  r.work_boundary = s.work_boundary;
  r.residual = r.balance() - initial_balance;
  const double scale = r.kinetic() + r.elastic + r.friction + r.contact_damping + r.global_damping +
                       std::fabs(r.work_body) + std::fabs(r.work_boundary) + initial_scale;
  r.relative_residual = scale > 0.0 ? std::fabs(r.residual) / scale : 0.0;
  return r;
}

}  // namespace dem
}  // namespace grainlab
