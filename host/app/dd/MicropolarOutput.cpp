#include "host/app/dd/MicropolarOutput.hpp"

#include <array>

#include "host/app/dd/SolutionOutput.hpp"
#include "host/fem/VtkWriter.hpp"

namespace grainlab {
namespace dd {
namespace {

/// Positions of a state block's components in a row-major 3x3 tensor: 2D strain-like
/// [11, 12, 21, 22], 2D curvature-like [31, 32]; 3D all nine in order.
std::vector<int> tensor_slots(MicropolarDimension d, bool curvature) {
  if (d == MicropolarDimension::Spatial) return {0, 1, 2, 3, 4, 5, 6, 7, 8};
  if (curvature) return {6, 7};
  return {0, 1, 3, 4};
}

}  // namespace

std::vector<std::string> write_micropolar_step_fields(const std::string& dir, int step, const fem::Mesh& mesh,
                                                      const fem::MaterialPoints& mp,
                                                      const MicropolarSolver& solver) {
  const MicropolarDimension d = mp.dim == 2 ? MicropolarDimension::Plane : MicropolarDimension::Spatial;
  const MicropolarLayout L = solver.layout();
  const int64_t m = mp.count(), ne = mesh.element_count(), nn = mesh.node_count();
  const size_t S = static_cast<size_t>(L.state());
  // The four tensors of the local states (eps, kappa, sigma, mu) as 3x3 per material point.
  const std::array<const char*, 4> names{"strain", "curvature", "stress", "couple_stress"};
  const std::array<int, 4> begin{0, L.strain, L.half(), L.half() + L.strain};
  std::vector<fem::VtkField> points;
  for (size_t b = 0; b < 4; ++b) {
    const std::vector<int> slots = tensor_slots(d, b % 2 == 1);
    fem::VtkField f{names[b], 9, std::vector<double>(static_cast<size_t>(9 * m), 0.0)};
    for (int64_t e = 0; e < m; ++e)
      for (size_t k = 0; k < slots.size(); ++k)
        f.values[static_cast<size_t>(9 * e + slots[k])] =
            solver.states()[static_cast<size_t>(e) * S + static_cast<size_t>(begin[b]) + k];
    points.push_back(f);
  }
  std::vector<fem::VtkField> cells;
  for (const fem::VtkField& f : points)
    cells.push_back(element_average_field(f.name, 9, f.values, mp.element, mp.weight, ne));
  cells.push_back(
      element_average_field("local_distance", 1, solver.local_distance(), mp.element, mp.weight, ne));
  fem::VtkField id{"data_id", 1, {}};
  for (int64_t a : solver.assignment()) id.values.push_back(static_cast<double>(a));
  points.push_back(id);
  points.push_back({"local_distance", 1, solver.local_distance()});
  points.push_back({"weight", 1, mp.weight});
  if (const MicropolarEnergyHistory* h = solver.history()) {  // Eq. 6.31 sums, as the Cauchy "dissipation"
    fem::VtkField dis{"dissipation", 1, {}};
    for (int64_t e = 0; e < m; ++e) dis.values.push_back(h->state(e).D_accumulated);
    points.push_back(dis);
    cells.push_back(element_average_field("dissipation", 1, dis.values, mp.element, mp.weight, ne));
  }
  // Nodal (u, theta): 2D theta3 is the z component of the microrotation vector.
  const int nd = mp.dofs_per_node;
  const std::vector<fem::VtkField> nodal{
      nodal_vector_field("displacement", solver.dofs(), nn, nd, 0, mp.dim),
      nodal_vector_field("microrotation", solver.dofs(), nn, nd, mp.dim, nd - mp.dim, mp.dim == 2 ? 2 : 0)};
  const std::vector<std::string> files = step_file_names(step);
  fem::write_vtu_mesh(dir + "/" + files[0], mesh, nodal, cells);
  fem::write_vtu_points(dir + "/" + files[1], mp.position, points);
  return files;
}

}  // namespace dd
}  // namespace grainlab
