/// \file Homogenizer.cpp
/// \brief Homogenizer and its region builders (see Homogenizer.hpp), explicitly
///        instantiated for every enabled backend.
#include "host/homog/Homogenizer.hpp"

#include <algorithm>
#include <cmath>

#include "host/common/Error.hpp"
#include "host/dem/WallBox.hpp"

namespace grainlab {
namespace homog {

template <class ExecSpace>
Homogenizer<ExecSpace>::Homogenizer(const Engine& engine, const RegionSet& regions,
                                    const HomogenizerOptions& options)
    : regions_(regions), options_(options) {
  regions.validate(engine.n_grains(), "Homogenizer");
  require(options.rattler_min_contacts >= 0, "Homogenizer: rattler_min_contacts must not be negative (got ",
          options.rattler_min_contacts, ")");
  const int n = engine.n_grains(), nr = regions.size();
  region_ = Kokkos::View<int32_t*, memory_space>("grainlab::Homogenizer::region", n);
  auto rh = Kokkos::create_mirror_view(region_);
  for (int g = 0; g < n; ++g) rh(g) = regions.grain_region[g];
  Kokkos::deep_copy(region_, rh);
  centroid_ = typename HomogInputs<memory_space>::Vec3View("grainlab::Homogenizer::centroid", nr);
  auto ch = Kokkos::create_mirror_view(centroid_);
  for (int r = 0; r < nr; ++r)
    for (int d = 0; d < 3; ++d) ch(r, d) = regions.centroid[r][d];
  Kokkos::deep_copy(centroid_, ch);
  n_materials_ = static_cast<int>(engine.setup().materials.size());
  active_ = Kokkos::View<uint8_t*, memory_space>("grainlab::Homogenizer::active", n);
  scratch_ = Kokkos::View<uint8_t*, memory_space>("grainlab::Homogenizer::active_next", n);
  active_contacts_ = Kokkos::View<int32_t*, memory_space>("grainlab::Homogenizer::active_contacts", n);
  reference_ =
      Kokkos::View<double**, Kokkos::LayoutRight, memory_space>("grainlab::Homogenizer::reference", nr, 7);
  reference_h_ = Kokkos::create_mirror_view(reference_);
  if (options.grain_stress) grain_stress_ = GrainStressView("grainlab::Homogenizer::grain_stress", n);
}

template <class ExecSpace>
std::vector<MicroState> Homogenizer<ExecSpace>::compute(const Engine& engine) {
  require(engine.n_grains() == static_cast<int>(regions_.grain_region.size()),
          "Homogenizer::compute: the engine has ", engine.n_grains(), " grains, the region set ",
          regions_.grain_region.size());
  const HomogInputs<memory_space> in = inputs(engine);
  const int nr = regions_.size();
  sweeps_ = Homogenization<ExecSpace>::rattlers(in, scratch_, options_.rattler_min_contacts);
  Homogenization<ExecSpace>::pre_pass(in, nr, pre_, options_.reduction);
  for (int r = 0; r < nr; ++r) {
    const auto ref = homog_reference(pre_.data() + size_t(r) * homog::kPreFields);
    for (int k = 0; k < 7; ++k) reference_h_(r, k) = ref[k];
  }
  Kokkos::deep_copy(reference_, reference_h_);
  Homogenization<ExecSpace>::main_pass(in, reference_, nr, main_, options_.reduction);
  if (options_.grain_stress) Homogenization<ExecSpace>::grain_stress(in, grain_stress_);
  if (has_reference()) {
    kin_in_.position = engine.grains().position;
    kin_in_.orientation = engine.grains().orientation;
    kin_in_.specimen = engine.grains().specimen;
    kin_in_.cells = engine.cells();
    HomogKinematics<ExecSpace>::sums(kin_in_, nr, kin_, options_.reduction);
  }
  std::vector<MicroState> out(nr);
  for (int r = 0; r < nr; ++r) {
    out[r] = finish_micro_state(r, regions_.volume[r], regions_.centroid[r],
                                pre_.data() + size_t(r) * homog::kPreFields,
                                main_.data() + size_t(r) * homog::kMainFields);
    if (has_reference())
      finish_kinematics(out[r], reference_volume_[r], kin_.data() + size_t(r) * homog::kKinFields);
  }
  return out;
}

template <class ExecSpace>
void Homogenizer<ExecSpace>::set_reference(const Engine& reference) {
  const int n = reference.n_grains();
  require(n == static_cast<int>(regions_.grain_region.size()), "Homogenizer::set_reference: the engine has ",
          n, " grains, the region set ", regions_.grain_region.size());
  const dem::DemHostGrains h = reference.grains_to_host();
  const std::vector<Vec3d> area = boundary_area_vectors(regions_, h.position);
  const std::vector<double> vol = grain_volumes(reference);
  using In = HomogKinematicInputs<memory_space>;
  kin_in_.ref_position = typename In::Vec3View("grainlab::Homogenizer::ref_position", n);
  kin_in_.ref_fraction = typename In::Vec3View("grainlab::Homogenizer::ref_fraction", n);
  kin_in_.ref_orientation = typename In::Vec4View("grainlab::Homogenizer::ref_orientation", n);
  kin_in_.boundary_area = typename In::Vec3View("grainlab::Homogenizer::boundary_area", n);
  kin_in_.grain_volume = Kokkos::View<double*, memory_space>("grainlab::Homogenizer::grain_volume", n);
  auto xp = Kokkos::create_mirror_view(kin_in_.ref_position);
  auto sp = Kokkos::create_mirror_view(kin_in_.ref_fraction);
  auto qp = Kokkos::create_mirror_view(kin_in_.ref_orientation);
  auto bp = Kokkos::create_mirror_view(kin_in_.boundary_area);
  auto vp = Kokkos::create_mirror_view(kin_in_.grain_volume);
  for (int g = 0; g < n; ++g) {
    const PeriodicCell& c = reference.cell(h.specimen[g]);
    const Vec3 x{h.position[g][0], h.position[g][1], h.position[g][2]};
    const Vec3 f = c.periodic ? c.fractional(x) : Vec3{0.0, 0.0, 0.0};
    const double fv[3] = {f.x, f.y, f.z};
    for (int d = 0; d < 3; ++d) {
      xp(g, d) = h.position[g][d];
      sp(g, d) = fv[d];
      bp(g, d) = area[g][d];
    }
    for (int d = 0; d < 4; ++d) qp(g, d) = h.orientation[g][d];
    vp(g) = vol[g];
  }
  Kokkos::deep_copy(kin_in_.ref_position, xp);
  Kokkos::deep_copy(kin_in_.ref_fraction, sp);
  Kokkos::deep_copy(kin_in_.ref_orientation, qp);
  Kokkos::deep_copy(kin_in_.boundary_area, bp);
  Kokkos::deep_copy(kin_in_.grain_volume, vp);
  kin_in_.region = region_;
  kin_in_.n_grains = n;
  boundary_area_ = area;
  reference_volume_ = regions_.volume;
  reference_set_ = true;
}

template <class ExecSpace>
void Homogenizer<ExecSpace>::set_region_geometry(int r, double volume, const Vec3d& centroid) {
  require(r >= 0 && r < regions_.size(), "Homogenizer::set_region_geometry: region ", r, " out of range (",
          regions_.size(), " regions)");
  require(volume > 0 && std::isfinite(volume), "Homogenizer::set_region_geometry: region ", r,
          " volume must be positive and finite, got ", volume);
  regions_.volume[r] = volume;
  regions_.centroid[r] = centroid;
  auto ch = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), centroid_);
  for (int d = 0; d < 3; ++d) ch(r, d) = centroid[d];
  Kokkos::deep_copy(centroid_, ch);
}

