/// \file CellResponse.hpp
/// \brief What the control of periodic cells measures, for every specimen of an engine in
///        one batched device reduction (kernels/CellResponse.hpp): the Love-Weber stress of
///        each cell and, when asked, the affine (Voigt) stiffness and viscosity of its
///        contact network (CellStiffness, host/dem/PeriodicServo.hpp). One copy of a few
///        values per specimen to the host, whatever the number of grains. Compiled once
///        per enabled backend in host/dem/CellResponse.cpp (`extern template` below).
#pragma once

#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/dem/PeriodicServo.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace dem {

/// \brief The measures of one periodic cell.
struct CellResponse {
  /// \brief Love-Weber stress (1/V) sum f (x) l over the contacts whose first grain is in
  ///        the specimen (f on the first grain, l its branch vector to the second grain's
  ///        image), row-major [Pa], tension positive; V = det h.
  Mat3d stress{};
  CellStiffness stiffness;  ///< filled when asked for (contacts counted always)
};

/// \brief CellResponse of every specimen of `engine` at its last force evaluation (one
///        reduction; `with_stiffness` adds the 72 stiffness sums per specimen). A specimen
///        that is not periodic gets zeros.
template <class ExecSpace>
std::vector<CellResponse> cell_response(const DemEngine<ExecSpace>& engine, bool with_stiffness);

#define GRAINLAB_CELL_RESPONSE_EXTERN(Space) \
  extern template std::vector<CellResponse> cell_response<Space>(const DemEngine<Space>&, bool);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_CELL_RESPONSE_EXTERN)
#undef GRAINLAB_CELL_RESPONSE_EXTERN

}  // namespace dem
}  // namespace grainlab
