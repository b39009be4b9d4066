/// \file tstLabMixedPaths.hpp
/// \brief Mixed stress / strain paths of a batch of periodic cells (host/lab/PathBatch):
///        the batched device measure of stress and affine stiffness (dem::cell_response)
///        against the same sums over host copies of the contacts; the batched setting of
///        all cells' velocity gradients against one call per cell; a batch of a drained
///        triaxial path, a stress probe and a strain path in which every cell holds its own
///        stress targets and equals the same path run alone; a mixed batch stopped at a
///        sample continues from its cursor to the same rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "host/dem/CellResponse.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/dem/DemEngineState.hpp"
#include "host/dem/DemHostCopies.hpp"
#include "host/lab/PathBatch.hpp"
#include "support/DemPackingSupport.hpp"
#include "support/PathBatchSupport.hpp"
#include "support/PeriodicCellSupport.hpp"

namespace {

using namespace grainlab;
using Exec = TEST_EXECSPACE;
using Engine = dem::DemEngine<Exec>;
using Rows = std::vector<lab::PathRow>;

/// Two clones of the consolidated cell, the second sheared a little: two different cells.
dem::DemEngineState two_cells() {
  Engine e(test::periodic_spheres(), dem::clone_specimen(test::consolidated_periodic_cell<Exec>(), 0, 2));
  e.set_cell_velocity_gradient(1, {0, 2.0, 0, 2.0, -1.0, 0, 0, 0, 0});
  e.run(200);
  e.set_cell_velocity_gradient(1, dem::Mat3d{});
  e.run(1);
  return e.save_state();
}

TEST(TEST_CATEGORY, cell_response_equals_the_sums_over_host_contacts) {
  Engine e(test::periodic_spheres(), two_cells());
  const std::vector<dem::CellResponse> r = dem::cell_response(e, true);
  const dem::DemHostContacts c = e.contacts_to_host();
  const dem::DemHostGrains g = e.grains_to_host();
  const auto law = dem::dem_law_table(e.setup());
  const int nm = static_cast<int>(e.setup().materials.size());
  ASSERT_EQ(r.size(), 2u);
  for (int s = 0; s < 2; ++s) {
    // The formulas of PeriodicServo.hpp over the host copies, summed in the contacts' order.
    std::array<double, 9> stress{};
    std::array<double, 81> E{}, C{};
    int contacts = 0;
    const double V = e.cell_volume(s);
    for (size_t k = 0; k < c.first.size(); ++k) {
      const int a = c.first[k], b = c.second[k];
      if (g.specimen[size_t(a)] != s) continue;
      ++contacts;
      const auto& p = law[size_t(g.material[size_t(a)]) * nm + size_t(g.material[size_t(b)])];
      const double kn = p.kn * c.node_count[k], kt = p.kt * c.node_count[k];
      const double ma = e.setup().materials[0].density * test::periodic_spheres()[0].volume, mb = ma;
      const double cn = 2.0 * p.damping_ratio * std::sqrt(ma * mb / (ma + mb) * kn);
      double l[3];
      for (int d = 0; d < 3; ++d) l[d] = g.position[size_t(b)][d] + c.shift[k][d] - g.position[size_t(a)][d];
      const double* n = c.normal[k].data();
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          stress[3 * i + j] += c.force[k][i] * l[j] / V;
          for (int q = 0; q < 3; ++q)
            for (int m = 0; m < 3; ++m) {
              E[27 * i + 9 * j + 3 * q + m] += l[j] * l[m] * ((i == q ? kt : 0.0) + (kn - kt) * n[i] * n[q]) / V;
              C[27 * i + 9 * j + 3 * q + m] += l[j] * l[m] * cn * n[i] * n[q] / V;
            }
        }
    }
    ASSERT_GT(contacts, 10) << "specimen " << s;
    EXPECT_EQ(r[s].stiffness.contacts, contacts);
    // Sums of the same terms in another order: rounding of 1e-12 of the largest term.
    double smax = 0, emax = 0, cmax = 0;
    for (double x : stress) smax = std::max(smax, std::fabs(x));
    for (double x : E) emax = std::max(emax, std::fabs(x));
    for (double x : C) cmax = std::max(cmax, std::fabs(x));
    for (int q = 0; q < 9; ++q) EXPECT_NEAR(r[s].stress[q], stress[q], 1e-12 * smax) << "specimen " << s;
    for (int q = 0; q < 81; ++q) {
      EXPECT_NEAR(r[s].stiffness.modulus[q], E[q], 1e-12 * emax) << "specimen " << s << " E " << q;
      EXPECT_NEAR(r[s].stiffness.viscosity[q], C[q], 1e-12 * cmax) << "specimen " << s << " C " << q;
    }
    // The stress alone comes from the same sums as with the stiffness: bit for bit on the
    // host backends (the same range reduction); on devices the reductions of 10 and of 82
    // fields per specimen are laid out otherwise (regions per launch, shared-memory
    // atomics), so they agree to rounding: 1e-12 of the largest component.
    const std::vector<dem::CellResponse> light = dem::cell_response(e, false);
    for (int q = 0; q < 9; ++q) {
      if (test::bitwise_backend<Exec>())
        EXPECT_EQ(light[s].stress[q], r[s].stress[q]);
      else
        EXPECT_NEAR(light[s].stress[q], r[s].stress[q], 1e-12 * smax);
    }
    std::printf("specimen %d: %d contacts, p = %.4g Pa, E_xxxx = %.4g Pa\n", s, contacts,
                -(stress[0] + stress[4] + stress[8]) / 3.0, E[0]);
  }
}

