#include "host/fem/ConstrainedSystem.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace fem {

struct ConstrainedSystem::Factor {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
};

Eigen::SparseMatrix<double> assemble_stiffness(const MaterialPoints& mp, const Mandel66& C, int64_t n_dofs) {
  // Element matrices summed over the element's consecutive material points (same dofs),
  // then one triplet per element entry.
  std::vector<Eigen::Triplet<double>> trip;
  size_t total = 0;
  for (int64_t e = 0; e < mp.count(); ++e) {
    if (e + 1 < mp.count() && mp.element[static_cast<size_t>(e) + 1] == mp.element[static_cast<size_t>(e)])
      continue;
    const size_t n = static_cast<size_t>(mp.dof_offset[static_cast<size_t>(e) + 1] -
                                         mp.dof_offset[static_cast<size_t>(e)]);
    total += n * n;
  }
  trip.reserve(total);
  double CB[6 * 24], k[24 * 24];
  bool fresh = true;
  for (int64_t e = 0; e < mp.count(); ++e) {
    const int64_t o = mp.dof_offset[static_cast<size_t>(e)];
    const int64_t n = mp.dof_offset[static_cast<size_t>(e) + 1] - o;
    require(n <= 24, "internal: material point with ", n, " dofs (linear elements have at most 24)");
    const double* B = &mp.B[static_cast<size_t>(6 * o)];
    const double w = mp.weight[static_cast<size_t>(e)];
    if (fresh) std::fill(k, k + n * n, 0.0);
    for (int r = 0; r < 6; ++r)
      for (int64_t j = 0; j < n; ++j) {
        double v = 0;
        for (int c = 0; c < 6; ++c) v += C(r, c) * B[c * n + j];
        CB[r * n + j] = w * v;
      }
    for (int64_t i = 0; i < n; ++i)
      for (int64_t j = 0; j < n; ++j) {
        double v = 0;
        for (int r = 0; r < 6; ++r) v += B[r * n + i] * CB[r * n + j];
        k[i * n + j] += v;
      }
    fresh =
        !(e + 1 < mp.count() && mp.element[static_cast<size_t>(e) + 1] == mp.element[static_cast<size_t>(e)]);
    if (!fresh) continue;
    const int64_t* dof = &mp.dofs[static_cast<size_t>(o)];
    for (int64_t i = 0; i < n; ++i)
      for (int64_t j = 0; j < n; ++j) trip.emplace_back(dof[i], dof[j], k[i * n + j]);
  }
  Eigen::SparseMatrix<double> K(n_dofs, n_dofs);
  K.setFromTriplets(trip.begin(), trip.end());
  return K;
}

ConstrainedSystem::ConstrainedSystem(const MaterialPoints& mp, const Mandel66& C, int64_t n_dofs,
                                     std::vector<int64_t> fixed_dofs)
    : n_dofs_(n_dofs), fixed_(std::move(fixed_dofs)), factor_(new Factor) {
  const auto t0 = std::chrono::steady_clock::now();
  std::sort(fixed_.begin(), fixed_.end());
  fixed_.erase(std::unique(fixed_.begin(), fixed_.end()), fixed_.end());
  free_index_.assign(static_cast<size_t>(n_dofs), -1);
  {
    size_t k = 0;
    for (int64_t d = 0; d < n_dofs; ++d) {
      if (k < fixed_.size() && fixed_[k] == d) {
        ++k;
        continue;
      }
      free_index_[static_cast<size_t>(d)] = static_cast<int64_t>(free_.size());
      free_.push_back(d);
    }
  }
  require(!free_.empty(), "finite-element system: every dof is constrained");
  K_ = assemble_stiffness(mp, C, n_dofs);
  std::vector<int64_t> fixed_index(static_cast<size_t>(n_dofs), -1);
  for (size_t i = 0; i < fixed_.size(); ++i)
    fixed_index[static_cast<size_t>(fixed_[i])] = static_cast<int64_t>(i);
  std::vector<Eigen::Triplet<double>> tff, tfc;
  for (int col = 0; col < K_.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K_, col); it; ++it) {
      const int64_t fr = free_index_[static_cast<size_t>(it.row())];
      if (fr < 0) continue;
      const int64_t fc = free_index_[static_cast<size_t>(col)];
      if (fc >= 0)
        tff.emplace_back(fr, fc, it.value());
      else
        tfc.emplace_back(fr, fixed_index[static_cast<size_t>(col)], it.value());
    }
  const int64_t nf = static_cast<int64_t>(free_.size());
  Eigen::SparseMatrix<double> Kff(nf, nf);
  Kff.setFromTriplets(tff.begin(), tff.end());
  Kfc_.resize(nf, static_cast<int64_t>(fixed_.size()));
  Kfc_.setFromTriplets(tfc.begin(), tfc.end());
  factor_->ldlt.compute(Kff);
  require(factor_->ldlt.info() == Eigen::Success,
          "finite-element system: factorization failed (matrix not positive definite)");
  const Eigen::VectorXd D = factor_->ldlt.vectorD();
  const double dmax = D.cwiseAbs().maxCoeff();
  require(D.minCoeff() > 1e-12 * dmax, "finite-element system: K_ff is singular (smallest pivot ",
          D.minCoeff(), ", largest ", dmax,
          "): the Dirichlet conditions do not remove all rigid-body motions, or the metric is not "
          "positive definite");
  setup_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

ConstrainedSystem::~ConstrainedSystem() = default;

Eigen::VectorXd ConstrainedSystem::solve(const Eigen::VectorXd& rhs,
                                         const Eigen::VectorXd& prescribed) const {
  require(rhs.size() == n_dofs_ && prescribed.size() == n_dofs_, "internal: solve with vectors of size ",
          rhs.size(), "/", prescribed.size(), " for ", n_dofs_, " dofs");
  const int64_t nf = static_cast<int64_t>(free_.size());
  Eigen::VectorXd b(nf);
  for (int64_t i = 0; i < nf; ++i) b[i] = rhs[free_[static_cast<size_t>(i)]];
  if (!fixed_.empty()) {
    Eigen::VectorXd uc(static_cast<int64_t>(fixed_.size()));
    bool any = false;
    for (size_t i = 0; i < fixed_.size(); ++i) {
      uc[static_cast<int64_t>(i)] = prescribed[fixed_[i]];
      any = any || uc[static_cast<int64_t>(i)] != 0.0;
    }
    if (any) b -= Kfc_ * uc;
  }
  const Eigen::VectorXd xf = factor_->ldlt.solve(b);
  Eigen::VectorXd x = prescribed;
  for (int64_t i = 0; i < nf; ++i) x[free_[static_cast<size_t>(i)]] = xf[i];
  return x;
}

Eigen::VectorXd ConstrainedSystem::solve_homogeneous(const Eigen::VectorXd& rhs) const {
  return solve(rhs, Eigen::VectorXd::Zero(n_dofs_));
}

}  // namespace fem
}  // namespace grainlab
