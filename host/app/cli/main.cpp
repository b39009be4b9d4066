/// \file main.cpp
/// \brief Entry point of the `grainlab` program: parses sub-commands, runs the
///        handler inside a Kokkos scope (host/app/cli/Run.hpp maps what ends it to an exit
///        code of host/common/ExitCodes.hpp).
#include <Kokkos_Core.hpp>
#include <cstdio>
#include <iostream>
#include <string>

#include "host/app/cli/BenchCampaignCommand.hpp"
#include "host/app/cli/BenchDdCommand.hpp"
#include "host/app/cli/BenchDemCommand.hpp"
#include "host/app/cli/CampaignCommand.hpp"
#include "host/app/cli/Commands.hpp"
#include "host/app/cli/DdCommand.hpp"
#include "host/app/cli/DemCommand.hpp"
#include "host/app/cli/RunCommand.hpp"
#include "host/common/Error.hpp"
#include "host/common/Version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"grainlab: level-set DEM and data-driven mechanics for granular materials", "grainlab"};
  app.require_subcommand(1);
  app.set_version_flag("--version", [] { return grainlab::build_info(); });
  grainlab::cli::add_info_command(app);
  grainlab::cli::add_grains_commands(app);
  grainlab::cli::add_dd_commands(app);
  grainlab::cli::add_bench_dd_command(app);
  grainlab::cli::add_bench_campaign_command(app);
  grainlab::cli::add_bench_dem_command(app);
  grainlab::cli::add_dem_commands(app);
  grainlab::cli::add_run_command(app);
  grainlab::cli::add_campaign_command(app);
  grainlab::cli::add_sample_command(app);
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "grainlab: unknown sub-command '" << argv[1] << "' (known: " << names
                << "; see grainlab --help)\n";
      return 106;  // CLI11's code for a missing required sub-command (ExitCodes.hpp)
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return 0;
}
