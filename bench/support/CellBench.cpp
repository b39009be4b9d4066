/// \file CellBench.cpp
/// \brief The prepared periodic cell of the batch benchmarks (see CellBench.hpp).
#include "bench/support/CellBench.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bench/support/BenchArgs.hpp"
#include "host/common/Error.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/dem/WallBox.hpp"
#include "host/lab/BoxControl.hpp"
#include "host/lab/PeriodicLab.hpp"
#include "host/lab/Preparation.hpp"
#include "host/morphology/SandGrain.hpp"

namespace grainlab {
namespace bench {

bool parse_cell_bench_option(const std::string& a, const std::string& v, CellBenchSpecimen& c) {
  if (a == "--grains")
    c.grains = int_arg(a, v);
  else if (a == "--nodes-per-grain" || a == "--nodes")
    c.nodes = int_arg(a, v, 4, 100000);
  else if (a == "--cells")
    c.cells = number_arg(a, v, 4, 400);
  else if (a == "--morphologies")
    c.morphologies = int_arg(a, v, 1, 1000000);
  else if (a == "--fraction")
    c.fraction = number_arg(a, v, 0.3, 0.7);
  else if (a == "--compress-steps")
    c.compress_steps = int_arg(a, v);
  else if (a == "--seed")
    c.seed = seed_arg(a, v);
  else if (a == "--backends") {
    c.backends.clear();
    std::stringstream ss(v);
    for (std::string item; std::getline(ss, item, ',');) {
      require(item == "host" || item == "device", a, " = '", v, "': unknown backend '", item, "' (host, device)");
      c.backends.push_back(item);
    }
  } else {
    return false;
  }
  return true;
}

std::vector<morphology::LevelSetGrain> cell_bench_morphologies(const CellBenchSpecimen& c) {
  morphology::BuildOptions bo;
  bo.cells_per_diameter = c.cells;
  bo.nodes = c.nodes;
  bo.seed = c.seed;
  return morphology::make_sand_population(morphology::SandPopulation{}, c.morphologies, c.seed, bo);
}

dem::DemEngineState prepared_periodic_cell(const CellBenchSpecimen& c,
                                           const std::vector<morphology::LevelSetGrain>& morphologies) {
  lab::PeriodicSpecimenOptions po;
  po.grains = c.grains;
  po.solid_fraction = 0.1;  // a loose start: the compression makes the state
  po.seed = c.seed;
  dem::DemSetup s = lab::periodic_random_setup(morphologies, po);
  s.config.check_interval = 100;
  dem::DemEngine<Kokkos::DefaultExecutionSpace> e(morphologies, s);
  // Volume ratio 0.1 / fraction over compress_steps steps: rate = -ln(ratio) / (3 T).
  const double T = c.compress_steps * e.dt();
  const double rate = -std::log(po.solid_fraction / c.fraction) / (3.0 * T);
  e.set_global_damping(0, 0.05 / e.dt());
  e.set_cell_velocity_gradient(0, dem::Mat3d{-rate, 0, 0, 0, -rate, 0, 0, 0, -rate});
  e.run(c.compress_steps);
  e.set_cell_velocity_gradient(0, dem::Mat3d{});
  e.run(c.compress_steps / 4);  // let the compression waves settle
  return e.save_state();
}

dem::DemEngineState prepared_wall_box(const CellBenchSpecimen& c,
                                      const std::vector<morphology::LevelSetGrain>& morphologies) {
  lab::LabInputs in;
  in.morphologies = morphologies;
  in.seed = c.seed;
  lab::InsertStage ins;
  ins.grains = c.grains;
  ins.solid_fraction = 0.2;  // a loose start: the compression makes the state
  dem::DemSetup s = lab::insertion_setup(in, ins, "bench insertion");
  s.config.check_interval = 100;
  dem::DemEngine<Kokkos::DefaultExecutionSpace> e(morphologies, s);
  const dem::WallBox box = dem::find_wall_box(e.setup(), 0);
  // Volume ratio 0.2 / fraction over compress_steps steps: each axis at the true strain
  // rate -ln(ratio) / (3 T), its walls moving at half the rate times the current length.
  const double T = c.compress_steps * e.dt();
  const double rate = -std::log(ins.solid_fraction / c.fraction) / (3.0 * T);
  e.set_global_damping(0, 0.05 / e.dt());
  const int chunk = 100;
  for (int done = 0; done < c.compress_steps; done += chunk) {
    Vec3d L;
    for (int a = 0; a < 3; ++a) L[a] = e.wall_position(box.hi[a])[a] - e.wall_position(box.lo[a])[a];
    lab::set_box_wall_rates(e, box, {-rate, -rate, -rate}, L);
    e.run(std::min(chunk, c.compress_steps - done));
  }
  for (int w = 0; w < e.n_walls(); ++w) e.set_wall_velocity(w, {0, 0, 0});
  e.run(c.compress_steps / 4);  // let the compression waves settle
  return e.save_state();
}

}  // namespace bench
}  // namespace grainlab
