/// \file SandGrain.cpp
/// \brief Sand-like grains: random radius field, affine calibration of the aspect
///        ratios on the radius table, level-set construction; populations in parallel.
#include "host/morphology/SandGrain.hpp"

#include <omp.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "host/common/Error.hpp"
#include "host/morphology/RadiusField.hpp"
#include "host/morphology/Random.hpp"
#include "host/morphology/VecMath.hpp"

namespace grainlab {
namespace morphology {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMinRadius = 0.3;  // smallest admissible r / r0 of the radius field

void validate(const SandParameters& p, const std::string& name) {
  require(p.d_eq > 0 && std::isfinite(p.d_eq), name, ": d_eq must be positive, got ", p.d_eq);
  require(p.elongation >= 0.3 && p.elongation <= 1.0, name, ": elongation must be in [0.3, 1], got ",
          p.elongation);
  require(p.flatness >= 0.3 && p.flatness <= 1.0, name, ": flatness must be in [0.3, 1], got ", p.flatness);
  require(p.irregularity >= 0 && p.irregularity <= 0.3, name, ": irregularity must be in [0, 0.3], got ",
          p.irregularity);
  require(p.roughness >= 0 && p.roughness <= 0.1, name, ": roughness must be in [0, 0.1], got ", p.roughness);
}

/// Shape-frame geometry of the stretched radius field: x_stretched = centroid + R x,
/// y_star = x_stretched / s (componentwise).
struct StarFrame {
  Vec3d s{1, 1, 1};
  Vec3d centroid{0, 0, 0};
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3d lo{0, 0, 0}, hi{0, 0, 0};
};

/// Moments of the star body r <= r(u) from the table quadrature, and its node points.
struct StarBody {
  double volume = 0;
  Vec3d first{0, 0, 0};
  double second[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  std::vector<Vec3d> points;
};

StarBody star_body(const RadiusTable& t) {
  StarBody b;
  for (int i = 0; i <= t.n_theta(); ++i) {
    const int nj = (i == 0 || i == t.n_theta()) ? 1 : t.n_phi();
    for (int j = 0; j < nj; ++j) {
      const double w = t.weight(i) * (nj == 1 ? t.n_phi() : 1);
      const Vec3d u = t.direction(i, j);
      const double r = t.at(i, j), r3 = r * r * r;
      b.volume += w * r3 / 3;
      for (int a = 0; a < 3; ++a) {
        b.first[a] += w * r3 * r / 4 * u[a];
        for (int c = 0; c < 3; ++c) b.second[a][c] += w * r3 * r * r / 5 * u[a] * u[c];
      }
      b.points.push_back(vec::scale(u, r));
    }
  }
  return b;
}

/// Principal axes (descending second moment) and extents along them of the body
/// stretched by s.
struct Stretched {
  Eigen::Matrix3d axes;  // columns, long axis first
  Vec3d extents;
  Vec3d centroid;
  double volume;
};

Stretched analyse(const StarBody& b, const Vec3d& s) {
  const double jac = s[0] * s[1] * s[2];
  Stretched out;
  out.volume = jac * b.volume;
  for (int a = 0; a < 3; ++a) out.centroid[a] = jac * s[a] * b.first[a] / out.volume;
  Eigen::Matrix3d c;
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 3; ++d)
      c(a, d) = jac * s[a] * s[d] * b.second[a][d] - out.volume * out.centroid[a] * out.centroid[d];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(c);
  for (int k = 0; k < 3; ++k) out.axes.col(k) = solver.eigenvectors().col(2 - k);
  for (int k = 0; k < 2; ++k) {
    int big = 0;
    for (int r = 1; r < 3; ++r)
      if (std::fabs(out.axes(r, k)) > std::fabs(out.axes(big, k))) big = r;
    if (out.axes(big, k) < 0) out.axes.col(k) *= -1.0;
  }
  out.axes.col(2) = out.axes.col(0).cross(out.axes.col(1));
  for (int k = 0; k < 3; ++k) {
    double lo = 1e300, hi = -1e300;
    for (const auto& p : b.points) {
      const double q =
          out.axes(0, k) * s[0] * p[0] + out.axes(1, k) * s[1] * p[1] + out.axes(2, k) * s[2] * p[2];
      lo = std::min(lo, q);
      hi = std::max(hi, q);
    }
    out.extents[k] = hi - lo;
  }
  return out;
}

/// Stretch factors giving principal extents in the ratio 1 : E : E F and volume-equivalent
/// diameter d_eq (fixed-point iteration on the table; the principal axes move with s).
StarFrame calibrate(const RadiusTable& table, double elongation, double flatness, double d_eq) {
  const StarBody body = star_body(table);
  const double target[3] = {1.0, elongation, elongation * flatness};
  Vec3d s{1, 1, 1};
  {
    Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const auto& p : body.points)
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
    for (int a = 0; a < 3; ++a) s[a] = target[a] / (hi[a] - lo[a]);
  }
  // Damped fixed point (the principal axes turn with s, and for nearly equal moments
  // they turn fast: the undamped update can cycle); the best iterate is kept.
  Vec3d best_s = s;
  double best_error = 1e300;
  for (int it = 0; it < 60; ++it) {
    const Stretched st = analyse(body, s);
    int axis_of[3];
    int used = 0;
    for (int k = 0; k < 3; ++k) {
      int best = 0;
      for (int a = 1; a < 3; ++a)
        if (std::fabs(st.axes(a, k)) > std::fabs(st.axes(best, k))) best = a;
      axis_of[k] = best;
      used |= 1 << best;
    }
    double error = 0;
    for (int k = 1; k < 3; ++k)
      error = std::max(error, std::fabs(st.extents[k] / (target[k] * st.extents[0]) - 1));
    if (error < best_error) best_error = error, best_s = s;
    if (error < 1e-5 || used != 7) break;
    for (int k = 1; k < 3; ++k) s[axis_of[k]] *= std::sqrt(target[k] * st.extents[0] / st.extents[k]);
  }
  s = best_s;
  // Volume-equivalent diameter.
  const double v_target = kPi * d_eq * d_eq * d_eq / 6;
  const double f = std::cbrt(v_target / analyse(body, s).volume);
  for (auto& v : s) v *= f;
  const Stretched st = analyse(body, s);
  StarFrame frame;
  frame.s = s;
  frame.centroid = st.centroid;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) frame.rotation[3 * r + c] = st.axes(r, c);
  frame.lo = {1e300, 1e300, 1e300};
  frame.hi = {-1e300, -1e300, -1e300};
  for (const auto& p : body.points) {
    const Vec3d x =
        vec::mul_transpose(frame.rotation, vec::sub({s[0] * p[0], s[1] * p[1], s[2] * p[2]}, frame.centroid));
    for (int a = 0; a < 3; ++a)
      frame.lo[a] = std::min(frame.lo[a], x[a]), frame.hi[a] = std::max(frame.hi[a], x[a]);
  }
  const double pad = 0.02 * d_eq;
  for (int a = 0; a < 3; ++a) frame.lo[a] -= pad, frame.hi[a] += pad;
  return frame;
}

