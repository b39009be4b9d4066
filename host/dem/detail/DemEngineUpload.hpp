/// \file DemEngineUpload.hpp
/// \brief DemEngine members that fill the device arrays from the setup: the constructor
///        from a DemSetup, the grain, wall, specimen and law uploads, the setters of
///        materials, gravity and damping, and the device memory count. Included only by
///        host/dem/DemEngine.cpp.
#pragma once

#include <algorithm>
#include <cmath>

#include "host/dem/DemEngine.hpp"
#include "host/dem/DemFailureDiagnosis.hpp"
#include "host/dem/MorphologyUpload.hpp"
#include "kernels/Integrator.hpp"

namespace grainlab {
namespace dem {
namespace detail {

/// \brief Bytes of the allocation behind a view.
template <class V>
size_t view_bytes(const V& v) {
  return v.span() * sizeof(typename V::value_type);
}

/// \brief Bytes of a grain-pair candidate list.
template <class MemorySpace>
size_t pair_list_bytes(const PairList<MemorySpace>& l) {
  return view_bytes(l.first) + view_bytes(l.second) + view_bytes(l.nodes_from_second) +
         view_bytes(l.row_offset) + view_bytes(l.col_offset) + view_bytes(l.col_pair) + view_bytes(l.order) +
         view_bytes(l.image);
}

}  // namespace detail

template <class ExecSpace>
DemEngine<ExecSpace>::DemEngine(const std::vector<morphology::LevelSetGrain>& morphologies, const DemSetup& setup)
    : setup_(setup) {
  validate_dem_setup(setup, morphologies);
  validate_dem_failure_config(setup.config);
  morph_ = upload_morphologies<memory_space>(morphologies);
  n_ = static_cast<int>(setup.grains.size());
  n_mat_ = static_cast<int>(setup.materials.size());
  dt_ = dem_time_step(setup, morphologies);
  symmetric_ = setup.config.symmetric_contacts;
  interp_ = setup.config.interpolation;
  profile_ = setup.config.profile;
  upload_state(morphologies);
  upload_walls_and_specimens();
  skin_ = setup.config.skin;
  if (!(skin_ > 0.0)) {
    double rmin = 1e300;
    for (const DemGrain& g : setup.grains) rmin = std::min(rmin, morphologies[g.morphology].bounding_radius);
    skin_ = n_ > 0 ? 0.1 * rmin : 0.0;
  }
  upload_cells_from_setup();
  hist_ = ContactHistory<memory_space>::empty();
  whist_ = ContactHistory<memory_space>::empty();
  rebuild_lists(true);
  evaluate_forces(0.0);
  VerletNoSquish<ExecSpace>::second_half(grains_, loads_, pairs_, pres_, wpairs_, wres_, 0.0, false);
  const auto e0 = EnergyTally<ExecSpace>::specimens(grains_, spec_off_d_, wall_spec_off_d_, pairs_, pres_,
                                                    wpairs_, wres_);
  initial_balance_.resize(e0.size());
  initial_scale_.resize(e0.size());
  initial_power_.resize(e0.size());
  for (size_t s = 0; s < e0.size(); ++s) {
    initial_power_[s] = e0[s].boundary_power + cell_power_[s];
    const DemEnergyReport r = make_energy_report(e0[s], 0.0, 0.0);
    initial_balance_[s] = r.balance();
    initial_scale_[s] = r.kinetic() + r.elastic;
  }
}

template <class ExecSpace>
void DemEngine<ExecSpace>::set_material_friction(int material, double mu) {
  require(material >= 0 && material < n_mat_, "DemEngine::set_material_friction: material ", material,
          " out of range (", n_mat_, " materials)");
  require(std::isfinite(mu) && mu >= 0.0, "DemEngine::set_material_friction: mu of material ", material,
          " ('", setup_.materials[material].name, "') must be finite and >= 0, got ", mu);
  setup_.materials[material].mu = mu;
  setup_.materials[material].friction = mu > 0.0;
  for (DemPairLaw& pl : setup_.pair_laws)
    if (pl.material_a == material || pl.material_b == material) pl.mu = mu;
  const auto table = dem_law_table(setup_);
  auto lt = Kokkos::create_mirror_view(law_table_);
  for (size_t k = 0; k < table.size(); ++k) lt(k) = table[k];
  Kokkos::deep_copy(law_table_, lt);
}

template <class ExecSpace>
void DemEngine<ExecSpace>::set_gravity(int s, const Vec3d& g) {
  require(s >= 0 && s < n_specimens(), "DemEngine::set_gravity: specimen ", s, " out of range (",
          n_specimens(), ")");
  setup_.specimens[s].gravity = g;
  upload_loads();
}

template <class ExecSpace>
void DemEngine<ExecSpace>::set_global_damping(int s, double gamma) {
  require(s >= 0 && s < n_specimens(), "DemEngine::set_global_damping: specimen ", s, " out of range (",
          n_specimens(), ")");
  require(std::isfinite(gamma) && gamma >= 0.0, "DemEngine::set_global_damping: specimen ", s,
          ": damping must be finite and >= 0, got ", gamma);
  setup_.specimens[s].global_damping = gamma;
  upload_loads();
}

template <class ExecSpace>
void DemEngine<ExecSpace>::set_specimen_frozen(int s, bool frozen) {
  require(s >= 0 && s < n_specimens(), "DemEngine::set_specimen_frozen: specimen ", s, " out of range (",
          n_specimens(), ")");
  const uint32_t set = frozen ? uint32_t(kGrainFrozen) : 0u, keep = ~uint32_t(kGrainFrozen);
  for (int g = spec_off_[s]; g < spec_off_[s + 1]; ++g)  // the setup's flags match the state's
    setup_.grains[g].flags = (setup_.grains[g].flags & keep) | set;
  auto flags = grains_.flags;
  Kokkos::parallel_for(
      "grainlab::DemEngine::set_specimen_frozen", Kokkos::RangePolicy<ExecSpace>(spec_off_[s], spec_off_[s + 1]),
      KOKKOS_LAMBDA(const int g) { flags(g) = (flags(g) & keep) | set; });
  Kokkos::fence();
}

template <class ExecSpace>
void DemEngine<ExecSpace>::quarantine_specimen(int s) {
  require(s >= 0 && s < n_specimens(), "DemEngine::quarantine_specimen: specimen ", s, " out of range (",
          n_specimens(), ")");
  auto x = grains_.position;
  auto x0 = grains_.position_at_build;
  auto v = grains_.velocity;
  auto w = grains_.angular_velocity;
  auto q = grains_.orientation;
  Kokkos::parallel_for(
      "grainlab::DemEngine::quarantine_specimen", Kokkos::RangePolicy<ExecSpace>(spec_off_[s], spec_off_[s + 1]),
      KOKKOS_LAMBDA(const int g) {
        bool finite = true;
        for (int k = 0; k < 4; ++k) finite = finite && q(g, k) - q(g, k) == 0.0;  // false for NaN and inf
        for (int k = 0; k < 3; ++k) {
          x(g, k) = x0(g, k);
          v(g, k) = 0.0;
          w(g, k) = 0.0;
        }
        if (!finite) {
          q(g, 0) = 1.0;
          q(g, 1) = q(g, 2) = q(g, 3) = 0.0;
        }
      });
  Kokkos::fence();
  set_specimen_frozen(s, true);
}

template <class ExecSpace>
size_t DemEngine<ExecSpace>::device_bytes() const {
  using detail::view_bytes;
  size_t b =
      size_t(n_) * GrainState<memory_space>::bytes_per_grain() + 2 * sizeof(double) * n_;  // + radius, volume
  b += view_bytes(morph_.phi) + view_bytes(morph_.grid) + view_bytes(morph_.node) +
       view_bytes(morph_.node_offset) + view_bytes(morph_.cluster_center) +
       view_bytes(morph_.cluster_radius) + view_bytes(morph_.cluster_node_offset) +
       view_bytes(morph_.cluster_offset) + view_bytes(morph_.volume) + view_bytes(morph_.inertia) +
       view_bytes(morph_.bounding_radius);
  b += detail::pair_list_bytes(pairs_) + 2 * hist_.bytes() +
       size_t(pairs_.count) * PairResults<memory_space>::bytes_per_pair(false);
  b += 4 * sizeof(int32_t) * wpairs_.count + 2 * sizeof(int32_t) * (n_walls() + n_ + 2) + 2 * whist_.bytes() +
       size_t(wpairs_.count) * PairResults<memory_space>::bytes_per_pair(true);
  b += view_bytes(morph_.cull) + view_bytes(morph_.coarse_min);
  return b;
}

template <class ExecSpace>
void DemEngine<ExecSpace>::upload_state(const std::vector<morphology::LevelSetGrain>& morph) {
  grains_.allocate(n_);
  radius_ = Kokkos::View<double*, memory_space>("grainlab::DemEngine::radius", n_);
  volume_ = Kokkos::View<double*, memory_space>("grainlab::DemEngine::volume", n_);
  auto pos = Kokkos::create_mirror_view(grains_.position);
  auto ori = Kokkos::create_mirror_view(grains_.orientation);
  auto vel = Kokkos::create_mirror_view(grains_.velocity);
  auto om = Kokkos::create_mirror_view(grains_.angular_velocity);
  auto mo = Kokkos::create_mirror_view(grains_.morphology);
  auto ma = Kokkos::create_mirror_view(grains_.material);
  auto sp = Kokkos::create_mirror_view(grains_.specimen);
  auto fl = Kokkos::create_mirror_view(grains_.flags);
  auto mass = Kokkos::create_mirror_view(grains_.mass);
  auto inr = Kokkos::create_mirror_view(grains_.inertia);
  auto rad = Kokkos::create_mirror_view(radius_);
  auto vol = Kokkos::create_mirror_view(volume_);
  auto br = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), morph_.bounding_radius);
  for (int g = 0; g < n_; ++g) {
    const DemGrain& gr = setup_.grains[g];
    const morphology::LevelSetGrain& m = morph[gr.morphology];
    const double rho = setup_.materials[gr.material].density;
    for (int d = 0; d < 3; ++d) {
      pos(g, d) = gr.position[d];
      vel(g, d) = gr.velocity[d];
      om(g, d) = gr.angular_velocity[d];
      inr(g, d) = rho * m.principal_inertia[d];
    }
    for (int d = 0; d < 4; ++d) ori(g, d) = gr.orientation[d];
    mo(g) = gr.morphology;
    ma(g) = gr.material;
    sp(g) = gr.specimen;
    fl(g) = gr.flags;
    mass(g) = rho * m.volume;
    rad(g) = br(gr.morphology);
    vol(g) = m.volume;
  }
  Kokkos::deep_copy(grains_.position, pos);
  Kokkos::deep_copy(grains_.orientation, ori);
  Kokkos::deep_copy(grains_.velocity, vel);
  Kokkos::deep_copy(grains_.angular_velocity, om);
  Kokkos::deep_copy(grains_.morphology, mo);
  Kokkos::deep_copy(grains_.material, ma);
  Kokkos::deep_copy(grains_.specimen, sp);
  Kokkos::deep_copy(grains_.flags, fl);
  Kokkos::deep_copy(grains_.mass, mass);
  Kokkos::deep_copy(grains_.inertia, inr);
  Kokkos::deep_copy(radius_, rad);
  Kokkos::deep_copy(volume_, vol);
  const auto table = dem_law_table(setup_);
  law_table_ = Kokkos::View<Law::Params*, memory_space>("grainlab::DemEngine::law_table", table.size());
  auto lt = Kokkos::create_mirror_view(law_table_);
  for (size_t k = 0; k < table.size(); ++k) lt(k) = table[k];
  Kokkos::deep_copy(law_table_, lt);
}