template <class ExecSpace>
HomogInputs<typename ExecSpace::memory_space> Homogenizer<ExecSpace>::inputs(const Engine& e) const {
  HomogInputs<memory_space> in;
  in.position = e.grains().position;
  in.morphology = e.grains().morphology;
  in.material = e.grains().material;
  in.morphology_volume = e.morphology().volume;
  in.dissipated_friction = e.grains().dissipated_friction;
  in.pairs = e.pairs();
  in.pair_results = e.pair_results();
  in.wall_pairs = e.wall_pairs();
  in.wall_results = e.wall_pair_results();
  in.wall_material = e.walls().material;
  in.laws = e.law_table();
  in.n_materials = n_materials_;
  in.region = region_;
  in.region_centroid = centroid_;
  in.active = active_;
  in.active_contacts = active_contacts_;
  in.pair_shift = e.pair_shift();
  in.periodic = (any_periodic(e) && static_cast<int>(in.pair_shift.extent(0)) >= in.pairs.count) ? 1 : 0;
  in.n_grains = e.n_grains();
  return in;
}

template <class ExecSpace>
bool Homogenizer<ExecSpace>::any_periodic(const Engine& e) {
  for (int s = 0; s < e.n_specimens(); ++s)
    if (e.cell(s).periodic) return true;
  return false;
}

