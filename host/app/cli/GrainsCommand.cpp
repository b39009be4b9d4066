/// \file GrainsCommand.cpp
/// \brief `grainlab grains generate | import | info | export`: morphology libraries.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "host/app/cli/Commands.hpp"
#include "host/app/cli/Run.hpp"
#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
#include "host/io/AtomicFile.hpp"
#include "host/io/SurfaceExport.hpp"
#include "host/morphology/Descriptors.hpp"
#include "host/morphology/GrainBuilder.hpp"
#include "host/morphology/MorphologyGenerate.hpp"
#include "host/morphology/MorphologyLibrary.hpp"
#include "host/morphology/SandGrain.hpp"
#include "host/morphology/SurfaceMesh.hpp"
#include "host/morphology/VoxelImport.hpp"
#include "host/viz/MeshRender.hpp"

namespace grainlab {
namespace cli {
namespace {

struct GenerateArgs : morphology::MorphologySpec {
  std::string output;
};

/// "--cells-per-diameter" for the key "cells_per_diameter".
std::string cli_key(const std::string& snake) {
  std::string s = "--" + snake;
  for (char& c : s)
    if (c == '_') c = '-';
  return s;
}

std::vector<int> parse_ids(const std::string& spec, int count) {
  std::vector<int> ids;
  if (spec.empty() || spec == "all") {
    for (int i = 0; i < count; ++i) ids.push_back(i);
    return ids;
  }
  std::stringstream ss(spec);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    const size_t dash = tok.find('-');
    const std::string what = "--ids '" + tok + "' (use e.g. 0,3,5-9 or all)";
    const int64_t lo = parse_int_in(tok.substr(0, dash), 0, std::numeric_limits<int>::max(), what);
    const int64_t hi = dash == std::string::npos
                           ? lo
                           : parse_int_in(tok.substr(dash + 1), 0, std::numeric_limits<int>::max(), what);
    require(hi - lo < 10000000, what, ": range ", lo, "-", hi, " is too long");
    for (int64_t i = lo; i <= hi; ++i) {
      require(i >= 0 && i < count, "--ids: morphology ", i, " does not exist (library has ", count, ")");
      ids.push_back(static_cast<int>(i));
    }
  }
  return ids;
}

std::string format_bytes(double b) {
  const char* unit[] = {"B", "KiB", "MiB", "GiB"};
  int u = 0;
  while (b >= 1024 && u < 3) {
    b /= 1024;
    ++u;
  }
  std::ostringstream os;
  os << std::fixed << std::setprecision(u ? 1 : 0) << b << " " << unit[u];
  return os.str();
}

std::string format_statistics(const morphology::LibraryStatistics& s) {
  std::ostringstream os;
  os << std::fixed;
  auto row = [&](const char* name, const morphology::DescriptorStatistics& d, double scale, int prec) {
    os << "  " << std::left << std::setw(22) << name << std::right << std::setprecision(prec) << " mean "
       << std::setw(9) << scale * d.mean << "  std " << std::setw(9) << scale * d.std << "  min "
       << std::setw(9) << scale * d.min << "  max " << std::setw(9) << scale * d.max << "\n";
  };
  row("d_eq [mm]", s.equivalent_diameter, 1e3, 4);
  row("sphericity", s.sphericity, 1, 3);
  row("elongation I/L", s.elongation, 1, 3);
  row("flatness S/I", s.flatness, 1, 3);
  row("convexity", s.convexity, 1, 3);
  row("bounding radius [mm]", s.bounding_radius, 1e3, 4);
  row("nodes", s.nodes, 1, 0);
  row("grid points", s.grid_points, 1, 0);
  return os.str();
}

int info(const std::string& path, bool json) {
  const morphology::MorphologyLibrary lib = morphology::read_morphology_library(path);
  const auto& g = lib.grains;
  double grid_bytes = 0, node_bytes = 0;
  for (const auto& m : g) {
    grid_bytes += sizeof(float) * static_cast<double>(m.phi.size());
    node_bytes += 3 * sizeof(float) * static_cast<double>(m.nodes.size());
  }
  if (json) {
    nlohmann::json j;
    j["file"] = path;
    j["morphologies"] = g.size();
    j["grid_bytes"] = grid_bytes;
    j["node_bytes_float"] = node_bytes;
    j["specimen_grains"] = lib.specimen ? lib.specimen->positions.size() : 0;
    j["statistics"] = nlohmann::json::parse(morphology::to_json(morphology::library_statistics(g)));
    for (const auto& m : g) {
      const auto& d = m.descriptors;
      j["grains"].push_back({{"kind", m.kind},
                             {"d_eq", d.equivalent_diameter},
                             {"volume", m.volume},
                             {"surface_area", d.surface_area},
                             {"sphericity", d.sphericity},
                             {"elongation", d.elongation},
                             {"flatness", d.flatness},
                             {"convexity", d.convexity},
                             {"nodes", m.nodes.size()},
                             {"grid", {m.grid.dims[0], m.grid.dims[1], m.grid.dims[2]}},
                             {"spacing", m.grid.spacing},
                             {"bounding_radius", m.bounding_radius}});
    }
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << path << ": " << g.size() << " morphologies";
  if (lib.specimen) std::cout << ", specimen of " << lib.specimen->positions.size() << " grains";
  std::cout << "\n";
  std::cout << "  id  kind            d_eq[mm]  sphericity  elong.  flat.  convex.  nodes  grid        \n";
  const size_t shown = std::min<size_t>(g.size(), 40);
  for (size_t i = 0; i < shown; ++i) {
    const auto& m = g[i];
    const auto& d = m.descriptors;
    std::ostringstream grid;
    grid << m.grid.dims[0] << "x" << m.grid.dims[1] << "x" << m.grid.dims[2];
    std::cout << std::setw(4) << i << "  " << std::left << std::setw(14) << m.kind << std::right << std::fixed
              << std::setprecision(4) << std::setw(10) << 1e3 * d.equivalent_diameter << std::setprecision(3)
              << std::setw(12) << d.sphericity << std::setw(8) << d.elongation << std::setw(7) << d.flatness
              << std::setw(9) << d.convexity << std::setw(7) << m.nodes.size() << "  " << grid.str() << "\n";
  }
  if (shown < g.size()) std::cout << "  ... (" << g.size() - shown << " more; --json lists all)\n";
  const morphology::LibraryStatistics s = morphology::library_statistics(g);
  std::cout << "summary:\n" << format_statistics(s);
  std::cout << "memory: grids " << format_bytes(grid_bytes) << " (float), nodes " << format_bytes(node_bytes)
            << " (float xyz), " << format_bytes((grid_bytes + node_bytes) / std::max<size_t>(1, g.size()))
            << " per morphology\n";
  return 0;
}

int export_meshes(const std::string& path, const std::string& ids_spec, const std::string& format,
                  const std::string& output, int width) {
  const morphology::MorphologyLibrary lib = morphology::read_morphology_library(path);
  const std::vector<int> ids = parse_ids(ids_spec, static_cast<int>(lib.grains.size()));
  require(!ids.empty(), "--ids selects no morphology");
  std::vector<morphology::TriangleMesh> meshes;
  for (int id : ids) meshes.push_back(morphology::extract_surface(lib.grains[static_cast<size_t>(id)]));
  // Lay the grains out on a grid, spaced by the largest bounding radius.
  double rmax = 0;
  for (int id : ids) rmax = std::max(rmax, lib.grains[static_cast<size_t>(id)].bounding_radius);
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(ids.size()))));
  std::vector<Vec3d> offsets;
  for (size_t i = 0; i < ids.size(); ++i)
    offsets.push_back(
        {2.2 * rmax * static_cast<double>(i % cols), 0.0, -2.2 * rmax * static_cast<double>(i / cols)});
  if (format == "png") {
    std::vector<viz::RenderMesh> rm;
    const std::array<std::array<uint8_t, 3>, 5> palette = {
        {{196, 164, 116}, {181, 142, 98}, {210, 184, 140}, {160, 130, 100}, {188, 150, 110}}};
    for (size_t i = 0; i < meshes.size(); ++i) {
      viz::RenderMesh m;
      for (const auto& v : meshes[i].vertices)
        m.vertices.push_back({v[0] + offsets[i][0], v[1] + offsets[i][1], v[2] + offsets[i][2]});
      m.triangles = meshes[i].triangles;
      m.color = palette[i % palette.size()];
      rm.push_back(std::move(m));
    }
    const viz::Camera cam = viz::frame_meshes(rm, {0.35, 1.0, -0.45});
    io::write_png(output, viz::render_meshes(rm, cam, width, width * 3 / 4));
  } else if (format == "obj" || format == "vtk") {
    std::vector<io::SurfacePatch> patches;
    for (size_t i = 0; i < meshes.size(); ++i) {
      io::SurfacePatch p;
      p.id = ids[i];
      for (const auto& v : meshes[i].vertices)
        p.vertices.push_back({v[0] + offsets[i][0], v[1] + offsets[i][1], v[2] + offsets[i][2]});
      p.triangles = meshes[i].triangles;
      patches.push_back(std::move(p));
    }
    io::write_surfaces(output, format, patches);
  } else {
    throw Error("--format '" + format + "' is unknown (obj, vtk, png)");
  }
  std::cout << "wrote " << output << " (" << ids.size() << " grains)\n";
  return 0;
}

}  // namespace

