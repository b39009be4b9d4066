/// \file PathBatchSupport.hpp
/// \brief A path batch stopped at a sample and continued from its cursor, for the
///        continuation tests of host/lab/PathBatch (cells, mixed paths, wall boxes).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "host/dem/DemEngine.hpp"
#include "host/dem/DemEngineState.hpp"
#include "host/lab/PathBatch.hpp"
#include "support/DemPackingSupport.hpp"

namespace grainlab {
namespace test {

/// \brief The rows of a batch run from `copies` clones of `base` on `paths` (a sample
///        every `every` steps): uninterrupted (`whole`), and stopped at the sample of step
///        `stop` (what a kill does to a campaign), saved with its cursor, continued by a
///        new batch from the saved state (`continued`: the rows before the stop and after
///        it); `cursor` is the cursor at the stop. `configure` (when given) sets up each of
///        the three batches before it runs (e.g. its equilibrium criteria).
template <class Exec>
struct StoppedBatch {
  std::vector<lab::PathRow> whole, continued;
  lab::PathCursor cursor;
  dem::DemEngineState saved;
};

template <class Exec>
StoppedBatch<Exec> stop_and_continue(const std::vector<morphology::LevelSetGrain>& m, const dem::DemEngineState& base,
                                     int copies, const std::vector<lab::StrainPathTable>& paths, int64_t every,
                                     int64_t stop,
                                     const std::function<void(lab::PathBatch<Exec>&)>& configure = {}) {
  using Engine = dem::DemEngine<Exec>;
  using Rows = std::vector<lab::PathRow>;
  struct StopAt {};
  StoppedBatch<Exec> out;
  {
    Engine e(m, dem::clone_specimen(base, 0, copies));
    lab::PathBatch<Exec> b(e, m, paths);
    if (configure) configure(b);
    b.run(every, [&](const Rows& r) { out.whole.insert(out.whole.end(), r.begin(), r.end()); });
  }
  {
    Engine e(m, dem::clone_specimen(base, 0, copies));
    lab::PathBatch<Exec> b(e, m, paths);
    if (configure) configure(b);
    try {
      b.run(every, [&](const Rows& r) {
        out.continued.insert(out.continued.end(), r.begin(), r.end());
        if (b.cursor().step == stop) {
          out.saved = e.save_state();
          out.cursor = b.cursor();
          throw StopAt{};
        }
      });
      ADD_FAILURE() << "the batch did not stop at step " << stop;
      return out;
    } catch (const StopAt&) {
    }
  }
  EXPECT_EQ(out.cursor.step, stop);
  Engine e2(m, out.saved);
  lab::PathBatch<Exec> b2(e2, m, paths, &out.cursor);
  if (configure) configure(b2);
  b2.run(every, [&](const Rows& r) { out.continued.insert(out.continued.end(), r.begin(), r.end()); });
  return out;
}

/// \brief The continued rows of `sc` against its uninterrupted ones: the same rows
///        (specimen, step, path end, segment), strains, stresses and wall stresses bit for
///        bit on the host backends (the same thread count in both runs); on devices the
///        atomic force scatter's rounding, amplified by the dynamics: stresses within 1e-6
///        of `stress_scale` (<= 0: of the row's pressure), strains within 1e-9 (exactly
///        with `exact_strain`: prescribed kinematics).
template <class Exec>
void expect_continued_rows(const StoppedBatch<Exec>& sc, double stress_scale, bool exact_strain) {
  const bool bitwise = bitwise_backend<Exec>();
  ASSERT_EQ(sc.continued.size(), sc.whole.size());
  for (size_t k = 0; k < sc.whole.size(); ++k) {
    const lab::PathRow &a = sc.continued[k], &b = sc.whole[k];
    const double scale = stress_scale > 0 ? stress_scale : std::fabs(b.pressure);
    EXPECT_EQ(a.specimen, b.specimen);
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.path_end, b.path_end);
    EXPECT_EQ(a.segment, b.segment);
    for (int c = 0; c < 9; ++c) {
      if (bitwise || exact_strain)
        EXPECT_EQ(a.strain[c], b.strain[c]) << "row " << k;
      else
        EXPECT_NEAR(a.strain[c], b.strain[c], 1e-9) << "row " << k;
    }
    for (int c = 0; c < 6; ++c) {
      if (bitwise)
        EXPECT_EQ(a.stress[c], b.stress[c]) << "row " << k;
      else
        EXPECT_NEAR(a.stress[c], b.stress[c], 1e-6 * scale) << "row " << k;
    }
    for (int c = 0; c < 3; ++c) {
      if (bitwise)
        EXPECT_EQ(a.wall_stress[c], b.wall_stress[c]) << "row " << k;
      else
        EXPECT_NEAR(a.wall_stress[c], b.wall_stress[c], 1e-6 * scale) << "row " << k;
    }
  }
}

}  // namespace test
}  // namespace grainlab
