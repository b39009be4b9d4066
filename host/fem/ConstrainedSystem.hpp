/// \file ConstrainedSystem.hpp
/// \brief The matrix K = sum_e w_e B_e^T C B_e with Dirichlet dofs eliminated,
///        assembled and factorized once (Eigen SimplicialLDLT) and reused for any number
///        of right-hand sides: the u- and eta-solves of every data-driven iteration
///        (Eqs. 4.9-4.10) and the linear elastic reference solution.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <functional>
#include <memory>
#include <vector>

#include "host/fem/MaterialPoints.hpp"

namespace grainlab {
namespace fem {

/// \brief 6 x 6 matrix in Mandel notation (stiffness or metric).
using Mandel66 = Eigen::Matrix<double, 6, 6>;

/// \brief K = sum_e w_e B_e^T M_e B_e for material points given by their B operators
///        (`rows` x n_e row-major at rows * dof_offset[e], dofs[dof_offset[e] ..]); metric(e)
///        returns the rows x rows row-major matrix M_e. Consecutive points of one element
///        are summed into one element matrix.
Eigen::SparseMatrix<double> assemble_normal_matrix(
    int rows, const std::vector<double>& weight, const std::vector<int64_t>& element,
    const std::vector<int64_t>& dof_offset, const std::vector<int64_t>& dofs, const std::vector<double>& B,
    const std::function<const double*(int64_t)>& metric, int64_t n_dofs);

/// \brief Sparse K of the material points with a uniform 6x6 matrix C (Mandel).
Eigen::SparseMatrix<double> assemble_stiffness(const MaterialPoints& mp, const Mandel66& C, int64_t n_dofs);

/// \brief K split into free (f) and constrained (c) dofs; K_ff factorized once.
class ConstrainedSystem {
 public:
  /// \brief Assemble and factorize. Throws if K_ff is singular (the constraints do not
  ///        remove the rigid-body motions) or C is not positive definite.
  ConstrainedSystem(const MaterialPoints& mp, const Mandel66& C, int64_t n_dofs,
                    std::vector<int64_t> fixed_dofs);
  /// \brief Eliminate and factorize an already assembled symmetric K (n_dofs = K.rows()),
  ///        e.g. a micropolar matrix with per-point metrics. Throws as above.
  ConstrainedSystem(Eigen::SparseMatrix<double> K, std::vector<int64_t> fixed_dofs);
  /// \brief Replace K by a matrix of the same size and sparsity pattern (same mesh, other
  ///        coefficients) and factorize it again, reusing the symbolic analysis.
  void refactorize(Eigen::SparseMatrix<double> K);
  ~ConstrainedSystem();
  ConstrainedSystem(const ConstrainedSystem&) = delete;
  ConstrainedSystem& operator=(const ConstrainedSystem&) = delete;

  /// \brief Solve K x = rhs on the free dofs with x = prescribed on the constrained dofs
  ///        (rhs and prescribed are full dof vectors; rhs at constrained dofs is ignored).
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs, const Eigen::VectorXd& prescribed) const;
  /// \brief Same with homogeneous constraints (x = 0 on the constrained dofs).
  Eigen::VectorXd solve_homogeneous(const Eigen::VectorXd& rhs) const;

  int64_t dof_count() const { return n_dofs_; }
  const std::vector<int64_t>& fixed_dofs() const { return fixed_; }
  /// \brief The full assembled K (before elimination).
  const Eigen::SparseMatrix<double>& matrix() const { return K_; }
  /// \brief Wall time of assembly plus factorization [ms] (the last one after refactorize()).
  double setup_ms() const { return setup_ms_; }

 private:
  struct Factor;
  void eliminate_and_factorize(bool analyze);
  int64_t n_dofs_;
  std::vector<int64_t> fixed_;
  std::vector<int64_t> free_;        ///< free dof ids in order
  std::vector<int64_t> free_index_;  ///< dof -> index among free dofs, -1 if constrained
  Eigen::SparseMatrix<double> K_, Kfc_;
  std::unique_ptr<Factor> factor_;
  double setup_ms_ = 0;
};

}  // namespace fem
}  // namespace grainlab
