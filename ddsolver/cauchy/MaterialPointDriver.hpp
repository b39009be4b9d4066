/// \file MaterialPointDriver.hpp
/// \brief Data-driven material-point simulation (thesis Eq. 4.21): an imposed strain
///        (or stress) path navigates the data sets; at every step the data point
///        closest to the imposed state among those admissible from the previous one
///        (history parametrization) is selected.
#pragma once

#include <string>
#include <vector>

#include "ddsolver/cauchy/DataAssigner.hpp"

namespace grainlab {
namespace dd {

/// \brief Which part of the state the path imposes.
enum class DrivingMode { Strain, Stress };

/// \brief One step of the material-point path.
struct DriverStep {
  Vec6 imposed = Vec6::Zero();  ///< imposed strain or stress
  int64_t data_id = -1;         ///< selected data point
  int trajectory = -1;          ///< its trajectory
  int64_t row = -1;             ///< its row
  Vec6 eps = Vec6::Zero();      ///< strain of the selected point
  Vec6 sig = Vec6::Zero();      ///< stress of the selected point [Pa]
  double distance = 0;          ///< distance in the imposed part, |C^1/2 d_eps| or |C^-1/2 d_sig| [sqrt(Pa)]
  double A = 0;                 ///< free energy of the selected point (energy data)
  double D = 0;                 ///< dissipation column of the selected point
  double dD = 0;                ///< Eq. 4.15 increment from the previous step
  double D_accumulated = 0;     ///< sum of the increments
};

/// \brief Piecewise-linear path direction * a with a going 0 -> peak -> end in steps of
///        `step` (the first point is the first step, not 0).
std::vector<Vec6> linear_cycle_path(const Vec6& direction, double peak, double end, double step);

/// \brief Drive one material point along `path` through the data of `assigner` (built
///        with StateCoordinates::Strain for strain driving, Stress for stress driving).
std::vector<DriverStep> drive_material_point(DataAssigner& assigner, const Metric& metric, DrivingMode mode,
                                             const std::vector<Vec6>& path);

}  // namespace dd
}  // namespace grainlab
