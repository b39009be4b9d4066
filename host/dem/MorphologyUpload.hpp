/// \file MorphologyUpload.hpp
/// \brief Copy a set of LevelSetGrain morphologies into a DeviceMorphology: grids
///        concatenated (float), nodes concatenated and clustered, mass properties.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "host/common/Error.hpp"
#include "host/dem/NodeClusters.hpp"
#include "host/morphology/GridInterp.hpp"
#include "host/morphology/LevelSetGrain.hpp"
#include "kernels/DeviceMorphology.hpp"

namespace grainlab {
namespace dem {

/// \brief Throw grainlab::Error naming morphology m when it cannot be used by the DEM.
inline void validate_dem_morphology(const morphology::LevelSetGrain& g, size_t m) {
  const auto& gr = g.grid;
  require(gr.dims[0] >= 2 && gr.dims[1] >= 2 && gr.dims[2] >= 2 && gr.spacing > 0.0, "DEM morphology ", m,
          " (", g.kind, "): grid needs >= 2 points per axis and positive spacing (dims ", gr.dims[0], "x",
          gr.dims[1], "x", gr.dims[2], ", spacing ", gr.spacing, ")");
  require(static_cast<int64_t>(g.phi.size()) == gr.size(), "DEM morphology ", m, " (", g.kind, "): phi has ",
          g.phi.size(), " values, grid has ", gr.size());
  require(!g.nodes.empty(), "DEM morphology ", m, " (", g.kind, "): no surface nodes");
  require(g.volume > 0.0 && g.principal_inertia[0] > 0.0 && g.principal_inertia[1] > 0.0 &&
              g.principal_inertia[2] > 0.0,
          "DEM morphology ", m, " (", g.kind, "): volume and principal inertia must be positive");
  for (float v : g.phi) require(std::isfinite(v), "DEM morphology ", m, " (", g.kind, "): phi is not finite");
}

/// \brief Upload `grains` to MemorySpace (morphology id = index).
template <class MemorySpace>
DeviceMorphology<MemorySpace> upload_morphologies(const std::vector<morphology::LevelSetGrain>& grains) {
  const int n = static_cast<int>(grains.size());
  require(n > 0, "DEM: the morphology library is empty");
  int64_t n_phi = 0;
  int n_nodes = 0;
  std::vector<NodeClusters> clusters(n);
  int n_clusters = 0;
  for (int m = 0; m < n; ++m) {
    validate_dem_morphology(grains[m], m);
    n_phi += grains[m].grid.size();
    n_nodes += static_cast<int>(grains[m].nodes.size());
    clusters[m] = cluster_nodes(grains[m].nodes, kMaxClusterNodes);
    n_clusters += static_cast<int>(clusters[m].center.size());
  }
  // Coarse grids (block minima) and boxes.
  std::vector<MorphologyCull> cull(n);
  std::vector<float> coarse;
  for (int m = 0; m < n; ++m) {
    const morphology::LevelSetGrain& g = grains[m];
    MorphologyCull& c = cull[m];
    for (int k = 0; k < 3; ++k) {
      c.box_lo[k] = 1e300;
      c.box_hi[k] = -1e300;
      c.coarse_dims[k] = (g.grid.dims[k] - 1 + kCoarseBlock - 1) / kCoarseBlock;
    }
    for (const Vec3d& p : g.nodes)
      for (int k = 0; k < 3; ++k) {
        c.box_lo[k] = std::min(c.box_lo[k], p[k] - g.grid.spacing);
        c.box_hi[k] = std::max(c.box_hi[k], p[k] + g.grid.spacing);
      }
    c.coarse_offset = static_cast<int64_t>(coarse.size());
    for (int bz = 0; bz < c.coarse_dims[2]; ++bz)
      for (int by = 0; by < c.coarse_dims[1]; ++by)
        for (int bx = 0; bx < c.coarse_dims[0]; ++bx) {
          float mn = std::numeric_limits<float>::infinity();
          for (int k = bz * kCoarseBlock; k <= std::min((bz + 1) * kCoarseBlock, g.grid.dims[2] - 1); ++k)
            for (int j = by * kCoarseBlock; j <= std::min((by + 1) * kCoarseBlock, g.grid.dims[1] - 1); ++j)
              for (int i = bx * kCoarseBlock; i <= std::min((bx + 1) * kCoarseBlock, g.grid.dims[0] - 1); ++i)
                mn = std::min(mn, g.phi[g.grid.index(i, j, k)]);
          coarse.push_back(mn);
        }
  }
  DeviceMorphology<MemorySpace> dm;
  dm.cull = Kokkos::View<MorphologyCull*, MemorySpace>("grainlab::DeviceMorphology::cull", n);
  dm.coarse_min = Kokkos::View<float*, MemorySpace>("grainlab::DeviceMorphology::coarse_min", coarse.size());
  {
    auto hc = Kokkos::create_mirror_view(dm.cull);
    auto hm = Kokkos::create_mirror_view(dm.coarse_min);
    for (int m = 0; m < n; ++m) hc(m) = cull[m];
    for (size_t k = 0; k < coarse.size(); ++k) hm(k) = coarse[k];
    Kokkos::deep_copy(dm.cull, hc);
    Kokkos::deep_copy(dm.coarse_min, hm);
  }
  dm.phi = Kokkos::View<float*, MemorySpace>("grainlab::DeviceMorphology::phi", n_phi);
  dm.grid = Kokkos::View<LevelSetHeader*, MemorySpace>("grainlab::DeviceMorphology::grid", n);
  dm.node = Kokkos::View<float* [3], MemorySpace>("grainlab::DeviceMorphology::node", n_nodes);
  dm.node_offset = Kokkos::View<int32_t*, MemorySpace>("grainlab::DeviceMorphology::node_offset", n + 1);
  dm.cluster_center =
      Kokkos::View<float* [3], MemorySpace>("grainlab::DeviceMorphology::cluster_center", n_clusters);
  dm.cluster_radius =
      Kokkos::View<float*, MemorySpace>("grainlab::DeviceMorphology::cluster_radius", n_clusters);
  dm.cluster_node_offset =
      Kokkos::View<int32_t*, MemorySpace>("grainlab::DeviceMorphology::cluster_node_offset", n_clusters + 1);
  dm.cluster_offset =
      Kokkos::View<int32_t*, MemorySpace>("grainlab::DeviceMorphology::cluster_offset", n + 1);
  dm.volume = Kokkos::View<double*, MemorySpace>("grainlab::DeviceMorphology::volume", n);
  dm.inertia = Kokkos::View<double* [3], MemorySpace>("grainlab::DeviceMorphology::inertia", n);
  dm.bounding_radius = Kokkos::View<double*, MemorySpace>("grainlab::DeviceMorphology::bounding_radius", n);

  auto phi = Kokkos::create_mirror_view(dm.phi);
  auto grid = Kokkos::create_mirror_view(dm.grid);
  auto node = Kokkos::create_mirror_view(dm.node);
  auto noff = Kokkos::create_mirror_view(dm.node_offset);
  auto cc = Kokkos::create_mirror_view(dm.cluster_center);
  auto cr = Kokkos::create_mirror_view(dm.cluster_radius);
  auto cno = Kokkos::create_mirror_view(dm.cluster_node_offset);
  auto coff = Kokkos::create_mirror_view(dm.cluster_offset);
  auto vol = Kokkos::create_mirror_view(dm.volume);
  auto inr = Kokkos::create_mirror_view(dm.inertia);
  auto br = Kokkos::create_mirror_view(dm.bounding_radius);
  int64_t po = 0;
  int no = 0, co = 0;
  for (int m = 0; m < n; ++m) {
    const morphology::LevelSetGrain& g = grains[m];
    const LevelSetHeader h = morphology::make_level_set_header(g.grid, po);
    grid(m) = h;
    for (int64_t k = 0; k < g.grid.size(); ++k) phi(po + k) = g.phi[k];
    po += g.grid.size();
    noff(m) = no;
    coff(m) = co;
    const NodeClusters& c = clusters[m];
    double rmax = g.bounding_radius;
    for (size_t k = 0; k < g.nodes.size(); ++k) {
      const Vec3d& p = g.nodes[c.order[k]];
      for (int d = 0; d < 3; ++d) node(no + k, d) = static_cast<float>(p[d]);
      rmax = std::max(rmax, std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]));
    }
    for (size_t k = 0; k < c.center.size(); ++k) {
      require(c.offset[k + 1] - c.offset[k] <= kMaxClusterNodes, "DEM morphology ", m, ": node cluster ", k,
              " has ", c.offset[k + 1] - c.offset[k], " nodes, more than the contact kernels' ",
              kMaxClusterNodes);
      double r = 0.0;
      for (int d = 0; d < 3; ++d) cc(co + k, d) = static_cast<float>(c.center[k][d]);
      // Radius about the float centre from the float nodes, rounded up.
      for (int q = c.offset[k]; q < c.offset[k + 1]; ++q) {
        double s = 0.0;
        for (int d = 0; d < 3; ++d) {
          const double e = double(node(no + q, d)) - double(cc(co + k, d));
          s += e * e;
        }
        r = std::max(r, std::sqrt(s));
      }
      cr(co + k) = static_cast<float>(r * (1.0 + 1e-6) + 1e-7 * rmax);
      cno(co + k) = no + c.offset[k];
    }
    no += static_cast<int>(g.nodes.size());
    co += static_cast<int>(c.center.size());
    vol(m) = g.volume;
    for (int d = 0; d < 3; ++d) inr(m, d) = g.principal_inertia[d];
    br(m) = rmax;
  }
  noff(n) = no;
  coff(n) = co;
  cno(co) = no;
  Kokkos::deep_copy(dm.phi, phi);
  Kokkos::deep_copy(dm.grid, grid);
  Kokkos::deep_copy(dm.node, node);
  Kokkos::deep_copy(dm.node_offset, noff);
  Kokkos::deep_copy(dm.cluster_center, cc);
  Kokkos::deep_copy(dm.cluster_radius, cr);
  Kokkos::deep_copy(dm.cluster_node_offset, cno);
  Kokkos::deep_copy(dm.cluster_offset, coff);
  Kokkos::deep_copy(dm.volume, vol);
  Kokkos::deep_copy(dm.inertia, inr);
  Kokkos::deep_copy(dm.bounding_radius, br);
  return dm;
}

}  // namespace dem
}  // namespace grainlab
