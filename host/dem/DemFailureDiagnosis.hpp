/// \file DemFailureDiagnosis.hpp
/// \brief Host-side diagnosis of a failed DEM state (after DemEngine::check_failure's
///        device scan found one): which grains, how far past the bound, the time step
///        against the stability limit; and the validation of the failure-check settings.
#pragma once

#include <climits>
#include <cstdint>
#include <vector>

#include "host/dem/DemTypes.hpp"

namespace grainlab {
namespace dem {

/// \brief Host copies of what the diagnosis reads: the scan result (FailureScanValue)
///        and the engine's grain state, laws and clock.
struct DemFailureEvidence {
  // FailureScanValue of the device scan.
  int nonfinite_grain = INT_MAX;  ///< INT_MAX: none
  double step_ratio = 0;          ///< largest motion per step / bounding radius
  int step_grain = -1;            ///< where step_ratio occurs
  double overlap_ratio = 0;       ///< largest penetration / smaller bounding radius
  int overlap_first = -1;         ///< overlap: the grain of the worst pair or wall pair
  int overlap_second = -1;        ///< overlap: the second grain of the pair (-1: a wall pair)
  // Grain state, n_grains rows (row-major: 3 columns, orientation 4).
  int n_grains = 0;
  std::vector<double> position, orientation, velocity, angular_velocity, mass, radius;
  std::vector<int32_t> specimen, material;
  // Contact laws: normal stiffness kn of law table entry material_a * n_materials + material_b.
  int n_materials = 0;
  std::vector<double> law_kn;
  // Clock and settings.
  int64_t steps = 0;
  double time = 0, dt = 0;
  DemConfig config;
};

/// \brief Throw DemFailure naming the step, time, cause, the offending grains (at most
///        five listed, with their specimens) and the time step against the stability
///        limit sqrt(m_min / k_n) of the listed grains.
[[noreturn]] void throw_dem_failure(const DemFailureEvidence& e);

/// \brief Throw grainlab::Error naming the key when the failure-check settings (or the
///        periodic wrap interval) are invalid.
void validate_dem_failure_config(const DemConfig& c);

}  // namespace dem
}  // namespace grainlab