/// Signed distance of the stretched star body: rho(y) = |y| / r(y/|y|) is homogeneous of
/// degree one; phi = (rho - 1) / |grad_x rho| (exact sign and zero set, first order).
struct SandSdf {
  std::shared_ptr<const RadiusTable> table;
  StarFrame frame;
  double inner;  // a distance used at the single point y = 0
  double operator()(const Vec3d& x) const {
    const Vec3d xs = vec::add(frame.centroid, vec::mul(frame.rotation, x));
    const Vec3d y{xs[0] / frame.s[0], xs[1] / frame.s[1], xs[2] / frame.s[2]};
    const double ny = vec::norm(y);
    if (ny == 0) return -inner;
    const Vec3d u = vec::scale(y, 1.0 / ny);
    Vec3d gs;
    const double r = table->radius(u, gs);
    const double rho = ny / r;
    Vec3d g;
    for (int a = 0; a < 3; ++a) g[a] = (u[a] - gs[a] / r) / (r * frame.s[a]);
    return (rho - 1) / vec::norm(g);
  }
};

double truncated_normal(Rng& rng, double mean, double std, double lo, double hi) {
  if (!(std > 0)) return std::min(hi, std::max(lo, mean));
  for (int it = 0; it < 1000; ++it) {
    const double v = mean + std * rng.normal();
    if (v >= lo && v <= hi) return v;
  }
  return std::min(hi, std::max(lo, mean));
}

}  // namespace

