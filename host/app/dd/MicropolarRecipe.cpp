#include "host/app/dd/MicropolarRecipe.hpp"

#include "ddsolver/micropolar/MicropolarElasticity.hpp"
#include "host/app/dd/Recipe.hpp"
#include "host/common/Error.hpp"
#include "host/common/Limits.hpp"
#include "host/io/TomlTable.hpp"

namespace grainlab {
namespace dd {

std::string dirichlet_component_name(int component) {
  const bool rotation = component >= kRotationComponent;
  const int axis = rotation ? component - kRotationComponent : component;
  require(axis >= 0 && axis <= 2, "internal: Dirichlet component ", component);
  return cat(rotation ? "theta_" : "", "xyz"[axis]);
}

MicropolarModuli parse_micropolar_moduli(const io::TomlTable& t) {
  // Magnitudes within the plausible range first (docs/formats/dd-recipe.md "Ranges"); the
  // constraints after thesis Eq. 6.11 follow once the dimension is known.
  const double max = ranges::kModulusMax;
  MicropolarModuli m;
  m.lambda = t.number_in("lambda", -max, max, "Pa");
  m.mu = t.number_in("mu", -max, max, "Pa");
  m.kappa = t.number_in("kappa", -max, max, "Pa");
  m.alpha = t.number_in_or("alpha", 0.0, -max, max, "N");
  m.beta = t.number_in("beta", -max, max, "N");
  m.gamma = t.number_in("gamma", -max, max, "N");
  return m;
}

PlaneCondition parse_plane_condition(const io::TomlTable& t) {
  const std::string p = t.string_or("plane", "strain");
  if (p == "strain") return PlaneCondition::Strain;
  if (p == "stress") return PlaneCondition::Stress;
  throw Error(t.key("plane") + ": must be \"strain\" or \"stress\", got '" + p + "'");
}

void parse_micropolar_metric(const io::TomlTable& metric, MicropolarRecipe& out) {
  metric.allow({"type", "plane", "bound_ratio", "lambda", "mu", "kappa", "alpha", "beta", "gamma"});
  out.metric_type = metric.string_or("type", "fixed");
  require(out.metric_type == "fixed" || out.metric_type == "parameter_free", metric.key("type"),
          ": unknown micropolar metric '", out.metric_type, "' (known: fixed, parameter_free)");
  out.metric = parse_micropolar_moduli(metric);
  out.metric_plane = parse_plane_condition(metric);
  require(out.metric_type == "parameter_free" || !metric.has("bound_ratio"), metric.key("bound_ratio"),
          " applies to type = \"parameter_free\" only");
  out.bound_ratio = metric.number_or("bound_ratio", 2.0);
  require(out.bound_ratio >= 1.0, metric.key("bound_ratio"),
          " must be >= 1 (each block modulus within [a / r, a r]), got ", out.bound_ratio);
  require_in_range(out.bound_ratio, 1.0, ranges::kBoundRatioMax, metric.key("bound_ratio"));
}

MicropolarMetricOptions micropolar_metric_options(const MicropolarRecipe& r, MicropolarDimension d,
                                                  const std::string& where) {
  // The constraints after Eq. 6.11 on the coefficients as given (a plane-stress lambda
  // is exactly constrained by lambda > -2 mu / 3), named like the recipe keys.
  validate_micropolar_moduli(r.metric, d, where + " (constraints after thesis Eq. 6.11)");
  MicropolarMetricOptions o;
  o.dimension = d;
  o.plane = PlaneCondition::Strain;  // the solver's metric family (MicropolarSolver.hpp)
  o.reference = r.metric;
  if (d == MicropolarDimension::Plane && r.metric_plane == PlaneCondition::Stress)
    o.reference.lambda = 2.0 * r.metric.lambda * r.metric.mu / (r.metric.lambda + 2.0 * r.metric.mu);
  o.bound_ratio = r.metric_type == "fixed" ? 1.0 : r.bound_ratio;
  return o;
}

std::vector<fem::DirichletCondition> micropolar_dirichlet(const std::vector<fem::DirichletCondition>& bcs,
                                                          int dim, const std::string& where) {
  std::vector<fem::DirichletCondition> out = bcs;
  for (fem::DirichletCondition& c : out) {
    const std::string name = dirichlet_component_name(c.component);
    if (c.component < kRotationComponent) {
      require(c.component < dim, where, ": [[dirichlet]] on '", c.boundary, "': component ", name, " in a ",
              dim, "D mesh");
    } else if (dim == 2) {
      require(c.component == kRotationComponent + 2, where, ": [[dirichlet]] on '", c.boundary,
              "': component ", name, " in a 2D mesh (the plane microrotation is theta_z)");
      c.component = 2;
    } else {
      c.component = dim + (c.component - kRotationComponent);
    }
  }
  return out;
}

}  // namespace dd
}  // namespace grainlab
