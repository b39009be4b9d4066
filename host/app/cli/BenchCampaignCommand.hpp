/// \file BenchCampaignCommand.hpp
/// \brief Registration of `grainlab bench campaign` (strain paths of a batch of periodic
///        cells against the same paths one after another, the same as
///        bench/bench_campaign).
#pragma once

#include <CLI/CLI.hpp>

namespace grainlab {
namespace cli {

/// \brief Add `campaign` under the app's `bench` sub-command, creating `bench` when absent.
void add_bench_campaign_command(CLI::App& app);

}  // namespace cli
}  // namespace grainlab
