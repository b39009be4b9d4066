/// \file CampaignRun.hpp
/// \brief `grainlab campaign RECIPE --out DIR` (docs/lab.md "Campaigns",
///        docs/formats/campaign-recipe.md, docs/formats/campaign-run.md): every strain path
///        of the recipe from every base state, the specimens cloned from the base and run
///        as batches of periodic cells or wall boxes in one engine each
///        (host/lab/PathBatch.hpp). The
///        batch size comes from the memory a specimen measurably takes and the free memory
///        of the device (or the host); batches run one after another, each written as it
///        ends. Progress for the whole campaign; checkpoints inside a batch, so a killed or
///        interrupted campaign continues with `--resume` to the same results. Compiled
///        once per enabled backend in host/app/lab/CampaignRun.cpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/app/lab/CampaignRecipe.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace lab {

/// \brief Format name and schema version of a campaign's manifest (campaign.json).
constexpr const char* kCampaignManifestFormat = "grainlab.campaign_run";
constexpr int64_t kCampaignManifestVersion = 1;

/// \brief Settings of run_campaign() that are not part of the recipe.
struct CampaignRunOptions {
  std::string directory;  ///< run folder (locked and checked by the caller, RunFolder.hpp)
  bool progress = true;   ///< progress lines on stderr
  bool resume = false;    ///< continue the campaign in `directory` (its campaign.json)
};

/// \brief What a campaign did (the CLI's closing lines; campaign.json holds all of it).
struct CampaignResult {
  int specimens = 0;              ///< paths x base states
  int batches = 0;                ///< batches the specimens ran in
  int batch_size = 0;             ///< specimens per batch
  int64_t specimen_steps = 0;     ///< steps of all specimens' paths
  double wall_seconds = 0;        ///< wall time of the whole campaign (every resumed part)
  double specimen_steps_per_second = 0;  ///< specimen_steps / the wall time of the batches
  std::vector<std::string> failed;        ///< specimens that failed and were stopped
};

/// \brief Check the base states of `recipe` without running anything: every base
///        checkpoint is one specimen, a periodic cell or a wall box.
void check_campaign_bases(const CampaignRecipe& recipe);

/// \brief Run (or, with options.resume, continue) the campaign `recipe` into
///        options.directory; see the file comment.
template <class ExecSpace = Kokkos::DefaultExecutionSpace>
CampaignResult run_campaign(const CampaignRecipe& recipe, const CampaignRunOptions& options);

#define GRAINLAB_CAMPAIGN_RUN_EXTERN(Space) \
  extern template CampaignResult run_campaign<Space>(const CampaignRecipe&, const CampaignRunOptions&);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_CAMPAIGN_RUN_EXTERN)
#undef GRAINLAB_CAMPAIGN_RUN_EXTERN

}  // namespace lab
}  // namespace grainlab
