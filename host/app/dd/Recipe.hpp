/// \file Recipe.hpp
/// \brief The `grainlab dd solve` recipe (TOML, docs/formats/dd-recipe.md): mesh,
///        boundary conditions with load histories, material data set, metric, index,
///        history parametrization, solver controls and outputs.
#pragma once

#include <string>
#include <vector>

#include "ddsolver/cauchy/FixedPointSolver.hpp"
#include "ddsolver/core/History.hpp"
#include "ddsolver/core/Mandel.hpp"
#include "ddsolver/core/Metric.hpp"
#include "host/app/dd/MicropolarRecipe.hpp"
#include "host/fem/BoundaryConditions.hpp"
#include "host/fem/Mesh.hpp"

namespace grainlab {
namespace dd {

/// \brief Recipe schema version written by this build; versions 1 (Cauchy only) and 2
///        (adds [solver] continuum, micropolar metric, [[couple]], theta components) are read.
constexpr int64_t kDdRecipeVersion = 2;

/// \brief The plausible ranges of a recipe's physical values (docs/formats/dd-recipe.md
///        "Ranges"): wide enough for any boundary value problem in SI units, narrow enough
///        to refuse a value that cannot describe one (a displacement of 9.2e18 m) before
///        it overflows the solve or ends in an unrelated failure later.
namespace ranges {
constexpr double kLengthMin = 1e-9, kLengthMax = 1e9;  ///< mesh sizes, half_width, radius [m]
constexpr double kDisplacementMax = 1e9;               ///< |[[dirichlet]] value| of x, y, z [m]
constexpr double kRotationMax = 1e3;                   ///< |[[dirichlet]] value| of theta_* [rad]
constexpr double kLoadMax = 1e12;    ///< |traction| [Pa or N], |couple| [N/m or N m], also x factor
constexpr double kFactorMax = 1e12;  ///< |factor| of a [[neumann]] or [[couple]]
constexpr double kYoungMin = 1e-6, kYoungMax = 1e13;  ///< young of [metric] and [reference] [Pa]
constexpr double kModulusMax = 1e13;  ///< |[metric] matrix entry| [Pa], |micropolar coefficient| [Pa or N]
constexpr double kGradingMin = 1e-3, kGradingMax = 1e3;  ///< plate_with_hole grading
constexpr double kBoundRatioMax = 1e6;                   ///< [metric] bound_ratio in [1, 1e6]
constexpr double kAbsTolMax = 1e12;                      ///< [history] dissipation_abs_tol [Pa]
constexpr double kEnergyWeightMax = 1e6;                 ///< [history] energy_weight in [0, 1e6]
constexpr double kGroupWeightMax = 1e7;                  ///< |[[history.group]] weight| [sqrt(Pa)]
}  // namespace ranges

/// \brief [mesh]: one of "rectangle", "box", "plate_with_hole", "gmsh".
struct MeshRecipe {
  std::string type;
  std::string elements;         ///< "quad"/"triangle" (2D), "hex"/"tet" (box)
  std::vector<double> size;     ///< rectangle [lx, ly], box [lx, ly, lz] [m]
  std::vector<int> cells;       ///< rectangle [nx, ny], box [nx, ny, nz]
  double half_width = 1.0;      ///< plate_with_hole [m]
  double radius = 0.2;          ///< plate_with_hole [m]
  int n_arc = 8, n_radial = 8;  ///< plate_with_hole
  double grading = 1.0;         ///< plate_with_hole
  std::string file;             ///< gmsh (absolute, resolved against the recipe folder)
};

/// \brief [metric]: "isotropic" (young, poisson), "matrix" (6x6 Mandel rows) or
///        "parameter_free" (reference young, poisson and bound_ratio: thesis Eq. 6.9 for
///        the local continuum, 3K and 2G minimised within a factor bound_ratio).
struct MetricRecipe {
  std::string type = "isotropic";
  double young = 0, poisson = 0;
  Mat6 matrix = Mat6::Zero();
  double bound_ratio = 2.0;  ///< parameter_free
};

/// \brief A parsed and validated recipe.
struct DdRecipe {
  std::string path;                  ///< the recipe file
  std::string continuum = "cauchy";  ///< [solver] continuum: "cauchy" | "micropolar"
  MicropolarRecipe micropolar;       ///< micropolar metric, couples, reference (continuum micropolar)
  std::string directory;             ///< its folder (relative paths are resolved against it)
  MeshRecipe mesh;
  int steps = 1;
  std::vector<fem::DirichletCondition> dirichlet;
  std::vector<fem::NeumannCondition> neumann;
  std::string data_file;  ///< material data set (resolved)
  MetricRecipe metric;
  std::string index = "flat";
  bool warm_start = true;
  std::string index_file;  ///< optional saved index (resolved), from `dd index build`
  /// [search] tracker: answer the unrestricted assignments through the certified tracker
  /// (search::ClosestPointTracker, lists of tracker_list candidates); fixed metrics only.
  bool tracker = false;
  int64_t tracker_list = 16;
  HistorySpec history;
  SolverOptions solver;
  std::string output_dir;  ///< resolved
  bool write_vtk = true;
  bool write_plots = true;
  bool has_reference = false;  ///< [reference]: linear elastic FEM solution for comparison
  /// \brief Whether the recipe solves a micropolar continuum (Algorithm 5).
  bool is_micropolar() const { return continuum == "micropolar"; }
  double reference_young = 0, reference_poisson = 0;
};

/// \brief Parse a recipe; errors name the file and the key (unknown keys are refused).
DdRecipe parse_dd_recipe(const std::string& path);

/// \brief The mesh described by the recipe (built or imported, validated).
fem::Mesh build_recipe_mesh(const DdRecipe& r);

/// \brief Open and validate the files a recipe names (`grainlab dd solve --check`): builds
///        and validates the mesh (a Gmsh file read), reads the material data set's header
///        and checks the saved index opens; a failure names the key.
void check_dd_recipe_files(const DdRecipe& r);

/// \brief The micropolar metric of a micropolar recipe for a mesh of dimension mesh_dim
///        (validated; errors name the recipe, [metric] and the coefficient key).
MicropolarMetricOptions build_recipe_micropolar_metric(const DdRecipe& r, int mesh_dim);

/// \brief The metric described by a Cauchy recipe (validated SPD; parameter_free: the
///        isotropic reference).
Metric build_recipe_metric(const DdRecipe& r);

}  // namespace dd
}  // namespace grainlab
