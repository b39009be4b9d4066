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

Eigen::SparseMatrix<double> assemble_normal_matrix(
    int rows, const std::vector<double>& weight, const std::vector<int64_t>& element,
    const std::vector<int64_t>& dof_offset, const std::vector<int64_t>& dofs, const std::vector<double>& B,
    const std::function<const double*(int64_t)>& metric, int64_t n_dofs) {
  // Element matrices summed over the element's consecutive material points (same dofs),
  // one triplet per element entry, elements in parallel into disjoint triplet ranges.
  const int64_t count = static_cast<int64_t>(weight.size());
  std::vector<int64_t> first{0};  // group g: points [first[g], first[g + 1])
  std::vector<size_t> offset{0};  // its triplets start at offset[g]
  for (int64_t e = 0; e < count; ++e) {
    if (e + 1 < count && element[static_cast<size_t>(e) + 1] == element[static_cast<size_t>(e)]) continue;
    const size_t n =
        static_cast<size_t>(dof_offset[static_cast<size_t>(e) + 1] - dof_offset[static_cast<size_t>(e)]);
    first.push_back(e + 1);
    offset.push_back(offset.back() + n * n);
  }
  const int64_t groups = static_cast<int64_t>(first.size()) - 1;
  std::vector<Eigen::Triplet<double>> trip(offset.back());
#pragma omp parallel if (groups > 256)
  {
    std::vector<double> MB, k;
#pragma omp for schedule(static)
    for (int64_t g = 0; g < groups; ++g) {
      const int64_t o = dof_offset[static_cast<size_t>(first[static_cast<size_t>(g)])];
      const int64_t n = dof_offset[static_cast<size_t>(first[static_cast<size_t>(g)]) + 1] - o;
      MB.resize(static_cast<size_t>(rows * n));
      k.assign(static_cast<size_t>(n * n), 0.0);
      for (int64_t e = first[static_cast<size_t>(g)]; e < first[static_cast<size_t>(g) + 1]; ++e) {
        const double* b = &B[static_cast<size_t>(rows * dof_offset[static_cast<size_t>(e)])];
        const double* M = metric(e);
        const double w = weight[static_cast<size_t>(e)];
        for (int r = 0; r < rows; ++r)
          for (int64_t j = 0; j < n; ++j) {
            double v = 0;
            for (int c = 0; c < rows; ++c) v += M[r * rows + c] * b[c * n + j];
            MB[static_cast<size_t>(r * n + j)] = w * v;
          }
        for (int64_t i = 0; i < n; ++i)
          for (int64_t j = 0; j < n; ++j) {
            double v = 0;
            for (int r = 0; r < rows; ++r) v += b[r * n + i] * MB[static_cast<size_t>(r * n + j)];
            k[static_cast<size_t>(i * n + j)] += v;
          }
      }
      const int64_t* dof = &dofs[static_cast<size_t>(o)];
      Eigen::Triplet<double>* t = &trip[offset[static_cast<size_t>(g)]];
      for (int64_t i = 0; i < n; ++i)
        for (int64_t j = 0; j < n; ++j)
          *t++ = Eigen::Triplet<double>(dof[i], dof[j], k[static_cast<size_t>(i * n + j)]);
    }
  }
  Eigen::SparseMatrix<double> K(n_dofs, n_dofs);
  K.setFromTriplets(trip.begin(), trip.end());
  return K;
}

Eigen::SparseMatrix<double> assemble_stiffness(const MaterialPoints& mp, const Mandel66& C, int64_t n_dofs) {
  const Eigen::Matrix<double, 6, 6, Eigen::RowMajor> Crow = C;
  return assemble_normal_matrix(
      6, mp.weight, mp.element, mp.dof_offset, mp.dofs, mp.B, [&](int64_t) { return Crow.data(); }, n_dofs);
}

ConstrainedSystem::ConstrainedSystem(const MaterialPoints& mp, const Mandel66& C, int64_t n_dofs,
                                     std::vector<int64_t> fixed_dofs)
    : n_dofs_(n_dofs), fixed_(std::move(fixed_dofs)), factor_(new Factor) {
  const auto t0 = std::chrono::steady_clock::now();
  K_ = assemble_stiffness(mp, C, n_dofs);
  eliminate_and_factorize(true);
  setup_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

ConstrainedSystem::ConstrainedSystem(Eigen::SparseMatrix<double> K, std::vector<int64_t> fixed_dofs)
    : n_dofs_(K.rows()), fixed_(std::move(fixed_dofs)), K_(std::move(K)), factor_(new Factor) {
  const auto t0 = std::chrono::steady_clock::now();
  require(K_.rows() == K_.cols(), "finite-element system: matrix is ", K_.rows(), " x ", K_.cols());
  eliminate_and_factorize(true);
  setup_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void ConstrainedSystem::refactorize(Eigen::SparseMatrix<double> K) {
  const auto t0 = std::chrono::steady_clock::now();
  require(K.rows() == n_dofs_ && K.cols() == n_dofs_, "finite-element system: refactorize with a ", K.rows(),
          " x ", K.cols(), " matrix for ", n_dofs_, " dofs");
  const bool same_pattern = K.nonZeros() == K_.nonZeros();
  K_ = std::move(K);
  eliminate_and_factorize(!same_pattern);
  setup_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void ConstrainedSystem::eliminate_and_factorize(bool analyze) {
  if (free_index_.empty()) {
    std::sort(fixed_.begin(), fixed_.end());
    fixed_.erase(std::unique(fixed_.begin(), fixed_.end()), fixed_.end());
    require(fixed_.empty() || (fixed_.front() >= 0 && fixed_.back() < n_dofs_),
            "finite-element system: constrained dof outside [0, ", n_dofs_, ")");
    free_index_.assign(static_cast<size_t>(n_dofs_), -1);
    size_t k = 0;
    for (int64_t d = 0; d < n_dofs_; ++d) {
      if (k < fixed_.size() && fixed_[k] == d) {
        ++k;
        continue;
      }
      free_index_[static_cast<size_t>(d)] = static_cast<int64_t>(free_.size());
      free_.push_back(d);
    }
    require(!free_.empty(), "finite-element system: every dof is constrained");
  }
  std::vector<int64_t> fixed_index(static_cast<size_t>(n_dofs_), -1);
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
  if (analyze) factor_->ldlt.analyzePattern(Kff);
  factor_->ldlt.factorize(Kff);
  require(factor_->ldlt.info() == Eigen::Success,
          "finite-element system: factorization failed (matrix not positive definite)");
  const Eigen::VectorXd D = factor_->ldlt.vectorD();
  const double dmax = D.cwiseAbs().maxCoeff();
  require(D.minCoeff() > 1e-12 * dmax, "finite-element system: K_ff is singular (smallest pivot ",
          D.minCoeff(), ", largest ", dmax,
          "): the Dirichlet conditions do not remove all rigid-body motions, or the metric is not "
          "positive definite");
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
