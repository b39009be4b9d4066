#include "ddsolver/micropolar/MicropolarSolver.hpp"

#include <chrono>
#include <cmath>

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
    : FixedPointIteration("micropolar data-driven solver", options, mp.count(), mp.n_dofs),
      mp_(mp),
      assigner_(assigner),
      initial_metric_(options.initial_metric) {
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
  set_system(std::make_unique<fem::ConstrainedSystem>(fem::assemble_micropolar_matrix(mp, {M0}),
                                                      std::move(fixed_dofs)));
  factorization_ms_ = ms_since(t0);
  factorizations_ = 1;
  states_.assign(m * S, 0.0);
  star_.assign(m * S, 0.0);
  distance_.assign(m, 0.0);
}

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
  check_assignment(ids);
  require(metric.empty() || metric.size() == ids.size(), "micropolar data-driven solver: initial metric has ",
          metric.size(), " entries for ", ids.size(), " material points");
  for (size_t e = 0; e < metric.size(); ++e)
    validate_micropolar_moduli(metric[e], dim_,
                               cat("micropolar data-driven solver: initial metric of point ", e));
  assignment_ = ids;
  if (metric.empty())
    metric_.assign(ids.size(), initial_metric_);
  else
    metric_ = metric;
  load_data_points({});
}

void MicropolarSolver::assignment_set() {
  metric_.assign(assignment_.size(), initial_metric_);
  load_data_points({});
}

void MicropolarSolver::assign_elastic_predictor(const Eigen::VectorXd& q) {
  const int H = layout_.half();
  for (int64_t e = 0; e < mp_.count(); ++e) {
    double* z = &states_[static_cast<size_t>(e * 2 * H)];
    mp_.kinematics(e, q, z);
    Eigen::Map<Eigen::VectorXd>(z + H, H) =
        block_[static_cast<size_t>(e)] * Eigen::Map<const Eigen::VectorXd>(z, H);
  }
  assigner_.assign(states_, assignment_, metric_, distance_);
  load_data_points({});
}

void MicropolarSolver::update_metric(IterationRecord& rec) {
  int64_t changed = 0;
  for (size_t e = 0; e < metric_.size(); ++e)
    if (!same_moduli(metric_[e], factored_[e])) ++changed;
  rec.metric_changed = changed;
  if (changed == 0) return;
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
}

void MicropolarSolver::add_data_terms(Eigen::VectorXd& rhs_q, Eigen::VectorXd& rhs_l) const {
  // Eqs. 6.14-6.15 and 6.20, 6.22: right-hand sides from the current data points z^e*.
  const int H = layout_.half();
  const size_t S = static_cast<size_t>(layout_.state());
  Eigen::VectorXd tmp(H);
  for (int64_t e = 0; e < mp_.count(); ++e) {
    const double* y = &star_[static_cast<size_t>(e) * S];
    const double w = mp_.weight[static_cast<size_t>(e)];
    tmp = block_[static_cast<size_t>(e)] * Eigen::Map<const Eigen::VectorXd>(y, H);
    mp_.add_transpose(e, tmp.data(), w, rhs_q);
    mp_.add_transpose(e, y + H, -w, rhs_l);
  }
}

void MicropolarSolver::update_local_states(const Eigen::VectorXd& q, const Eigen::VectorXd& lambda) {
  // Eqs. 6.5-6.6 (kinematics) and 6.16-6.17 (kinetics: s = s* + M B lambda).
  const int64_t m = mp_.count();
  const int H = layout_.half();
  const size_t S = static_cast<size_t>(layout_.state());
#pragma omp parallel for schedule(static) if (m > 512)
  for (int64_t e = 0; e < m; ++e) {
    double* z = &states_[static_cast<size_t>(e) * S];
    const double* y = &star_[static_cast<size_t>(e) * S];
    mp_.kinematics(e, q, z);
    Eigen::VectorXd bl(H);
    mp_.kinematics(e, lambda, bl.data());
    Eigen::Map<Eigen::VectorXd>(z + H, H) =
        Eigen::Map<const Eigen::VectorXd>(y + H, H) + block_[static_cast<size_t>(e)] * bl;
  }
}

int64_t MicropolarSolver::assign_data_points(IterationRecord& rec) {
  // Step iv: closest data points and their metrics.
  previous_ = assignment_;
  const auto t1 = std::chrono::steady_clock::now();
  assigner_.assign(states_, assignment_, metric_, distance_);
  rec.search_ms = ms_since(t1);
  int64_t changed = 0;
  for (size_t e = 0; e < assignment_.size(); ++e) {
    require(assignment_[e] >= 0 && assignment_[e] < assigner_.size(),
            "micropolar data-driven solver: assigner '", assigner_.description(), "' returned id ",
            assignment_[e], " for material point ", e);
    if (assignment_[e] != previous_[e]) ++changed;
  }
  load_data_points(previous_);
  return changed;
}

void MicropolarSolver::global_distances(double& d2, double& z2) const {
  // The assigner's local distances; |z| under the factorized metric.
  const int H = layout_.half();
  const size_t S = static_cast<size_t>(layout_.state());
  for (int64_t e = 0; e < mp_.count(); ++e) {
    const double w = mp_.weight[static_cast<size_t>(e)];
    const Eigen::Map<const Eigen::VectorXd> zk(&states_[static_cast<size_t>(e) * S], H),
        zs(&states_[static_cast<size_t>(e) * S + static_cast<size_t>(H)], H);
    d2 += w * distance_[static_cast<size_t>(e)];
    z2 += w * (zk.dot(block_[static_cast<size_t>(e)] * zk) + zs.dot(block_inv_[static_cast<size_t>(e)] * zs));
  }
}

void MicropolarSolver::commit_step() {
  if (history_) history_->commit(assignment_, star_);
  if (internal_) internal_->commit(assignment_);
}

void MicropolarSolver::set_internal_variables(MicropolarInternalVariables* internal) {
  require(!internal || internal->points() == mp_.count(),
          "micropolar data-driven solver: internal variables for ", internal ? internal->points() : 0,
          " material points, the mesh has ", mp_.count());
  internal_ = internal;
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
    for (int c = 0; c < mp_.dim; ++c) u[static_cast<size_t>(n * mp_.dim + c)] = u_[n * nd + c];
  return u;
}

std::vector<double> MicropolarSolver::rotation_field() const {
  const int nd = mp_.dofs_per_node;
  const int nr = nd - mp_.dim;  // 1 (theta3) or 3
  const int64_t nn = mp_.n_dofs / nd;
  std::vector<double> t(static_cast<size_t>(nn * nr));
  for (int64_t n = 0; n < nn; ++n)
    for (int c = 0; c < nr; ++c) t[static_cast<size_t>(n * nr + c)] = u_[n * nd + mp_.dim + c];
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

RunResult run_load_steps(MicropolarSolver& solver, const fem::Mesh& mesh,
                         const std::vector<fem::DirichletCondition>& dirichlet,
                         const std::vector<fem::NeumannCondition>& forces,
                         const std::vector<fem::NeumannCondition>& couples, int steps,
                         const MicropolarStepCallback& callback, bool stop_on_failure) {
  const int nd = fem::micropolar_dofs_per_node(mesh.dim);
  return run_load_steps(
      solver, steps, [&](int k) { return fem::micropolar_loads(mesh, forces, couples, k); },
      [&](int k) { return fem::prescribed_displacements(mesh, dirichlet, k, nd); },
      [&](const StepResult& r) {
        if (callback) callback(r, solver);
      },
      stop_on_failure);
}

}  // namespace dd
}  // namespace grainlab
