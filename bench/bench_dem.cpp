/// \file bench_dem.cpp
/// \brief LS-DEM engine benchmark: dense lattice packings of sand-like grains in a box,
///        Hookean-Coulomb contacts with the thesis' Table 3.1 parameters. Prints a JSON
///        array with one object per (grains, threads) run: grains, nodes_per_grain,
///        node_checks_per_s, grain_steps_per_s, device_bytes_per_grain, threads,
///        backend, plus contacts, CPU time (grain_steps_per_cpu_s: robust to other jobs on a
///        shared machine) and a per-phase time breakdown. The thread counts of
///        one invocation (default 1 and 2: the 1-thread run is the baseline) run as child
///        processes of the same binary, so they are measured in the same run.
///
/// Usage: bench_dem [--grains 1000,10000] [--threads 1,2] [--nodes 500] [--cells 30]
///                  [--morphologies 32] [--steps 20] [--fraction 0.6] [--relax-steps 300] [--seed 1]
///
/// node_checks_per_s counts, per step, the surface nodes of the node-supplying grain of
/// every candidate pair whose bounding spheres overlap (what a per-node loop without
/// cluster culling would test), times steps per second; nodes_tested_per_step is what
/// survives the cluster bounding-sphere test and is actually transformed.
#include <Kokkos_Core.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "host/dem/DemEngine.hpp"
#include "host/morphology/SandGrain.hpp"

namespace {

using namespace grainlab;
using Exec = Kokkos::DefaultHostExecutionSpace;

struct Options {
  std::vector<int> grains{1000, 10000};
  std::vector<int> threads{1, 2};
  int nodes = 500;
  double cells = 30;
  int morphologies = 32;
  int steps = 20;
  double fraction = 0.6;  ///< solid fraction of the initial lattice (before relaxation)
  int relax_steps = 300;  ///< overdamped relaxation steps before timing
  uint64_t seed = 1;
  bool child = false;
};

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::atoi(item.c_str()));
  return v;
}

