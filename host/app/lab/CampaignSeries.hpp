/// \file CampaignSeries.hpp
/// \brief The per-specimen time series of a campaign (docs/formats/campaign-run.md): one
///        table of named columns per specimen (strain, stress, invariants, void ratio,
///        coordination, fabric, energies, path segment) and its material-data rows, in one
///        HDF5 file "grainlab.campaign_series" version 1 (the batch files and the
///        campaign's timeseries.h5), written atomically.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/dem/DemTypes.hpp"
#include "host/io/MaterialDataSet.hpp"
#include "host/lab/PathBatch.hpp"

namespace grainlab {
namespace lab {

/// \brief Format name and schema version of campaign series files.
constexpr const char* kCampaignSeriesFormat = "grainlab.campaign_series";
constexpr int64_t kCampaignSeriesVersion = 2;

/// \brief The time-series columns of a campaign specimen, in storage order.
const std::vector<std::string>& campaign_columns();

/// \brief One specimen's rows.
struct SpecimenSeries {
  std::string name;            ///< the specimen's name (CampaignSpecimen::name)
  std::string path;            ///< its path's name
  int base = 0;                ///< its base state
  int batch = 0;               ///< the batch it ran in
  int64_t trajectory_id = 0;   ///< its index in the campaign (the material data's trajectory id)
  std::string status;          ///< "completed" or "running"
  io::Attributes attributes;   ///< the path's attributes (CampaignPath::attributes)
  std::vector<double> values;    ///< rows x campaign_columns(), row-major
  std::vector<double> material;  ///< rows x material columns, row-major (empty: none)
  /// \brief Rows of the time series.
  size_t rows() const { return values.size() / campaign_columns().size(); }
};

/// \brief The specimens of a file, with the material data's column names.
struct CampaignSeries {
  std::vector<std::string> material_columns;
  std::vector<SpecimenSeries> specimens;
};

/// \brief The row of campaign_columns() of one sample: the cell-path row and the specimen's
///        energies at the same step.
std::vector<double> campaign_row(const PathRow& row, const dem::DemEnergyReport& energy);

/// \brief Write `series` to `path` (temporary name, then rename).
void write_campaign_series(const std::string& path, const CampaignSeries& series);

/// \brief Read a file of write_campaign_series; throws naming the file when it is not a
///        campaign series of this schema version or its shapes disagree.
CampaignSeries read_campaign_series(const std::string& path);

}  // namespace lab
}  // namespace grainlab
