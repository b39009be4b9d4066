/// \file History.hpp
/// \brief History parametrizations of the local data sets (thesis section 4.4):
///        energy-based (phase space augmented with free energy A and dissipation D,
///        admissibility by the discrete Clausius-Planck inequality, Eq. 4.15) and
///        internal-variable based (state variables q appended to the search
///        coordinates, Eq. 4.17, with Frobenius norms per group).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "ddsolver/core/Mandel.hpp"

namespace grainlab {
namespace dd {

/// \brief Which history parametrization restricts the local data sets D_{e,k+1}.
enum class HistoryMode { None, Energy, InternalVariables };

/// \brief "none", "energy", "internal_variables".
const char* history_mode_name(HistoryMode m);
/// \brief Parse a mode name; throws naming the known ones.
HistoryMode parse_history_mode(const std::string& name);

/// \brief A group of internal-variable columns (a tensor in Mandel notation, a scalar
///        such as the void ratio, ...) and its weight: the group contributes
///        weight^2 |q - q'|^2 to the squared search distance, |.| the Euclidean norm of the
///        columns = the Frobenius norm of a Mandel tensor. weight <= 0 means the default
///        sqrt(metric scale) [sqrt(Pa)], which prices a unit change of q like a unit strain.
struct InternalVariableGroup {
  std::string name;
  std::vector<std::string> columns;
  double weight = 0;
};

/// \brief History parametrization and its parameters.
struct HistorySpec {
  HistoryMode mode = HistoryMode::None;
  /// Energy-based: data columns of the free energy density and the accumulated
  /// dissipation density [Pa = J/m^3].
  std::string free_energy_column = "A";
  std::string dissipation_column = "D";
  /// Energy-based: a candidate is admissible if its dissipation increment (Eq. 4.15)
  /// from the material point's converged state is >= -(abs_tol + rel_tol * scale), scale
  /// = |sigma_mean : d_eps| + |dA| (the magnitude of the two terms of Eq. 4.15).
  double dissipation_rel_tol = 1e-3;
  double dissipation_abs_tol = 0;
  /// Energy-based: also require that the data's accumulated dissipation column does not
  /// decrease (D_y >= D_k within the tolerances): Eq. 4.15 alone admits a return to a
  /// less dissipated state (e.g. the virgin state) whenever that releases free energy.
  bool monotone_dissipation_column = true;
  /// Energy-based: weight w of the dissipation coordinate appended to the search space,
  /// w D / sqrt(metric scale) [sqrt(Pa)]; 0 omits it (admissibility filter only). The
  /// free energy enters through the admissibility (Eq. 4.15) only: as a search
  /// coordinate it favours thermodynamically admissible shortcuts (jumps onto the
  /// unloading branch of a higher peak, which has a lower free energy).
  double energy_weight = 1.0;
  /// Internal-variable groups (mode InternalVariables).
  std::vector<InternalVariableGroup> groups;
};

/// \brief The converged state of a material point that restricts its next data set:
///        strain, stress, free energy and data dissipation of the assigned data point,
///        dissipation accumulated by Eq. 4.15 along the path, internal variables.
struct HistoryState {
  Vec6 eps = Vec6::Zero();
  Vec6 sig = Vec6::Zero();
  double A = 0;
  double D = 0;              ///< dissipation column of the assigned data point
  double D_accumulated = 0;  ///< sum of Eq. 4.15 increments along the path
  std::vector<double> q;
};

/// \brief Dissipation increment of Eq. 4.15 from state (eps0, sig0, A0) to (eps1, sig1, A1):
///        (sig0 + sig1)/2 : (eps1 - eps0) - (A1 - A0) [Pa].
inline double dissipation_increment(const Vec6& eps0, const Vec6& sig0, double A0, const Vec6& eps1,
                                    const Vec6& sig1, double A1) {
  return 0.5 * (sig0 + sig1).dot(eps1 - eps0) - (A1 - A0);
}

/// \brief The admissibility rule of dissipation_admissible() given the work term
///        `work` of the transition (Eq. 4.15: (sig0 + sig1)/2 : (eps1 - eps0); micropolar
///        Eq. 6.31 adds (mu0 + mu1)/2 : (kappa1 - kappa0)) and the free energies and
///        dissipation columns of both states: work - (A1 - A0) >= -(abs_tol + rel_tol
///        (|work| + |A1 - A0|)) and, with h.monotone_dissipation_column, D1 >= D0 - (abs_tol +
///        rel_tol |D0|).
inline bool dissipation_admissible_work(const HistorySpec& h, double work, double A0, double D0, double A1,
                                        double D1) {
  const double dA = A1 - A0;
  const double tol = h.dissipation_abs_tol + h.dissipation_rel_tol * (std::abs(work) + std::abs(dA));
  if (work - dA < -tol) return false;
  return !h.monotone_dissipation_column ||
         D1 >= D0 - (h.dissipation_abs_tol + h.dissipation_rel_tol * std::abs(D0));
}

/// \brief Whether the transition from (eps0, sig0, A0, D0) to data point (eps1, sig1, A1, D1)
///        is admissible within the tolerances of `h`: Eq. 4.15, and, with
///        h.monotone_dissipation_column, D1 >= D0 - (abs_tol + rel_tol |D0|).
inline bool dissipation_admissible(const HistorySpec& h, const Vec6& eps0, const Vec6& sig0, double A0,
                                   double D0, const Vec6& eps1, const Vec6& sig1, double A1, double D1) {
  return dissipation_admissible_work(h, 0.5 * (sig0 + sig1).dot(eps1 - eps0), A0, D0, A1, D1);
}

}  // namespace dd
}  // namespace grainlab
