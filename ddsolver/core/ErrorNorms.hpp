/// \file ErrorNorms.hpp
/// \brief Energy-weighted RMS errors of a solution against a reference (thesis
///        Eqs. 6.24-6.25 in their Cauchy form):
///          RMS_W  = ( sum_e w_e W(eps_e - eps_e^ref)   / sum_e w_e W(eps_e^ref)   )^1/2,
///          RMS_W* = ( sum_e w_e W*(sig_e - sig_e^ref)  / sum_e w_e W*(sig_e^ref)  )^1/2,
///        with W(eps) = 1/2 C eps.eps and W*(sig) = 1/2 C^-1 sig.sig for the reference
///        material's stiffness C.
#pragma once

#include <vector>

#include "ddsolver/core/Mandel.hpp"

namespace grainlab {
namespace dd {

/// \brief The two RMS errors.
struct EnergyErrors {
  double strain = 0;  ///< RMS_W
  double stress = 0;  ///< RMS_W*
};

/// \brief Errors of (eps, sig) against (eps_ref, sig_ref) with weights w and stiffness C.
EnergyErrors energy_errors(const std::vector<double>& weights, const Mat6& C, const std::vector<Vec6>& eps,
                           const std::vector<Vec6>& sig, const std::vector<Vec6>& eps_ref,
                           const std::vector<Vec6>& sig_ref);

}  // namespace dd
}  // namespace grainlab
