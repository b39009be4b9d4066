/// \file StrainPath.hpp
/// \brief A prescribed history of a periodic cell (docs/lab-periodic.md "Strain and mixed paths"):
///        the cell's strain, or for chosen components its stress, at times t_0 = 0 < t_1
///        < ..., linear in between. Strain-controlled components follow a constant rate
///        of deformation per segment, D = (eps_k+1 - eps_k) / (t_k+1 - t_k), imposed as
///        the cell velocity gradient (no spin); stress-controlled components are servoed
///        to the start stress plus the table's change (mixed control, PeriodicServo.hpp).
///        Read from a CSV table, e.g. the history of one Gauss point of a finite-element
///        solution.
#pragma once

#include <array>
#include <cstdint>
#include <cstddef>
#include <string>
#include <vector>

#include "host/dem/DemTypes.hpp"

namespace grainlab {
namespace lab {

/// \brief A strain path with optional stress-controlled components: times [s] and, per
///        tensor component (order xx, yy, zz, yz, xz, xy), the strain since the path's
///        start (extension positive) or, where `stress` is set, the change of the cell's
///        stress since the path's start [Pa] (tension positive); both zero at t_0.
struct StrainPathTable {
  std::string name;                        ///< the path's name (the file's stem when read)
  std::vector<double> t;                   ///< simulated time since the path's start [s]
  std::vector<std::array<double, 6>> eps;  ///< strain at each time (strain-controlled components)
  /// \brief Per component, 1 when it is stress-controlled (the column is `sig_..`).
  std::array<uint8_t, 6> stress{};
  /// \brief Stress change at each time [Pa] (stress-controlled components; empty when none).
  std::vector<std::array<double, 6>> sig;
  /// \brief Per row (empty: none), 1 where the segment that ends at this row is a settle
  ///        segment: a hold (the row repeats the row before) that ends as soon as the
  ///        specimen meets the equilibrium criteria, or at the latest after t_k - t_k-1
  ///        (PathBatch::set_equilibrium). The first row is 0.
  std::vector<uint8_t> settle;
  /// \brief Whether any component is stress-controlled.
  bool mixed() const {
    for (uint8_t c : stress)
      if (c) return true;
    return false;
  }
  /// \brief Whether segment k (rows k, k + 1) is a settle segment.
  bool settles(size_t k) const { return k + 1 < settle.size() && settle[k + 1] != 0; }
};

/// \brief Largest |stress change| of a path table [Pa].
constexpr double kMaxPathStress = 1e9;

/// \brief The most rows a strain-path table may have.
constexpr size_t kMaxStrainPathRows = 10000000;

/// \brief Read a strain-path CSV (docs/formats/strain-path.md): '#' comment lines, the
///        header `t` and the six components xx, yy, zz, yz, xz, xy in this order, each as
///        `eps_..` (strain-controlled) or `sig_..` (stress-controlled), optionally a last
///        column `settle` (0 or 1), then at least two rows with t strictly increasing from
///        0 and zeros in the first. Every refusal
///        names the file, the line and the column.
StrainPathTable read_strain_path_csv(const std::string& path);

/// \brief Format name and schema version of strain-path set files (HDF5).
constexpr const char* kStrainPathsFormat = "grainlab.strain_paths";
constexpr int64_t kStrainPathsVersion = 3;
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

/// \brief Check that a (valid) table suits a wall box: its yz, xz, xy columns are zero,
///        strain or stress (six walls neither shear nor hold a shear stress: a box ignores
///        them); `what` names it in messages.
void validate_box_path(const StrainPathTable& p, const std::string& what);

/// \brief Velocity gradient (row-major, symmetric) of the strain-controlled components of
///        segment k (rows k, k+1) [1/s]; zero in the stress-controlled ones.
dem::Mat3d strain_path_rate(const StrainPathTable& p, size_t k);

/// \brief The plane of a strain probe set (docs/formats/campaign-recipe.md "Strain probes").
enum class ProbePlane {
  rendulic,   ///< axisymmetric about z: axial and radial strain, angle from radial compression
  deviatoric  ///< the deviatoric (pi) plane at constant volume: Lode angle from axial compression
};

/// \brief "rendulic" / "deviatoric" to ProbePlane; throws naming `what` and the value.
ProbePlane probe_plane(const std::string& name, const std::string& what);

/// \brief What a probe set prescribes (docs/formats/campaign-recipe.md "Probes").
enum class ProbeControl {
  strain,  ///< a strain increment (every component strain-controlled)
  stress   ///< a stress increment (every component stress-controlled, shear stresses held)
};

/// \brief "strain" / "stress" to ProbeControl; throws naming `what` and the value.
ProbeControl probe_control(const std::string& name, const std::string& what);

/// \brief A probe: a straight increment of norm `magnitude` (strain, or stress in Pa) in
///        the direction `angle_deg` of `plane` (compression positive, see ProbePlane),
///        reached at t = `duration`; with `unload`, straight back to the start at
///        2 `duration`. Rendulic: d_a = m sin(angle), d_r = m cos(angle) / sqrt 2 (a = z;
///        strain probes: 90 deg is axial compression at zero lateral strain, 35.26 deg
///        isotropic compression; stress probes: 90 deg axial loading at constant lateral
///        stress, 35.26 deg isotropic loading). Deviatoric: principal values (z, x, y) =
///        sqrt(2/3) m cos(angle - 2 pi k / 3), k = 0, 1, 2 (0 deg: axial compression) at
///        constant volume (strain) or constant mean stress (stress). Stress probes servo
///        all six stress components: the shear stresses stay at their start values.
///        With `settle` > 0 the probe settles (a settle segment of at most `settle` s)
///        after its loading and after its unloading.
StrainPathTable probe_path(std::string name, ProbeControl control, ProbePlane plane, double angle_deg,
                           double magnitude, double duration, bool unload, double settle = 0.0);

/// \brief Engine steps of each segment at time step dt: round(dt_k / dt), at least 1.
std::vector<int64_t> strain_path_steps(const StrainPathTable& p, double dt);

/// \brief Engine steps of the whole path at time step dt (strain_path_steps, summed).
int64_t strain_path_total_steps(const StrainPathTable& p, double dt);

}  // namespace lab
}  // namespace grainlab
