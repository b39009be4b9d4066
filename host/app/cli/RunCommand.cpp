/// \file RunCommand.cpp
/// \brief `grainlab run RECIPE [--out DIR] [--check] [--quiet] [--backend host|device]`.
#include "host/app/cli/RunCommand.hpp"

#include <iostream>
#include <memory>

#include "host/app/cli/Backend.hpp"
#include "host/app/cli/Run.hpp"
#include "host/app/lab/LabRecipe.hpp"
#include "host/app/lab/LabRun.hpp"
#include "host/common/Progress.hpp"

namespace grainlab {
namespace cli {

void add_run_command(CLI::App& app) {
  struct Args {
    std::string recipe, out, backend;
    bool check = false, quiet = false;
  };
  auto a = std::make_shared<Args>();
  auto* run = app.add_subcommand(
      "run",
      "Run a lab recipe (TOML, docs/formats/lab-recipe.md): preparation and loading stages of a specimen");
  run->add_option("recipe", a->recipe, "recipe file")->required();
  run->add_option("-o,--out", a->out, "run folder (default: runs/<[run] name>)");
  run->add_flag("--check", a->check, "only parse and validate the recipe and the files it names");
  run->add_flag("-q,--quiet", a->quiet, "no progress lines");
  add_backend_option(run, a->backend);
  run->callback([a] {
    run_in_kokkos([a] {
      const lab::LabRecipe recipe = lab::parse_lab_recipe(a->recipe);
      if (a->check) {
        lab::check_lab_recipe_files(recipe);
        std::cout << a->recipe << ": valid (" << recipe.stages.size() << " stages)\n";
        return 0;
      }
      lab::LabRunOptions o;
      o.directory = a->out.empty() ? "runs/" + recipe.name : a->out;
      o.progress = !a->quiet;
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
