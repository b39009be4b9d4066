/// \file ClosestPointIndex.hpp
/// \brief Interface of a nearest-neighbour index over material data points
///        (row-major float32 coordinates, plain Euclidean distance).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace grainlab {
namespace search {

/// \brief Result of a batched k-nearest query: nq*k ids and squared distances,
///        row per query, nearest first; id -1 where fewer than k points exist.
struct KnnResult {
  int64_t k = 0;
  std::vector<int64_t> ids;
  std::vector<float> sq_distances;
};

/// \brief A closest-point index. Data are in the transformed coordinates in which
///        the data-driven distance is Euclidean (see ddsolver's metric transform).
class ClosestPointIndex {
 public:
  virtual ~ClosestPointIndex() = default;
  /// \brief Name with parameters, e.g. "flat" or "hnsw:M=32,efSearch=64".
  virtual std::string name() const = 0;
  /// \brief Dimension of the points.
  virtual int dims() const = 0;
  /// \brief Number of indexed points.
  virtual int64_t size() const = 0;
  /// \brief Index n points (row-major n x dims()). Replaces any previous content.
  virtual void build(const float* points, int64_t n) = 0;
  /// \brief k nearest neighbours of nq queries (row-major nq x dims()).
  virtual KnnResult query(const float* queries, int64_t nq, int64_t k) const = 0;
};

/// \brief Create an index by name: "flat" (exact, FAISS IndexFlatL2).
std::unique_ptr<ClosestPointIndex> make_index(const std::string& spec, int dims);

}  // namespace search
}  // namespace grainlab
