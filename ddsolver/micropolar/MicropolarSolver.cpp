#include "ddsolver/micropolar/MicropolarSolver.hpp"

#include <chrono>
#include <cmath>
#include <random>

#include "ddsolver/core/LoadStepping.hpp"
#include "ddsolver/micropolar/MicropolarElasticity.hpp"
#include "host/common/Error.hpp"
#include "host/common/Timing.hpp"
#include "host/fem/MicropolarLoads.hpp"

namespace grainlab {
namespace dd {
namespace {

bool same_moduli(const MicropolarModuli& a, const MicropolarModuli& b) {
  return a.lambda == b.lambda && a.mu == b.mu && a.kappa == b.kappa && a.alpha == b.alpha &&
         a.beta == b.beta && a.gamma == b.gamma;
}

}  // namespace

MicropolarSolver::MicropolarSolver(const fem::MaterialPoints& mp, std::vector<int64_t> fixed_dofs,
                                   MicropolarAssigner& assigner, const MicropolarSolverOptions& options)
    : mp_(mp), assigner_(assigner), opt_(options), fixed_(std::move(fixed_dofs)) {
  require(options.max_iterations >= 1, "micropolar data-driven solver: max_iterations must be >= 1, got ",
          options.max_iterations);
  require(options.distance_tolerance >= 0 && std::isfinite(options.distance_tolerance),
          "micropolar data-driven solver: distance_tolerance must be >= 0, got ", options.distance_tolerance);
  require(mp.count() > 0, "micropolar data-driven solver: the mesh has no material points");
  dim_ = micropolar_dimension(mp.dim);
  layout_ = MicropolarLayout::of(dim_);
  const MicropolarLayout dl = assigner.layout();
  require(dl.strain == layout_.strain && dl.curvature == layout_.curvature,
          "micropolar data-driven solver: the data set's states have ", dl.state(), " values (", dl.strain,
          " strain, ", dl.curvature, " curvature components per half) but a ",
          dim_ == MicropolarDimension::Plane ? "plane" : "spatial", " micropolar problem needs ",
          layout_.state(), " (eps ", layout_.strain, ", kappa ", layout_.curvature, ", sigma ",
          layout_.strain, ", mu ", layout_.curvature, ")",
          dl.curvature == 0 ? ": the data has no curvature / couple-stress columns" : "");
  require(assigner.size() > 0, "micropolar data-driven solver: the data set is empty");
  validate_micropolar_moduli(options.initial_metric, dim_, "micropolar data-driven solver: initial_metric");
  const size_t m = static_cast<size_t>(mp.count());
  const size_t S = static_cast<size_t>(layout_.state());
  metric_.assign(m, options.initial_metric);
  factored_ = metric_;
  const Eigen::MatrixXd M0 = micropolar_block(options.initial_metric, dim_);
  block_.assign(m, M0);
  block_inv_.assign(m, M0.inverse());
  const auto t0 = std::chrono::steady_clock::now();
  system_ = std::make_unique<fem::ConstrainedSystem>(fem::assemble_micropolar_matrix(mp, {M0}), fixed_);
  factorization_ms_ = ms_since(t0);
  factorizations_ = 1;
  q_ = Eigen::VectorXd::Zero(mp.n_dofs);
  lambda_ = Eigen::VectorXd::Zero(mp.n_dofs);
  states_.assign(m * S, 0.0);
  star_.assign(m * S, 0.0);
  committed_.assign(m * S, 0.0);
  distance_.assign(m, 0.0);
  assignment_.assign(m, -1);
}

MicropolarSolver::~MicropolarSolver() = default;

void MicropolarSolver::load_data_points(const std::vector<int64_t>& previous) {
  const size_t S = static_cast<size_t>(layout_.state());
  for (size_t e = 0; e < assignment_.size(); ++e) {
    if (!previous.empty() && previous[e] == assignment_[e]) continue;
    const std::vector<double> y = assigner_.data_point(assignment_[e]);
    require(y.size() == S, "micropolar data-driven solver: data point ", assignment_[e], " has ", y.size(),
            " values, expected ", S);
    std::copy(y.begin(), y.end(), star_.begin() + static_cast<std::ptrdiff_t>(e * S));
  }
}

void MicropolarSolver::set_initial_assignment(const std::vector<int64_t>& ids,
                                              const std::vector<MicropolarModuli>& metric) {
  require(ids.size() == assignment_.size(), "micropolar data-driven solver: initial assignment has ",
          ids.size(), " entries for ", assignment_.size(), " material points");
  const int64_t n = assigner_.size();
  for (size_t e = 0; e < ids.size(); ++e)
    require(ids[e] >= 0 && ids[e] < n, "micropolar data-driven solver: initial assignment of material point ",
            e, " is ", ids[e], ", outside the data set [0, ", n, ")");
  require(metric.empty() || metric.size() == ids.size(), "micropolar data-driven solver: initial metric has ",
          metric.size(), " entries for ", ids.size(), " material points");
  for (size_t e = 0; e < metric.size(); ++e)
    validate_micropolar_moduli(metric[e], dim_,
                               cat("micropolar data-driven solver: initial metric of point ", e));
  assignment_ = ids;
  if (metric.empty())
    metric_.assign(ids.size(), opt_.initial_metric);
  else
    metric_ = metric;
  load_data_points({});
}

void MicropolarSolver::set_random_assignment(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int64_t> pick(0, assigner_.size() - 1);
  for (auto& a : assignment_) a = pick(rng);
  metric_.assign(assignment_.size(), opt_.initial_metric);
  load_data_points({});
}

void MicropolarSolver::set_elastic_predictor_assignment(const Eigen::VectorXd& loads,
                                                        const Eigen::VectorXd& prescribed) {
  const Eigen::VectorXd q = system_->solve(loads, prescribed);
  const int H = layout_.half();
  for (int64_t e = 0; e < mp_.count(); ++e) {
    double* z = &states_[static_cast<size_t>(e * 2 * H)];
    mp_.kinematics(e, q, z);
    Eigen::Map<Eigen::VectorXd>(z + H, H) =
        block_[static_cast<size_t>(e)] * Eigen::Map<const Eigen::VectorXd>(z, H);
  }
  std::fill(assignment_.begin(), assignment_.end(), -1);
  assigner_.assign(states_, assignment_, metric_, distance_);
  load_data_points({});
}

int64_t MicropolarSolver::refactorize_if_metric_changed(MicropolarIterationRecord& rec) {
  int64_t changed = 0;
  for (size_t e = 0; e < metric_.size(); ++e)
    if (!same_moduli(metric_[e], factored_[e])) ++changed;
  rec.metric_changed = changed;
  if (changed == 0) return 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t e = 0; e < metric_.size(); ++e) {
    if (same_moduli(metric_[e], factored_[e])) continue;
    validate_micropolar_moduli(
        metric_[e], dim_,
        cat("micropolar data-driven solver: metric of material point ", e, " returned by the assigner"));
    block_[e] = micropolar_block(metric_[e], dim_);
    block_inv_[e] = block_[e].inverse();
    factored_[e] = metric_[e];
  }
  system_->refactorize(fem::assemble_micropolar_matrix(mp_, block_));
  rec.factorizations = 1;
  rec.factorization_ms = ms_since(t0);
  ++factorizations_;
  factorization_ms_ += rec.factorization_ms;
  return changed;
}

MicropolarStepResult MicropolarSolver::solve_step(int step, const Eigen::VectorXd& loads,
                                                  const Eigen::VectorXd& prescribed) {
  const int64_t m = mp_.count();
  const int64_t nd = mp_.n_dofs;
  const int H = layout_.half();
  const size_t S = static_cast<size_t>(layout_.state());
  require(loads.size() == nd && prescribed.size() == nd,
          "micropolar data-driven solver: load vectors of size ", loads.size(), "/", prescribed.size(),
          " for ", nd, " dofs");
  if (assignment_[0] < 0) {
    require(
        opt_.initial != InitialAssignment::Given,
        "micropolar data-driven solver: initial assignment 'given' but none was set before the first step");
    if (opt_.initial == InitialAssignment::Random)
      set_random_assignment(opt_.seed);
    else
      set_elastic_predictor_assignment(loads, prescribed);
  }
  MicropolarStepResult res;
  res.step = step;
  std::vector<int64_t> previous;
  for (int it = 1; it <= opt_.max_iterations; ++it) {
    MicropolarIterationRecord rec;
    rec.step = step;
    rec.iteration = it;
    refactorize_if_metric_changed(rec);
    const auto t0 = std::chrono::steady_clock::now();
    // Eqs. 6.14-6.15 and 6.20, 6.22: right-hand sides from the current data points z^e*.
    Eigen::VectorXd rhs_q = Eigen::VectorXd::Zero(nd);
    Eigen::VectorXd rhs_l = loads;
    Eigen::VectorXd tmp(H);
    for (int64_t e = 0; e < m; ++e) {
      const double* y = &star_[static_cast<size_t>(e) * S];
      const double w = mp_.weight[static_cast<size_t>(e)];
      tmp = block_[static_cast<size_t>(e)] * Eigen::Map<const Eigen::VectorXd>(y, H);
      mp_.add_transpose(e, tmp.data(), w, rhs_q);
      mp_.add_transpose(e, y + H, -w, rhs_l);
    }
    q_ = system_->solve(rhs_q, prescribed);
    lambda_ = system_->solve_homogeneous(rhs_l);
    // Eqs. 6.5-6.6 (kinematics) and 6.16-6.17 (kinetics: s = s* + M B lambda).
#pragma omp parallel for schedule(static) if (m > 512)
    for (int64_t e = 0; e < m; ++e) {
      double* z = &states_[static_cast<size_t>(e) * S];
      const double* y = &star_[static_cast<size_t>(e) * S];
      mp_.kinematics(e, q_, z);
      Eigen::VectorXd bl(H);
      mp_.kinematics(e, lambda_, bl.data());
      Eigen::Map<Eigen::VectorXd>(z + H, H) =
          Eigen::Map<const Eigen::VectorXd>(y + H, H) + block_[static_cast<size_t>(e)] * bl;
    }
    rec.solve_ms = ms_since(t0);
    // Step iv: closest data points and their metrics.
    previous = assignment_;
    const auto t1 = std::chrono::steady_clock::now();
    assigner_.assign(states_, assignment_, metric_, distance_);
    rec.search_ms = ms_since(t1);
    for (size_t e = 0; e < assignment_.size(); ++e) {
      require(assignment_[e] >= 0 && assignment_[e] < assigner_.size(),
              "micropolar data-driven solver: assigner '", assigner_.description(), "' returned id ",
              assignment_[e], " for material point ", e);
      if (assignment_[e] != previous[e]) ++rec.changed;
    }
    load_data_points(previous);
    // Global distance with the assigner's local distances; |z| under the factorized metric.
    double d2 = 0, z2 = 0;
    for (int64_t e = 0; e < m; ++e) {
      const double w = mp_.weight[static_cast<size_t>(e)];
      const Eigen::Map<const Eigen::VectorXd> zk(&states_[static_cast<size_t>(e) * S], H),
          zs(&states_[static_cast<size_t>(e) * S + static_cast<size_t>(H)], H);
      d2 += w * distance_[static_cast<size_t>(e)];
      z2 +=
          w * (zk.dot(block_[static_cast<size_t>(e)] * zk) + zs.dot(block_inv_[static_cast<size_t>(e)] * zs));
    }
    rec.global_distance = std::sqrt(d2);
    rec.relative_distance = z2 > 0 ? std::sqrt(d2 / z2) : 0.0;
    records_.push_back(rec);
    res.factorizations += rec.factorizations;
    res.factorization_ms += rec.factorization_ms;
    if (accumulate_iteration(rec, opt_.distance_tolerance, res)) return res;
  }
  mark_iteration_cap(opt_.max_iterations, records_.back().changed, res);
  return res;
}

void MicropolarSolver::commit_step() {
  committed_ = states_;
  if (history_) history_->commit(assignment_, star_);
}

void MicropolarSolver::set_history(MicropolarEnergyHistory* history) {
  require(!history || history->points() == mp_.count(), "micropolar data-driven solver: history for ",
          history ? history->points() : 0, " material points, the mesh has ", mp_.count());
  history_ = history;
}

std::vector<double> MicropolarSolver::displacement_field() const {
  const int nd = mp_.dofs_per_node;
  const int64_t nn = mp_.n_dofs / nd;
  std::vector<double> u(static_cast<size_t>(nn * mp_.dim));
  for (int64_t n = 0; n < nn; ++n)
    for (int c = 0; c < mp_.dim; ++c) u[static_cast<size_t>(n * mp_.dim + c)] = q_[n * nd + c];
  return u;
}

std::vector<double> MicropolarSolver::rotation_field() const {
  const int nd = mp_.dofs_per_node;
  const int nr = nd - mp_.dim;  // 1 (theta3) or 3
  const int64_t nn = mp_.n_dofs / nd;
  std::vector<double> t(static_cast<size_t>(nn * nr));
  for (int64_t n = 0; n < nn; ++n)
    for (int c = 0; c < nr; ++c) t[static_cast<size_t>(n * nr + c)] = q_[n * nd + mp_.dim + c];
  return t;
}

Eigen::VectorXd MicropolarSolver::internal_forces() const {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(mp_.n_dofs);
  const size_t S = static_cast<size_t>(layout_.state());
  for (int64_t e = 0; e < mp_.count(); ++e)
    mp_.add_transpose(e, &states_[static_cast<size_t>(e) * S + static_cast<size_t>(layout_.half())],
                      mp_.weight[static_cast<size_t>(e)], r);
  return r;
}

MicropolarRunResult run_micropolar_load_steps(MicropolarSolver& solver, const fem::Mesh& mesh,
                                              const std::vector<fem::DirichletCondition>& dirichlet,
                                              const std::vector<fem::NeumannCondition>& forces,
                                              const std::vector<fem::NeumannCondition>& couples, int steps,
                                              const MicropolarStepCallback& callback, bool stop_on_failure) {
  const int nd = fem::micropolar_dofs_per_node(mesh.dim);
  MicropolarRunResult run;
  run.converged = run_steps(
      steps, stop_on_failure, run.steps,
      [&](int k) {
        MicropolarStepResult r = solver.solve_step(k, fem::micropolar_loads(mesh, forces, couples, k),
                                                   fem::prescribed_displacements(mesh, dirichlet, k, nd));
        solver.commit_step();
        return r;
      },
      [&](const MicropolarStepResult& r) {
        if (callback) callback(r, solver);
      });
  return run;
}

}  // namespace dd
}  // namespace grainlab
