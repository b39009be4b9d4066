/// \file bench_homog.cpp
/// \brief Cost of the per-region homogenization (host/homog/Homogenizer.hpp) against one
///        DEM step on the same packing, in the same run: the bench_dem packing (sand-like
///        grains relaxed on a lattice in six walls, bench/DemBench.hpp), then per timed step
///        one DemEngine::step() and one Homogenizer::compute() for each region set (whole
///        specimen; 2 x 2 x 2 boxes; 4 x 4 x 4 boxes; on devices also the 4 x 4 x 4 boxes
///        through the chunked range reduction, the baseline of the team-scratch one, and
///        the largest stress difference between the two), each timed apart. Prints a JSON
///        array, one object per (grains, threads) case; thread counts run as child
///        processes of this binary (the 1-thread run is the baseline).
///
/// Usage: bench_homog [--grains 1000] [--threads 1,2] [--backends host,device] [--nodes-per-grain 500]
/// [--cells 30]
///                    [--morphologies 32] [--steps 20] [--fraction 0.6] [--relax-steps 300] [--seed 1]
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench/support/BenchArgs.hpp"
#include "bench/support/DemBench.hpp"
#include "host/common/ThreadBinding.hpp"
#include "host/homog/Homogenizer.hpp"

namespace {

using namespace grainlab;

std::vector<homog::RegionBox> box_grid(const homog::RegionBox& b, int n) {
  std::vector<homog::RegionBox> out;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int idx[3] = {i, j, k};
        homog::RegionBox r;
        for (int d = 0; d < 3; ++d) {
          const double h = (b.hi[d] - b.lo[d]) / n;
          r.lo[d] = b.lo[d] + idx[d] * h;
          r.hi[d] = idx[d] + 1 == n ? b.hi[d] : b.lo[d] + (idx[d] + 1) * h;
        }
        out.push_back(r);
      }
  return out;
}

double seconds(const std::chrono::steady_clock::time_point& a,
               const std::chrono::steady_clock::time_point& b) {
  return std::chrono::duration<double>(b - a).count();
}

// One (grains, threads) case in this process on Exec: the bench_dem packing, then timed steps.
template <class Exec>
nlohmann::json run_case(const bench::DemBenchOptions& o) {
  bench::validate_dem_bench_options(o);
  const int n_grains = o.grains[0];
  std::vector<morphology::LevelSetGrain> morph;
  dem::DemSetup s = bench::dem_bench_packing<Exec>(o, n_grains, morph);
  dem::DemEngine<Exec> e(morph, s);
  e.run(2);  // warm-up (first touch, history growth)
  const homog::RegionBox box = homog::specimen_wall_box(e, 0);
  struct Case {
    std::string name;
    homog::Homogenizer<Exec> h;
    double seconds = 0;
  };
  std::vector<Case> cases;
  cases.push_back({"whole_specimen", homog::Homogenizer<Exec>(e, homog::regions_whole_specimens(e, {box.volume()})), 0});
  cases.push_back({"boxes_2x2x2", homog::Homogenizer<Exec>(e, homog::regions_from_boxes(e, box_grid(box, 2))), 0});
  cases.push_back({"boxes_4x4x4", homog::Homogenizer<Exec>(e, homog::regions_from_boxes(e, box_grid(box, 4))), 0});
  if (RegionReductionTraits<Exec>::has_team_scratch) {
    // Baseline on devices: the same 64 boxes through the chunked range reduction.
    homog::HomogenizerOptions range;
    range.reduction = RegionReductionMethod::range;
    cases.push_back({"boxes_4x4x4_range_reduction",
                     homog::Homogenizer<Exec>(e, homog::regions_from_boxes(e, box_grid(box, 4)), range), 0});
  }
  for (auto& c : cases) c.h.compute(e);  // warm-up
  double step_s = 0;
  std::vector<homog::MicroState> last;
  for (int k = 0; k < o.steps; ++k) {
    Kokkos::fence();
    const auto t0 = std::chrono::steady_clock::now();
    e.step();
    Kokkos::fence();
    const auto t1 = std::chrono::steady_clock::now();
    step_s += seconds(t0, t1);
    for (auto& c : cases) {
      const auto a = std::chrono::steady_clock::now();
      last = c.h.compute(e);
      Kokkos::fence();
      const auto b = std::chrono::steady_clock::now();
      c.seconds += seconds(a, b);
    }
  }
  nlohmann::json j;
  j["grains"] = n_grains;
  j["threads"] =
      IsDeviceBackend<Exec>::value ? Kokkos::DefaultHostExecutionSpace().concurrency() : Exec().concurrency();
  j["backend"] = backend_name<Exec>();
  j["device"] = device_description<Exec>();
  j["steps"] = o.steps;
  j["candidate_pairs"] = e.n_pairs();
  j["dem_step_s"] = step_s / o.steps;
  const auto whole = cases[0].h.compute(e);
  j["contacts"] = whole[0].contacts;
  j["coordination"] = whole[0].coordination;
  j["pressure_pa"] = whole[0].pressure;
  if (cases.size() > 3) {
    // The two reductions of the 64 boxes must agree to round-off (atomic order).
    const auto a = cases[2].h.compute(e), b = cases[3].h.compute(e);
    double diff = 0, scale = 0;
    for (size_t r = 0; r < a.size(); ++r)
      for (int k = 0; k < 9; ++k) {
        diff = std::max(diff, std::fabs(a[r].stress[k] - b[r].stress[k]));
        scale = std::max(scale, std::fabs(b[r].stress[k]));
      }
    j["boxes_4x4x4_reductions_max_stress_difference_relative"] = scale > 0 ? diff / scale : diff;
  }
  for (const auto& c : cases) {
    nlohmann::json r;
    r["regions"] = c.h.regions().size();
    r["homogenize_s"] = c.seconds / o.steps;
    r["percent_of_dem_step"] = 100.0 * c.seconds / step_s;
    j[c.name] = r;
  }
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  bench::DemBenchOptions o;
  o.grains = {1000};
  bool child = false;
  const std::string usage =
      "usage: bench_homog [--grains 1000] [--threads 1,2] [--backends host,device] [--nodes-per-grain 500]\n"
      "                   [--cells 30]\n"
      "                   [--morphologies 32] [--steps 20] [--fraction 0.6] [--relax-steps 300] "
      "[--seed 1]\n";
  try {
    if (!bench::parse_dem_bench_args(argc, argv, "bench_homog", usage, o, child))
      return grainlab::bench::kUsageExit;
    if (child) {
      int kargc = 1;  // threads come from OMP_NUM_THREADS, set by the parent
      grainlab::default_thread_binding();
      Kokkos::ScopeGuard kokkos(kargc, argv);
      using Host = Kokkos::DefaultHostExecutionSpace;
      require(o.grains.size() == 1 && o.threads.size() == 1 && o.backends.size() == 1,
              "bench homog: a child run takes one case");
      if (o.backends[0] == "device") {
        std::cout << run_case<Kokkos::DefaultExecutionSpace>(o).dump() << std::endl;
        return 0;
      }
      require(Host().concurrency() == o.threads[0], "bench homog: asked for ", o.threads[0],
              " threads but the backend runs ", Host().concurrency(), " (set OMP_NUM_THREADS)");
      std::cout << run_case<Host>(o).dump() << std::endl;
      return 0;
    }
    const std::string self = bench::shell_quote(bench::self_executable());
    std::cout << bench::run_dem_bench_children(o, self).dump(2) << std::endl;
  } catch (const std::exception& ex) {
    return grainlab::bench::bench_failure("bench_homog", ex);
  }
  return 0;
}
