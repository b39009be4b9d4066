/// \file PeriodicStrain.hpp
/// \brief Strain measures of a periodic cell against a reference cell matrix h0: the
///        deformation gradient F = h h0^-1, the small-strain tensor sym(F) - I and its
///        Mandel form, and the cell matrix as a row-major Mat3d.
#pragma once

#include <array>

#include "host/dem/DemTypes.hpp"
#include "kernels/PeriodicCell.hpp"

namespace grainlab {
namespace dem {

/// \brief Rows of the cell matrix h as a Mat3d (row-major).
Mat3d cell_matrix(const PeriodicCell& cell);

/// \brief Deformation gradient F = h h0^-1 of the cell (row-major). Throws
///        grainlab::Error when h0 is singular.
Mat3d cell_deformation_gradient(const PeriodicCell& cell, const Mat3d& h0);

/// \brief Small-strain tensor of the cell, eps = sym(F) - I with F = h h0^-1 (row-major).
Mat3d cell_strain(const PeriodicCell& cell, const Mat3d& h0);

/// \brief Mandel form (xx, yy, zz, sqrt2 yz, sqrt2 xz, sqrt2 xy) of a symmetric strain
///        tensor (row-major).
std::array<double, 6> mandel_strain(const Mat3d& e);

/// \brief Mandel strain (xx, yy, zz, sqrt2 yz, sqrt2 xz, sqrt2 xy) of the cell since `h0`.
std::array<double, 6> periodic_mandel_strain(const PeriodicCell& cell, const Mat3d& h0);

}  // namespace dem
}  // namespace grainlab