LevelSetGrain make_sand_grain(const SandParameters& p, uint64_t seed, const BuildOptions& opt,
                              const std::string& name) {
  validate(p, name);
  RadiusSpectrum spectrum;
  spectrum.irregularity = p.irregularity;
  spectrum.roughness = p.roughness;
  std::shared_ptr<RadiusTable> table;
  int attempt = 0;
  for (; attempt < 8; ++attempt) {
    table = std::make_shared<RadiusTable>(random_radius_table(spectrum, derive_seed(seed, attempt)));
    if (table->min_radius() >= kMinRadius) break;
  }
  require(attempt < 8, name, ": the radius field came out below ", kMinRadius,
          " of its mean radius in 8 draws; lower irregularity (", p.irregularity, ") or roughness (",
          p.roughness, ")");
  SandSdf sdf{table, calibrate(*table, p.elongation, p.flatness, p.d_eq), 0.0};
  sdf.inner = kMinRadius * std::min(sdf.frame.s[0], std::min(sdf.frame.s[1], sdf.frame.s[2]));
  const nlohmann::json params{{"d_eq", p.d_eq},
                              {"elongation", p.elongation},
                              {"flatness", p.flatness},
                              {"irregularity", p.irregularity},
                              {"roughness", p.roughness},
                              {"seed", seed},
                              {"field_draw", attempt},
                              {"max_degree", spectrum.max_degree},
                              {"spectrum_exponent", spectrum.spectrum_exponent}};
  return build_grain_with_diameter(sdf, sdf.frame.lo, sdf.frame.hi, opt, "sand", params.dump(), name, p.d_eq)
      .grain;
}

LevelSetGrain make_sand_grain(const SandParameters& p, uint64_t seed, const BuildOptions& opt) {
  return make_sand_grain(p, seed, opt, cat("sand grain (seed ", seed, ")"));
}

SandParameters sand_population_member(const SandPopulation& pop, uint64_t seed, int index) {
  Rng rng(derive_seed(seed, uint64_t(index)));
  SandParameters p;
  p.d_eq = truncated_normal(rng, pop.d_eq_mean, pop.d_eq_std, 0.25 * pop.d_eq_mean, 4 * pop.d_eq_mean);
  p.elongation = truncated_normal(rng, pop.elongation_mean, pop.elongation_std, 0.3, 1.0);
  p.flatness = truncated_normal(rng, pop.flatness_mean, pop.flatness_std, 0.3, 1.0);
  p.irregularity = pop.irregularity;
  p.roughness = pop.roughness;
  return p;
}

std::vector<LevelSetGrain> make_sand_population(const SandPopulation& pop, int count, uint64_t seed,
                                                const BuildOptions& opt, int threads) {
  require(count >= 0, "sand population: the grain count must be >= 0, got ", count);
  require(pop.d_eq_mean > 0 && pop.d_eq_std >= 0 && pop.elongation_std >= 0 && pop.flatness_std >= 0,
          "sand population: d_eq_mean must be positive and the standard deviations >= 0");
  require(pop.elongation_mean >= 0.3 && pop.elongation_mean <= 1 && pop.flatness_mean >= 0.3 &&
              pop.flatness_mean <= 1,
          "sand population: elongation_mean and flatness_mean must be in [0.3, 1]");
  std::vector<LevelSetGrain> grains(count);
  std::vector<std::string> errors(count);
  const int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
  for (int i = 0; i < count; ++i) {
    try {
      BuildOptions o = opt;
      o.seed = derive_seed(opt.seed, uint64_t(i));
      const uint64_t shape_seed = derive_seed(derive_seed(seed, uint64_t(i)), 1);
      grains[i] = make_sand_grain(sand_population_member(pop, seed, i), shape_seed, o, cat("grain ", i));
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  }
  for (const auto& e : errors)
    if (!e.empty()) throw Error(e);
  return grains;
}

std::vector<LevelSetGrain> make_sand_population(const SandPopulation& pop, int count, uint64_t seed,
                                                const BuildOptions& opt) {
  return make_sand_population(pop, count, seed, opt, 0);
}

}  // namespace morphology
}  // namespace grainlab
