/// \file CampaignCommand.hpp
/// \brief Registration of `grainlab campaign RECIPE`: many strain paths of periodic cells
///        from cloned base states, run as batches (host/app/lab/CampaignRun.hpp).
#pragma once

#include <CLI/CLI.hpp>

namespace grainlab {
namespace cli {

/// \brief Add the `campaign` sub-command to the app.
void add_campaign_command(CLI::App& app);

}  // namespace cli
}  // namespace grainlab
