#include "bench/support/DemBench.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <Kokkos_Core.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench/support/BenchArgs.hpp"
#include "host/common/Error.hpp"
#include "host/dem/DemEngine.hpp"
#include "host/dem/LatticePacking.hpp"
#include "host/morphology/SandGrain.hpp"
#include "kernels/ForceAccumulationTraits.hpp"

namespace grainlab {
namespace bench {


void validate_dem_bench_options(const DemBenchOptions& o) {
  require(!o.grains.empty() && !o.threads.empty(),
          "bench dem: --grains and --threads need at least one value");
  for (int n : o.grains) require(n > 0, "bench dem: --grains must be positive (got ", n, ")");
  for (int t : o.threads) require(t > 0, "bench dem: --threads must be positive (got ", t, ")");
  require(!o.backends.empty(), "bench dem: --backends needs at least one of host, device");
  for (const auto& b : o.backends)
    require(b == "host" || b == "device", "bench dem: unknown backend '", b,
            "' in --backends (host, device)");
  require(o.nodes > 0, "bench dem: --nodes-per-grain must be positive (got ", o.nodes, ")");
  require(o.steps > 0, "bench dem: --steps must be positive (got ", o.steps, ")");
  require(o.morphologies > 0, "bench dem: --morphologies must be positive (got ", o.morphologies, ")");
  require(o.cells >= 4, "bench dem: --cells must be at least 4 (got ", o.cells, ")");
  require(o.fraction > 0 && o.fraction < 1, "bench dem: --fraction must lie in (0, 1) (got ", o.fraction,
          ")");
  require(o.relax_steps >= 0, "bench dem: --relax-steps must not be negative (got ", o.relax_steps, ")");
}

namespace detail {

// CPU time of the whole process (all threads) [s].
inline double process_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

inline double seconds_since(const std::chrono::steady_clock::time_point& t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Work of the narrow phase at the current configuration, stage by stage, with the
// kernel's own tests: [0] nodes of the node grain over candidate pairs whose bounding
// spheres overlap (a per-node loop without culling), [1] nodes in clusters passing the
// cluster tests (transformed), [2] nodes inside the other grain's bounding sphere,
// [3] nodes passing its box and coarse grid (fine-grid probes), [4] probes past the
// nearest-corner exit (8-corner interpolations), [5] contacting nodes (tricubic).
template <class Exec>
std::array<double, 6> node_work_on_host(const dem::DemEngine<Exec>& e) {
  static_assert(Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Exec::memory_space>::accessible,
                "grainlab::bench::node_work_on_host reads the engine's views on the host");
  const auto& pl = e.pairs();
  const auto& g = e.grains();
  const auto& m = e.morphology();
  std::array<double, 6> w{0, 0, 0, 0, 0, 0};
  for (int p = 0; p < pl.count; ++p) {
    const int i = pl.first(p), j = pl.second(p);
    const int a = pl.nodes_from_second(p) ? j : i, b = pl.nodes_from_second(p) ? i : j;
    const Vec3 xa{g.position(a, 0), g.position(a, 1), g.position(a, 2)};
    const Vec3 xb{g.position(b, 0), g.position(b, 1), g.position(b, 2)};
    const int ma = g.morphology(a), mb = g.morphology(b);
    const double ra = m.bounding_radius(ma), rb = m.bounding_radius(mb);
    if (norm2(xa - xb) >= (ra + rb) * (ra + rb)) continue;
    w[0] += m.node_offset(ma + 1) - m.node_offset(ma);
    const Quat qa{g.orientation(a, 0), g.orientation(a, 1), g.orientation(a, 2), g.orientation(a, 3)};
    const Quat qb{g.orientation(b, 0), g.orientation(b, 1), g.orientation(b, 2), g.orientation(b, 3)};
    const Mat3 Ra = rotation_matrix(qa), Rb = rotation_matrix(qb);
    const Mat3 Rrel = transpose_times(Rb, Ra);
    const Vec3 trel = transpose_times(Rb, xa - xb);
    const LevelSetHeader hb = m.grid(mb);
    const MorphologyCull cb = m.cull(mb);
    const double reach = rb + hb.h;
    for (int c = m.cluster_offset(ma); c < m.cluster_offset(ma + 1); ++c) {
      const Vec3 yc =
          Rrel * Vec3{m.cluster_center(c, 0), m.cluster_center(c, 1), m.cluster_center(c, 2)} + trel;
      const double rc = reach + m.cluster_radius(c), rcl = m.cluster_radius(c);
      if (norm2(yc) > rc * rc) continue;
      const double ex = std::max(std::max(cb.box_lo[0] - yc.x, yc.x - cb.box_hi[0]), 0.0);
      const double ey = std::max(std::max(cb.box_lo[1] - yc.y, yc.y - cb.box_hi[1]), 0.0);
      const double ez = std::max(std::max(cb.box_lo[2] - yc.z, yc.z - cb.box_hi[2]), 0.0);
      if (ex * ex + ey * ey + ez * ez > rcl * rcl) continue;
      for (int k = m.cluster_node_offset(c); k < m.cluster_node_offset(c + 1); ++k) {
        w[1] += 1;
        const Vec3 y = Rrel * Vec3{m.node(k, 0), m.node(k, 1), m.node(k, 2)} + trel;
        if (norm2(y) > reach * reach) continue;
        w[2] += 1;
        if (m.certainly_outside(cb, hb, y.x, y.y, y.z)) continue;
        w[3] += 1;
        LevelSetSample smp;
        if (!LevelSetInterp::probe(m.phi, hb, y.x, y.y, y.z, 1.3 * hb.h, smp)) continue;
        w[4] += 1;
        if (contact_sample<ContactInterpolation::Cubic>(m.phi, hb, y, smp)) w[5] += 1;
      }
    }
  }
  return w;
}

// The same counts for an engine on any backend: a device engine is counted on a host
// engine restored from its state (the same candidate lists and configuration).
template <class Exec>
std::array<double, 6> node_work(const dem::DemEngine<Exec>& e, const std::vector<morphology::LevelSetGrain>& morph) {
  if constexpr (Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Exec::memory_space>::accessible)
    return node_work_on_host(e);
  else
    return node_work_on_host(dem::DemEngine<Kokkos::DefaultHostExecutionSpace>(morph, e.save_state()));
}

// Dense packing: grains with random orientations on a cubic lattice at solid fraction
// `fraction` (overlapping, like a compressed assembly), inside six walls; the overlaps
// are relaxed by an overdamped frictionless run (velocity damped by exp(-1/2) per step)
// so that the timed run starts from a confined packing in near-equilibrium.
template <class Exec>
void relax(const std::vector<morphology::LevelSetGrain>& morph, dem::DemSetup& s, int steps) {
  dem::DemSetup r = s;
  for (auto& m : r.materials) {
    m.friction = false;
    m.restitution = 0.2;
  }
  r.specimens[0].gravity = {0, 0, 0};
  r.config.dt_safety = 0.05;
  const double dt = dem::dem_time_step(r, morph);
  r.config.dt = dt;
  r.specimens[0].global_damping = 0.5 / dt;
  // The lattice starts deliberately overlapping (deeper than the engine's failure bound
  // on penetration): relaxing those overlaps is this run's purpose, so no failure checks.
  r.config.check_interval = 0;
  dem::DemEngine<Exec> e(morph, r);
  e.run(steps);
  const auto h = e.grains_to_host();
  for (size_t g = 0; g < s.grains.size(); ++g) {
    s.grains[g].position = h.position[g];
    s.grains[g].orientation = h.orientation[g];
  }
}

}  // namespace detail

template <class Exec>
dem::DemSetup dem_bench_packing(const DemBenchOptions& o, int n_grains, std::vector<morphology::LevelSetGrain>& morph,
                           double* build_s, double* pack_s) {
  using namespace detail;
  const auto t_build = std::chrono::steady_clock::now();
  morphology::BuildOptions bo;
  bo.cells_per_diameter = o.cells;
  bo.nodes = o.nodes;
  bo.seed = o.seed;
  morphology::SandPopulation pop;  // d_eq 1 mm, elongation/flatness 0.8 +- 0.05, irregular, rough
  morph = morphology::make_sand_population(pop, o.morphologies, o.seed, bo);
  if (build_s) *build_s = seconds_since(t_build);

  dem::LatticePackingOptions lp;  // thesis Table 3.1 materials, gravity, six walls
  lp.grains = n_grains;
  lp.side = static_cast<int>(std::ceil(std::cbrt(double(n_grains))));  // the bench's own rows (as before)
  lp.fraction = o.fraction;
  lp.allow_overlap = true;  // a compressed start, relaxed below
  lp.seed = o.seed;
  lp.morphology_choice = dem::LatticeMorphologyChoice::Cyclic;
  dem::DemSetup s = dem::lattice_packing_setup(morph, lp);
  // The initial velocities continue the orientation stream of the lattice (seed o.seed,
  // one quaternion per grain), as before the lattice construction moved to
  // host/dem/LatticePacking: same options, same packing, same results.
  std::mt19937_64 rng(o.seed);
  for (int k = 0; k < n_grains; ++k) dem::random_unit_quaternion(rng);
  std::normal_distribution<double> nd(0.0, 1.0);
  const auto t_pack = std::chrono::steady_clock::now();
  relax<Exec>(morph, s, o.relax_steps);
  if (pack_s) *pack_s = seconds_since(t_pack);
  for (auto& g : s.grains) g.velocity = {0.01 * nd(rng), 0.01 * nd(rng), 0.01 * nd(rng)};
  return s;
}

bool parse_dem_bench_args(int argc, char** argv, const std::string& program, const std::string& usage,
                          DemBenchOptions& o, bool& child) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    const auto value = [&]() -> std::string { return argv[++i]; };
    const bool takes_value = arg == "--grains" || arg == "--threads" || arg == "--nodes-per-grain" ||
                             arg == "--nodes" || arg == "--cells" || arg == "--morphologies" ||
                             arg == "--steps" || arg == "--fraction" || arg == "--relax-steps" ||
                             arg == "--seed" || arg == "--backends";
    if (takes_value && !has_value) {
      std::cerr << program << ": " << arg << " needs a value\n";
      return false;
    }
    if (arg == "--grains")
      o.grains = int_list_arg(arg, value());
    else if (arg == "--threads")
      o.threads = int_list_arg(arg, value(), 1, 4096);
    else if (arg == "--nodes-per-grain" || arg == "--nodes")
      o.nodes = int_arg(arg, value(), 4, 100000);
    else if (arg == "--cells")
      o.cells = number_arg(arg, value(), 4, 400);
    else if (arg == "--morphologies")
      o.morphologies = int_arg(arg, value(), 1, 1000000);
    else if (arg == "--steps")
      o.steps = int_arg(arg, value());
    else if (arg == "--fraction")
      o.fraction = number_arg(arg, value(), 0, 1);
    else if (arg == "--relax-steps")
      o.relax_steps = int_arg(arg, value(), 0);
    else if (arg == "--seed")
      o.seed = seed_arg(arg, value());
    else if (arg == "--backends") {
      o.backends.clear();
      std::stringstream ss(value());
      std::string item;
      while (std::getline(ss, item, ',')) o.backends.push_back(item);
    } else if (arg == "--child")
      child = true;
    else if (arg != "--json") {
      std::cerr << usage;
      return false;
    }
  }
  return true;
}

/// \brief Build the packing of `n_grains` grains and time `o.steps` steps on Exec with the
///        threads Kokkos was initialized with (one (grains, threads) case, in-process).
template <class Exec>
nlohmann::json run_dem_bench_case(const DemBenchOptions& o, int n_grains) {
  using namespace detail;
  validate_dem_bench_options(o);
  require(n_grains > 0, "bench dem: --grains must be positive (got ", n_grains, ")");
  double build_s = 0, pack_s = 0;
  std::vector<morphology::LevelSetGrain> morph;
  dem::DemSetup s = dem_bench_packing<Exec>(o, n_grains, morph, &build_s, &pack_s);
  s.config.profile = true;

  const auto t_setup = std::chrono::steady_clock::now();
  dem::DemEngine<Exec> e(morph, s);
  const double setup_s = seconds_since(t_setup);
  e.run(2);  // warm-up (first-touch, history growth)
  Kokkos::fence();
  const dem::DemPhaseTimes before = e.phase_times();
  const int rebuilds_before = e.rebuilds();
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_seconds();
  e.run(o.steps);
  Kokkos::fence();
  const double wall = seconds_since(t0);
  const double cpu = process_cpu_seconds() - cpu0;
  const dem::DemPhaseTimes after = e.phase_times();
  const auto work = node_work(e, morph);
  const double steps_per_s = o.steps / wall;
  const auto contacts = e.contacts_to_host();

  nlohmann::json j;
  j["grains"] = n_grains;
  j["nodes_per_grain"] = o.nodes;
  // Host threads (on a GPU backend: those of the host-side work, not the GPU's).
  j["threads"] =
      IsDeviceBackend<Exec>::value ? Kokkos::DefaultHostExecutionSpace().concurrency() : Exec().concurrency();
  j["backend"] = backend_name<Exec>();
  j["device"] = device_description<Exec>();
  const ContactLaunchShape shape = ForceAccumulationTraits<Exec>::launch_shape();
  j["contact_launch"] = {
      {"team_size", shape.team_size == 0 ? std::string("auto") : std::to_string(shape.team_size)},
      {"vector_length", shape.vector_length},
      {"pairs_per_team", shape.pairs_per_team}};
  j["steps"] = o.steps;
  j["seconds"] = wall;
  j["grain_steps_per_s"] = n_grains * steps_per_s;
  // CPU seconds of all threads: on a shared machine wall time also counts other jobs.
  j["cpu_seconds"] = cpu;
  j["grain_steps_per_cpu_s"] = n_grains * o.steps / cpu;
  j["node_checks_per_step"] = work[0];
  j["node_checks_per_s"] = work[0] * steps_per_s;
  j["nodes_tested_per_step"] = work[1];
  j["nodes_in_bounding_sphere_per_step"] = work[2];
  j["grid_probes_per_step"] = work[3];
  j["interpolations_per_step"] = work[4];
  j["contacting_nodes_per_step"] = work[5];
  j["device_bytes_per_grain"] = double(e.device_bytes()) / n_grains;
  j["candidate_pairs_per_grain"] = double(e.n_pairs()) / n_grains;
  j["contacts_per_grain"] = 2.0 * contacts.first.size() / n_grains;
  j["contact_nodes_per_contact"] =
      contacts.first.empty() ? 0.0 : double(e.contact_node_count()) / double(contacts.first.size());
  j["history_slots_per_pair"] = e.n_pairs() > 0 ? double(e.history_slots()) / e.n_pairs() : 0.0;
  j["rebuilds_during_timing"] = e.rebuilds() - rebuilds_before;
  j["morphologies"] = o.morphologies;
  j["cells_per_diameter"] = o.cells;
  j["dt"] = e.dt();
  j["morphology_build_s"] = build_s;
  j["packing_relax_s"] = pack_s;
  j["solid_fraction_of_lattice"] = o.fraction;
  j["engine_setup_s"] = setup_s;
  nlohmann::json ph;
  ph["integrate_first"] = (after.integrate_first - before.integrate_first) / wall;
  ph["rebuild"] = (after.rebuild - before.rebuild) / wall;
  ph["grain_pairs"] = (after.grain_pairs - before.grain_pairs) / wall;
  ph["walls"] = (after.walls - before.walls) / wall;
  ph["integrate_second"] = (after.integrate_second - before.integrate_second) / wall;
  j["time_fraction"] = ph;
  return j;
}

std::string self_executable() {
  std::vector<char> buf(4096);
  const ssize_t len = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  require(len > 0, "bench dem: cannot resolve /proc/self/exe to start the child runs");
  return std::string(buf.data(), static_cast<size_t>(len));
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string dem_bench_child_arguments(const DemBenchOptions& o, int n_grains, int threads,
                                      const std::string& backend) {
  std::ostringstream a;
  a << std::setprecision(17) << "--child --backends " << backend << " --grains " << n_grains << " --threads "
    << threads << " --nodes-per-grain " << o.nodes << " --cells " << o.cells << " --morphologies "
    << o.morphologies << " --steps " << o.steps << " --fraction " << o.fraction << " --relax-steps "
    << o.relax_steps << " --seed " << o.seed;
  return a.str();
}

nlohmann::json run_dem_bench_child(const DemBenchOptions& o) {
  using Exec = Kokkos::DefaultHostExecutionSpace;
  require(o.grains.size() == 1 && o.threads.size() == 1 && o.backends.size() == 1,
          "bench dem: a child run takes one --grains, one --threads and one --backends");
  if (o.backends[0] == "device") return run_dem_bench_case<Kokkos::DefaultExecutionSpace>(o, o.grains[0]);
  const int have = Exec().concurrency();
  require(have == o.threads[0], "bench dem: asked for ", o.threads[0], " threads but the ",
          backend_name<Exec>(), " backend runs ", have, " (set OMP_NUM_THREADS, or use --threads ", have,
          ")");
  return run_dem_bench_case<Exec>(o, o.grains[0]);
}

nlohmann::json run_dem_bench_children(const DemBenchOptions& o, const std::string& command_prefix) {
  validate_dem_bench_options(o);
  nlohmann::json all = nlohmann::json::array();
  std::vector<std::pair<std::string, int>> runs;  // (backend, threads), host cases first
  for (const auto& b : o.backends)
    if (b == "host")
      for (int t : o.threads) runs.emplace_back(b, t);
  for (const auto& b : o.backends)
    if (b == "device") runs.emplace_back(b, *std::max_element(o.threads.begin(), o.threads.end()));
  for (int n : o.grains)
    for (const auto& [backend, t] : runs) {
      const std::string cmd = "OMP_PROC_BIND=false OMP_NUM_THREADS=" + std::to_string(t) + " " +
                              command_prefix + " " + dem_bench_child_arguments(o, n, t, backend);
      FILE* pipe = popen(cmd.c_str(), "r");
      require(pipe != nullptr, "bench dem: cannot start ", cmd);
      std::string out;
      char buf[4096];
      while (fgets(buf, sizeof buf, pipe)) out += buf;
      const int status = pclose(pipe);
      const int rc = status == -1 ? -1 : WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      const auto pos = out.rfind("\n{\"");  // the child's JSON is its last line
      const auto start =
          pos == std::string::npos ? (out.rfind("{\"", 0) == 0 ? 0 : std::string::npos) : pos + 1;
      require(rc == 0 && start != std::string::npos, "bench dem: child run (grains ", n, ", threads ", t,
              ", backend ", backend, ") failed (exit status ", rc, "): ", cmd, "\n", out);
      all.push_back(nlohmann::json::parse(out.substr(start)));
    }
  return all;
}

void print_dem_bench_table(std::ostream& os, const nlohmann::json& cases) {
  os << "bench dem: dense packings of sand-like grains, Hookean-Coulomb, timed steps after relaxation\n";
  os << "  grains  nodes threads backend   grain-steps/s  (per CPU s)  node-checks/s  contacts/grain  device "
        "B/grain\n";
  for (const auto& j : cases) {
    os << std::setw(8) << j["grains"].get<int>() << std::setw(7) << j["nodes_per_grain"].get<int>()
       << std::setw(8) << j["threads"].get<int>() << " " << std::left << std::setw(9)
       << j["backend"].get<std::string>() << std::right << std::setw(14) << std::fixed << std::setprecision(0)
       << j["grain_steps_per_s"].get<double>() << std::setw(13) << j["grain_steps_per_cpu_s"].get<double>()
       << std::setw(15) << std::scientific << std::setprecision(3) << j["node_checks_per_s"].get<double>()
       << std::setw(16) << std::fixed << std::setprecision(2) << j["contacts_per_grain"].get<double>()
       << std::setw(16) << std::setprecision(0) << j["device_bytes_per_grain"].get<double>() << "\n";
    os.unsetf(std::ios::floatfield);
  }
}

#define GRAINLAB_BENCH_PACKING_INSTANTIATE(Space)                                           \
  template dem::DemSetup dem_bench_packing<Space>(const DemBenchOptions&, int, std::vector<morphology::LevelSetGrain>&, \
                                             double*, double*);
GRAINLAB_FOR_EACH_EXECUTION_SPACE(GRAINLAB_BENCH_PACKING_INSTANTIATE)
#undef GRAINLAB_BENCH_PACKING_INSTANTIATE

}  // namespace bench
}  // namespace grainlab