template <class ExecSpace>
std::vector<MicroState> homogenize(const dem::DemEngine<ExecSpace>& engine, const RegionSet& regions,
                                   const HomogenizerOptions& options) {
  Homogenizer<ExecSpace> h(engine, regions, options);
  return h.compute(engine);
}

template <class ExecSpace>
std::vector<double> grain_volumes(const dem::DemEngine<ExecSpace>& engine) {
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), engine.morphology().volume);
  auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), engine.grains().morphology);
  std::vector<double> out(engine.n_grains());
  for (int g = 0; g < engine.n_grains(); ++g) out[g] = v(m(g));
  return out;
}

template <class ExecSpace>
RegionSet regions_whole_specimens(const dem::DemEngine<ExecSpace>& engine, const std::vector<double>& volumes) {
  require(static_cast<int>(volumes.size()) == engine.n_specimens(),
          "regions_whole_specimens: ", volumes.size(), " volumes for ", engine.n_specimens(), " specimens");
  const auto h = engine.grains_to_host();
  return regions_whole_specimens(h.specimen, h.position, grain_volumes(engine), volumes);
}

template <class ExecSpace>
RegionSet regions_from_boxes(const dem::DemEngine<ExecSpace>& engine, const std::vector<RegionBox>& boxes) {
  return regions_from_boxes(engine.grains_to_host().position, boxes);
}

template <class ExecSpace>
RegionSet regions_from_gauss_points(const dem::DemEngine<ExecSpace>& engine, const std::vector<Vec3d>& points,
                                    const std::vector<double>& weights) {
  return regions_from_gauss_points(engine.grains_to_host().position, points, weights);
}

template <class ExecSpace>
std::pair<double, Vec3d> periodic_cell_geometry(const dem::DemEngine<ExecSpace>& engine, int specimen) {
  const PeriodicCell& c = engine.cell(specimen);
  require(c.periodic, "periodic_cell_geometry: specimen ", specimen, " is not periodic");
  const Vec3 m = c.cell_times(0.5, 0.5, 0.5);
  return {engine.cell_volume(specimen), Vec3d{c.origin[0] + m.x, c.origin[1] + m.y, c.origin[2] + m.z}};
}

template <class ExecSpace>
RegionFrame periodic_cell_frame(const dem::DemEngine<ExecSpace>& engine, int specimen) {
  const PeriodicCell& c = engine.cell(specimen);
  require(c.periodic, "periodic_cell_frame: specimen ", specimen, " is not periodic");
  RegionFrame f;
  for (int r = 0; r < 3; ++r) {
    f.origin[r] = c.origin[r];
    for (int k = 0; k < 3; ++k) f.h[3 * r + k] = c.h[r][k];
  }
  return f;
}

