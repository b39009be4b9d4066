/// \file SampleCommand.cpp
/// \brief `grainlab sample RUN|CHECKPOINT... --regions SPEC -o DATA.h5`: homogenized
///        material data from stored DEM states (host/homog/CheckpointSampling.hpp).
#include <iostream>
#include <memory>

#include "host/app/cli/Backend.hpp"
#include "host/app/cli/Commands.hpp"
#include "host/app/cli/Run.hpp"
#include "host/homog/CheckpointSampling.hpp"

namespace grainlab {
namespace cli {

void add_sample_command(CLI::App& app) {
  struct Args {
    std::vector<std::string> inputs;
    std::string regions = "whole", out, reference, contacts, backend;
    int contacts_region = -1;
  };
  auto a = std::make_shared<Args>();
  auto* s = app.add_subcommand("sample",
                               "Homogenize stored DEM states (a lab run folder or checkpoints) region by "
                               "region into a material data set");
  s->add_option("inputs", a->inputs,
                "lab run folder(s) (their checkpoints/) or checkpoint files, in path order")
      ->required();
  s->add_option("--regions", a->regions,
                "whole | boxes:NXxNYxNZ | gauss:NXxNYxNZ (2x2x2 Gauss points per hexahedron); periodic "
                "runs: whole (the cell) or boxes (its sub-cells)")
      ->capture_default_str();
  s->add_option("-o,--output", a->out, "material data set (HDF5)")->required();
  s->add_option("--reference", a->reference,
                "checkpoint that is the reference state: zero strain, the grain -> region map and the "
                "kinematic strain/curvature reference (default: the first input)");
  s->add_option("--contacts", a->contacts,
                "also write the per-node contact records of checkpoint k to PREFIX_<k>.h5");
  s->add_option("--contacts-region", a->contacts_region,
                "restrict --contacts to the pairs touching this region (default: all)");
  add_backend_option(s, a->backend);
  s->callback([a] {
    run_in_kokkos([a] {
      const homog::SampleRegionSpec spec = homog::parse_sample_regions(a->regions);
      const std::vector<std::string> files = homog::sample_inputs(a->inputs);
      const homog::SampleReport r = with_backend(a->backend, [&](auto space) {
        return homog::sample_checkpoints<decltype(space)>(files, spec, a->out, a->reference, a->contacts,
                                                   a->contacts_region);
      });
      std::cout << "wrote " << r.output << ": " << r.regions << " regions x " << r.states << " states\n";
      return 0;
    });
  });
}

}  // namespace cli
}  // namespace grainlab
