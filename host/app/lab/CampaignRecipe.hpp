/// \file CampaignRecipe.hpp
/// \brief Campaign recipes (TOML, docs/formats/campaign-recipe.md): a base state of a
///        periodic cell (checkpoints, or a periodic lab recipe run once) and the strain
///        paths every base state is cloned onto, explicit (CSV tables) or generated
///        (strain probe sets). Parsing reads every table and checks every file, so a bad
///        recipe fails before any simulation work.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/io/MaterialDataSet.hpp"
#include "host/lab/LabStages.hpp"
#include "host/lab/StrainPath.hpp"

namespace grainlab {
namespace lab {

/// \brief The campaign recipe version this grainlab reads.
constexpr int64_t kCampaignRecipeVersion = 1;
/// \brief The most specimens (paths x base states) one campaign may hold.
constexpr int64_t kMaxCampaignSpecimens = 1000000;

/// \brief One loading path of a campaign.
struct CampaignPath {
  StrainPathTable table;    ///< the strain history (its name is the path's name)
  io::Attributes attributes;  ///< where it comes from: source, and for probes set, plane, angle, magnitude
};

/// \brief A parsed campaign recipe.
struct CampaignRecipe {
  std::string path, directory;  ///< the recipe file and its folder (relative paths are from there)
  std::string text;             ///< the recipe as read (copied into the run folder)
  std::string name = "campaign";               ///< [campaign] name
  std::vector<std::string> base_checkpoints;   ///< [base] checkpoint / checkpoints (resolved)
  std::string base_recipe;                     ///< [base] recipe: a periodic lab recipe (resolved)
  int batch_size = 0;                          ///< [batch] size: specimens per batch (0: from memory)
  double memory_fraction = 0.5;                ///< [batch] memory_fraction of the free memory a batch may use
  int64_t sample_every = 100;                  ///< [output] sample_every: steps between samples
  int64_t checkpoint_every_steps = 0;          ///< [output] checkpoint_every_steps (0: off)
  double checkpoint_every_seconds = 300;       ///< [output] checkpoint_every_seconds (0: off)
  bool plots = true;                           ///< [output] plots
  bool material_data = true;                   ///< [output] material_data
  std::vector<CampaignPath> paths;             ///< [[path]] then [[probes]], in recipe order
  /// \brief [equilibrium]: the criteria that end the paths' settle segments.
  EquilibriumCriteria equilibrium;
};

/// \brief One specimen of a campaign: path `path` from base state `base`.
struct CampaignSpecimen {
  std::string name;  ///< the path's name, with "@b<base>" appended when there are several bases
  int path = 0;
  int base = 0;
};

/// \brief Parse and validate the recipe at `path` (every path table read and checked, every
///        named file present). `directory` overrides the folder relative paths are taken
///        from (a resumed campaign: the original recipe's folder). Throws grainlab::Error
///        naming the file, the table and the key.
CampaignRecipe parse_campaign_recipe(const std::string& path, const std::string& directory = "");

/// \brief The number of base states: the checkpoints, or 1 for a base recipe.
int campaign_base_count(const CampaignRecipe& recipe);

/// \brief Every specimen, base-major (all paths of base 0, then of base 1, ...).
std::vector<CampaignSpecimen> campaign_specimens(const CampaignRecipe& recipe);

}  // namespace lab
}  // namespace grainlab