template <class ExecSpace>
RegionSet regions_periodic_cells(const dem::DemEngine<ExecSpace>& engine) {
  std::vector<std::pair<double, Vec3d>> geometry(engine.n_specimens());
  std::vector<double> volumes(engine.n_specimens());
  for (int s = 0; s < engine.n_specimens(); ++s) {
    geometry[s] = periodic_cell_geometry(engine, s);
    volumes[s] = geometry[s].first;
  }
  RegionSet rs = regions_whole_specimens(engine, volumes);
  for (int s = 0; s < engine.n_specimens(); ++s) {
    rs.centroid[s] = geometry[s].second;
    rs.frames.push_back(periodic_cell_frame(engine, s));
  }
  return rs;
}

template <class ExecSpace>
std::vector<RegionFrame> periodic_sub_cell_frames(const dem::DemEngine<ExecSpace>& engine,
                                                  const std::array<int, 3>& n) {
  require(n[0] >= 1 && n[1] >= 1 && n[2] >= 1, "periodic_sub_cell_frames: counts must be >= 1 (got ", n[0],
          "x", n[1], "x", n[2], ")");
  const RegionFrame cell = periodic_cell_frame(engine, 0);
  std::vector<RegionFrame> out;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const double s[3] = {double(i) / n[0], double(j) / n[1], double(k) / n[2]};
        RegionFrame f;
        for (int r = 0; r < 3; ++r) {
          f.origin[r] = cell.origin[r];
          for (int c = 0; c < 3; ++c) {
            f.origin[r] += cell.h[3 * r + c] * s[c];
            f.h[3 * r + c] = cell.h[3 * r + c] / n[c];
          }
        }
        out.push_back(f);
      }
  return out;
}

std::pair<double, Vec3d> frame_geometry(const RegionFrame& f) {
  Vec3d c = f.origin;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c[r] += 0.5 * f.h[3 * r + k];
  return {f.volume(), c};
}

template <class ExecSpace>
RegionSet regions_periodic_sub_cells(const dem::DemEngine<ExecSpace>& engine, const std::array<int, 3>& n) {
  require(engine.n_specimens() == 1, "regions_periodic_sub_cells: needs a single periodic specimen, got ",
          engine.n_specimens(), " specimens");
  const std::vector<RegionFrame> frames = periodic_sub_cell_frames(engine, n);
  const RegionFrame cell = periodic_cell_frame(engine, 0);
  const dem::DemHostGrains g = engine.grains_to_host();
  RegionSet rs;
  rs.grain_region.resize(g.position.size());
  for (size_t p = 0; p < g.position.size(); ++p) {
    const Vec3d s = cell.fractional(g.position[p]);
    int idx[3];
    for (int d = 0; d < 3; ++d) {  // modulo the cell: a grain a little outside it is its image
      const double f = s[d] - std::floor(s[d]);
      idx[d] = std::min(static_cast<int>(std::floor(f * n[d])), n[d] - 1);
    }
    rs.grain_region[p] = idx[0] + n[0] * (idx[1] + n[1] * idx[2]);
  }
  for (const RegionFrame& f : frames) {
    const auto geo = frame_geometry(f);
    rs.volume.push_back(geo.first);
    rs.centroid.push_back(geo.second);
  }
  rs.frames = frames;
  return rs;
}

template <class ExecSpace>
RegionBox specimen_wall_box(const dem::DemEngine<ExecSpace>& engine, int specimen) {
  const dem::WallBox walls = dem::find_wall_box(engine.setup(), specimen);
  RegionBox b;
  for (int d = 0; d < 3; ++d) {
    b.lo[d] = engine.wall_position(walls.lo[d])[d];
    b.hi[d] = engine.wall_position(walls.hi[d])[d];
  }
  return b;
}

#define GRAINLAB_HOMOGENIZER_INSTANTIATE(Space) GRAINLAB_HOMOGENIZER_TEMPLATES(template, Space)
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_HOMOGENIZER_INSTANTIATE)
#undef GRAINLAB_HOMOGENIZER_INSTANTIATE

}  // namespace homog
}  // namespace grainlab