// CPU time of the whole process (all threads) [s].
double process_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double seconds_since(const std::chrono::steady_clock::time_point& t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Work of the narrow phase at the current configuration, stage by stage, with the
// kernel's own tests: [0] nodes of the node grain over candidate pairs whose bounding
// spheres overlap (a per-node loop without culling), [1] nodes in clusters passing the
// cluster tests (transformed), [2] nodes inside the other grain's bounding sphere,
// [3] nodes passing its box and coarse grid (fine-grid probes), [4] probes past the
// nearest-corner exit (8-corner interpolations), [5] contacting nodes (tricubic).
std::array<double, 6> node_work(const DemEngine<Exec>& e) {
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
      const Vec3 yc = Rrel * Vec3{m.cluster_center(c, 0), m.cluster_center(c, 1), m.cluster_center(c, 2)} + trel;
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

std::array<double, 4> random_quaternion(std::mt19937_64& rng) {
  std::normal_distribution<double> nd(0.0, 1.0);
  std::array<double, 4> q{nd(rng), nd(rng), nd(rng), nd(rng)};
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& x : q) x /= qn;
  return q;
}

// Dense packing: grains with random orientations on a cubic lattice at solid fraction
// `fraction` (overlapping, like a compressed assembly), inside six walls; the overlaps
// are relaxed by an overdamped frictionless run (velocity damped by exp(-1/2) per step)
// so that the timed run starts from a confined packing in near-equilibrium.
void relax(const std::vector<LevelSetGrain>& morph, DemSetup& s, int steps) {
  DemSetup r = s;
  for (auto& m : r.materials) {
    m.friction = false;
    m.restitution = 0.2;
  }
  r.specimens[0].gravity = {0, 0, 0};
  r.config.dt_safety = 0.05;
  const double dt = dem_time_step(r, morph);
  r.config.dt = dt;
  r.specimens[0].global_damping = 0.5 / dt;
  DemEngine<Exec> e(morph, r);
  e.run(steps);
  const auto h = e.grains_to_host();
  for (size_t g = 0; g < s.grains.size(); ++g) {
    s.grains[g].position = h.position[g];
    s.grains[g].orientation = h.orientation[g];
  }
}

nlohmann::json run_child(const Options& o, int n_grains) {
  const auto t_build = std::chrono::steady_clock::now();
  BuildOptions bo;
  bo.cells_per_diameter = o.cells;
  bo.nodes = o.nodes;
  bo.seed = o.seed;
  SandPopulation pop;  // d_eq 1 mm, elongation/flatness 0.8 +- 0.05, irregular, rough
  const auto morph = make_sand_population(pop, o.morphologies, o.seed, bo);
  const double build_s = seconds_since(t_build);

  DemSetup s;
  DemMaterial mat;  // thesis Table 3.1
  mat.name = "sand";
  mat.density = 2500.0;
  mat.kn = 3.0e4;
  mat.kt = 2.7e4;
  mat.mu = 0.4;
  mat.restitution = 0.6;
  s.materials = {mat};
  const int side = static_cast<int>(std::ceil(std::cbrt(double(n_grains))));
  double v_mean = 0.0;
  for (const auto& g : morph) v_mean += g.volume / morph.size();
  const double a = std::cbrt(v_mean / o.fraction);
  double rmax = 0.0;
  for (const auto& g : morph) rmax = std::max(rmax, g.bounding_radius);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int k = 0; k < n_grains; ++k) {
    DemGrain g;
    g.morphology = k % o.morphologies;
    g.position = {a * (k % side), a * ((k / side) % side), a * (k / (side * side))};
    g.orientation = random_quaternion(rng);
    s.grains.push_back(g);
  }
  const int layers = (n_grains + side * side - 1) / (side * side);
  const double m = 0.5 * a;  // walls half a spacing outside the outer lattice planes
  const Vec3d lo{-m, -m, -m}, hi{a * (side - 1) + m, a * (side - 1) + m, a * (layers - 1) + m};
  for (int d = 0; d < 3; ++d)
    for (int sgn = 0; sgn < 2; ++sgn) {
      DemWall w;
      w.point = sgn ? hi : lo;
      w.normal = {0, 0, 0};
      w.normal[d] = sgn ? -1.0 : 1.0;
      s.walls.push_back(w);
    }
  s.specimens[0].gravity = {0, 0, -9.81};
  const auto t_pack = std::chrono::steady_clock::now();
  relax(morph, s, o.relax_steps);
  const double pack_s = seconds_since(t_pack);
  for (auto& g : s.grains) g.velocity = {0.01 * nd(rng), 0.01 * nd(rng), 0.01 * nd(rng)};
  s.config.profile = true;

  const auto t_setup = std::chrono::steady_clock::now();
  DemEngine<Exec> e(morph, s);
  const double setup_s = seconds_since(t_setup);
  e.run(2);  // warm-up (first-touch, history growth)
  const DemPhaseTimes before = e.phase_times();
  const int rebuilds_before = e.rebuilds();
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_seconds();
  e.run(o.steps);
  const double wall = seconds_since(t0);
  const double cpu = process_cpu_seconds() - cpu0;
  const DemPhaseTimes after = e.phase_times();
  const auto work = node_work(e);
  const double steps_per_s = o.steps / wall;
  const auto contacts = e.contacts_to_host();

  nlohmann::json j;
  j["grains"] = n_grains;
  j["nodes_per_grain"] = o.nodes;
  j["threads"] = Exec().concurrency();
  j["backend"] = backend_name<Exec>();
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

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::vector<char*> kargs{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "bench_dem: " << arg << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--grains") o.grains = parse_list(value());
    else if (arg == "--threads") o.threads = parse_list(value());
    else if (arg == "--nodes") o.nodes = std::atoi(value().c_str());
    else if (arg == "--cells") o.cells = std::atof(value().c_str());
    else if (arg == "--morphologies") o.morphologies = std::atoi(value().c_str());
    else if (arg == "--steps") o.steps = std::atoi(value().c_str());
    else if (arg == "--fraction") o.fraction = std::atof(value().c_str());
    else if (arg == "--relax-steps") o.relax_steps = std::atoi(value().c_str());
    else if (arg == "--seed") o.seed = std::strtoull(value().c_str(), nullptr, 10);
    else if (arg == "--child") o.child = true;
    else if (arg.rfind("--kokkos-", 0) == 0) kargs.push_back(argv[i]);
    else {
      std::cerr << "usage: bench_dem [--grains 1000,10000] [--threads 1,2] [--nodes 500] [--cells 30]\n"
                   "                 [--morphologies 32] [--steps 20] [--fraction 0.6] [--relax-steps 300] [--seed 1]\n";
      return 2;
    }
  }
  if (o.child) {
    int kargc = static_cast<int>(kargs.size());
    Kokkos::ScopeGuard kokkos(kargc, kargs.data());
    try {
      std::cout << run_child(o, o.grains.at(0)).dump() << std::endl;
    } catch (const std::exception& ex) {
      std::cerr << "bench_dem: " << ex.what() << "\n";
      return 1;
    }
    return 0;
  }
  // Parent: one child process per (grains, threads), all in this run.
  nlohmann::json all = nlohmann::json::array();
  for (int n : o.grains)
    for (int t : o.threads) {
      std::ostringstream cmd;
      cmd << "OMP_PROC_BIND=false OMP_NUM_THREADS=" << t << " '" << argv[0] << "' --child --grains " << n
          << " --nodes " << o.nodes << " --cells " << o.cells << " --morphologies " << o.morphologies << " --steps "
          << o.steps << " --fraction " << o.fraction << " --relax-steps " << o.relax_steps << " --seed " << o.seed << " --kokkos-threads=" << t;
      FILE* pipe = popen(cmd.str().c_str(), "r");
      if (!pipe) {
        std::cerr << "bench_dem: cannot start " << cmd.str() << "\n";
        return 1;
      }
      std::string out;
      char buf[4096];
      while (fgets(buf, sizeof buf, pipe)) out += buf;
      const int rc = pclose(pipe);
      const auto pos = out.rfind("\n{\"");  // the child's JSON is its last line
      const auto start = pos == std::string::npos ? (out.rfind("{\"", 0) == 0 ? 0 : std::string::npos) : pos + 1;
      if (rc != 0 || start == std::string::npos) {
        std::cerr << "bench_dem: child run (grains " << n << ", threads " << t << ") failed\n" << out;
        return 1;
      }
      all.push_back(nlohmann::json::parse(out.substr(start)));
    }
  std::cout << all.dump(2) << std::endl;
  return 0;
}