TEST(TEST_CATEGORY, cell_velocity_gradients_set_at_once_equal_one_call_per_cell) {
  const dem::DemEngineState st = two_cells();
  Engine a(test::periodic_spheres(), st), b(test::periodic_spheres(), st);
  const dem::Mat3d L0{-1, 0.5, 0, 0, 0.3, 0, 0, 0, 0.2}, L1{0, 0, 0, 0, -2, 0, 0, 0, 1};
  a.set_cell_velocity_gradient(0, L0);
  a.set_cell_velocity_gradient(1, L1);
  b.set_cell_velocity_gradients({L0, L1});
  a.run(50);
  b.run(50);
  const auto ga = a.grains_to_host(), gb = b.grains_to_host();
  const bool bitwise = test::bitwise_backend<Exec>();
  for (size_t g = 0; g < ga.position.size(); ++g)
    for (int d = 0; d < 3; ++d) {
      if (bitwise)
        EXPECT_EQ(ga.velocity[g][d], gb.velocity[g][d]) << "grain " << g;
      else
        EXPECT_NEAR(ga.velocity[g][d], gb.velocity[g][d], 1e-9) << "grain " << g;
    }
  for (int s = 0; s < 2; ++s) {
    const double wa = a.energies()[s].work_boundary, wb = b.energies()[s].work_boundary;
    EXPECT_NEAR(wa, wb, 1e-12 * std::fabs(wa) + 1e-300) << "specimen " << s;
  }
  EXPECT_THROW(b.set_cell_velocity_gradients({L0}), Error);
}

/// Table with the given stress-controlled components (order xx, yy, zz, yz, xz, xy).
lab::StrainPathTable mixed(const std::vector<double>& t, const std::array<uint8_t, 6>& stress,
                           const std::vector<std::array<double, 6>>& eps,
                           const std::vector<std::array<double, 6>>& sig) {
  lab::StrainPathTable p;
  p.t = t;
  p.eps = eps;
  p.stress = stress;
  p.sig = sig;
  return p;
}

/// A drained triaxial compression (eps_zz prescribed, the other five stresses held), a
/// stress probe loaded and unloaded, and a strain-only shear.
std::vector<lab::StrainPathTable> campaign_paths(double dt) {
  const std::array<double, 6> z{};
  std::vector<lab::StrainPathTable> p;
  p.push_back(mixed({0, 1200 * dt}, {1, 1, 0, 1, 1, 1}, {z, {0, 0, -0.004, 0, 0, 0}}, {z, z}));
  p.push_back(lab::probe_path("probe", lab::ProbeControl::stress, lab::ProbePlane::rendulic, 60.0, 1.0e4,
                              600 * dt, true));
  lab::StrainPathTable shear;
  shear.t = {0, 800 * dt};
  shear.eps = {z, {0, 0, 0, 0, 0, 0.002}};
  p.push_back(shear);
  return p;
}

/// Target of stress component u (Voigt) of path p at row time t: start + table change.
double target(const lab::StrainPathTable& p, const dem::Mat3d& start, int u, double t) {
  constexpr int I[6] = {0, 1, 2, 1, 0, 0}, J[6] = {0, 1, 2, 2, 2, 1};
  size_t k = 0;
  while (k + 2 < p.t.size() && t > p.t[k + 1]) ++k;
  const double f = std::min(1.0, (t - p.t[k]) / (p.t[k + 1] - p.t[k]));
  return 0.5 * (start[3 * I[u] + J[u]] + start[3 * J[u] + I[u]]) + p.sig[k][u] + f * (p.sig[k + 1][u] - p.sig[k][u]);
}

