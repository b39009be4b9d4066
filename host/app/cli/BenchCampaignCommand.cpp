/// \file BenchCampaignCommand.cpp
/// \brief `grainlab bench campaign [--paths N] [--grains G] ... [--json]`
///        (bench/support/CampaignBench.hpp).
#include "host/app/cli/BenchCampaignCommand.hpp"

#include <iostream>
#include <memory>

#include "bench/support/CampaignBench.hpp"
#include "host/app/cli/BenchGroup.hpp"
#include "host/app/cli/Run.hpp"

namespace grainlab {
namespace cli {

void add_bench_campaign_command(CLI::App& app) {
  CLI::App* bench = bench_group(app);
  auto o = std::make_shared<bench::CampaignBenchOptions>();
  auto json = std::make_shared<bool>(false);
  auto* sub = bench->add_subcommand(
      "campaign", "Strain or mixed paths of a batch of periodic cells, batched against one after another");
  sub->add_option("--paths", o->paths, "cells, one strain path each")->check(CLI::Range(1, 1000000));
  sub->add_option("--grains", o->cell.grains, "grains per cell")->check(CLI::Range(1, 100000000));
  sub->add_option("--nodes-per-grain", o->cell.nodes, "surface nodes per grain")
      ->check(CLI::Range(4, 100000));
  sub->add_option("--cells", o->cell.cells, "level-set cells per equivalent diameter")
      ->check(CLI::Range(4.0, 400.0));
  sub->add_option("--morphologies", o->cell.morphologies, "distinct sand-like shapes")
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--fraction", o->cell.fraction, "solid fraction of the prepared cell")
      ->check(CLI::Range(0.3, 0.7));
  sub->add_option("--compress-steps", o->cell.compress_steps, "steps of the preparatory compression")
      ->check(CLI::Range(1, 2147483647));
  sub->add_option("--steps", o->steps, "steps of each of a path's two segments")
      ->check(CLI::Range(1, 2147483647));
  sub->add_option("--strain", o->strain, "strain magnitude of every path")->check(CLI::Range(1e-9, 0.1));
  sub->add_option("--sample-every", o->sample_every, "steps between samples")
      ->check(CLI::Range(1, 2147483647));
  sub->add_option("--length-spread", o->length_spread,
                  "path i runs --steps x (1 + F i / (paths - 1)): paths of different lengths, also run held")
      ->check(CLI::Range(0.0, 100.0));
  sub->add_option("--control", o->control, "strain: strain paths; mixed: eps_zz prescribed, the other stresses held")
      ->check(CLI::IsMember({"strain", "mixed"}));
  sub->add_option("--boundary", o->boundary, "periodic: cells on strain or mixed paths; walls: boxes on stress probes")
      ->check(CLI::IsMember({"periodic", "walls"}));
  sub->add_option("--probe-fraction", o->probe_fraction, "walls: probe norm over the start pressure")
      ->check(CLI::Range(1e-4, 0.9));
  sub->add_option("--backends", o->cell.backends, "host and/or device")->delimiter(',');
  sub->add_option("--seed", o->cell.seed, "shapes, insertion and path directions");
  sub->add_flag("--json", *json, "print the figures as JSON (the default output is JSON too)");
  sub->callback([o, json] {  // the flag's storage lives as long as the callback
    run_in_kokkos([&] {
      std::cout << bench::run_campaign_bench(*o).dump(2) << std::endl;
      return 0;
    });
  });
}

}  // namespace cli
}  // namespace grainlab
