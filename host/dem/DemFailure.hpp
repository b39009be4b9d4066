/// \file DemFailure.hpp
/// \brief The error a DEM run stops with when its state blows up (non-finite values,
///        runaway velocities, overlaps beyond a bound), with the grains, the step and a
///        probable cause.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dem {

/// \brief What DemEngine::check_failure found.
enum class DemFailureCause {
  NonFinite,  ///< a position, orientation, velocity or angular velocity is NaN or infinite
  Runaway,    ///< a grain moves more than config.max_step_fraction x its bounding radius in one step
  Overlap,    ///< a node penetrates deeper than config.max_penetration_fraction x the smaller radius
};

/// \brief A grain involved in a failure: its index in the batch and its specimen.
struct DemFailureGrain {
  int grain = -1;
  int specimen = -1;
};

/// \brief Thrown by DemEngine::step() (every config.check_interval steps) when the state
///        is no longer physical. what() names the step, the time, the grains (with their
///        specimens), the cause and a hint (time step against the stability limit).
class DemFailure : public NumericalFailure {
 public:
  DemFailure(DemFailureCause cause, int64_t step, double time, std::vector<DemFailureGrain> grains,
             const std::string& message)
      : NumericalFailure(message), cause_(cause), step_(step), time_(time), grains_(std::move(grains)) {}
  /// \brief What was detected.
  DemFailureCause cause() const { return cause_; }
  /// \brief Steps taken when the failure was detected.
  int64_t step() const { return step_; }
  /// \brief Simulated time when the failure was detected [s].
  double time() const { return time_; }
  /// \brief The offending grains (the worst first; a pair names both of its grains).
  const std::vector<DemFailureGrain>& grains() const { return grains_; }

 private:
  DemFailureCause cause_;
  int64_t step_;
  double time_;
  std::vector<DemFailureGrain> grains_;
};

}  // namespace dem
}  // namespace grainlab
