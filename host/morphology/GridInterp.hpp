/// \file GridInterp.hpp
/// \brief Host-side use of the device interpolation: a LevelSetHeader for a grid.
#pragma once

#include <cstdint>

#include "host/morphology/LevelSetGrain.hpp"
#include "kernels/LevelSetInterp.hpp"

namespace grainlab {
namespace morphology {

/// \brief Device header of a grid whose values start at `offset` in a concatenated array.
inline LevelSetHeader make_level_set_header(const GridGeometry& grid, int64_t offset = 0) {
  LevelSetHeader h{};
  for (int a = 0; a < 3; ++a) {
    h.origin[a] = grid.origin[a];
    h.dims[a] = grid.dims[a];
  }
  h.h = grid.spacing;
  h.inv_h = 1.0 / grid.spacing;
  h.offset = offset;
  return h;
}

}  // namespace morphology
}  // namespace grainlab
