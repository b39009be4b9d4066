/// \file Synthetic.hpp
/// \brief Synthetic material data sets for tests and benchmarks: isotropic linear
///        elastic states on regular strain grids or at given strains, and J2
///        elastoplastic states (isotropic linear hardening, radial return) along
///        loading-unloading strain paths with free energy A and dissipation D; optional
///        Gaussian noise.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ddsolver/core/Mandel.hpp"
#include "host/io/MaterialDataSet.hpp"

namespace grainlab {
namespace dd {

/// \brief Linear elastic states sigma = C eps with the Mandel strain components
///        `components` on a regular grid of n points each over [lo[i], hi[i]] (other
///        components zero): n^components.size() rows in one trajectory "grid".
///        Columns eps_1..6, sig_1..6, A (= W(eps)), D (= 0).
io::MaterialDataSet elastic_grid_dataset(const Mat6& C, const std::vector<int>& components,
                                     const std::vector<double>& lo, const std::vector<double>& hi, int n);

/// \brief Linear elastic states at the given strains (one trajectory "points").
io::MaterialDataSet elastic_dataset_from_strains(const Mat6& C, const std::vector<Vec6>& strains);

/// \brief J2 plasticity with isotropic linear hardening.
struct J2Parameters {
  double young = 200e6;         ///< E [Pa]
  double poisson = 0.3;         ///< nu
  double yield_stress = 200e3;  ///< initial uniaxial yield stress sigma_y [Pa]
  double hardening = 20e6;      ///< isotropic hardening modulus H [Pa]
  /// \brief Throws unless E > 0, -1 < nu < 0.5, sigma_y > 0, H >= 0.
  void validate() const;
};

/// \brief A strain-driven J2 material point. Free energy A = 1/2 eps_e:C:eps_e +
///        1/2 H alpha^2; dissipation D = sigma_y alpha (exact for linear isotropic
///        hardening: dD = sigma:d eps_p - H alpha d alpha = sigma_y d alpha).
class J2MaterialPoint {
 public:
  explicit J2MaterialPoint(const J2Parameters& p);
  /// \brief Advance to total strain eps (radial return from the current state).
  void update(const Vec6& eps);
  const Vec6& strain() const { return eps_; }
  const Vec6& stress() const { return sig_; }
  const Vec6& plastic_strain() const { return eps_p_; }
  double equivalent_plastic_strain() const { return alpha_; }
  double free_energy() const;
  double dissipation() const { return p_.yield_stress * alpha_; }

 private:
  J2Parameters p_;
  Mat6 C_;
  double G_;
  Vec6 eps_ = Vec6::Zero(), sig_ = Vec6::Zero(), eps_p_ = Vec6::Zero();
  double alpha_ = 0;
};

/// \brief Columns of the J2 data sets: eps_1..6, sig_1..6, A, D, alpha, epsp_1..6.
const std::vector<std::string>& j2_columns();

/// \brief Rows (j2_columns()) of a J2 material point driven along `path` (first row: the
///        unloaded initial state).
std::vector<double> j2_rows(const J2Parameters& p, const std::vector<Vec6>& path);

/// \brief Loading-unloading strain path along `direction`: amplitude 0 -> peak in steps
///        of `step`, then back in steps of `step` while the stress along the direction
///        stays positive (unloading to zero stress) and the amplitude positive.
std::vector<Vec6> j2_cycle_path(const J2Parameters& p, const Vec6& direction, double peak, double step);

/// \brief One trajectory per peak ("cycle_<i>"), each j2_cycle_path; attributes
///        "peak" and "direction".
io::MaterialDataSet j2_cycle_dataset(const J2Parameters& p, const Vec6& direction,
                                 const std::vector<double>& peaks, double step);

/// \brief Add Gaussian noise of standard deviation relative_sd x (RMS of the column over
///        the data set) to each named column; seeded.
void add_noise(io::MaterialDataSet& ds, const std::vector<std::string>& columns, double relative_sd,
               uint64_t seed);

}  // namespace dd
}  // namespace grainlab
