/// \file DemEngine.cpp
/// \brief The one translation unit that compiles DemEngine: explicit instantiation for
///        every enabled backend (matched by the `extern template` in DemEngine.hpp).
#include "host/dem/DemEngine.hpp"

#include "host/dem/detail/DemEngineExport.hpp"
#include "host/dem/detail/DemEnginePeriodic.hpp"
#include "host/dem/detail/DemEngineStateIo.hpp"
#include "host/dem/detail/DemEngineStep.hpp"
#include "host/dem/detail/DemEngineUpload.hpp"
#include "host/dem/detail/DemEngineWalls.hpp"

namespace grainlab {
namespace dem {

#define GRAINLAB_DEM_ENGINE_INSTANTIATE(Space) template class DemEngine<Space>;
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_DEM_ENGINE_INSTANTIATE)
#undef GRAINLAB_DEM_ENGINE_INSTANTIATE

}  // namespace dem
}  // namespace grainlab
