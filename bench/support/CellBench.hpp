/// \file CellBench.hpp
/// \brief The periodic unit cell of the batch benchmarks (bench/bench_cells,
///        bench/bench_campaign): sand-like grains inserted at random into a periodic cell
///        (solid fraction 0.1) and compressed isotropically at a constant cell strain rate
///        to a given solid fraction with background damping, then left to settle; the
///        options the two share, their parsing, and the loop over the backends.
#pragma once

#include <Kokkos_Core.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/common/Error.hpp"
#include "host/dem/DemEngineState.hpp"
#include "host/morphology/LevelSetGrain.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace bench {

/// \brief The prepared cell, its grains and the backends of a batch benchmark.
struct CellBenchSpecimen {
  int grains = 500;           ///< grains of the cell
  int nodes = 500;            ///< surface nodes per grain
  double cells = 30;          ///< level-set cells per equivalent diameter
  int morphologies = 16;      ///< distinct sand-like shapes
  double fraction = 0.5;      ///< solid fraction after the compression
  int compress_steps = 4000;  ///< steps of the compression (then a quarter of them to settle)
  uint64_t seed = 1;          ///< shapes and insertion
  std::vector<std::string> backends{"host", "device"};  ///< Kokkos host and default spaces
};

/// \brief Parse `option` = `value` when it is one of the shared options (--grains,
///        --nodes-per-grain or --nodes, --cells, --morphologies, --fraction,
///        --compress-steps, --seed, --backends); false when it is not. A bad value throws
///        grainlab::Error naming the option (bench/support/BenchArgs.hpp).
bool parse_cell_bench_option(const std::string& option, const std::string& value, CellBenchSpecimen& c);

/// \brief The sand-like morphologies of `c` (shapes, nodes, grid from `c`).
std::vector<morphology::LevelSetGrain> cell_bench_morphologies(const CellBenchSpecimen& c);

/// \brief The prepared cell, on Kokkos' default execution space.
dem::DemEngineState prepared_periodic_cell(const CellBenchSpecimen& c,
                                           const std::vector<morphology::LevelSetGrain>& morphologies);

/// \brief The prepared wall box, on Kokkos' default execution space: `c.grains` grains
///        inserted at random into a box at solid fraction 0.2 (lab insertion, thesis
///        Table 3.1 law), its six walls moved in at a constant strain rate to solid
///        fraction `c.fraction` over `c.compress_steps` steps with background damping,
///        then a quarter of them at rest.
dem::DemEngineState prepared_wall_box(const CellBenchSpecimen& c,
                                      const std::vector<morphology::LevelSetGrain>& morphologies);

/// \brief backend, device and threads of an execution space, the first fields of every
///        batch benchmark's JSON object.
template <class Exec>
nlohmann::json cell_bench_backend_fields() {
  nlohmann::json j;
  j["backend"] = backend_name<Exec>();
  j["device"] = device_description<Exec>();
  j["threads"] = Kokkos::DefaultHostExecutionSpace().concurrency();
  return j;
}

/// \brief The JSON array of `run(Exec())` over `c.backends` ("host": Kokkos'
///        default host execution space, "device": its default execution space), each
///        object with `preparation_s` added.
template <class Run>
nlohmann::json run_cell_bench_backends(const CellBenchSpecimen& c, double preparation_s, Run&& run) {
  nlohmann::json all = nlohmann::json::array();
  for (const std::string& b : c.backends) {
    require(b == "host" || b == "device", "unknown backend '", b, "' (host, device)");
    nlohmann::json j = b == "host" ? run(Kokkos::DefaultHostExecutionSpace()) : run(Kokkos::DefaultExecutionSpace());
    j["preparation_s"] = preparation_s;
    all.push_back(j);
  }
  return all;
}

}  // namespace bench
}  // namespace grainlab
