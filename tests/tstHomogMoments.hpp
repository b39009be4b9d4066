/// \file tstHomogMoments.hpp
/// \brief Exact contact moments in the homogenization (issue "Contact fidelity", item 1):
///        in a periodic cell of frictional spheres with multi-node contacts, the per-grain
///        stress moments, the boundary-form couple stress (Eq. 6.34) and the body-form
///        couple stress (Eq. 2.37) of a two-region split equal the sums over the contacts'
///        nodes computed on the host from independently re-evaluated node forces
///        (homog::node_contacts), and the whole cell's Love-Weber stress equals
///        sum f (x) l over the pairs (the arm cancels).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/homog/Homogenizer.hpp"
#include "host/homog/NodeContacts.hpp"
#include "support/PeriodicCellSupport.hpp"

namespace {

using namespace grainlab;
using Exec = TEST_EXECSPACE;
using Engine = dem::DemEngine<Exec>;
using M9 = std::array<double, 9>;

Vec3d minus(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3d crossd(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
void add_outer(M9& m, const Vec3d& a, const Vec3d& b, double w = 1.0) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[3 * i + j] += w * a[i] * b[j];
}
double largest(const M9& m) {
  double x = 0;
  for (double v : m) x = std::max(x, std::fabs(v));
  return x;
}

/// The shortest periodic image of d in the cell h (row-major columns: cell vectors).
Vec3d nearest_image(const PeriodicCell& c, const Vec3d& d) {
  // Solve h s = d by Cramer's rule, round s, subtract h round(s).
  const auto& h = c.h;
  const double det = h[0][0] * (h[1][1] * h[2][2] - h[1][2] * h[2][1]) -
                     h[0][1] * (h[1][0] * h[2][2] - h[1][2] * h[2][0]) +
                     h[0][2] * (h[1][0] * h[2][1] - h[1][1] * h[2][0]);
  double s[3];
  for (int k = 0; k < 3; ++k) {
    double m[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[i][j] = j == k ? d[i] : h[i][j];
    s[k] = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
            m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) /
           det;
  }
  Vec3d out = d;
  for (int k = 0; k < 3; ++k) {
    const double r = std::round(s[k]);
    for (int i = 0; i < 3; ++i) out[i] -= h[i][k] * r;
  }
  return out;
}

TEST(TEST_CATEGORY, homog_moments_equal_the_sums_over_contact_nodes) {
  const auto& m = test::periodic_spheres();
  dem::DemEngineState st = test::consolidated_periodic_cell<Exec>();
  // No viscous damping: the node forces re-evaluated from the stored histories are then the
  // whole contact forces (the pair dashpot is not split per node).
  for (dem::DemMaterial& mat : st.setup.materials) mat.restitution = 1.0;
  for (dem::DemPairLaw& law : st.setup.pair_laws) law.restitution = 1.0;
  Engine e(m, st);
  e.step();
  const dem::DemHostGrains g = e.grains_to_host();
  const PeriodicCell cell = e.cell(0);
  const int n = e.n_grains();
  // Two regions: the grains below and above the median x.
  std::vector<double> xs;
  for (int k = 0; k < n; ++k) xs.push_back(g.position[k][0]);
  std::vector<double> sorted = xs;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const double mid = sorted[n / 2];
  homog::RegionSet rs;
  rs.grain_region.resize(n);
  for (int k = 0; k < n; ++k) rs.grain_region[k] = xs[k] < mid ? 0 : 1;
  const double V = e.cell_volume(0);
  rs.volume = {0.5 * V, 0.5 * V};
  rs.centroid = {{0, 0, 0}, {0, 0, 0}};
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d) rs.centroid[rs.grain_region[k]][d] += g.position[k][d];
  int in0 = 0;
  for (int r : rs.grain_region) in0 += r == 0;
  for (int d = 0; d < 3; ++d) {
    rs.centroid[0][d] /= in0;
    rs.centroid[1][d] /= (n - in0);
  }
  homog::HomogenizerOptions opt;
  opt.grain_stress = true;
  homog::Homogenizer<Exec> hz(e, rs, opt);
  const std::vector<homog::MicroState> ms = hz.compute(e);
  auto gs = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), hz.grain_stress());

  // Host sums over the re-evaluated nodes. A node's point is in the first grain's frame;
  // the second grain sees it at its nearest image.
  const homog::HostNodeContacts nc = homog::node_contacts(e);
  ASSERT_GT(nc.size(), 0u);
  std::vector<M9> W(n, M9{});
  std::array<M9, 2> stress{}, couple{}, boundary{};
  int multi = 0;
  for (size_t k = 0; k + 1 < nc.node_offset.size(); ++k) {
    const int a = nc.first[k], b = nc.second[k];
    const int64_t n0 = nc.node_offset[k], n1 = nc.node_offset[k + 1];
    multi += (n1 - n0) > 1;
    Vec3d fsum{0, 0, 0}, mean{0, 0, 0};
    for (int64_t q = n0; q < n1; ++q)
      for (int d = 0; d < 3; ++d) {
        fsum[d] += nc.force[3 * q + d];
        mean[d] += nc.point[3 * q + d] / double(n1 - n0);
      }
    // Premise: no viscous part.
    for (int d = 0; d < 3; ++d) ASSERT_NEAR(nc.damping_force[3 * k + d], 0.0, 1e-12 * (1e-300 + std::fabs(fsum[0]) + std::fabs(fsum[1]) + std::fabs(fsum[2])));
    const int grain[2] = {a, b};
    for (int s = 0; s < 2; ++s) {
      const int gi = grain[s], r = rs.grain_region[gi];
      const double sign = s == 0 ? 1.0 : -1.0;
      const Vec3d xg = g.position[gi];
      M9 w{};
      Vec3d t{0, 0, 0}, mc{0, 0, 0};
      for (int64_t q = n0; q < n1; ++q) {
        const Vec3d f{sign * nc.force[3 * q], sign * nc.force[3 * q + 1], sign * nc.force[3 * q + 2]};
        const Vec3d x{nc.point[3 * q], nc.point[3 * q + 1], nc.point[3 * q + 2]};
        const Vec3d rel = s == 0 ? minus(x, xg) : nearest_image(cell, minus(x, xg));  // x_k - x_g
        add_outer(w, f, rel);
        const Vec3d tk = crossd(rel, f);
        const Vec3d xc = minus(rel, minus(rs.centroid[r], xg));  // x_k - c in g's frame
        const Vec3d mk = crossd(xc, f);
        for (int d = 0; d < 3; ++d) {
          t[d] += tk[d];
          mc[d] += mk[d];
        }
      }
      for (int q = 0; q < 9; ++q) W[gi][q] += w[q];
      for (int q = 0; q < 9; ++q) stress[r][q] += w[q];
      const Vec3d arm = s == 0 ? minus(mean, xg) : nearest_image(cell, minus(mean, xg));
      add_outer(couple[r], mc, arm, 0.5);
      if (rs.grain_region[grain[1 - s]] != r) add_outer(boundary[r], t, minus(xg, rs.centroid[r]));
    }
  }
  std::printf("%zu node records, %d of %zu contacts with several nodes\n", nc.size(), multi, nc.first.size());
  ASSERT_GT(multi, 0);  // multi-node contacts: the case the exact moments are for
  // Tolerances: 1e-10 of the largest entry. The node forces are re-evaluated by the
  // engine's own law from the stored history (the same terms as the step's sums, in
  // another order); the host sums add them in yet another order.
  double worst = 0;
  double wmax = 0;
  for (int k = 0; k < n; ++k) wmax = std::max(wmax, largest(W[k]));
  for (int k = 0; k < n; ++k)
    for (int q = 0; q < 9; ++q) {
      EXPECT_NEAR(gs(k, q), W[k][q], 1e-10 * wmax) << "grain " << k << " component " << q;
      worst = std::max(worst, std::fabs(gs(k, q) - W[k][q]) / wmax);
    }
  for (int r = 0; r < 2; ++r) {
    const double v = rs.volume[r];
    const double sm = largest(stress[r]) / v, cm = largest(couple[r]) / v, bm = largest(boundary[r]) / v;
    ASSERT_GT(bm, 0.0);
    for (int q = 0; q < 9; ++q) {
      EXPECT_NEAR(ms[r].stress[q], stress[r][q] / v, 1e-10 * sm) << "region " << r << " stress " << q;
      EXPECT_NEAR(ms[r].couple_stress[q], couple[r][q] / v, 1e-10 * cm) << "region " << r << " couple " << q;
      EXPECT_NEAR(ms[r].couple_stress_boundary[q], boundary[r][q] / v, 1e-10 * bm) << "region " << r << " mu " << q;
    }
  }
  std::printf("per-grain stress moments against the node sums: largest difference %.3g of the largest moment\n",
              worst);
  // The whole cell's Love-Weber stress: sum f (x) l over the pairs, independent of the arm.
  const dem::DemHostContacts ct = e.contacts_to_host();
  M9 lw{};
  for (size_t c = 0; c < ct.first.size(); ++c) {
    const Vec3d l{g.position[ct.second[c]][0] + ct.shift[c][0] - g.position[ct.first[c]][0],
                  g.position[ct.second[c]][1] + ct.shift[c][1] - g.position[ct.first[c]][1],
                  g.position[ct.second[c]][2] + ct.shift[c][2] - g.position[ct.first[c]][2]};
    add_outer(lw, ct.force[c], l);
  }
  homog::Homogenizer<Exec> whole(e, homog::regions_periodic_cells(e));
  const homog::MicroState cellm = whole.compute(e)[0];
  const double lm = largest(lw) / V;
  for (int q = 0; q < 9; ++q) {
    EXPECT_NEAR(cellm.stress[q], lw[q] / V, 1e-12 * lm) << "component " << q;
    EXPECT_NEAR(ms[0].stress[q] * 0.5 + ms[1].stress[q] * 0.5, lw[q] / V, 1e-12 * lm) << "component " << q;
  }
}

}  // namespace
