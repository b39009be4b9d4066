/// \file RunCommand.cpp
/// \brief `grainlab run RECIPE [--out DIR] [--force] [--check] [--quiet] [--backend host|device]`
///        and `grainlab run --resume DIR`.
#include "host/app/cli/RunCommand.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "host/app/cli/Backend.hpp"
#include "host/app/cli/Run.hpp"
#include "host/app/lab/LabRecipe.hpp"
#include "host/app/lab/LabRun.hpp"
#include "host/app/lab/RunFolder.hpp"
#include "host/common/Progress.hpp"
#include "host/common/StopSignal.hpp"

namespace grainlab {
namespace cli {
namespace {

/// \brief The manifest's status ("" when there is none).
std::string manifest_status(const std::string& dir) {
  const std::string m = lab::file_text(dir + "/manifest.json");
  const auto k = m.find("\"status\": \"");
  if (k == std::string::npos) return "";
  const auto b = k + 11, e = m.find('"', b);
  return e == std::string::npos ? "" : m.substr(b, e - b);
}

}  // namespace

void add_run_command(CLI::App& app) {
  struct Args {
    std::string recipe, out, backend, resume;
    bool check = false, quiet = false, force = false;
  };
  auto a = std::make_shared<Args>();
  auto* run = app.add_subcommand(
      "run",
      "Run a lab recipe (TOML, docs/formats/lab-recipe.md): preparation and loading stages of a specimen");
  run->add_option("recipe", a->recipe, "recipe file (not with --resume: the run folder's recipe.toml)");
  run->add_option("-o,--out", a->out, "run folder (default: runs/<[run] name>)");
  run->add_option("--resume", a->resume, "continue the interrupted or killed run in this folder");
  run->add_flag("--force", a->force, "clear a non-empty run folder (the previous run's files) first");
  run->add_flag("--check", a->check, "only parse and validate the recipe and the files it names");
  run->add_flag("-q,--quiet", a->quiet, "no progress lines");
  add_backend_option(run, a->backend);
  run->callback([a] {
    run_in_kokkos([a] {
      require(a->resume.empty() != a->recipe.empty(),
              "grainlab run: give a RECIPE or --resume DIR (not both)");
      require(a->resume.empty() || (a->out.empty() && !a->force),
              "grainlab run --resume DIR: --out and --force do not apply (the run folder is DIR)");
      lab::LabRecipe recipe;
      if (!a->resume.empty()) {
        require(std::filesystem::is_regular_file(a->resume + "/recipe.toml"), "--resume: '", a->resume,
                "' is not a run folder (no recipe.toml)");
        recipe = lab::parse_lab_recipe(a->resume + "/recipe.toml");
      } else {
        recipe = lab::parse_lab_recipe(a->recipe);
      }
      if (a->check) {
        lab::check_lab_recipe_files(recipe);
        std::cout << (a->resume.empty() ? a->recipe : a->resume) << ": valid (" << recipe.stages.size()
                  << " stages)\n";
        return 0;
      }
      lab::LabRunOptions o;
      o.directory = lab::run_folder_path(a->resume, a->out, recipe.name);
      o.progress = !a->quiet;
      lab::RunFolderLock lock(o.directory);
      lab::RunFolderState folder;
      folder.status = manifest_status(o.directory);
      folder.resumable =
          std::filesystem::is_regular_file(o.directory + "/checkpoints/resume.json") && folder.status != "completed";
      folder.same_recipe = lab::file_text(o.directory + "/recipe.toml") == recipe.text;
      o.resume = !a->resume.empty();
      const int stale = lab::prepare_run_folder(o.directory, o.resume, a->force, folder);
      if (stale > 0 && o.progress)
        std::cerr << "grainlab run: removed " << stale << " stale temporary file(s) of dead processes\n";
      install_stop_handlers();
      const lab::LabRunRecord rec = with_backend(
          a->backend, [&](auto space) { return lab::run_lab_recipe<decltype(space)>(recipe, o); });
      std::cout << "run '" << recipe.name << "' completed in " << format_duration(rec.wall_seconds) << " ("
                << rec.grains << " grains): " << o.directory << "\n";
      for (const lab::StageRecord& s : rec.stages)
        std::cout << "  " << s.name << ": " << s.report.steps << " steps, "
                  << format_duration(s.report.wall_seconds) << "; " << s.report.summary << "\n";
      for (const lab::TriaxialRecord& t : rec.triaxial) std::cout << "\n" << t.paragraph << "\n";
      std::cout << "\noutputs: manifest.json, timeseries.csv/.h5, material_data.h5, plots/*.png, "
                   "snapshots/series.xdmf (ParaView), checkpoints/\n";
      return 0;
    });
  });
}

}  // namespace cli
}  // namespace grainlab
