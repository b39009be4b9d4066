/// \file CampaignOutputs.hpp
/// \brief The result files of a campaign run folder (docs/formats/campaign-run.md), made
///        from the series of its finished specimens: timeseries.h5 and timeseries.csv,
///        material_data.h5 (one trajectory per specimen), summary.csv and summary.json,
///        and the overlaid plots of all paths (plots/*.png). Rewritten, each file
///        atomically, whenever a batch ends.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/app/lab/CampaignSeries.hpp"
#include "host/io/MaterialDataSet.hpp"

namespace grainlab {
namespace lab {

/// \brief What to write.
struct CampaignOutputOptions {
  bool plots = true;                 ///< plots/stress_path.png, deviatoric_response.png, volumetric_strain.png
  bool material_data = true;         ///< material_data.h5
  io::Attributes provenance;         ///< the material data's provenance
};

/// \brief The summary of one specimen (a summary.json entry and a summary.csv line):
///        identity, status, rows, steps, and its final and peak state.
nlohmann::json specimen_summary(const SpecimenSeries& s);

/// \brief Write the result files of `series` into `dir`; returns the files written
///        (relative to `dir`).
std::vector<std::string> write_campaign_outputs(const std::string& dir, const CampaignSeries& series,
                                                const CampaignOutputOptions& options);

}  // namespace lab
}  // namespace grainlab