template <class ExecSpace>
void DemEngine<ExecSpace>::upload_walls_and_specimens() {
  const int ns = static_cast<int>(setup_.specimens.size());
  const int nw = static_cast<int>(setup_.walls.size());
  spec_off_.assign(ns + 1, 0);
  for (const DemGrain& g : setup_.grains) ++spec_off_[g.specimen + 1];
  for (int s = 0; s < ns; ++s) spec_off_[s + 1] += spec_off_[s];
  std::vector<int> wso(ns + 1, 0);
  wall_spec_.resize(nw);
  for (int w = 0; w < nw; ++w) {
    ++wso[setup_.walls[w].specimen + 1];
    wall_spec_[w] = setup_.walls[w].specimen;
  }
  for (int s = 0; s < ns; ++s) wso[s + 1] += wso[s];
  spec_off_d_ = Kokkos::View<int32_t*, memory_space>("grainlab::DemEngine::specimen_offset", ns + 1);
  wall_spec_off_d_ =
      Kokkos::View<int32_t*, memory_space>("grainlab::DemEngine::wall_specimen_offset", ns + 1);
  auto so = Kokkos::create_mirror_view(spec_off_d_);
  auto wo = Kokkos::create_mirror_view(wall_spec_off_d_);
  for (int s = 0; s <= ns; ++s) {
    so(s) = spec_off_[s];
    wo(s) = wso[s];
  }
  Kokkos::deep_copy(spec_off_d_, so);
  Kokkos::deep_copy(wall_spec_off_d_, wo);

  loads_.gravity = decltype(loads_.gravity)("grainlab::DemEngine::gravity", ns);
  loads_.global_damping = decltype(loads_.global_damping)("grainlab::DemEngine::global_damping", ns);
  upload_loads();

  walls_.point = typename WallSet<memory_space>::Vec3View("grainlab::DemEngine::wall_point", nw);
  walls_.normal = typename WallSet<memory_space>::Vec3View("grainlab::DemEngine::wall_normal", nw);
  walls_.velocity = typename WallSet<memory_space>::Vec3View("grainlab::DemEngine::wall_velocity", nw);
  walls_.specimen = Kokkos::View<int32_t*, memory_space>("grainlab::DemEngine::wall_specimen", nw);
  walls_.material = Kokkos::View<int32_t*, memory_space>("grainlab::DemEngine::wall_material", nw);
  wall_point_h_ = Kokkos::create_mirror_view(walls_.point);
  wall_vel_h_ = Kokkos::create_mirror_view(walls_.velocity);
  wall_point_at_build_.assign(size_t(nw) * 3, 0.0);
  auto nh = Kokkos::create_mirror_view(walls_.normal);
  auto sh = Kokkos::create_mirror_view(walls_.specimen);
  auto mh = Kokkos::create_mirror_view(walls_.material);
  for (int w = 0; w < nw; ++w) {
    const DemWall& wl = setup_.walls[w];
    for (int d = 0; d < 3; ++d) {
      wall_point_h_(w, d) = wl.point[d];
      wall_vel_h_(w, d) = wl.velocity[d];
      nh(w, d) = wl.normal[d];
    }
    sh(w) = wl.specimen;
    mh(w) = wl.material;
  }
  Kokkos::deep_copy(walls_.point, wall_point_h_);
  Kokkos::deep_copy(walls_.velocity, wall_vel_h_);
  Kokkos::deep_copy(walls_.normal, nh);
  Kokkos::deep_copy(walls_.specimen, sh);
  Kokkos::deep_copy(walls_.material, mh);
}

/// Copy the per-specimen gravity and background damping of setup_ to the device.
template <class ExecSpace>
void DemEngine<ExecSpace>::upload_loads() {
  const int ns = static_cast<int>(setup_.specimens.size());
  auto gh = Kokkos::create_mirror_view(loads_.gravity);
  auto dh = Kokkos::create_mirror_view(loads_.global_damping);
  for (int s = 0; s < ns; ++s) {
    for (int d = 0; d < 3; ++d) gh(s, d) = setup_.specimens[s].gravity[d];
    dh(s) = setup_.specimens[s].global_damping;
  }
  Kokkos::deep_copy(loads_.gravity, gh);
  Kokkos::deep_copy(loads_.global_damping, dh);
}

}  // namespace dem
}  // namespace grainlab
