/// \file LabPlots.hpp
/// \brief PNG plots of a lab run's standard curves from its time series: stress ratio q/p
///        and volumetric strain against axial strain for the compression stages, the
///        stress path in the p-q plane, and void ratio against pressure.
#pragma once

#include <string>
#include <vector>

#include "host/app/lab/TimeSeries.hpp"

namespace grainlab {
namespace lab {

/// \brief Write <dir>/q_over_p.png, volumetric_strain.png (for `compression_stages`,
///        skipped when none), stress_path.png and void_ratio.png (all stages but
///        `skip_stages`, e.g. pluviation). Uses the columns eps_zz, eps_v, p, q,
///        void_ratio. Returns the files written.
std::vector<std::string> write_lab_plots(const TimeSeries& series,
                                         const std::vector<std::string>& compression_stages,
                                         const std::vector<std::string>& skip_stages, const std::string& dir);

}  // namespace lab
}  // namespace grainlab
