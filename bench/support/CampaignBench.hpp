/// \file CampaignBench.hpp
/// \brief The campaign benchmark shared by bench/bench_campaign and `grainlab bench
///        campaign` (issue #25, acceptance (b)): --paths periodic cells, each on its own
///        strain path, stepped together in one engine by lab::PathBatch (controlled:
///        the velocity gradient changes at segment ends, a batched homogenization every
///        --sample-every steps), against the same paths run one after another (sequential,
///        the baseline) and against the same batch stepped without control or samples
///        (uncontrolled: the physics alone, as bench_cells), in the same run, on every
///        requested backend. Path i is a strain of magnitude --strain along a direction of
///        strain space drawn from --seed (a symmetric tensor of unit norm), reached in
///        --steps steps and reversed in as many. One JSON object per backend: backend,
///        device, threads, paths, grains_per_cell, nodes_per_grain, steps_per_path,
///        sample_every, dt, the seconds and specimen-steps per second of the sequential,
///        batched and uncontrolled runs, batch_speedup (batched / sequential),
///        control_share (batched rate / uncontrolled rate), rows (samples of the batched
///        run), device_bytes_per_grain, preparation_s. With --length-spread F > 0 path i
///        runs --steps x (1 + F i / (paths - 1)) per segment, and the batch is also run
///        with its ended cells held at L = 0 instead of frozen (held_seconds,
///        held_specimen_steps_per_s, freeze_speedup = held / frozen time). With
///        --control mixed every path is mixed (docs/lab-periodic.md "Strain and mixed
///        paths"): eps_zz along the path (its direction's zz component at magnitude
///        --strain, sign drawn), the other five stress components servoed to their start
///        values every step (drained triaxial compression or extension). With
///        --boundary walls the specimens are wall boxes (bench/support/CellBench.hpp
///        prepared_wall_box) and path i is a Rendulic stress probe at 360 i / --paths deg of
///        norm --probe-fraction x the start pressure (start_pressure in the JSON), loaded
///        in --steps and unloaded in as many, every box servoed every step; the
///        uncontrolled run holds the walls at rest.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/support/CellBench.hpp"

namespace grainlab {
namespace bench {

/// \brief Options of the campaign benchmark (the defaults: acceptance (b)).
struct CampaignBenchOptions {
  int paths = 64;         ///< cells, one strain path each
  int steps = 200;        ///< steps of each of the two segments
  double strain = 1e-3;   ///< strain magnitude of every path
  int sample_every = 50;  ///< steps between samples of the controlled runs
  /// Path i runs steps x (1 + length_spread x i / (paths - 1)) per segment: paths of
  /// different lengths, whose ended cells the batch freezes (0: all of --steps).
  double length_spread = 0;
  /// "strain": every component strain-controlled; "mixed": eps_zz prescribed, the other
  /// stress components held (a servo update of every cell every step).
  std::string control = "strain";
  /// "periodic": cells (acceptance (b)); "walls": wall boxes on stress probes
  /// (acceptance (a): path i a Rendulic stress probe at 360 i / paths deg of norm
  /// --probe-fraction x the box's start pressure, loaded in --steps and unloaded).
  std::string boundary = "periodic";
  double probe_fraction = 0.1;  ///< walls: probe norm / start pressure
  /// The cell (2000 grains at solid fraction 0.55), its grains and the backends; its
  /// seed also draws the path directions.
  CellBenchSpecimen cell{2000, 500, 30, 16, 0.55, 4000, 1, {"host", "device"}};
};

/// \brief Run the benchmark (prepares the cell, then every backend): the JSON array.
nlohmann::json run_campaign_bench(const CampaignBenchOptions& o);

}  // namespace bench
}  // namespace grainlab
