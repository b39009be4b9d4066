/// \file MicropolarRecipe.hpp
/// \brief The micropolar part of a `dd solve` recipe ([solver] continuum = "micropolar",
///        docs/formats/dd-recipe.md): the metric of Eqs. 6.9-6.11 (fixed or
///        parameter-free, the six isotropic coefficients), the couple tractions, the
///        classical micropolar reference, and the Dirichlet components of the
///        microrotations; their validation against the thesis' constraints.
#pragma once

#include <string>
#include <vector>

#include "ddsolver/micropolar/MicropolarMetric.hpp"
#include "ddsolver/micropolar/MicropolarState.hpp"
#include "host/fem/BoundaryConditions.hpp"

namespace grainlab {

namespace io {
class TomlTable;  // host/io/TomlTable.hpp (toml11 stays out of installed headers)
}  // namespace io

namespace dd {

/// \brief Recipe encoding of a microrotation component in fem::DirichletCondition::component:
///        kRotationComponent + axis (axis 0, 1, 2 = theta_x, theta_y, theta_z); the dof
///        component of a mesh comes from micropolar_dirichlet().
constexpr int kRotationComponent = 3;

/// \brief The micropolar sections of a recipe.
struct MicropolarRecipe {
  std::string metric_type = "fixed";                     ///< [metric] type: "fixed" | "parameter_free"
  MicropolarModuli metric;                               ///< [metric] lambda, mu, kappa, alpha, beta, gamma
  PlaneCondition metric_plane = PlaneCondition::Strain;  ///< 2D: lambda is a plane-stress modulus
  double bound_ratio = 2.0;                              ///< [metric] bound_ratio (parameter_free)
  std::vector<fem::NeumannCondition> couples;            ///< [[couple]]: traction = couple vector
  MicropolarModuli reference;                            ///< [reference] moduli
  PlaneCondition reference_plane = PlaneCondition::Strain;
};

/// \brief Name of a Dirichlet component as written in recipes and output columns:
///        "x", "y", "z", "theta_x", "theta_y", "theta_z".
std::string dirichlet_component_name(int component);

/// \brief The six coefficients of `t` (keys lambda, mu, kappa, beta, gamma required; alpha
///        defaults to 0, it does not enter plane problems).
MicropolarModuli parse_micropolar_moduli(const io::TomlTable& t);

/// \brief `plane` key of `t`: "strain" (default) or "stress".
PlaneCondition parse_plane_condition(const io::TomlTable& t);

/// \brief [metric] of a micropolar recipe (keys type, plane, bound_ratio and the moduli).
void parse_micropolar_metric(const io::TomlTable& metric, MicropolarRecipe& out);

/// \brief The metric options of the solver for a problem of dimension d: the recipe's
///        coefficients validated against the constraints after Eq. 6.11 (the message names
///        `where` and the coefficient, i.e. the key), in 2D plane stress mapped to the
///        solver's family (lambda -> 2 lambda mu / (lambda + 2 mu)), bound ratio 1 for "fixed".
MicropolarMetricOptions micropolar_metric_options(const MicropolarRecipe& r, MicropolarDimension d,
                                                  const std::string& where);

/// \brief Dirichlet conditions with the dof components of a micropolar mesh of dimension
///        `dim` (u: 0..dim-1; theta_z in 2D: 2; theta_x..z in 3D: 3..5); throws naming
///        `where` for a displacement z in 2D or an in-plane rotation in 2D.
std::vector<fem::DirichletCondition> micropolar_dirichlet(const std::vector<fem::DirichletCondition>& bcs,
                                                          int dim, const std::string& where);

}  // namespace dd
}  // namespace grainlab
