/// \file CellPathBatch.hpp
/// \brief A batch of periodic cells, each on its own strain path (StrainPath.hpp), stepped
///        together in one DemEngine (docs/lab-periodic.md "Strain paths"): specimen s of
///        the engine follows path s. The host sets a specimen's velocity gradient only
///        where its path changes segment; the Love-Weber stress of every cell comes from
///        one batched Homogenizer reduction per sample. Segment k runs round(dt_k / dt)
///        steps at the rate that gives the table's strain increment exactly. A specimen
///        whose path has ended is held at L = 0 (its grains still move) until the longest
///        path ends. Compiled once per enabled backend
///        in host/lab/CellPathBatch.cpp (`extern template` below).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/homog/Homogenizer.hpp"
#include "host/lab/StrainPath.hpp"
#include "host/morphology/LevelSetGrain.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace lab {

/// \brief One sample of one cell of the batch.
struct CellPathRow {
  int specimen = 0;         ///< specimen = path index
  int64_t step = 0;         ///< steps since the batch started
  double time = 0;          ///< simulated time since the batch started [s]
  dem::Mat3d strain{};      ///< cell strain sym(F) - I since the start (row-major)
  homog::Sym6 stress{};     ///< symmetric Love-Weber stress [Pa], tension positive
  double pressure = 0;      ///< p = -tr(sigma)/3 [Pa]
  double deviatoric = 0;    ///< q [Pa]
  double void_ratio = 0;    ///< det h / V_solid - 1
  double coordination = 0;  ///< Z
  bool path_end = false;    ///< the sample at the end of this specimen's path
};

/// \brief Called with the rows of every sample: one per specimen still on its path, and
///        the final row of each path that ends at this step.
using CellPathObserver = std::function<void(const std::vector<CellPathRow>&)>;

/// \brief Drives the periodic specimens of `engine` along `paths` (one per specimen).
template <class ExecSpace>
class CellPathBatch {
 public:
  using Engine = dem::DemEngine<ExecSpace>;
  /// \brief Every specimen of `engine` periodic, one path per specimen (each validated);
  ///        strains are measured from the cells as they are now.
  CellPathBatch(Engine& engine, const std::vector<morphology::LevelSetGrain>& morphologies,
                std::vector<StrainPathTable> paths);
  /// \brief Steps of the longest path.
  int64_t total_steps() const { return total_; }
  /// \brief Step the batch until every path has ended; the observer gets a sample at the
  ///        start, every `sample_every` steps (>= 1) and at each path's end.
  void run(int64_t sample_every, const CellPathObserver& observer);

 private:
  std::vector<CellPathRow> sample(int64_t step, const std::vector<uint8_t>& include,
                                  const std::vector<uint8_t>& ends);

  Engine& engine_;
  std::vector<StrainPathTable> paths_;
  std::vector<std::vector<int64_t>> segment_steps_;  ///< per path, steps of each segment
  std::vector<dem::Mat3d> h0_;                       ///< cells at the start
  std::vector<double> solid_;                        ///< grain volume per specimen [m^3]
  std::unique_ptr<homog::Homogenizer<ExecSpace>> homog_;
  int64_t total_ = 0;
  double time0_ = 0;
};

#define GRAINLAB_CELL_PATH_BATCH_EXTERN(Space) extern template class CellPathBatch<Space>;
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_CELL_PATH_BATCH_EXTERN)
#undef GRAINLAB_CELL_PATH_BATCH_EXTERN

}  // namespace lab
}  // namespace grainlab
