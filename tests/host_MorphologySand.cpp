/// \file host_MorphologySand.cpp
/// \brief Sand-like grains and populations: the radius field's spectrum, requested
///        aspect ratios per grain and over a population, reproducibility for any
///        thread count, error messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "host/common/Error.hpp"
#include "host/morphology/Descriptors.hpp"
#include "host/morphology/RadiusField.hpp"
#include "host/morphology/SandGrain.hpp"

namespace {

grainlab::morphology::BuildOptions cells(double cpd, int nodes) {
  grainlab::morphology::BuildOptions o;
  o.cells_per_diameter = cpd;
  o.nodes = nodes;
  return o;
}

TEST(MorphologySand, radius_field_has_the_requested_rms_deviation) {
  // Mean over seeds of the RMS relative deviation of r from 1 (quadrature on the table):
  // E[rms^2] = irregularity^2 + roughness^2 for orthonormal harmonics. 20 seeds give a
  // ~6% standard error on the mean of rms^2 (the degree-3..7 band has 55 coefficients).
  grainlab::morphology::RadiusSpectrum sp;
  sp.irregularity = 0.1;
  sp.roughness = 0.03;
  double mean_ms = 0;
  const int seeds = 20;
  for (int s = 0; s < seeds; ++s) {
    const grainlab::morphology::RadiusTable t = grainlab::morphology::random_radius_table(sp, 1000 + s);
    double ms = 0, w = 0;
    for (int i = 0; i <= t.n_theta(); ++i)
      for (int j = 0; j < t.n_phi(); ++j) {
        ms += t.weight(i) * (t.at(i, j) - 1) * (t.at(i, j) - 1);
        w += t.weight(i);
      }
    EXPECT_NEAR(w, 4 * 3.14159265358979323846, 1e-9);
    mean_ms += ms / w / seeds;
  }
  const double want = sp.irregularity * sp.irregularity + sp.roughness * sp.roughness;
  EXPECT_NEAR(mean_ms, want, 0.2 * want);
  // The pole rows are constant (continuity of the interpolant there).
  const grainlab::morphology::RadiusTable t = grainlab::morphology::random_radius_table(sp, 3);
  for (int j = 1; j < t.n_phi(); ++j) {
    EXPECT_NEAR(t.at(0, j), t.at(0, 0), 1e-12);
    EXPECT_NEAR(t.at(t.n_theta(), j), t.at(t.n_theta(), 0), 1e-12);
  }
}

TEST(MorphologySand, grain_reaches_its_targets_and_is_reproducible) {
  grainlab::morphology::SandParameters p;
  p.d_eq = 0.8e-3;
  p.elongation = 0.7;
  p.flatness = 0.75;
  const auto g = grainlab::morphology::make_sand_grain(p, 7, cells(40, 500));
  // The affine stretch is calibrated on the radius table; the grid zero set then gives
  // the descriptors to ~0.1% at 40 cells (1% allowed).
  EXPECT_NEAR(g.descriptors.elongation, p.elongation, 0.01 * p.elongation);
  EXPECT_NEAR(g.descriptors.flatness, p.flatness, 0.01 * p.flatness);
  EXPECT_NEAR(g.descriptors.equivalent_diameter, p.d_eq, 0.005 * p.d_eq);
  EXPECT_NEAR(g.grid.spacing, p.d_eq / 40, 1e-15);
  EXPECT_EQ(g.nodes.size(), 500u);
  EXPECT_EQ(g.kind, "sand");
  EXPECT_LT(g.descriptors.convexity, 1.0);  // irregular and rough: not convex
  EXPECT_GT(g.descriptors.convexity, 0.7);
  EXPECT_LT(g.descriptors.sphericity, 0.95);
  EXPECT_LE(g.principal_inertia[0], g.principal_inertia[1]);
  EXPECT_LE(g.principal_inertia[1], g.principal_inertia[2]);
  // Body x is the long axis: the nodes span (nearly) the long extent along x.
  double lo = 1e9, hi = -1e9;
  for (const auto& x : g.nodes) lo = std::min(lo, x[0]), hi = std::max(hi, x[0]);
  EXPECT_NEAR(hi - lo, g.descriptors.extents[0], 0.05 * g.descriptors.extents[0]);
  const auto again = grainlab::morphology::make_sand_grain(p, 7, cells(40, 500));
  EXPECT_EQ(g.phi, again.phi);
  EXPECT_EQ(g.nodes, again.nodes);
  const auto other = grainlab::morphology::make_sand_grain(p, 8, cells(40, 500));
  EXPECT_NE(g.phi, other.phi);
}

TEST(MorphologySand, population_reproduces_requested_statistics) {
  grainlab::morphology::SandPopulation pop;
  pop.d_eq_mean = 1e-3;
  pop.d_eq_std = 0.1e-3;
  pop.elongation_mean = 0.7;
  pop.elongation_std = 0.08;
  pop.flatness_mean = 0.75;
  pop.flatness_std = 0.06;
  const int n = 200;
  // Coarse grids keep the test fast; at 12 cells per diameter each grain's elongation and
  // flatness still match its own target within ~3% (checked below at 4%).
  const auto grains = grainlab::morphology::make_sand_population(pop, n, 42, cells(12, 50));
  ASSERT_EQ(grains.size(), size_t(n));
  const grainlab::morphology::LibraryStatistics st = grainlab::morphology::library_statistics(grains);
  // Acceptance: the requested means within 5% over 200 grains.
  EXPECT_NEAR(st.elongation.mean, pop.elongation_mean, 0.05 * pop.elongation_mean);
  EXPECT_NEAR(st.flatness.mean, pop.flatness_mean, 0.05 * pop.flatness_mean);
  EXPECT_NEAR(st.equivalent_diameter.mean, pop.d_eq_mean, 0.05 * pop.d_eq_mean);
  // Standard deviations: the sampling error of a std over 200 draws is ~5%; 20% allowed.
  EXPECT_NEAR(st.elongation.std, pop.elongation_std, 0.2 * pop.elongation_std);
  EXPECT_NEAR(st.flatness.std, pop.flatness_std, 0.2 * pop.flatness_std);
  for (int i = 0; i < n; ++i) {
    const grainlab::morphology::SandParameters want = grainlab::morphology::sand_population_member(pop, 42, i);
    EXPECT_NEAR(grains[i].descriptors.elongation, want.elongation, 0.04 * want.elongation) << "grain " << i;
    EXPECT_NEAR(grains[i].descriptors.flatness, want.flatness, 0.04 * want.flatness) << "grain " << i;
    EXPECT_EQ(grains[i].nodes.size(), 50u);
  }
}

TEST(MorphologySand, population_is_identical_for_any_thread_count) {
  grainlab::morphology::SandPopulation pop;
  const auto one = grainlab::morphology::make_sand_population(pop, 6, 5, cells(12, 40), 1);
  const auto two = grainlab::morphology::make_sand_population(pop, 6, 5, cells(12, 40), 2);
  const auto three = grainlab::morphology::make_sand_population(pop, 6, 5, cells(12, 40), 3);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(one[i].phi, two[i].phi) << "grain " << i;
    EXPECT_EQ(one[i].nodes, two[i].nodes) << "grain " << i;
    EXPECT_EQ(one[i].phi, three[i].phi) << "grain " << i;
    EXPECT_EQ(one[i].parameters, three[i].parameters) << "grain " << i;
  }
  // Grain i does not depend on how many grains are generated.
  const auto first = grainlab::morphology::make_sand_population(pop, 2, 5, cells(12, 40), 2);
  EXPECT_EQ(first[1].phi, one[1].phi);
  EXPECT_NE(one[0].phi, one[1].phi);
}

TEST(MorphologySand, errors_name_the_grain) {
  grainlab::morphology::SandParameters p;
  p.elongation = 1.5;
  EXPECT_THROW(grainlab::morphology::make_sand_grain(p, 1, cells(12, 40)), grainlab::Error);
  p.elongation = 0.8;
  p.irregularity = 0.5;
  EXPECT_THROW(grainlab::morphology::make_sand_grain(p, 1, cells(12, 40)), grainlab::Error);
  // Too many nodes for a coarse grid: the message names the population member.
  grainlab::morphology::SandPopulation pop;
  try {
    grainlab::morphology::make_sand_population(pop, 3, 1, cells(6, 5000));
    FAIL() << "5000 nodes at 6 cells per diameter must be rejected";
  } catch (const grainlab::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("grain 0"), std::string::npos) << m;
    EXPECT_NE(m.find("surface nodes"), std::string::npos) << m;
  }
}

}  // namespace
