/// \file CellBench.cpp
/// \brief The prepared periodic cell of the batch benchmarks (see CellBench.hpp).
#include "bench/support/CellBench.hpp"

#include <Kokkos_Core.hpp>
#include <cmath>

#include "host/dem/DemEngine.hpp"
#include "host/lab/PeriodicLab.hpp"

namespace grainlab {
namespace bench {

dem::DemEngineState prepared_periodic_cell(const CellBenchSpecimen& o,
                                           const std::vector<morphology::LevelSetGrain>& morphologies) {
  lab::PeriodicSpecimenOptions po;
  po.grains = o.grains;
  po.solid_fraction = 0.1;  // a loose start: the compression makes the state
  po.seed = o.seed;
  dem::DemSetup s = lab::periodic_random_setup(morphologies, po);
  s.config.check_interval = 100;
  dem::DemEngine<Kokkos::DefaultExecutionSpace> e(morphologies, s);
  // Volume ratio 0.1 / fraction over compress_steps steps: rate = -ln(ratio) / (3 T).
  const double T = o.compress_steps * e.dt();
  const double rate = -std::log(po.solid_fraction / o.fraction) / (3.0 * T);
  e.set_global_damping(0, 0.05 / e.dt());
  e.set_cell_velocity_gradient(0, dem::Mat3d{-rate, 0, 0, 0, -rate, 0, 0, 0, -rate});
  e.run(o.compress_steps);
  e.set_cell_velocity_gradient(0, dem::Mat3d{});
  e.run(o.compress_steps / 4);  // let the compression waves settle
  return e.save_state();
}

}  // namespace bench
}  // namespace grainlab
