/// \file LabValidate.hpp
/// \brief Parameter checks of the lab stages, before anything runs.
#pragma once

#include <string>

#include "host/lab/LabStages.hpp"
#include "host/lab/Preparation.hpp"

namespace grainlab {
namespace lab {

/// \name Plausible ranges of the physical inputs (docs/formats/lab-recipe.md "Ranges"):
///        values outside them are refused with the range in the message, before they can
///        overflow a step count or end in an unrelated failure.
/// @{
constexpr double kDensityRange[2] = {1.0, 1.0e5};        ///< grain density [kg/m^3]
constexpr double kStiffnessRange[2] = {1.0e-6, 1.0e12};  ///< contact stiffness kn [N/m] (kt: [0, max])
constexpr double kDtRange[2] = {1.0e-12, 1.0};           ///< a given time step [s] (0: automatic)
constexpr double kMaxPressure = 1.0e10;                  ///< pressures and stress magnitudes [Pa]
constexpr double kMaxLength = 1.0e3;                     ///< box sides, widths, drop heights [m]
constexpr double kMaxTime = 1.0e3;                       ///< simulated durations (hold, max_time) [s]
constexpr double kMaxFriction = 10.0;                    ///< friction coefficients
constexpr double kMaxDamping = 1.0e9;                    ///< damping rates [1/s]
constexpr double kMaxGravity = 1.0e4;                    ///< gravity [m/s^2]
constexpr double kMaxRate = 1.0e9;                       ///< pluviation rate [grains/s]
/// @}

/// \brief Throw grainlab::Error "lab stage 'NAME' (TYPE): KEY = VALUE ...; allowed: RANGE"
///        for the first parameter of `stage` out of its range (negative pressure,
///        friction < 0, axial_strain outside (0, 1), inertial_number <= 0, ...).
void validate_stage(const Stage& stage, const std::string& name);

/// \brief Throw grainlab::Error naming the key when the grain material is out of range
///        (density, kn <= 0, kt < 0, friction mu < 0, restitution outside (0, 1]).
void validate_lab_inputs(const LabInputs& inputs);

/// \brief "insert", "pluviate", "consolidate", "triaxial", "probe", "hold", "simple_shear".
std::string stage_type_name(const Stage& stage);

}  // namespace lab
}  // namespace grainlab
