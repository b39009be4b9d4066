#include "ddsolver/synthetic/Synthetic.hpp"

#include <cmath>
#include <random>

#include "ddsolver/synthetic/ElasticGrid.hpp"
#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"

namespace grainlab {
namespace dd {
namespace {

std::string vec_string(const Vec6& d) {
  return cat(d[0], ",", d[1], ",", d[2], ",", d[3], ",", d[4], ",", d[5]);
}

}  // namespace

io::MaterialDataSet elastic_grid_dataset(const Mat6& C, const std::vector<int>& components,
                                     const std::vector<double>& lo, const std::vector<double>& hi, int n) {
  const ElasticGrid g(C, components, lo, hi, n);
  require(
      g.rows() <= 50000000, "elastic grid: ", n, "^", components.size(),
      " points exceed the 5e7 limit of an in-memory data set (write_elastic_grid_dataset streams any size)");
  io::MaterialDataSet ds;
  ds.columns = elastic_columns();
  ds.provenance = elastic_grid_provenance(g);
  std::vector<double> v;
  elastic_grid_rows(g, 0, g.rows(), v);
  ds.add_trajectory("grid", std::move(v));
  return ds;
}

io::MaterialDataSet elastic_dataset_from_strains(const Mat6& C, const std::vector<Vec6>& strains) {
  io::MaterialDataSet ds;
  ds.columns = elastic_columns();
  ds.provenance = {{"generator", "elastic_points"}};
  std::vector<double> v;
  for (const Vec6& e : strains) push_elastic_row(C, e, v);
  ds.add_trajectory("points", std::move(v));
  return ds;
}

void J2Parameters::validate() const {
  require(std::isfinite(young) && young > 0, "J2 parameters: Young's modulus must be positive, got ", young);
  require(std::isfinite(poisson) && poisson > -1 && poisson < 0.5,
          "J2 parameters: Poisson's ratio must be in (-1, 0.5), got ", poisson);
  require(std::isfinite(yield_stress) && yield_stress > 0,
          "J2 parameters: yield stress must be positive, got ", yield_stress);
  require(std::isfinite(hardening) && hardening >= 0, "J2 parameters: hardening modulus must be >= 0, got ",
          hardening);
}

J2MaterialPoint::J2MaterialPoint(const J2Parameters& p) : p_(p) {
  p.validate();
  C_ = isotropic_stiffness_young(p.young, p.poisson);
  G_ = p.young / (2 * (1 + p.poisson));
}

void J2MaterialPoint::update(const Vec6& eps) {
  eps_ = eps;
  const Vec6 trial = C_ * (eps - eps_p_);
  const Vec6 s = deviator(trial);
  const double snorm = s.norm();
  const double f = std::sqrt(1.5) * snorm - (p_.yield_stress + p_.hardening * alpha_);
  if (f <= 0) {
    sig_ = trial;
    return;
  }
  const double dgamma = f / (3 * G_ + p_.hardening);
  const Vec6 n = s / snorm;
  eps_p_ += std::sqrt(1.5) * dgamma * n;
  alpha_ += dgamma;
  sig_ = trial - 2 * G_ * std::sqrt(1.5) * dgamma * n;
}

double J2MaterialPoint::free_energy() const {
  const Vec6 ee = eps_ - eps_p_;
  return 0.5 * ee.dot(C_ * ee) + 0.5 * p_.hardening * alpha_ * alpha_;
}

const std::vector<std::string>& j2_columns() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> v = io::cauchy_state_columns();
    v.insert(v.end(), {"A", "D", "alpha", "epsp_1", "epsp_2", "epsp_3", "epsp_4", "epsp_5", "epsp_6"});
    return v;
  }();
  return c;
}

std::vector<double> j2_rows(const J2Parameters& p, const std::vector<Vec6>& path) {
  J2MaterialPoint mp(p);
  std::vector<double> v;
  auto push = [&] {
    for (int c = 0; c < 6; ++c) v.push_back(mp.strain()[c]);
    for (int c = 0; c < 6; ++c) v.push_back(mp.stress()[c]);
    v.push_back(mp.free_energy());
    v.push_back(mp.dissipation());
    v.push_back(mp.equivalent_plastic_strain());
    for (int c = 0; c < 6; ++c) v.push_back(mp.plastic_strain()[c]);
  };
  push();
  for (const Vec6& e : path) {
    mp.update(e);
    push();
  }
  return v;
}

std::vector<Vec6> j2_cycle_path(const J2Parameters& p, const Vec6& direction, double peak, double step) {
  require(direction.norm() > 0, "J2 cycle: zero strain direction");
  require(peak > 0 && step > 0 && step <= peak, "J2 cycle: need 0 < step <= peak, got step ", step, ", peak ",
          peak);
  // Checked before the cast: a step of 2^-32 of the peak must not wrap to one step.
  const int n = static_cast<int>(checked_count(std::round(peak / step), 1000000, "J2 cycle: steps peak / step",
                                               "the most steps of one cycle"));
  J2MaterialPoint mp(p);
  std::vector<Vec6> path;
  for (int i = 1; i <= n; ++i) {
    path.push_back(direction * (peak * i / n));
    mp.update(path.back());
  }
  const Vec6 dhat = direction / direction.norm();
  for (int i = n - 1; i >= 0; --i) {
    const Vec6 e = direction * (peak * i / n);
    J2MaterialPoint probe = mp;
    probe.update(e);
    if (probe.stress().dot(dhat) < 0) break;
    mp = probe;
    path.push_back(e);
  }
  return path;
}

io::MaterialDataSet j2_cycle_dataset(const J2Parameters& p, const Vec6& direction,
                                 const std::vector<double>& peaks, double step) {
  p.validate();
  require(!peaks.empty(), "J2 cycle data set: no peaks given");
  io::MaterialDataSet ds;
  ds.columns = j2_columns();
  ds.provenance = {{"generator", "j2_cycles"},      {"young", cat(p.young)},
                   {"poisson", cat(p.poisson)},     {"yield_stress", cat(p.yield_stress)},
                   {"hardening", cat(p.hardening)}, {"step", cat(step)}};
  for (size_t i = 0; i < peaks.size(); ++i) {
    ds.add_trajectory(cat("cycle_", i), j2_rows(p, j2_cycle_path(p, direction, peaks[i], step)),
                      {{"peak", cat(peaks[i])}, {"direction", vec_string(direction)}});
  }
  return ds;
}

void add_noise(io::MaterialDataSet& ds, const std::vector<std::string>& columns, double relative_sd,
               uint64_t seed) {
  require(std::isfinite(relative_sd) && relative_sd >= 0, "noise: relative standard deviation must be >= 0");
  if (relative_sd == 0) return;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const size_t nc = ds.columns.size();
  for (const auto& name : columns) {
    const int c = ds.require_column(name, "noise");
    double s2 = 0;
    int64_t n = 0;
    for (const auto& t : ds.trajectories)
      for (size_t r = 0; r < t.values.size() / nc; ++r, ++n)
        s2 += t.values[r * nc + c] * t.values[r * nc + c];
    const double sd = relative_sd * (n > 0 ? std::sqrt(s2 / n) : 0.0);
    for (auto& t : ds.trajectories)
      for (size_t r = 0; r < t.values.size() / nc; ++r) t.values[r * nc + c] += sd * normal(rng);
  }
}

}  // namespace dd
}  // namespace grainlab
