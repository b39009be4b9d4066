#include "ddsolver/cauchy/FixedPointSolver.hpp"

#include <chrono>
#include <cmath>

#include "host/common/Error.hpp"
#include "host/common/Timing.hpp"

namespace grainlab {
namespace dd {

FixedPointSolver::FixedPointSolver(const fem::MaterialPoints& mp, int64_t n_dofs,
                                   std::vector<int64_t> fixed_dofs, const Metric& metric,
                                   DataAssigner& assigner, const SolverOptions& options)
    : FixedPointIteration("data-driven solver", options, mp.count(), n_dofs),
      mp_(mp),
      metric_(metric),
      assigner_(assigner) {
  set_system(std::make_unique<fem::ConstrainedSystem>(mp, metric.C(), n_dofs, std::move(fixed_dofs)));
  const size_t m = static_cast<size_t>(mp.count());
  eps_.assign(m, Vec6::Zero());
  sig_.assign(m, Vec6::Zero());
  sqd_.assign(m, 0.0);
  history_.assign(m, initial_history_state(assigner.data()));
  if (assigner.parameter_free()) {
    point_metric_ = true;
    // The reference as the assigner returns it (from its block moduli 3K, 2G), so that a
    // point assigned the reference metric does not count as changed.
    reference_ = CauchyBlockBasis::moduli_from_blocks(
        assigner.parameter_free_metric().block_metric().reference().data());
    const Mat6 Cref = CauchyBlockBasis::matrix(reference_);
    require((Cref - metric.C()).cwiseAbs().maxCoeff() <= 1e-10 * Cref.cwiseAbs().maxCoeff(),
            "data-driven solver: the metric (", metric.description(),
            ") is not the parameter-free assigner's reference (K=", reference_.bulk, " G=", reference_.shear,
            ")");
    moduli_.assign(m, reference_);
    factored_ = moduli_;
  }
}

void FixedPointSolver::assignment_set() {
  if (point_metric_) moduli_.assign(assignment_.size(), reference_);
}

void FixedPointSolver::update_metric(IterationRecord& rec) {
  if (!point_metric_) return;
  int64_t changed = 0;
  for (size_t e = 0; e < moduli_.size(); ++e) changed += moduli_[e] != factored_[e];
  rec.metric_changed = changed;
  if (changed == 0) return;
  const auto t0 = std::chrono::steady_clock::now();
  factored_ = moduli_;
  using RowMat6 = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
  std::vector<RowMat6> C(factored_.size());
  for (size_t e = 0; e < factored_.size(); ++e) C[e] = CauchyBlockBasis::matrix(factored_[e]);
  system_->refactorize(fem::assemble_normal_matrix(
      6, mp_.weight, mp_.element, mp_.dof_offset, mp_.dofs, mp_.B,
      [&](int64_t e) { return C[static_cast<size_t>(e)].data(); }, system_->dof_count()));
  rec.factorizations = 1;
  rec.factorization_ms = ms_since(t0);
  ++factorizations_;
}

Vec6 FixedPointSolver::apply_metric(int64_t e, const Vec6& v) const {
  return point_metric_ ? CauchyBlockBasis::apply(factored_[static_cast<size_t>(e)], v)
                       : Vec6(metric_.C() * v);
}

void FixedPointSolver::assign_elastic_predictor(const Eigen::VectorXd& u) {
  std::vector<Vec6> eps(assignment_.size()), sig(assignment_.size());
  for (int64_t e = 0; e < mp_.count(); ++e) {
    eps[static_cast<size_t>(e)] = mp_.strain(e, u);
    sig[static_cast<size_t>(e)] = apply_metric(e, eps[static_cast<size_t>(e)]);
  }
  assigner_.assign(eps, sig, history_, assignment_, sqd_, nullptr, point_metric_ ? &moduli_ : nullptr);
}

void FixedPointSolver::add_data_terms(Eigen::VectorXd& rhs_u, Eigen::VectorXd& rhs_eta) const {
  // Eqs. 4.9-4.10: both right-hand sides from the current data points.
  const DataPoints& data = assigner_.data();
  for (int64_t e = 0; e < mp_.count(); ++e) {
    const int64_t id = assignment_[static_cast<size_t>(e)];
    const double w = mp_.weight[static_cast<size_t>(e)];
    mp_.add_transpose(e, apply_metric(e, data.strain(id)), w, rhs_u);
    mp_.add_transpose(e, data.stress(id), -w, rhs_eta);
  }
}

void FixedPointSolver::update_local_states(const Eigen::VectorXd& u, const Eigen::VectorXd& eta) {
  // Eqs. 4.1 and 4.11.
  const DataPoints& data = assigner_.data();
  const int64_t m = mp_.count();
#pragma omp parallel for schedule(static) if (m > 512)
  for (int64_t e = 0; e < m; ++e) {
    const int64_t id = assignment_[static_cast<size_t>(e)];
    eps_[static_cast<size_t>(e)] = mp_.strain(e, u);
    sig_[static_cast<size_t>(e)] = data.stress(id) + apply_metric(e, mp_.strain(e, eta));
  }
}

int64_t FixedPointSolver::assign_data_points(IterationRecord& rec) {
  AssignmentStats st;
  const int64_t changed =
      assigner_.assign(eps_, sig_, history_, assignment_, sqd_, &st, point_metric_ ? &moduli_ : nullptr);
  rec.search_ms = st.search_ms;
  if (observer_) observer_(eps_, sig_, history_, assignment_, sqd_);
  return changed;
}

void FixedPointSolver::global_distances(double& d2, double& z2) const {
  // Eq. 4.7 between the local states and their data points; Eq. 4.6 norm of z.
  const DataPoints& data = assigner_.data();
  for (int64_t e = 0; e < mp_.count(); ++e) {
    const int64_t id = assignment_[static_cast<size_t>(e)];
    const double w = mp_.weight[static_cast<size_t>(e)];
    const Vec6& ee = eps_[static_cast<size_t>(e)];
    const Vec6& se = sig_[static_cast<size_t>(e)];
    if (point_metric_) {
      // The distance under the assigner's metric of the point; |z| under the factorized one.
      d2 += w * CauchyBlockBasis::squared_distance(moduli_[static_cast<size_t>(e)], ee - data.strain(id),
                                                   se - data.stress(id));
      z2 += w * CauchyBlockBasis::squared_distance(factored_[static_cast<size_t>(e)], ee, se);
      continue;
    }
    d2 += w * metric_.squared_distance(ee - data.strain(id), se - data.stress(id));
    z2 += w * metric_.squared_distance(ee, se);
  }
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
    history_[e] = history_state_of(data, id, h.D_accumulated + dD);
  }
}

std::vector<double> FixedPointSolver::local_distance() const {
  const DataPoints& data = assigner_.data();
  std::vector<double> d(assignment_.size());
  for (size_t e = 0; e < d.size(); ++e) {
    const int64_t id = assignment_[e];
    d[e] = std::sqrt(point_metric_
                         ? CauchyBlockBasis::squared_distance(moduli_[e], eps_[e] - data.strain(id),
                                                              sig_[e] - data.stress(id))
                         : metric_.squared_distance(eps_[e] - data.strain(id), sig_[e] - data.stress(id)));
  }
  return d;
}

Eigen::VectorXd FixedPointSolver::internal_forces() const {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(system_->dof_count());
  for (int64_t e = 0; e < mp_.count(); ++e)
    mp_.add_transpose(e, sig_[static_cast<size_t>(e)], mp_.weight[static_cast<size_t>(e)], r);
  return r;
}

RunResult run_load_steps(FixedPointSolver& solver, const fem::Mesh& mesh,
                         const std::vector<fem::DirichletCondition>& dirichlet,
                         const std::vector<fem::NeumannCondition>& neumann, int steps,
                         const StepCallback& callback, bool stop_on_failure) {
  return run_load_steps(
      solver, steps, [&](int k) { return fem::neumann_forces(mesh, neumann, k); },
      [&](int k) { return fem::prescribed_displacements(mesh, dirichlet, k); },
      [&](const StepResult& r) {
        if (callback) callback(r, solver);
      },
      stop_on_failure);
}

}  // namespace dd
}  // namespace grainlab
