/// \file StrainPath.hpp
/// \brief A prescribed strain history of a periodic cell (docs/lab-periodic.md "Strain
///        paths"): the cell's strain at times t_0 = 0 < t_1 < ..., linear in between, so
///        that each segment is a constant rate of deformation D = (eps_k+1 - eps_k) /
///        (t_k+1 - t_k) imposed as the cell velocity gradient L = D (no spin). Read from a
///        CSV table, e.g. the strain history of one Gauss point of a finite-element solution.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "host/dem/DemTypes.hpp"

namespace grainlab {
namespace lab {

/// \brief A strain path: times [s] and strains (tensor components xx, yy, zz, yz, xz, xy,
///        extension positive, since the path's start; eps(t_0) = 0).
struct StrainPathTable {
  std::string name;                          ///< the path's name (the file's stem when read)
  std::vector<double> t;                     ///< simulated time since the path's start [s]
  std::vector<std::array<double, 6>> eps;    ///< strain at each time
};

/// \brief The most rows a strain-path table may have.
constexpr size_t kMaxStrainPathRows = 10000000;

/// \brief Read a strain-path CSV: '#' comment lines, the header
///        `t,eps_xx,eps_yy,eps_zz,eps_yz,eps_xz,eps_xy`, then at least two rows with t
///        strictly increasing from 0 and a zero strain in the first. Every refusal names
///        the file, the line and the column.
StrainPathTable read_strain_path_csv(const std::string& path);

/// \brief Format name and schema version of strain-path set files (HDF5).
constexpr const char* kStrainPathsFormat = "grainlab.strain_paths";
constexpr int64_t kStrainPathsVersion = 1;
/// \brief The most paths one strain-path set file may hold.
constexpr int64_t kMaxStrainPaths = 10000000;

/// \brief Read a strain-path set (HDF5, docs/formats/strain-path.md "Sets of paths"):
///        many paths in one file, e.g. the strain histories of every Gauss point of a
///        finite-element solution. Each path is checked by the rules of the CSV tables;
///        a refusal names the file and the path.
std::vector<StrainPathTable> read_strain_paths_hdf5(const std::string& path);

/// \brief Write a strain-path set (temporary name, then rename); names as path names
///        (1-64 letters, digits, '_', '-', '.'; unique), every table checked first.
void write_strain_paths_hdf5(const std::string& path, const std::vector<StrainPathTable>& paths);

/// \brief Write a table in the format read_strain_path_csv reads (17 significant digits,
///        atomically: temporary name, then rename).
void write_strain_path_csv(const std::string& path, const StrainPathTable& p);

/// \brief Check a table (the rules of read_strain_path_csv); `what` names it in messages.
void validate_strain_path(const StrainPathTable& p, const std::string& what);

/// \brief Velocity gradient (row-major, symmetric) of segment k (rows k, k+1) [1/s].
dem::Mat3d strain_path_rate(const StrainPathTable& p, size_t k);

/// \brief The plane of a strain probe set (docs/formats/campaign-recipe.md "Strain probes").
enum class ProbePlane {
  rendulic,   ///< axisymmetric about z: axial and radial strain, angle from radial compression
  deviatoric  ///< the deviatoric (pi) plane at constant volume: Lode angle from axial compression
};

/// \brief "rendulic" / "deviatoric" to ProbePlane; throws naming `what` and the value.
ProbePlane probe_plane(const std::string& name, const std::string& what);

/// \brief A strain probe: a straight strain increment of norm |d eps| = `magnitude` in the
///        direction `angle_deg` of `plane` (compression positive, see ProbePlane), reached
///        at t = `duration`; with `unload`, straight back to zero strain at 2 `duration`.
///        Rendulic: d eps_a = m sin(angle), d eps_r = m cos(angle) / sqrt 2 (a = z; 90 deg:
///        axial compression at zero lateral strain, 35.26 deg: isotropic compression).
///        Deviatoric: principal strains (z, x, y) = sqrt(2/3) m cos(angle - 2 pi k / 3),
///        k = 0, 1, 2 (0 deg: axial compression).
StrainPathTable strain_probe_path(std::string name, ProbePlane plane, double angle_deg, double magnitude,
                                  double duration, bool unload);

/// \brief Engine steps of each segment at time step dt: round(dt_k / dt), at least 1.
std::vector<int64_t> strain_path_steps(const StrainPathTable& p, double dt);

/// \brief Engine steps of the whole path at time step dt (strain_path_steps, summed).
int64_t strain_path_total_steps(const StrainPathTable& p, double dt);

}  // namespace lab
}  // namespace grainlab
