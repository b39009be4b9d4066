/// \file LabValidate.hpp
/// \brief Parameter checks of the lab stages, before anything runs.
#pragma once

#include <string>

#include "host/lab/LabStages.hpp"
#include "host/lab/Preparation.hpp"

namespace grainlab {
namespace lab {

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
