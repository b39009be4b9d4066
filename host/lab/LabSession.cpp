/// \file LabSession.cpp
/// \brief LabSession (host/lab/LabSession.hpp) compiled once per enabled backend.
#include "host/lab/LabSession.hpp"

#include "host/lab/detail/LabSessionConsolidation.hpp"
#include "host/lab/detail/LabSessionCore.hpp"
#include "host/lab/detail/LabSessionPreparation.hpp"
#include "host/lab/detail/LabSessionProbe.hpp"
#include "host/lab/detail/LabSessionServo.hpp"
#include "host/lab/detail/LabSessionTriaxial.hpp"

namespace grainlab {
namespace lab {

#define GRAINLAB_LAB_SESSION_INSTANTIATE(Space) template class LabSession<Space>;
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_LAB_SESSION_INSTANTIATE)
#undef GRAINLAB_LAB_SESSION_INSTANTIATE

}  // namespace lab
}  // namespace grainlab
