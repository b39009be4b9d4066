/// \file DemBench.hpp
/// \brief LS-DEM engine benchmark shared by bench/bench_dem and `grainlab bench dem`
///        (bench/support, linked by both): dense lattice packings of sand-like grains
///        in a box, Hookean-Coulomb contacts with the thesis' Table 3.1 parameters. One
///        JSON object per (grains, threads) case: grains, nodes_per_grain,
///        node_checks_per_s, grain_steps_per_s, device_bytes_per_grain, threads, backend,
///        plus contacts, CPU time (grain_steps_per_cpu_s: robust to other jobs on a shared
///        machine) and a per-phase time breakdown. The thread counts of one invocation
///        (default 1 and 2: the 1-thread run is the baseline) run as child processes of
///        the same executable (/proc/self/exe), so they are measured in the same run.
///        `--backends host,device` adds one case per grain count on Kokkos' default
///        execution space (the GPU in a CUDA build), after the host cases of the same run;
///        every object names its backend and `device` (GPU model or CPU model).
///
/// node_checks_per_s counts, per step, the surface nodes of the node-supplying grain of
/// every candidate pair whose bounding spheres overlap (what a per-node loop without
/// cluster culling would test), times steps per second; nodes_tested_per_step is what
/// survives the cluster bounding-sphere test and is actually transformed.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "host/dem/DemSetup.hpp"
#include "host/morphology/LevelSetGrain.hpp"
#include "kernels/KokkosCompat.hpp"

namespace grainlab {
namespace bench {

/// \brief Options of the DEM benchmark (defaults: 1k and 10k grains, 1 and 2 threads).
struct DemBenchOptions {
  std::vector<int> grains{1000, 10000};  ///< one case per entry
  std::vector<int> threads{1, 2};        ///< OpenMP threads, one child process per entry
  /// "host" (Kokkos::DefaultHostExecutionSpace, one case per thread count) and/or "device"
  /// (Kokkos::DefaultExecutionSpace, one case per grain count, host threads: the largest
  /// --threads value).
  std::vector<std::string> backends{"host"};
  int nodes = 500;        ///< surface nodes per grain
  double cells = 30;      ///< level-set cells per equivalent diameter
  int morphologies = 32;  ///< distinct sand-like shapes
  int steps = 20;         ///< timed steps
  double fraction = 0.6;  ///< solid fraction of the initial lattice (before relaxation)
  int relax_steps = 300;  ///< overdamped relaxation steps before timing
  uint64_t seed = 1;
};

/// \brief Throw grainlab::Error naming the first option out of range.
void validate_dem_bench_options(const DemBenchOptions& o);

/// \brief The bench packing: o.morphologies sand-like shapes (d_eq 1 mm, elongation and
///        flatness 0.8 +- 0.05, irregular, rough), n_grains of them on a compressed lattice
///        in six walls (thesis Table 3.1 materials, gravity), relaxed for o.relax_steps
///        steps on Exec, then small random velocities. Build and relaxation seconds go to
///        *build_s and *pack_s when given. Instantiated for every enabled execution space.
template <class Exec>
dem::DemSetup dem_bench_packing(const DemBenchOptions& o, int n_grains, std::vector<morphology::LevelSetGrain>& morph,
                           double* build_s = nullptr, double* pack_s = nullptr);

/// \brief Parse the shared bench options (--grains, --threads, --nodes-per-grain/--nodes,
///        --cells, --morphologies, --steps, --fraction, --relax-steps, --seed, --child;
///        --json accepted and ignored). Returns false (after printing `usage` to stderr) on
///        an unknown option or a missing value; throws grainlab::Error naming the option for
///        a value that is not a whole integer / number in its range (BenchArgs.hpp).
bool parse_dem_bench_args(int argc, char** argv, const std::string& program, const std::string& usage,
                          DemBenchOptions& o, bool& child);

/// \brief Path of the running executable (readlink of /proc/self/exe), so that a child
///        started through the shell runs the same binary.
std::string self_executable();

/// \brief `s` quoted for /bin/sh.
std::string shell_quote(const std::string& s);

/// \brief The child's options for one case (understood by bench_dem and by `grainlab
///        bench dem`): --child --grains N --threads T --nodes-per-grain M ...
std::string dem_bench_child_arguments(const DemBenchOptions& o, int n_grains, int threads,
                                      const std::string& backend = "host");

/// \brief The child side of one case: run it and check that Kokkos got the requested
///        thread count (threads come from OMP_NUM_THREADS set by the parent).
nlohmann::json run_dem_bench_child(const DemBenchOptions& o);

/// \brief The parent side: one child process per (grains, threads) pair, all in this run,
///        started as `<command_prefix> <dem_bench_child_arguments>` with OMP_NUM_THREADS
///        set (command_prefix: the quoted executable, plus sub-command words). Returns the
///        JSON array of the children's results; throws grainlab::Error when a child fails.
nlohmann::json run_dem_bench_children(const DemBenchOptions& o, const std::string& command_prefix);

/// \brief One line per case, for people (the JSON has everything).
void print_dem_bench_table(std::ostream& os, const nlohmann::json& cases);

#define GRAINLAB_BENCH_PACKING_EXTERN(Space)                                                    \
  extern template dem::DemSetup dem_bench_packing<Space>(const DemBenchOptions&, int,                \
                                                    std::vector<morphology::LevelSetGrain>&, double*, double*);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_BENCH_PACKING_EXTERN)
#undef GRAINLAB_BENCH_PACKING_EXTERN

}  // namespace bench
}  // namespace grainlab
