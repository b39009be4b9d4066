/// \file MicropolarData.hpp
/// \brief Micropolar material data: the data points as local states (layout of
///        MicropolarState.hpp), read from a material data set by column name
///        (docs/formats/material-dataset.md, "Micropolar columns"), and the synthetic
///        uniform grids of the plate benchmark (thesis 6.3.2): the 6-dimensional
///        plane-stress hypercube (sigma11, sigma12, sigma21, sigma22, mu31, mu32) with
///        the conjugate strains and curvatures of the isotropic micropolar law.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ddsolver/core/History.hpp"
#include "ddsolver/micropolar/MicropolarState.hpp"
#include "host/io/MaterialDataSet.hpp"

namespace grainlab {
namespace dd {

/// \brief Data points as local states [eps, kappa, sigma, mu], row-major.
struct MicropolarDataPoints {
  MicropolarDimension dimension = MicropolarDimension::Plane;
  int64_t n = 0;
  std::vector<double> values;  ///< n x layout().state()
  /// \brief Layout of one point.
  MicropolarLayout layout() const { return MicropolarLayout::of(dimension); }
  /// \brief Pointer to the state of point i.
  const double* point(int64_t i) const { return &values[static_cast<size_t>(i * layout().state())]; }
  /// \brief Throws naming `where` when there is no point, values is not n whole states,
  ///        or a value is not finite (names the row and the component).
  void validate(const std::string& where) const;
};

/// \brief Column-name prefixes of the four tensors; a column is "<prefix>_<ij>" with
///        ij in 11..33 (row-major, unscaled). Defaults: the reserved micropolar names.
struct MicropolarColumnNames {
  std::string strain = "gam";     ///< non-symmetric strain eps_ij = u_i,j + e_ijk theta_k
  std::string curvature = "kap";  ///< curvature kappa_ij = theta_i,j [1/m]
  std::string stress = "tau";     ///< non-symmetric stress sigma_ij [Pa]
  std::string couple = "mu";      ///< couple stress mu_ij [Pa m]
};

/// \brief The state columns in layout order: 2D gam_11, gam_12, gam_21, gam_22, kap_31,
///        kap_32, tau_11, ..., mu_32 (12); 3D all nine components of each (36).
std::vector<std::string> micropolar_columns(MicropolarDimension dimension,
                                            const MicropolarColumnNames& names = {});

/// \brief Every row of every trajectory as one data point. Throws naming `where` and
///        the missing column (and saying so when the set holds Cauchy columns only).
MicropolarDataPoints gather_micropolar_points(const io::MaterialDataSet& ds, MicropolarDimension dimension,
                                              const std::string& where,
                                              const MicropolarColumnNames& names = {});

/// \brief Free energy and dissipation of every data point for the energy history: the
///        columns history.free_energy_column, history.dissipation_column in the row order of
///        gather_micropolar_points. Throws naming `where` and every missing column.
void gather_energy_columns(const io::MaterialDataSet& ds, const HistorySpec& history, const std::string& where,
                           std::vector<double>& A, std::vector<double>& D);

/// \brief Internal variables of every data point for the internal-variable history: the
///        columns of history.groups (group by group) in the row order of
///        gather_micropolar_points (q, `nq` per point), the spec weight of each component
///        (`weights`, <= 0: the assigner's default) and the mean of the first rows of all
///        trajectories (`initial`, the unloaded state every material point starts from).
///        Throws naming `where` and the group of a missing column, or an empty group.
void gather_internal_variables(const io::MaterialDataSet& ds, const HistorySpec& history,
                               const std::string& where, int& nq, std::vector<double>& q,
                               std::vector<double>& weights, std::vector<double>& initial);

/// \brief A material data set (one trajectory "grid") holding the points.
io::MaterialDataSet micropolar_dataset(const MicropolarDataPoints& points,
                                   const MicropolarColumnNames& names = {});

/// \brief Uniform grid over the plane-stress subspace of the plate benchmark.
struct MicropolarPlaneGrid {
  std::array<double, 6> lo{};  ///< lower corner (sigma11, sigma12, sigma21, sigma22 [Pa], mu31, mu32 [Pa m])
  std::array<double, 6> hi{};  ///< upper corner
  int n = 2;                   ///< points per dimension (n^6 points; n = 1: the box centre)
};

/// \brief The n^6 grid points (sigma, mu) with eps = C^-1 sigma, kappa = D^-1 mu of the
///        isotropic law with `moduli` (2D, `plane` condition). Grid order: sigma11 fastest.
MicropolarDataPoints micropolar_plane_grid_points(const MicropolarModuli& moduli, PlaneCondition plane,
                                                  const MicropolarPlaneGrid& grid);

}  // namespace dd
}  // namespace grainlab
