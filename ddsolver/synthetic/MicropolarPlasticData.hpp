/// \file MicropolarPlasticData.hpp
/// \brief Synthetic dissipative micropolar data for the energy history (thesis section
///        6.4): a 1D elastoplastic law with linear isotropic hardening embedded in the plane
///        micropolar phase space as uniaxial stress sigma11 (all other strain, curvature,
///        stress and couple-stress components zero), with the free energy A and the
///        dissipation D of every state computed exactly from the law.
#pragma once

#include "host/io/MaterialDataSet.hpp"

namespace grainlab {
namespace dd {

/// \brief The law and its data, in the form of the Cauchy J2 cycles (Synthetic.hpp): the
///        virgin loading curve and elastic unloading branches from some of its points.
///        States: e11 = i de (i in [strain_lo, strain_hi]), plastic strain ep = j dep (j in
///        [0, plastic_levels]), dep = de E / (E + H), sigma11 = E (e11 - ep) with
///        |sigma11| <= sigma_y + H ep. Level j = 0 and every branch_every-th level hold all such
///        states (the virgin elastic branch; the unloading branch from the hardening point of
///        that level, down to compressive yield); the other levels only their hardening point
///        sigma11 = sigma_y + H ep. A = E (e11 - ep)^2 / 2 + H ep^2 / 2, D = sigma_y ep (the
///        dissipation of the flow rule; the hardening work is stored in A). With sigma_y / E a
///        multiple of de, the hardening branch e11 = sigma_y / E + j de holds a data point at
///        every strain step. Sparse branches keep the data unambiguous under strain steps:
///        with a branch at every level, a strain increment is matched equally well by plastic
///        flow to a neighbouring branch (thermodynamically admissible, Eq. 6.31 >= 0).
struct MicropolarPlasticLaw {
  double young = 2e9;         ///< E [Pa]
  double yield_stress = 2e6;  ///< initial yield stress sigma_y [Pa]
  double hardening = 0.5e9;   ///< linear isotropic hardening modulus H [Pa]
  double strain_step = 1e-4;  ///< de
  int strain_lo = -10;        ///< lowest e11 / de
  int strain_hi = 20;         ///< highest e11 / de
  int plastic_levels = 10;    ///< highest ep / dep
  int branch_every = 5;       ///< levels with an elastic branch: 0, m, 2m, ... (m = 1: all)
};

/// \brief Plastic strain increment per strain step on the hardening branch, de E / (E + H).
double plastic_strain_step(const MicropolarPlasticLaw& law);

/// \brief The data set: one trajectory "grid" with the plane micropolar columns
///        (micropolar_columns) plus "A", "D" and "ep"; provenance records the law. Throws
///        for E <= 0, sigma_y <= 0, H < 0, de <= 0, an empty strain range, negative levels or
///        branch_every < 1.
io::MaterialDataSet micropolar_plastic_dataset(const MicropolarPlasticLaw& law);

}  // namespace dd
}  // namespace grainlab
