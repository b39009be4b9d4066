/// \file tstLabTriaxial.hpp
/// \brief Drained triaxial compression of sphere packings (125 grains, three sizes,
///        mu = 0.5): a dense one (consolidated frictionless) peaks and dilates after an
///        initial contraction; loose ones (consolidated with mu = 2) contract and show no
///        peak on average over an ensemble of specimens. Property tests, not curve matching.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "host/lab/LabSession.hpp"
#include "support/LabTestSupport.hpp"

namespace {

using namespace grainlab;
using namespace grainlab::lab;

struct TriaxialCurve {
  std::vector<double> eps_a, eps_v, ratio;  ///< compressive axial strain, volumetric strain (dilation +), q/p
  double lateral_error = 0;                 ///< largest |sigma_lat / p_lat - 1| over the samples
  double lateral_error_at = 0;              ///< axial strain where it occurred
  double lateral_error_mean = 0;            ///< mean |sigma_lat / p_lat - 1| over the samples and both axes
  double void_ratio_start = -1;             ///< void ratio at the first sample
  StageReport report;
  /// \brief Mean q/p over the samples with eps_a in [lo, hi).
  double mean_ratio(double lo, double hi) const {
    double s = 0;
    int n = 0;
    for (size_t k = 0; k < eps_a.size(); ++k)
      if (eps_a[k] >= lo && eps_a[k] < hi) {
        s += ratio[k];
        ++n;
      }
    return n ? s / n : 0.0;
  }
  /// \brief Largest mean q/p over windows of 1% axial strain ending at or before `hi`
  ///        (smooths stick-slip events).
  double peak_ratio(double hi) const {
    return peak_window_mean([this](double lo, double up) { return mean_ratio(lo, up); }, hi);
  }
  /// \brief Largest window_mean(a, a + 1%) over the windows ending at or before `hi`.
  template <class WindowMean>
  static double peak_window_mean(const WindowMean& window_mean, double hi) {
    double m = 0;
    for (double a = 0; a + 0.01 <= hi + 1e-12; a += 0.0025) m = std::max(m, window_mean(a, a + 0.01));
    return m;
  }
};

TriaxialCurve drained_test(double consolidation_mu, uint64_t seed = 3) {
  const auto& p = test::lab_prepared_spheres<TEST_EXECSPACE>(125, 50e3, consolidation_mu, seed);
  LabSession<TEST_EXECSPACE> s(p.first, p.second);
  TriaxialStage t;
  t.axial_strain = 0.1;
  t.inertial_number = 5e-3;  // 5x the default bound, to keep the test short; the dense/loose
                             // contrast below is far larger than the rate effect at this I
  t.sample_every = 100;
  TriaxialCurve c;
  c.report = s.run(
      t, "triaxial",
      [&](const LabSample& x) {
        if (c.void_ratio_start < 0) c.void_ratio_start = x.void_ratio;
        c.eps_a.push_back(-x.strain[2]);
        c.eps_v.push_back(x.strain[0] + x.strain[1] + x.strain[2]);
        c.ratio.push_back(x.p > 0 ? x.q / x.p : 0.0);
        for (int a = 0; a < 2; ++a) c.lateral_error_mean += std::fabs(-x.wall_stress[a] / 50e3 - 1);
        for (int a = 0; a < 2; ++a)
          if (std::fabs(-x.wall_stress[a] / 50e3 - 1) > c.lateral_error) {
            c.lateral_error = std::fabs(-x.wall_stress[a] / 50e3 - 1);
            c.lateral_error_at = -x.strain[2];
          }
      },
      false);
  c.lateral_error_mean /= std::max<size_t>(1, 2 * c.eps_a.size());
  return c;
}

TEST(TEST_CATEGORY, lab_dense_drained_triaxial_peaks_and_dilates) {
  const TriaxialCurve c = drained_test(0.0);
  ASSERT_GT(c.eps_a.size(), 50u);
  // Peak: the largest 1%-window mean before the residual range [7%, 10%].
  const double peak = c.peak_ratio(0.07);
  const double residual = c.mean_ratio(0.07, 0.1);
  std::printf(
      "dense: void ratio %.4f at the first sample, peak / residual q/p %.4f / %.4f, eps_v at the end %.5f\n",
      c.void_ratio_start, peak, residual, c.eps_v.back());
  // Peak well above the residual stress ratio (measured 1.46 against 0.93 on this packing;
  // the 1% windows leave stick-slip drops of a few % of q/p).
  EXPECT_GT(peak, 1.2 * residual) << c.report.summary;
  // Initial contraction, then dilation past the start volume.
  const auto first_min = std::min_element(c.eps_v.begin(), c.eps_v.begin() + c.eps_v.size() / 10);
  EXPECT_LT(*first_min, 0.0) << c.report.summary;
  EXPECT_GT(c.eps_v.back(), 0.02) << c.report.summary;
  // Drained: lateral stress held on average within 3%. Single samples deviate more: in a
  // 125-grain specimen a collapsing force chain drops the wall stress by up to ~25% within
  // a few hundred steps, faster than the inertial-number cap lets the walls follow.
  EXPECT_LT(c.lateral_error_mean, 0.03)
      << "largest " << c.lateral_error << " at eps_a = " << c.lateral_error_at;
  EXPECT_LE(c.report.max_inertial_number, 5e-3 * (1 + 1e-12));
}

TEST(TEST_CATEGORY, lab_loose_drained_triaxial_contracts_without_peak) {
  // "No peak" is a property of the expected response of a loose specimen, not of every
  // 125-grain realisation: one realisation carries stick-slip fluctuations of several % of
  // q/p in its 1% windows (the GPU's summation order turned the seed-3 specimen into one
  // with peak/residual 1.135; Serial and OpenMP measure 0.97-1.0). So the property is
  // asserted on the ensemble mean curve of three specimens (insertion seeds 3, 4, 5),
  // which divides the realisation noise by about sqrt(3); the bound stays 10%.
  const uint64_t seeds[3] = {3, 4, 5};
  std::vector<TriaxialCurve> cs;
  for (const uint64_t seed : seeds) cs.push_back(drained_test(2.0, seed));
  const auto ensemble_mean = [&cs](double lo, double hi) {
    double s = 0;
    for (const auto& c : cs) s += c.mean_ratio(lo, hi);
    return s / static_cast<double>(cs.size());
  };
  const double peak = TriaxialCurve::peak_window_mean(ensemble_mean, 0.07);
  const double residual = ensemble_mean(0.07, 0.1);
  std::string each;
  for (size_t k = 0; k < cs.size(); ++k)
    each += " seed " + std::to_string(seeds[k]) + ": " + std::to_string(cs[k].peak_ratio(0.07)) + " / " +
            std::to_string(cs[k].mean_ratio(0.07, 0.1)) + ";";
  EXPECT_LT(peak, 1.1 * residual) << "ensemble peak " << peak << ", residual " << residual
                                  << "; per specimen peak / residual:" << each;
  // The figures of every specimen, also when the test passes (realisations differ between
  // backends, and from run to run on devices).
  for (size_t k = 0; k < cs.size(); ++k)
    std::printf(
        "seed %d: void ratio %.4f at the first sample, peak / residual q/p %.4f / %.4f, eps_v at the end "
        "%.5f (smallest %.5f)\n",
        static_cast<int>(seeds[k]), cs[k].void_ratio_start, cs[k].peak_ratio(0.07),
        cs[k].mean_ratio(0.07, 0.1), cs[k].eps_v.back(),
        *std::min_element(cs[k].eps_v.begin(), cs[k].eps_v.end()));
  // Contraction, of the ensemble mean. The volume change of one 125-grain realisation
  // scatters by about 1% of eps_v: OpenMP, the loose preparation's friction changed by 1e-9
  // (8 realisations per seed): seed 5 ended at -0.20% to -3.48% (mean -1.47%), seed 4 at
  // -0.90% to -4.95% (mean -2.46%); on the CUDA backend seed-5 realisations have ended
  // between -0.31% and +0.135% (their preparation at void ratio about 0.92, OpenMP's at
  // 0.974). A change of the engine's rounding is another realisation: with the torques
  // taken from the pairs' first moments, Serial and OpenMP measure -2.21%, -0.70% and
  // +0.45% for seeds 3, 4 and 5 (seed 5 prepared at void ratio 0.923, like the CUDA
  // realisations), so a single specimen's sign is not the property; the ensemble mean is
  // (about -1% to -2%, with about 0.6% of scatter), on every backend.
  double mean_eps_v = 0;
  for (const TriaxialCurve& c : cs) mean_eps_v += c.eps_v.back() / static_cast<double>(cs.size());
  EXPECT_LT(mean_eps_v, 0.0) << "ensemble mean volumetric strain at the end " << mean_eps_v
                             << " (per specimen: the lines printed above)";
  for (size_t k = 0; k < cs.size(); ++k) {
    const TriaxialCurve& c = cs[k];
    ASSERT_GT(c.eps_a.size(), 50u) << "seed " << seeds[k];
    // Every specimen contracts first (loose: its smallest volume lies below its start).
    EXPECT_LT(*std::min_element(c.eps_v.begin(), c.eps_v.end()), 0.0) << "seed " << seeds[k] << ": " << c.report.summary;
    // Lateral stress held on average (the friction drop from 2 to 0.5 at the start makes
    // the loose specimen collapse: the largest deviation is there).
    EXPECT_LT(c.lateral_error_mean, 0.03)
        << "seed " << seeds[k] << ": largest " << c.lateral_error << " at eps_a = " << c.lateral_error_at;
  }
}

}  // namespace
