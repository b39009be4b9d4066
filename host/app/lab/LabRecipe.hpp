/// \file LabRecipe.hpp
/// \brief The `grainlab run` recipe (TOML, docs/formats/lab-recipe.md, version 1): where the
///        morphologies come from, the grain material, engine settings, outputs, an optional
///        starting checkpoint and the chain of preparation and loading stages.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/dem/DemTypes.hpp"
#include "host/io/TomlTable.hpp"
#include "host/lab/LabStages.hpp"
#include "host/morphology/MorphologyGenerate.hpp"

namespace grainlab {
namespace dem {
struct DemCheckpoint;
}  // namespace dem
namespace lab {

/// \brief Recipe schema version read by this build.
constexpr int64_t kLabRecipeVersion = 1;

/// \brief [morphology]: a library file, or a generated population.
struct MorphologyRecipe {
  std::string library;  ///< HDF5 morphology library (resolved against the recipe folder); "" = generate
  morphology::MorphologySpec generate;
};

/// \brief [output]: what the run folder receives.
struct OutputRecipe {
  int64_t sample_every = 0;     ///< steps between time-series rows (0: each stage's own default)
  int64_t snapshot_every = 0;   ///< steps between ParaView snapshots (0: only at stage ends)
  bool stage_snapshots = true;  ///< a snapshot at the end of every stage
  bool plots = true;            ///< PNG plots of the standard curves
  bool material_data = true;    ///< homogenized states as a material data set (material_data.h5)
};

/// \brief One [[stage]]: its name (unique; default "<index>_<type>") and description.
struct StageRecipe {
  std::string name;
  std::string type;
  Stage stage;
};

/// \brief A parsed and validated recipe.
struct LabRecipe {
  std::string path, directory;  ///< the recipe file and its folder
  std::string text;             ///< the recipe as read (copied into the run folder)
  std::string name = "lab";     ///< [run] name
  uint64_t seed = 1;            ///< [run] seed (insertion, orientations)
  std::string start;            ///< [run] start: checkpoint to start from ("" = a preparation stage first)
  bool periodic = false;        ///< [run] boundary = "periodic": a periodic cell (PeriodicRun.hpp)
  int64_t checkpoint_every_steps = 0;  ///< [run] mid-stage checkpoint every this many steps (0: off)
  double checkpoint_every_seconds =
      300;  ///< [run] mid-stage checkpoint every this many wall seconds (0: off)
  MorphologyRecipe morphology;
  bool morphology_given = false;  ///< [morphology] present (else a start checkpoint's morphologies)
  dem::DemMaterial material;      ///< [material] (Table 3.1 defaults, density 2500)
  dem::DemConfig engine;          ///< [engine]
  OutputRecipe output;
  std::vector<StageRecipe> stages;
};

/// \brief The criteria of the `equilibrium` table of `parent` (defaults where it or a key
///        is absent); `with_max_time`: the table may set max_time. Bounded values, unknown
///        keys refused, each error naming the key.
EquilibriumCriteria parse_equilibrium_criteria(const io::TomlTable& parent, bool with_max_time = true);

/// \brief Parse and validate `path`. Throws grainlab::Error naming the file, the table and
///        the key (unknown keys, wrong types, values out of range with the allowed range).
///        Does no simulation work, so a bad recipe fails at once.
LabRecipe parse_lab_recipe(const std::string& path);

/// \brief Morphologies of a recipe: the start checkpoint's (read into *start when given),
///        a library file, or generated from [morphology].
std::vector<morphology::LevelSetGrain> recipe_morphologies(const LabRecipe& recipe,
                                                           dem::DemCheckpoint* start);

/// \brief Open and validate the files the recipe names (`grainlab run --check`): the start
///        checkpoint and the morphology library, refused naming the key; the stability
///        limit of a given dt against the library's lightest grain.
void check_lab_recipe_files(const LabRecipe& recipe);

/// \brief Whether the stage builds a new specimen (insert, pluviate) rather than loading one.
bool is_preparation(const Stage& stage);

}  // namespace lab
}  // namespace grainlab
