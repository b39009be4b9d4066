/// \file TriaxialSummary.hpp
/// \brief Key figures of a triaxial compression curve: peak and end-of-test friction
///        angles, contraction and dilation, dilatancy angle; and the one-paragraph summary
///        `grainlab run` prints. Compression-positive inputs (geotechnical convention).
#pragma once

#include <string>
#include <vector>

namespace grainlab {
namespace lab {

/// \brief One triaxial curve, compression positive: axial strain eps_a, volumetric strain
///        eps_v (> 0: contraction), axial and radial stresses sigma_a >= sigma_r > 0 [Pa].
struct TriaxialCurve {
  std::vector<double> eps_a, eps_v, sigma_a, sigma_r;
};

/// \brief What summarize_triaxial() found. Angles in degrees.
struct TriaxialFigures {
  double peak_stress_ratio = 0;        ///< max q/p
  double peak_axial_strain = 0;        ///< eps_a at the peak
  double peak_friction_angle = 0;      ///< asin((s_a - s_r)/(s_a + s_r)) at the peak
  double end_stress_ratio = 0;         ///< mean q/p over the last 10% of the axial-strain range
  double end_friction_angle = 0;       ///< from the mean principal stress ratio over that range
  double max_contraction = 0;          ///< max eps_v (>= 0)
  double max_contraction_strain = 0;   ///< eps_a where it occurs
  double final_volumetric_strain = 0;  ///< eps_v at the end (< 0: net dilation)
  double max_dilatancy_angle = 0;      ///< max over windows of asin(s / (s - 2)), s = d eps_v / d eps_a
  double dilatancy_window = 0;         ///< axial-strain width of the slope windows
  bool has_peak = false;               ///< peak q/p exceeds the end value by more than 2% (relative)
  bool dilates = false;                ///< eps_v falls by more than 0.1% (absolute) after its maximum
};

/// \brief Figures of `curve` (at least 3 points, eps_a increasing overall). Slopes are
///        least-squares fits over windows of `window` axial strain (0: 1/20 of the range).
TriaxialFigures summarize_triaxial(const TriaxialCurve& curve, double window = 0);

/// \brief One paragraph in words (peak friction angle, end angle, contraction, dilatancy).
std::string describe_triaxial(const TriaxialFigures& f, double confining_pressure);

}  // namespace lab
}  // namespace grainlab
