/// \file CheckpointSampling.hpp
/// \brief `grainlab sample`: homogenize stored DEM states (checkpoints, e.g. the ones a
///        lab run writes) region by region into a material data set — the thesis'
///        self-consistent sampling (4.5.3): a DEM boundary value problem becomes one data
///        set trajectory per region (box or Gauss point).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "host/common/Vec3d.hpp"
#include "host/homog/Regions.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace homog {

/// \brief Regions of a specimen's wall box: "whole" (one region), "boxes:NXxNYxNZ" (a grid
///        of boxes, grains by centroid) or "gauss:NXxNYxNZ" (the 2x2x2 Gauss points of each
///        hexahedron of an NX x NY x NZ mesh of the box, grains to the nearest point; the
///        region volumes are the Gauss weights).
struct SampleRegionSpec {
  std::string kind = "whole";
  std::array<int, 3> cells{1, 1, 1};
};

/// \brief Parse a region spec; throws grainlab::Error naming the spec and the valid forms.
SampleRegionSpec parse_sample_regions(const std::string& spec);

/// \brief The checkpoints of a lab run folder (<dir>/checkpoints/*.h5) in stage order, or
///        the given files when they are files. Throws naming a path that is neither.
std::vector<std::string> sample_inputs(const std::vector<std::string>& paths);

/// \brief Regions of `spec` for the box [lo, hi) and the given grain centroids.
RegionSet sample_regions(const SampleRegionSpec& spec, const RegionBox& box,
                         const std::vector<Vec3d>& positions);

/// \brief What sample_checkpoints() wrote.
struct SampleReport {
  int regions = 0;
  int states = 0;
  std::string output;
};

/// \brief Homogenize every checkpoint (specimen 0, a wall box) over the regions of `spec`
///        and write a material data set to `output`: one trajectory "region_<r>" per region,
///        one row per checkpoint in order. The reference state is the first checkpoint (or
///        `reference` when given): its grain -> region map is kept for every checkpoint (a
///        region is a material point that follows its grains; volumes and centroids follow
///        the current box), and its grain positions and orientations are the reference of
///        the kinematic strain and curvature columns (gam_*, kap_*, Eqs. 6.35-6.36). The
///        strain columns eps_* are the specimen's boundary strain (L - L_ref) / L_ref
///        against the reference box, on the box axes (Mandel, off-diagonals 0).
///        A periodic specimen (single; --regions whole or boxes:NXxNYxNZ): the regions are
///        the cell or its sub-cells (regions_periodic_sub_cells; their faces at the
///        reference are the kinematic boundary, grains keep the sub-cell of the reference)
///        and eps_* the cell strain against the reference cell (periodic_mandel_strain).
///        With `contacts_prefix`, the per-node contact records of checkpoint k (in input
///        order) go to `<contacts_prefix>_<k>.h5` (write_node_contacts), restricted to the
///        pairs touching region `contacts_region` (of the reference map) when it is >= 0.
template <class ExecSpace = Kokkos::DefaultExecutionSpace>
SampleReport sample_checkpoints(const std::vector<std::string>& checkpoints, const SampleRegionSpec& spec,
                                const std::string& output, const std::string& reference = "",
                                const std::string& contacts_prefix = "", int contacts_region = -1);

#define GRAINLAB_SAMPLE_CHECKPOINTS_EXTERN(Space)                                                      \
  extern template SampleReport sample_checkpoints<Space>(const std::vector<std::string>&,              \
                                                         const SampleRegionSpec&, const std::string&, \
                                                         const std::string&, const std::string&, int);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_SAMPLE_CHECKPOINTS_EXTERN)
#undef GRAINLAB_SAMPLE_CHECKPOINTS_EXTERN

}  // namespace homog
}  // namespace grainlab
