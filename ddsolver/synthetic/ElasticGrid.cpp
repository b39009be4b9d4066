#include "ddsolver/synthetic/ElasticGrid.hpp"

#include <cmath>
#include <limits>

#include "host/common/Error.hpp"

namespace grainlab {
namespace dd {

ElasticGrid::ElasticGrid(const Mat6& C_, const std::vector<int>& components_, const std::vector<double>& lo_,
                         const std::vector<double>& hi_, int n_)
    : C(C_), components(components_), lo(lo_), hi(hi_), n(n_) {
  const size_t k = components.size();
  require(k >= 1 && k <= 6, "elastic grid: 1 to 6 strain components, got ", k);
  require(lo.size() == k && hi.size() == k, "elastic grid: need one lower and upper bound per component");
  require(n >= 1, "elastic grid: points per dimension must be >= 1, got ", n);
  for (size_t i = 0; i < k; ++i) {
    require(components[i] >= 0 && components[i] < 6, "elastic grid: Mandel component ", components[i],
            " outside 0..5");
    require(std::isfinite(lo[i]) && std::isfinite(hi[i]) && hi[i] >= lo[i], "elastic grid: bad range [",
            lo[i], ", ", hi[i], "] for component ", components[i]);
  }
  const double total = std::pow(static_cast<double>(n), static_cast<double>(k));
  require(total <= static_cast<double>(std::numeric_limits<int32_t>::max()), "elastic grid: ", n, "^", k,
          " points exceed the 2^31-1 that the solvers' indices hold");
  rows_ = 1;
  for (size_t i = 0; i < k; ++i) rows_ *= n;
}

Vec6 ElasticGrid::strain(int64_t p) const {
  Vec6 e = Vec6::Zero();
  int64_t rest = p;
  for (size_t i = 0; i < components.size(); ++i) {
    const int64_t idx = rest % n;
    rest /= n;
    // Same expression as the in-memory generator ever had: bitwise the same strains.
    e[components[i]] =
        n == 1 ? 0.5 * (lo[i] + hi[i]) : lo[i] + (hi[i] - lo[i]) * static_cast<double>(idx) / (n - 1);
  }
  return e;
}

const std::vector<std::string>& elastic_columns() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> v = io::cauchy_state_columns();
    v.push_back("A");
    v.push_back("D");
    return v;
  }();
  return c;
}

void elastic_row(const Mat6& C, const Vec6& e, double* v) {
  const Vec6 s = C * e;
  for (int c = 0; c < 6; ++c) v[c] = e[c];
  for (int c = 0; c < 6; ++c) v[6 + c] = s[c];
  v[12] = 0.5 * e.dot(s);
  v[13] = 0.0;
}

void push_elastic_row(const Mat6& C, const Vec6& e, std::vector<double>& v) {
  const size_t at = v.size();
  v.resize(at + elastic_columns().size());
  elastic_row(C, e, &v[at]);
}

void elastic_grid_rows(const ElasticGrid& g, int64_t first, int64_t count, std::vector<double>& out) {
  require(first >= 0 && count >= 0 && first + count <= g.rows(), "elastic grid: rows [", first, ", ",
          first + count, ") outside [0, ", g.rows(), ")");
  const size_t nc = elastic_columns().size();
  out.resize(static_cast<size_t>(count) * nc);
#pragma omp parallel for schedule(static) if (count > 4096)
  for (int64_t r = 0; r < count; ++r)
    elastic_row(g.C, g.strain(first + r), &out[static_cast<size_t>(r) * nc]);
}

io::Attributes elastic_grid_provenance(const ElasticGrid& g) {
  return {{"generator", "elastic_grid"}, {"points_per_dimension", std::to_string(g.n)}};
}

int64_t write_elastic_grid_dataset(const std::string& path, const ElasticGrid& g,
                                   const io::Attributes& extra_provenance, int64_t block_rows) {
  require(block_rows > 0, "elastic grid: block_rows must be positive, got ", block_rows);
  io::Attributes prov = elastic_grid_provenance(g);
  prov.insert(prov.end(), extra_provenance.begin(), extra_provenance.end());
  io::MaterialDataSetWriter w(path, elastic_columns(), prov);
  w.begin_trajectory("grid");
  std::vector<double> block;
  for (int64_t first = 0; first < g.rows(); first += block_rows) {
    elastic_grid_rows(g, first, std::min(block_rows, g.rows() - first), block);
    w.append_rows(block);
  }
  w.commit();
  return w.total_rows();
}

}  // namespace dd
}  // namespace grainlab