void add_grains_commands(CLI::App& app) {
  auto* grains =
      app.add_subcommand("grains", "Grain morphology: generate, import, inspect and export shapes");
  grains->require_subcommand(1);

  auto a = std::make_shared<GenerateArgs>();
  auto* gen = grains->add_subcommand("generate", "Generate a morphology library of level-set grains");
  gen->add_option("--kind", a->kind, "sphere | ellipsoid | superellipsoid | polyhedron | sand")
      ->capture_default_str();
  gen->add_option("-n,--count", a->count, "number of morphologies")->capture_default_str();
  gen->add_option("--seed", a->seed, "random seed (results are reproducible)")->capture_default_str();
  gen->add_option("--cells-per-diameter", a->cells_per_diameter, "grid cells per equivalent diameter")
      ->capture_default_str();
  gen->add_option("--nodes", a->nodes, "surface nodes per grain")->capture_default_str();
  gen->add_option("--diameter", a->diameter, "volume-equivalent diameter [m]")->capture_default_str();
  gen->add_option("--diameter-std", a->diameter_std, "standard deviation of the diameter [m]")
      ->capture_default_str();
  gen->add_option("--radii", a->radii, "ellipsoid semi-axes a,b,c (rescaled to --diameter)")->delimiter(',');
  gen->add_option("--exponents", a->exponents, "superellipsoid exponents e1,e2")->delimiter(',');
  gen->add_option("--vertices", a->vertices, "points of a random convex polyhedron")->capture_default_str();
  gen->add_option("--elongation", a->elongation, "sand: mean elongation I/L")->capture_default_str();
  gen->add_option("--elongation-std", a->elongation_std, "sand: std of elongation")->capture_default_str();
  gen->add_option("--flatness", a->flatness, "sand: mean flatness S/I")->capture_default_str();
  gen->add_option("--flatness-std", a->flatness_std, "sand: std of flatness")->capture_default_str();
  gen->add_option("--irregularity", a->irregularity, "sand: low-order radius perturbation")
      ->capture_default_str();
  gen->add_option("--roughness", a->roughness, "sand: high-order radius perturbation")->capture_default_str();
  gen->add_option("-o,--output", a->output, "library file (HDF5)")->required();
  gen->callback([a] {
    run_in_kokkos([a] {
      morphology::MorphologyLibrary lib;
      lib.grains = morphology::generate_morphologies(*a, cli_key);
      lib.provenance = "grainlab grains generate --kind " + a->kind + " --count " + std::to_string(a->count) +
                       " --seed " + std::to_string(a->seed);
      morphology::write_morphology_library(a->output, lib);
      std::cout << "wrote " << a->output << " (" << lib.grains.size() << " " << a->kind << " morphologies)\n";
      return 0;
    });
  });

  auto imp_in = std::make_shared<std::string>();
  auto imp_out = std::make_shared<std::string>();
  auto imp = std::make_shared<morphology::VoxelImportOptions>();
  auto* im = grains->add_subcommand("import", "Import a labelled voxel volume (segmented XRCT) as a library");
  im->add_option("volume", *imp_in, "labelled volume (grainlab raw or HDF5, see docs/formats)")->required();
  im->add_option("-o,--output", *imp_out, "library file (HDF5)")->required();
  im->add_option("--spacing", imp->spacing, "level-set grid spacing [m] (0: from --cells-per-diameter)")
      ->capture_default_str();
  im->add_option("--cells-per-diameter", imp->build.cells_per_diameter, "grid cells per diameter")
      ->capture_default_str();
  im->add_option("--nodes", imp->build.nodes, "surface nodes per grain")->capture_default_str();
  im->add_option("--min-voxels", imp->min_voxels, "smallest label accepted as a grain")
      ->capture_default_str();
  im->add_option("--labels", imp->only_labels, "import only these labels")->delimiter(',');
  im->callback([imp_in, imp_out, imp] {
    run_in_kokkos([&] {
      const morphology::LabelVolume vol = morphology::read_label_volume(*imp_in);
      std::vector<std::string> warnings;
      morphology::MorphologyLibrary lib = morphology::import_label_volume(vol, *imp, &warnings);
      for (const std::string& w : warnings) std::cerr << "grainlab: warning: " << w << "\n";
      lib.provenance = "grainlab grains import " + *imp_in;
      morphology::write_morphology_library(*imp_out, lib);
      std::cout << "wrote " << *imp_out << " (" << lib.grains.size() << " grains from " << *imp_in << ")\n";
      return 0;
    });
  });

  auto info_in = std::make_shared<std::string>();
  auto info_json = std::make_shared<bool>(false);
  auto* inf = grains->add_subcommand("info", "Table of shape descriptors and memory use of a library");
  inf->add_option("library", *info_in, "library file")->required();
  inf->add_flag("--json", *info_json, "print JSON instead of a table");
  inf->callback([info_in, info_json] { run_in_kokkos([&] { return info(*info_in, *info_json); }); });

  struct ExportArgs {
    std::string in, ids = "0-3", format = "vtk", out;
    int width = 1200;
  };
  auto e = std::make_shared<ExportArgs>();
  auto* ex = grains->add_subcommand("export", "Export grain surfaces as OBJ/VTK (ParaView) or a PNG render");
  ex->add_option("library", e->in, "library file")->required();
  ex->add_option("--ids", e->ids, "morphology ids, e.g. 0,3,5-9 or all")->capture_default_str();
  ex->add_option("--format", e->format, "obj | vtk | png")->capture_default_str();
  ex->add_option("--width", e->width, "PNG width in pixels")->capture_default_str();
  ex->add_option("-o,--output", e->out, "output file")->required();
  ex->callback(
      [e] { run_in_kokkos([&] { return export_meshes(e->in, e->ids, e->format, e->out, e->width); }); });
}

}  // namespace cli
}  // namespace grainlab
