/// \file CampaignCommand.cpp
/// \brief `grainlab campaign RECIPE [--out DIR] [--force] [--check] [--quiet] [--backend host|device]`
///        and `grainlab campaign --resume DIR` (docs/cli.md, docs/formats/campaign-recipe.md).
#include "host/app/cli/CampaignCommand.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "host/app/cli/Backend.hpp"
#include "host/app/cli/Run.hpp"
#include "host/app/lab/CampaignRecipe.hpp"
#include "host/app/lab/CampaignRun.hpp"
#include "host/app/lab/RunFolder.hpp"
#include "host/common/ExitCodes.hpp"
#include "host/common/Progress.hpp"
#include "host/common/StopSignal.hpp"

namespace grainlab {
namespace cli {
namespace {

/// The campaign manifest of `dir` (null when there is none or it is unreadable).
nlohmann::json manifest(const std::string& dir) {
  std::ifstream in(dir + "/campaign.json");
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

}  // namespace

void add_campaign_command(CLI::App& app) {
  struct Args {
    std::string recipe, out, backend, resume;
    bool check = false, quiet = false, force = false;
  };
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand(
      "campaign",
      "Run a campaign (TOML, docs/formats/campaign-recipe.md): many strain, stress or mixed paths of periodic "
      "cells or wall boxes cloned from base states, stepped together in batches");
  sub->add_option("recipe", a->recipe, "campaign recipe (not with --resume: the folder's campaign.toml)");
  sub->add_option("-o,--out", a->out, "run folder (default: runs/<[campaign] name>)");
  sub->add_option("--resume", a->resume, "continue the interrupted or killed campaign in this folder");
  sub->add_flag("--force", a->force, "clear a non-empty run folder (the previous run's files) first");
  sub->add_flag("--check", a->check, "only parse and validate the recipe and the files it names");
  sub->add_flag("-q,--quiet", a->quiet, "no progress lines");
  add_backend_option(sub, a->backend);
  sub->callback([a] {
    run_in_kokkos([a] {
      require(a->resume.empty() != a->recipe.empty(), "grainlab campaign: give a RECIPE or --resume DIR (not both)");
      require(a->resume.empty() || (a->out.empty() && !a->force),
              "grainlab campaign --resume DIR: --out and --force do not apply (the run folder is DIR)");
      lab::CampaignRecipe recipe;
      if (!a->resume.empty()) {
        const nlohmann::json m = manifest(a->resume);
        require(m.is_object() && std::filesystem::is_regular_file(a->resume + "/campaign.toml"), "--resume: '",
                a->resume, "' is not a campaign folder (no readable campaign.json and campaign.toml)");
        recipe = lab::parse_campaign_recipe(a->resume + "/campaign.toml", m.value("recipe_directory", ""));
      } else {
        recipe = lab::parse_campaign_recipe(a->recipe);
      }
      lab::check_campaign_bases(recipe);
      if (a->check) {
        std::cout << (a->resume.empty() ? a->recipe : a->resume) << ": valid ("
                  << lab::campaign_specimens(recipe).size() << " specimens: " << recipe.paths.size() << " paths x "
                  << lab::campaign_base_count(recipe) << " base state(s))\n";
        return 0;
      }
      lab::CampaignRunOptions o;
      o.directory = lab::run_folder_path(a->resume, a->out, recipe.name);
      o.progress = !a->quiet;
      lab::RunFolderLock lock(o.directory);
      const nlohmann::json m = manifest(o.directory);
      const std::string status = m.is_object() ? m.value("status", "") : "";
      lab::RunFolderState folder;
      folder.what = "campaign";
      folder.command = "grainlab campaign";
      folder.status = status;
      folder.resumable = m.is_object() && status != "completed";
      folder.same_recipe = lab::file_text(o.directory + "/campaign.toml") == recipe.text;
      o.resume = !a->resume.empty();
      const int stale = lab::prepare_run_folder(o.directory, o.resume, a->force, folder);
      if (stale > 0 && o.progress)
        std::cerr << "grainlab campaign: removed " << stale << " stale temporary file(s) of dead processes\n";
      install_stop_handlers();
      const lab::CampaignResult res = with_backend(
          a->backend, [&](auto space) { return lab::run_campaign<decltype(space)>(recipe, o); });
      std::cout << "campaign '" << recipe.name << "' completed in " << format_duration(res.wall_seconds) << ": "
                << res.specimens << " specimens in " << res.batches << " batch(es) of up to " << res.batch_size
                << ", " << res.specimen_steps << " specimen-steps";
      if (res.specimen_steps_per_second > 0)
        std::cout << " (" << static_cast<long long>(res.specimen_steps_per_second) << " specimen-steps/s)";
      std::cout << ": " << o.directory
                << "\noutputs: campaign.json, timeseries.h5/.csv, material_data.h5, summary.csv/.json, plots/*.png\n";
      if (res.failed.empty()) return 0;
      std::cerr << "grainlab campaign: " << res.failed.size() << " specimen(s) failed and were stopped (the others "
                << "completed; campaign.json \"failures\", snapshots in " << o.directory << "/failures/):";
      for (const std::string& n : res.failed) std::cerr << " " << n;
      std::cerr << "\n";
      return exit_status(ExitCode::numerical_failure);
    });
  });
}

}  // namespace cli
}  // namespace grainlab
