#include "ddsolver/micropolar/MicropolarHistory.hpp"

#include <algorithm>
#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {

double micropolar_work_increment(const MicropolarLayout& L, const double* z0, const double* z1) {
  const int H = L.half();
  double w = 0;
  for (int k = 0; k < H; ++k) w += 0.5 * (z0[H + k] + z1[H + k]) * (z1[k] - z0[k]);
  return w;
}

MicropolarEnergyHistory::MicropolarEnergyHistory(const HistorySpec& spec, MicropolarLayout layout,
                                                 std::vector<double> A, std::vector<double> D, int64_t points)
    : spec_(spec), layout_(layout), A_(std::move(A)), D_(std::move(D)) {
  require(spec.mode == HistoryMode::Energy, "micropolar history: mode '", history_mode_name(spec.mode),
          "' (only 'energy' is supported)");
  require(A_.size() == D_.size() && !A_.empty(), "micropolar history: ", A_.size(), " free energies and ",
          D_.size(), " dissipations for the data points");
  for (size_t i = 0; i < A_.size(); ++i)
    require(std::isfinite(A_[i]) && std::isfinite(D_[i]), "micropolar history: data point ", i,
            " has a non-finite ", spec.free_energy_column, " or ", spec.dissipation_column);
  require(points > 0, "micropolar history: no material points");
  MicropolarHistoryState virgin;
  virgin.z.assign(static_cast<size_t>(layout.state()), 0.0);
  states_.assign(static_cast<size_t>(points), virgin);
  last_.assign(static_cast<size_t>(points), 0.0);
}

bool MicropolarEnergyHistory::admissible(int64_t e, const double* y, int64_t id) const {
  const MicropolarHistoryState& h = states_[static_cast<size_t>(e)];
  const double work = micropolar_work_increment(layout_, h.z.data(), y);
  return dissipation_admissible_work(spec_, work, h.A, h.D, A_[static_cast<size_t>(id)],
                                     D_[static_cast<size_t>(id)]);
}

void MicropolarEnergyHistory::commit(const std::vector<int64_t>& ids, const std::vector<double>& y) {
  const size_t S = static_cast<size_t>(layout_.state());
  require(ids.size() == states_.size() && y.size() == ids.size() * S, "micropolar history: commit of ",
          ids.size(), " ids / ", y.size(), " values for ", states_.size(), " material points");
  for (size_t e = 0; e < ids.size(); ++e) {
    const int64_t id = ids[e];
    require(id >= 0 && id < static_cast<int64_t>(A_.size()), "micropolar history: material point ", e,
            " assigned to data point ", id, " outside [0, ", A_.size(), ")");
    MicropolarHistoryState& h = states_[e];
    const double* z1 = &y[e * S];
    const double A1 = A_[static_cast<size_t>(id)];
    last_[e] = micropolar_work_increment(layout_, h.z.data(), z1) - (A1 - h.A);
    h.D_accumulated += last_[e];
    h.z.assign(z1, z1 + S);
    h.A = A1;
    h.D = D_[static_cast<size_t>(id)];
  }
}

MicropolarInternalVariables::MicropolarInternalVariables(const HistorySpec& spec, int components,
                                                         std::vector<double> q, std::vector<double> weights,
                                                         const std::vector<double>& initial, int64_t points)
    : spec_(spec), nq_(components), q_(std::move(q)), weights_(std::move(weights)) {
  require(spec.mode == HistoryMode::InternalVariables, "micropolar internal variables: mode '",
          history_mode_name(spec.mode), "' (expected 'internal_variables')");
  require(components >= 1 && !q_.empty() && q_.size() % static_cast<size_t>(components) == 0,
          "micropolar internal variables: ", q_.size(), " values are not whole points of ", components,
          " components");
  require(weights_.size() == static_cast<size_t>(components) && initial.size() == weights_.size(),
          "micropolar internal variables: ", weights_.size(), " weights and ", initial.size(),
          " initial values for ", components, " components");
  for (size_t i = 0; i < q_.size(); ++i)
    require(std::isfinite(q_[i]), "micropolar internal variables: data point ",
            i / static_cast<size_t>(components), " has a non-finite internal variable (component ",
            i % static_cast<size_t>(components), ")");
  require(points > 0, "micropolar internal variables: no material points");
  state_.resize(static_cast<size_t>(points) * static_cast<size_t>(components));
  for (int64_t e = 0; e < points; ++e)
    std::copy(initial.begin(), initial.end(), state_.begin() + static_cast<std::ptrdiff_t>(e * components));
}

void MicropolarInternalVariables::commit(const std::vector<int64_t>& ids) {
  require(static_cast<int64_t>(ids.size()) == points(), "micropolar internal variables: commit of ",
          ids.size(), " ids for ", points(), " material points");
  for (size_t e = 0; e < ids.size(); ++e) {
    require(ids[e] >= 0 && ids[e] < data_points(), "micropolar internal variables: material point ", e,
            " assigned to data point ", ids[e], " outside [0, ", data_points(), ")");
    std::copy_n(data(ids[e]), nq_,
                state_.begin() + static_cast<std::ptrdiff_t>(e * static_cast<size_t>(nq_)));
  }
}

}  // namespace dd
}  // namespace grainlab
