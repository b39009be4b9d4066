/// \file BruteForceIndex.hpp
/// \brief ClosestPointIndex over the Kokkos brute-force kernel ("bruteforce"): the
///        points live on ExecSpace's memory (a host copy is kept for the exact
///        restricted scan and for saving).
#pragma once

#include <algorithm>
#include <string>

#include "search/BruteForceKnn.hpp"
#include "search/ClosestPointIndex.hpp"
#include "search/HostScan.hpp"
#include "search/IndexFile.hpp"
#include "search/SearchError.hpp"

namespace grainlab {
namespace search {

/// \brief Exact index: every query scans all points on ExecSpace.
template <class ExecSpace>
class BruteForceIndex final : public ClosestPointIndex {
  using Knn = BruteForceKnn<ExecSpace>;
  using points_type = typename Knn::points_type;
  using host_points_type = typename points_type::HostMirror;

 public:
  /// \brief Empty index of dimension d; Kokkos must be initialized.
  explicit BruteForceIndex(int d) : dims_(d) {
    check(Kokkos::is_initialized(), "search index 'bruteforce' needs Kokkos to be initialized");
  }

  std::string name() const override { return "bruteforce"; }
  int dims() const override { return dims_; }
  int64_t size() const override { return knn_.size(); }
  bool is_exact() const override { return true; }

 protected:
  void do_build(const float* points, int64_t n) override {
    points_type dev("grainlab::search::BruteForceIndex::points", n, dims_);
    host_ = Kokkos::create_mirror_view(dev);
    std::copy_n(points, n * dims_, host_.data());
    Kokkos::deep_copy(dev, host_);
    knn_ = Knn(dev);
  }

  void do_query(const float* q, int64_t nq, int64_t k, int64_t* ids, float* sqd) const override {
    points_type dq("grainlab::search::BruteForceIndex::queries", nq, dims_);
    auto hq = Kokkos::create_mirror_view(dq);
    std::copy_n(q, nq * dims_, hq.data());
    Kokkos::deep_copy(dq, hq);
    typename Knn::ids_type dids("grainlab::search::BruteForceIndex::ids", nq, k);
    typename Knn::dist_type dd("grainlab::search::BruteForceIndex::sqd", nq, k);
    knn_.query(dq, static_cast<int>(k), dids, dd);
    auto hids = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), dids);
    auto hd = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), dd);
    std::copy_n(hids.data(), nq * k, ids);
    std::copy_n(hd.data(), nq * k, sqd);
  }

  void do_query_exact(const float* q, int64_t nq, int64_t k, int64_t* ids, float* sqd) const override {
    do_query(q, nq, k, ids, sqd);
  }

  int64_t do_scan_admissible(const float* query, int64_t query_row, int64_t k, const AdmissibleFn& admissible,
                             int64_t* ids, float* sqd) const override {
    return scan_admissible_rows(host_.data(), size(), dims_, nullptr, query, query_row, k, admissible, ids,
                                sqd);
  }

  void do_get_point(int64_t id, float* out) const override {
    std::copy_n(host_.data() + id * dims_, dims_, out);
  }

  void write_payload(std::FILE* file, const std::string& path) const override {
    detail::write_bytes(file, path, host_.data(), static_cast<size_t>(size() * dims_) * sizeof(float));
  }

  void read_payload(std::FILE* file, const std::string& path, const SavedIndexInfo& info) override {
    host_points_type h("grainlab::search::BruteForceIndex::host_points", info.size, dims_);
    detail::read_bytes(file, path, h.data(), static_cast<size_t>(info.size * dims_) * sizeof(float));
    do_build(h.data(), info.size);
  }

 private:
  int dims_;
  Knn knn_;
  host_points_type host_;
};

}  // namespace search
}  // namespace grainlab
