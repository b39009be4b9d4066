#include "ddsolver/core/FixedPointIteration.hpp"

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

FixedPointIteration::FixedPointIteration(std::string name, const SolverOptions& options,
                                         int64_t material_points, int64_t n_dofs)
    : name_(std::move(name)), options_(options) {
  require(options.max_iterations >= 1, name_, ": max_iterations must be >= 1, got ", options.max_iterations);
  require(options.distance_tolerance >= 0 && std::isfinite(options.distance_tolerance), name_,
          ": distance_tolerance must be >= 0, got ", options.distance_tolerance);
  require(material_points > 0, name_, ": the mesh has no material points");
  u_ = Eigen::VectorXd::Zero(n_dofs);
  eta_ = Eigen::VectorXd::Zero(n_dofs);
  assignment_.assign(static_cast<size_t>(material_points), -1);
}

FixedPointIteration::~FixedPointIteration() = default;

void FixedPointIteration::check_assignment(const std::vector<int64_t>& ids) const {
  require(ids.size() == assignment_.size(), name_, ": initial assignment has ", ids.size(), " entries for ",
          assignment_.size(), " material points");
  const int64_t n = data_point_count();
  for (size_t e = 0; e < ids.size(); ++e)
    require(ids[e] >= 0 && ids[e] < n, name_, ": initial assignment of material point ", e, " is ", ids[e],
            ", outside the data set [0, ", n, ")");
}

void FixedPointIteration::set_initial_assignment(const std::vector<int64_t>& ids) {
  check_assignment(ids);
  assignment_ = ids;
  assignment_set();
}

void FixedPointIteration::set_random_assignment(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int64_t> pick(0, data_point_count() - 1);
  for (auto& a : assignment_) a = pick(rng);
  assignment_set();
}

void FixedPointIteration::set_elastic_predictor_assignment(const Eigen::VectorXd& f,
                                                           const Eigen::VectorXd& u_prescribed) {
  const Eigen::VectorXd u = system_->solve(f, u_prescribed);
  std::fill(assignment_.begin(), assignment_.end(), -1);
  assign_elastic_predictor(u);
}

StepResult FixedPointIteration::solve_step(int step, const Eigen::VectorXd& f,
                                           const Eigen::VectorXd& u_prescribed) {
  const int64_t nd = system_->dof_count();
  require(f.size() == nd && u_prescribed.size() == nd, name_, ": load vectors of size ", f.size(), "/",
          u_prescribed.size(), " for ", nd, " dofs");
  if (assignment_[0] < 0) {
    require(options_.initial != InitialAssignment::Given, name_,
            ": initial assignment 'given' but none was set before the first step");
    const auto t0 = std::chrono::steady_clock::now();
    if (options_.initial == InitialAssignment::Random)
      set_random_assignment(options_.seed);
    else
      set_elastic_predictor_assignment(f, u_prescribed);
    initial_ms_ = ms_since(t0);
  }
  StepResult res;
  res.step = step;
  for (int it = 1; it <= options_.max_iterations; ++it) {
    IterationRecord rec;
    rec.step = step;
    rec.iteration = it;
    update_metric(rec);
    const auto t0 = std::chrono::steady_clock::now();
    // Both right-hand sides from the current data points, the two solves, the local states.
    Eigen::VectorXd rhs_u = Eigen::VectorXd::Zero(nd);
    Eigen::VectorXd rhs_eta = f;
    add_data_terms(rhs_u, rhs_eta);
    u_ = system_->solve(rhs_u, u_prescribed);
    eta_ = system_->solve_homogeneous(rhs_eta);
    update_local_states(u_, eta_);
    rec.solve_ms = ms_since(t0);
    rec.changed = assign_data_points(rec);
    // Global distance between the local states and their (new) data points; norm of z.
    double d2 = 0, z2 = 0;
    global_distances(d2, z2);
    rec.global_distance = std::sqrt(d2);
    rec.relative_distance = z2 > 0 ? std::sqrt(d2 / z2) : 0.0;
    records_.push_back(rec);
    res.factorizations += rec.factorizations;
    res.factorization_ms += rec.factorization_ms;
    if (accumulate_iteration(rec, options_.distance_tolerance, res)) return res;
  }
  mark_iteration_cap(options_.max_iterations, records_.back().changed, res);
  return res;
}

}  // namespace dd
}  // namespace grainlab
