/// \file MicropolarState.hpp
/// \brief Shared vocabulary of the micropolar (Cosserat) data-driven solver (thesis
///        chapter 6): the layout of a local state z = (eps, kappa, sigma, mu), the six
///        isotropic metric coefficients of Eqs. 6.10-6.11, and the interface of the
///        closest-point projection P_D of Algorithm 5 (step iv).
///
/// Layout of one local state (row-major components, no scaling: the Euclidean norm of
/// a block is the Frobenius norm of the non-symmetric tensor):
///   - Plane (2D, unknowns u1, u2, theta3 per node):
///       eps   = [e11, e12, e21, e22]      kappa = [k31, k32]
///       sigma = [s11, s12, s21, s22]      mu    = [m31, m32]
///   - Spatial (3D, unknowns u, theta per node): eps, kappa, sigma, mu with 9 components
///       each, row-major (11, 12, 13, 21, ..., 33).
/// A state vector is [eps, kappa, sigma, mu] in this order (12 values in 2D, 36 in 3D).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ddsolver/core/Assigner.hpp"

namespace grainlab {
namespace dd {

/// \brief Plane (2D: u1, u2, theta3) or spatial (3D: u, theta) micropolar problem.
enum class MicropolarDimension { Plane, Spatial };

/// \brief In 2D, whether the out-of-plane direction is in plane strain or plane stress.
enum class PlaneCondition { Strain, Stress };

/// \brief Sizes of the blocks of a local state.
struct MicropolarLayout {
  int strain = 4;     ///< components of eps (and of sigma)
  int curvature = 2;  ///< components of kappa (and of mu)
  /// \brief Kinematic (eps, kappa) or kinetic (sigma, mu) part.
  int half() const { return strain + curvature; }
  /// \brief Whole state (eps, kappa, sigma, mu).
  int state() const { return 2 * half(); }
  /// \brief Layout of a plane (4 + 2) or spatial (9 + 9) problem.
  static MicropolarLayout of(MicropolarDimension d) {
    return d == MicropolarDimension::Plane ? MicropolarLayout{4, 2} : MicropolarLayout{9, 9};
  }
};

/// \brief The six coefficients of the isotropic micropolar tensors (Eqs. 6.10-6.11):
///        C_ijkl = lambda d_ij d_kl + (mu + kappa) d_ik d_jl + (mu - kappa) d_il d_jk,
///        D_ijkl = alpha d_ij d_kl + (gamma + beta) d_ik d_jl + (gamma - beta) d_il d_jk.
///        Used both as the classical elastic law of a reference solution and as the
///        numerical metric of the data-driven distance (Eq. 6.9). [Pa] for lambda, mu,
///        kappa; [Pa m^2] = [N] for alpha, beta, gamma.
struct MicropolarModuli {
  double lambda = 0;
  double mu = 0;
  double kappa = 0;
  double alpha = 0;
  double beta = 0;
  double gamma = 0;
};

/// \brief Closest-point projection of Algorithm 5, step iv: for every material point,
///        the data point closest to its local state and the metric coefficients under
///        which that distance is measured (the optimal ones of Eq. 6.9 for the
///        parameter-free metric, the fixed ones otherwise).
class MicropolarAssigner : public Assigner {
 public:
  /// \brief `states`: M local states, layout().state() values each, row-major.
  ///        `ids`: on entry the previous assignment (-1 where there is none, usable as a
  ///        warm start); on exit the closest data row of each state. `metric`: on exit
  ///        the coefficients of each material point's distance. `distance`: on exit the
  ///        local squared distance |z^e - z^e*| of Eq. 6.9 of each point [Pa].
  virtual void assign(const std::vector<double>& states, std::vector<int64_t>& ids,
                      std::vector<MicropolarModuli>& metric, std::vector<double>& distance) = 0;
  /// \brief Layout of the states and data points.
  virtual MicropolarLayout layout() const = 0;
  /// \brief The data point `id` as a state vector (layout().state() values).
  virtual std::vector<double> data_point(int64_t id) const = 0;
};

}  // namespace dd
}  // namespace grainlab
