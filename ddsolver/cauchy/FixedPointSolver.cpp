#include "ddsolver/cauchy/FixedPointSolver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "host/common/Error.hpp"
#include "host/common/Timing.hpp"

namespace grainlab {
namespace dd {
const char* initial_assignment_name(InitialAssignment a) {
  switch (a) {
    case InitialAssignment::Random:
      return "random";
    case InitialAssignment::ElasticPredictor:
      return "metric";
    case InitialAssignment::Given:
      return "given";
  }
  return "?";
}

InitialAssignment parse_initial_assignment(const std::string& name, bool allow_given) {
  if (name == "random") return InitialAssignment::Random;
  if (name == "metric" || name == "elastic_predictor") return InitialAssignment::ElasticPredictor;
  if (name == "given") {
    if (allow_given) return InitialAssignment::Given;
    throw Error(
        "initial assignment 'given' is an API option only (use random or metric / elastic_predictor)");
  }
  throw Error("unknown initial assignment '" + name + "' (known: random, metric (= elastic_predictor)" +
              (allow_given ? ", given)" : ")"));
}

bool accumulate_iteration(const IterationRecord& rec, double distance_tolerance, StepResult& res) {
  res.iterations = rec.iteration;
  res.global_distance = rec.global_distance;
  res.relative_distance = rec.relative_distance;
  res.solve_ms += rec.solve_ms;
  res.search_ms += rec.search_ms;
  if (rec.changed == 0) {
    res.converged = true;
    res.reason = "assignment unchanged";
    return true;
  }
  if (distance_tolerance > 0 && rec.relative_distance <= distance_tolerance) {
    res.converged = true;
    res.reason = "distance below tolerance";
    return true;
  }
  return false;
}

void mark_iteration_cap(int max_iterations, int64_t changed, StepResult& res) {
  res.converged = false;
  res.reason = cat("not converged: iteration cap ", max_iterations, " reached with ", changed,
                   " assignments still changing");
}

FixedPointSolver::FixedPointSolver(const fem::MaterialPoints& mp, int64_t n_dofs,
                                   std::vector<int64_t> fixed_dofs, const Metric& metric,
                                   DataAssigner& assigner, const SolverOptions& options)
    : mp_(mp), metric_(metric), assigner_(assigner), opt_(options) {
  require(options.max_iterations >= 1, "data-driven solver: max_iterations must be >= 1, got ",
          options.max_iterations);
  require(options.distance_tolerance >= 0 && std::isfinite(options.distance_tolerance),
          "data-driven solver: distance_tolerance must be >= 0, got ", options.distance_tolerance);
  require(mp.count() > 0, "data-driven solver: the mesh has no material points");
  system_ = std::make_unique<fem::ConstrainedSystem>(mp, metric.C(), n_dofs, std::move(fixed_dofs));
  const size_t m = static_cast<size_t>(mp.count());
  u_ = Eigen::VectorXd::Zero(n_dofs);
  eta_ = Eigen::VectorXd::Zero(n_dofs);
  eps_.assign(m, Vec6::Zero());
  sig_.assign(m, Vec6::Zero());
  assignment_.assign(m, -1);
  sqd_.assign(m, 0.0);
  history_.assign(m, initial_history_state(assigner.data()));
  last_dD_.assign(m, 0.0);
}

void FixedPointSolver::set_initial_assignment(const std::vector<int64_t>& ids) {
  require(ids.size() == assignment_.size(), "data-driven solver: initial assignment has ", ids.size(),
          " entries for ", assignment_.size(), " material points");
  const int64_t n = assigner_.data().n;
  for (size_t e = 0; e < ids.size(); ++e)
    require(ids[e] >= 0 && ids[e] < n, "data-driven solver: initial assignment of material point ", e, " is ",
            ids[e], ", outside the data set [0, ", n, ")");
  assignment_ = ids;
}

void FixedPointSolver::set_random_assignment(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int64_t> pick(0, assigner_.data().n - 1);
  for (auto& a : assignment_) a = pick(rng);
}

void FixedPointSolver::set_elastic_predictor_assignment(const Eigen::VectorXd& f,
                                                        const Eigen::VectorXd& u_prescribed) {
  const Eigen::VectorXd u = system_->solve(f, u_prescribed);
  std::vector<Vec6> eps(assignment_.size()), sig(assignment_.size());
  for (int64_t e = 0; e < mp_.count(); ++e) {
    eps[static_cast<size_t>(e)] = mp_.strain(e, u);
    sig[static_cast<size_t>(e)] = metric_.C() * eps[static_cast<size_t>(e)];
  }
  std::fill(assignment_.begin(), assignment_.end(), -1);
  assigner_.assign(eps, sig, history_, assignment_, sqd_);
}

StepResult FixedPointSolver::solve_step(int step, const Eigen::VectorXd& f,
                                        const Eigen::VectorXd& u_prescribed) {
  const DataPoints& data = assigner_.data();
  const int64_t m = mp_.count();
  const int64_t nd = system_->dof_count();
  require(f.size() == nd && u_prescribed.size() == nd, "data-driven solver: load vectors of size ", f.size(),
          "/", u_prescribed.size(), " for ", nd, " dofs");
  if (assignment_[0] < 0) {
    require(opt_.initial != InitialAssignment::Given,
            "data-driven solver: initial assignment 'given' but none was set before the first step");
    const auto t0 = std::chrono::steady_clock::now();
    if (opt_.initial == InitialAssignment::Random)
      set_random_assignment(opt_.seed);
    else
      set_elastic_predictor_assignment(f, u_prescribed);
    initial_ms_ = ms_since(t0);
  }
  const Mat6& C = metric_.C();
  StepResult res;
  res.step = step;
  for (int it = 1; it <= opt_.max_iterations; ++it) {
    const auto t0 = std::chrono::steady_clock::now();
    // Eqs. 4.9-4.10: both right-hand sides from the current data points.
    Eigen::VectorXd rhs_u = Eigen::VectorXd::Zero(nd);
    Eigen::VectorXd rhs_eta = f;
    for (int64_t e = 0; e < m; ++e) {
      const int64_t id = assignment_[static_cast<size_t>(e)];
      const double w = mp_.weight[static_cast<size_t>(e)];
      mp_.add_transpose(e, C * data.strain(id), w, rhs_u);
      mp_.add_transpose(e, data.stress(id), -w, rhs_eta);
    }
    u_ = system_->solve(rhs_u, u_prescribed);
    eta_ = system_->solve_homogeneous(rhs_eta);
    // Eqs. 4.1 and 4.11: local states.
#pragma omp parallel for schedule(static) if (m > 512)
    for (int64_t e = 0; e < m; ++e) {
      const int64_t id = assignment_[static_cast<size_t>(e)];
      eps_[static_cast<size_t>(e)] = mp_.strain(e, u_);
      sig_[static_cast<size_t>(e)] = data.stress(id) + C * mp_.strain(e, eta_);
    }
    IterationRecord rec;
    rec.step = step;
    rec.iteration = it;
    rec.solve_ms = ms_since(t0);
    AssignmentStats st;
    rec.changed = assigner_.assign(eps_, sig_, history_, assignment_, sqd_, &st);
    rec.search_ms = st.search_ms;
    if (observer_) observer_(eps_, sig_, history_, assignment_, sqd_);
    // Eq. 4.7 between the local states and their (new) data points; Eq. 4.6 norm of z.
    double d2 = 0, z2 = 0;
    for (int64_t e = 0; e < m; ++e) {
      const int64_t id = assignment_[static_cast<size_t>(e)];
      const double w = mp_.weight[static_cast<size_t>(e)];
      const Vec6& ee = eps_[static_cast<size_t>(e)];
      const Vec6& se = sig_[static_cast<size_t>(e)];
      d2 += w * metric_.squared_distance(ee - data.strain(id), se - data.stress(id));
      z2 += w * metric_.squared_distance(ee, se);
    }
    rec.global_distance = std::sqrt(d2);
    rec.relative_distance = z2 > 0 ? std::sqrt(d2 / z2) : 0.0;
    records_.push_back(rec);
    if (accumulate_iteration(rec, opt_.distance_tolerance, res)) return res;
  }
  mark_iteration_cap(opt_.max_iterations, records_.back().changed, res);
  return res;
}

void FixedPointSolver::commit_step() {
  const DataPoints& data = assigner_.data();
  for (size_t e = 0; e < assignment_.size(); ++e) {
    const int64_t id = assignment_[e];
    const HistoryState& h = history_[e];
    double dD = 0;
    if (data.has_energy())
      dD = dissipation_increment(h.eps, h.sig, h.A, data.strain(id), data.stress(id),
                                 data.A[static_cast<size_t>(id)]);
    last_dD_[e] = dD;
    history_[e] = history_state_of(data, id, h.D_accumulated + dD);
  }
}

std::vector<double> FixedPointSolver::local_distance() const {
  const DataPoints& data = assigner_.data();
  std::vector<double> d(assignment_.size());
  for (size_t e = 0; e < d.size(); ++e) {
    const int64_t id = assignment_[e];
    d[e] = std::sqrt(metric_.squared_distance(eps_[e] - data.strain(id), sig_[e] - data.stress(id)));
  }
  return d;
}

Eigen::VectorXd FixedPointSolver::internal_forces() const {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(system_->dof_count());
  for (int64_t e = 0; e < mp_.count(); ++e)
    mp_.add_transpose(e, sig_[static_cast<size_t>(e)], mp_.weight[static_cast<size_t>(e)], r);
  return r;
}

}  // namespace dd
}  // namespace grainlab
