/// \file MaterialRows.hpp
/// \brief Rows of a material data set (host/io/MaterialDataSet.hpp, schema version 1)
///        from homogenized DEM states: the DEM column list and the row builder. Strain
///        is given by the caller (it comes from the boundary: walls or periodic cell).
///        Columns: docs/formats/material-dataset.md ("DEM columns").
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "host/homog/MicroState.hpp"
#include "host/io/MaterialDataSet.hpp"

namespace grainlab {
namespace homog {

/// \brief Column names of a DEM material data set row, in storage order: eps_1..6,
///        sig_1..6 (Mandel), A, D, dD, void_ratio, packing_fraction, fabric_n_1..6,
///        fabric_fn_1..6, fabric_ft_1..6 (Mandel), Z, Z_m, p, q, mean_fn, force_scale,
///        sliding_fraction, mobilized_friction, strong_fraction, mu_11..mu_33 (couple
///        stress, boundary form Eq. 6.34) and mucg_11..mucg_33 (coarse-grained body form
///        Eq. 2.37), row-major, unscaled; with `kinematics` also gam_11..gam_33 (kinematic
///        strain, Eq. 6.35), kap_11..kap_33 (curvature, Eq. 6.36) and tau_11..tau_33 (the
///        full, non-symmetric Love-Weber stress), row-major: with mu_* the four tensors the
///        micropolar solver reads (ddsolver/micropolar/MicropolarData.hpp).
const std::vector<std::string>& dem_material_columns(bool kinematics = false);

/// \brief One row (dem_material_columns(state.kinematics) order) from a homogenized state and the
///        caller's strain (Mandel, extension positive). Throws grainlab::Error naming the
///        region and the column when a value is not finite (e.g. a region without grains).
std::vector<double> dem_material_row(const MicroState& state, const std::array<double, 6>& strain_mandel);

/// \brief Append one row per state (strains[k] for states[k]) to trajectory `trajectory`
///        of the data set at `path`, creating the file (columns
///        dem_material_columns(states[0].kinematics), `provenance`) when it does not exist;
///        all states must agree on `kinematics`. Returns the trajectory's row count.
int64_t append_dem_material_rows(const std::string& path, const std::string& trajectory,
                                 const std::vector<MicroState>& states,
                                 const std::vector<std::array<double, 6>>& strains,
                                 const io::Attributes& trajectory_attributes = {},
                                 const io::Attributes& provenance = {});

}  // namespace homog
}  // namespace grainlab
