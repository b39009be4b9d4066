/// \file CellBench.cpp
/// \brief The prepared periodic cell of the batch benchmarks (see CellBench.hpp).
#include "bench/support/CellBench.hpp"

#include <cmath>
#include <sstream>

#include "bench/support/BenchArgs.hpp"
#include "host/common/Error.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/lab/PeriodicLab.hpp"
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

}  // namespace bench
}  // namespace grainlab
