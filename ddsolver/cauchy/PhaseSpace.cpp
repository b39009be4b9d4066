#include "ddsolver/cauchy/PhaseSpace.hpp"

#include <cmath>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {

PhaseSpace::PhaseSpace(const Metric& metric, const HistorySpec& history, const DataPoints& data,
                       StateCoordinates state)
    : metric_(metric), state_(state) {
  dims_ = state == StateCoordinates::StrainStress ? 12 : 6;
  if (history.mode == HistoryMode::Energy) {
    require(data.has_energy(), "energy-based history: the data points carry no free energy / dissipation");
    require(std::isfinite(history.energy_weight) && history.energy_weight >= 0,
            "energy-based history: energy_weight must be >= 0, got ", history.energy_weight);
    if (history.energy_weight > 0) {
      energy_ = true;
      energy_scale_ = history.energy_weight / std::sqrt(metric.scale());
      dims_ += 1;
    }
  }
  if (history.mode == HistoryMode::InternalVariables) {
    nq_ = data.nq;
    q_weight_ = data.q_weight;
    dims_ += nq_;
  }
  history_ = history_mode_name(history.mode);
}

void PhaseSpace::point(const DataPoints& data, int64_t i, double* out) const {
  int o = 0;
  if (state_ != StateCoordinates::Stress) {
    const Vec6 e = metric_.strain_coordinates(data.strain(i));
    for (int c = 0; c < 6; ++c) out[o++] = e[c];
  }
  if (state_ != StateCoordinates::Strain) {
    const Vec6 s = metric_.stress_coordinates(data.stress(i));
    for (int c = 0; c < 6; ++c) out[o++] = s[c];
  }
  if (energy_) out[o++] = energy_scale_ * data.D[static_cast<size_t>(i)];
  for (int c = 0; c < nq_; ++c)
    out[o++] = q_weight_[static_cast<size_t>(c)] * data.q[static_cast<size_t>(i * nq_ + c)];
}

namespace {
/// \brief Room for one phase-space point: on the stack up to 64 coordinates, else on the heap.
class PointScratch {
 public:
  explicit PointScratch(int dims) {
    if (dims > 64) heap_.resize(static_cast<size_t>(dims));
  }
  double* data() { return heap_.empty() ? stack_ : heap_.data(); }

 private:
  double stack_[64];
  std::vector<double> heap_;
};
}  // namespace

std::vector<float> PhaseSpace::data_coordinates(const DataPoints& data) const {
  std::vector<float> x(static_cast<size_t>(data.n * dims_));
  const int64_t n = data.n;
#pragma omp parallel for schedule(static) if (n > 4096)
  for (int64_t i = 0; i < n; ++i) {
    PointScratch scratch(dims_);
    double* p = scratch.data();
    point(data, i, p);
    for (int c = 0; c < dims_; ++c) x[static_cast<size_t>(i * dims_ + c)] = static_cast<float>(p[c]);
  }
  return x;
}

void PhaseSpace::query(const Vec6& eps, const Vec6& sig, const HistoryState& h, double* out) const {
  int o = 0;
  if (state_ != StateCoordinates::Stress) {
    const Vec6 e = metric_.strain_coordinates(eps);
    for (int c = 0; c < 6; ++c) out[o++] = e[c];
  }
  if (state_ != StateCoordinates::Strain) {
    const Vec6 s = metric_.stress_coordinates(sig);
    for (int c = 0; c < 6; ++c) out[o++] = s[c];
  }
  if (energy_) out[o++] = energy_scale_ * h.D;
  for (int c = 0; c < nq_; ++c) out[o++] = q_weight_[static_cast<size_t>(c)] * h.q[static_cast<size_t>(c)];
}

double PhaseSpace::squared_distance(const double* query, const DataPoints& data, int64_t i) const {
  PointScratch scratch(dims_);
  double* p = scratch.data();
  point(data, i, p);
  double s = 0;
  for (int c = 0; c < dims_; ++c) s += (query[c] - p[c]) * (query[c] - p[c]);
  return s;
}

double PhaseSpace::history_squared_distance(const double* query, const DataPoints& data, int64_t i) const {
  const double* h = query + mechanical_dims();
  double s = 0;
  int o = 0;
  if (energy_) {
    const double d = h[o++] - energy_scale_ * data.D[static_cast<size_t>(i)];
    s += d * d;
  }
  for (int c = 0; c < nq_; ++c) {
    const double d = h[o++] - q_weight_[static_cast<size_t>(c)] * data.q[static_cast<size_t>(i * nq_ + c)];
    s += d * d;
  }
  return s;
}

std::string PhaseSpace::describe() const {
  const char* st = state_ == StateCoordinates::StrainStress ? "eps'=C^1/2 eps, sig'=C^-1/2 sig"
                   : state_ == StateCoordinates::Strain     ? "eps'=C^1/2 eps"
                                                            : "sig'=C^-1/2 sig";
  return cat(st, "; metric ", metric_.description(), "; history ", history_,
             energy_ ? "; dissipation coordinate" : "",
             nq_ > 0 ? cat("; ", nq_, " internal-variable coordinates") : std::string(), "; dims ", dims_);
}

}  // namespace dd
}  // namespace grainlab