TEST(TEST_CATEGORY, lab_mixed_paths_hold_their_targets_and_equal_them_alone) {
  const auto& m = test::periodic_spheres();
  const dem::DemEngineState& base = test::consolidated_periodic_cell<Exec>();
  const std::vector<lab::StrainPathTable> paths = campaign_paths(base.dt);
  const int ns = static_cast<int>(paths.size());
  Engine batch(m, dem::clone_specimen(base, 0, ns));
  lab::PathBatch<Exec> b(batch, m, paths);
  std::vector<Rows> rows(ns);
  b.run(100, [&](const Rows& r) {
    for (const auto& x : r) rows[x.specimen].push_back(x);
  });
  const std::vector<dem::Mat3d> start = b.cursor().stress0;
  ASSERT_EQ(start.size(), size_t(ns));
  const double p0 = -(start[0][0] + start[0][4] + start[0][8]) / 3.0;
  // Every stress-controlled component of every row within 1% of the start pressure of its
  // target (the equilibrium tolerance of the periodic lab; the homogenizer's stress of the
  // rows against the servo's targets). Starts within the consolidation's 1%.
  for (int s = 0; s < 2; ++s) {
    double worst = 0;
    for (const auto& r : rows[s])
      for (int u = 0; u < 6; ++u)
        if (paths[s].stress[u]) worst = std::max(worst, std::fabs(r.stress[u] - target(paths[s], start[s], u, r.time)));
    std::printf("path %d: %zu rows, worst stress error %.3g%% of p0 = %.4g Pa\n", s, rows[s].size(),
                100 * worst / p0, p0);
    EXPECT_LT(worst, 0.01 * p0) << "path " << s;
  }
  // The triaxial cell's axial strain is the table's (F_zz = exp(-0.004)); it carries a
  // deviator. The probe at 60 deg of the Rendulic plane loads axially and radially: the
  // cell compresses along z and returns close to its start on unloading.
  const auto& tri = rows[0].back();
  EXPECT_NEAR(tri.strain[8] + 1.0, std::exp(-0.004), 1e-6);
  EXPECT_GT(tri.deviatoric, 0.1 * p0);
  double min_ezz = 0;
  for (const auto& r : rows[1]) min_ezz = std::min(min_ezz, r.strain[8]);
  EXPECT_LT(min_ezz, 0.0);
  EXPECT_LT(std::fabs(rows[1].back().strain[8]), std::fabs(min_ezz));
  // Each cell against its path alone: bit for bit on one host thread; otherwise the
  // servo feeds the stress reduction's rounding back into the cell (1e-15 of p at a
  // step), which the contact dynamics amplify over the path: 1e-6 of p and 1e-9 of strain.
  const bool one_thread = test::bitwise_backend<Exec>() && Exec().concurrency() == 1;
  double worst_s = 0, worst_e = 0;
  for (int s = 0; s < ns; ++s) {
    Engine alone(m, base);
    lab::PathBatch<Exec> one(alone, m, {paths[s]});
    Rows r1;
    one.run(100, [&](const Rows& r) { r1.insert(r1.end(), r.begin(), r.end()); });
    ASSERT_EQ(r1.size(), rows[s].size()) << "path " << s;
    for (size_t k = 0; k < r1.size(); ++k) {
      EXPECT_EQ(r1[k].step, rows[s][k].step);
      for (int c = 0; c < 9; ++c) {
        worst_e = std::max(worst_e, std::fabs(r1[k].strain[c] - rows[s][k].strain[c]));
        if (one_thread) {
          EXPECT_EQ(r1[k].strain[c], rows[s][k].strain[c]) << "path " << s << " row " << k;
        }
      }
      for (int c = 0; c < 6; ++c) {
        worst_s = std::max(worst_s, std::fabs(r1[k].stress[c] - rows[s][k].stress[c]) / p0);
        if (one_thread) {
          EXPECT_EQ(r1[k].stress[c], rows[s][k].stress[c]) << "path " << s << " row " << k;
        }
      }
    }
  }
  std::printf("mixed batch against alone: largest stress difference %.3g of p0, strain %.3g\n", worst_s, worst_e);
  EXPECT_LT(worst_s, 1e-6);
  EXPECT_LT(worst_e, 1e-9);
}

TEST(TEST_CATEGORY, lab_mixed_paths_continue_from_a_cursor) {
  const auto& m = test::periodic_spheres();
  const dem::DemEngineState& base = test::consolidated_periodic_cell<Exec>();
  const std::vector<lab::StrainPathTable> paths = campaign_paths(base.dt);
  // Stopped at step 700: mid-segment for every path, not a stiffness step.
  const test::StoppedBatch<Exec> sc = test::stop_and_continue<Exec>(m, base, 3, paths, 100, 700);
  const lab::PathCursor& cursor = sc.cursor;
  const dem::DemEngineState& saved = sc.saved;
  ASSERT_EQ(cursor.stress0.size(), 3u);
  test::expect_continued_rows(sc, test::kPressure, false);
  // A cursor without the start stresses is refused for mixed paths.
  lab::PathCursor bad = cursor;
  bad.stress0.clear();
  Engine e3(m, saved);
  EXPECT_THROW(lab::PathBatch<Exec>(e3, m, paths, &bad), Error);
}

}  // namespace
