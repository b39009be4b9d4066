/// \file KdTreeIndex.cpp
/// \brief "kdtree[:leaf=32]": exact k-nearest search in a k-d tree. Points are stored
///        once, as float32 in leaf order, with the storage-to-id permutation and its
///        inverse (n*d*4 + n*8 bytes) and a compact node array (about 2n/leaf nodes of
///        12 bytes plus a float bounding box, 8d bytes: 6% of the points at leaf=32, d=12). Build: median
///        split on the dimension of widest spread (quickselect on the rows themselves, so every pass is
///        sequential in memory), the top levels serially and the subtrees below in parallel, with a node
///        layout that does not depend on the thread count. Query: depth-first, nearer child first, pruned by
///        the distance to each node's full bounding box (2d floats per node: for data on
///        a low-dimensional manifold queried from off the manifold, split-plane bounds
///        alone miss the normal offset and visit far too many leaves); squared distances
///        accumulated in double in dimension order and ranked by (distance, id), so
///        answers equal the brute force exactly.
#include "search/KdTreeIndex.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "search/FiniteCheck.hpp"
#include "search/IndexFile.hpp"
#include "search/IndexKinds.hpp"
#include "search/SearchError.hpp"

namespace grainlab {
namespace search {
namespace {

/// Inner node: split dimension `dim` (median split: the left subtree's rows have
/// coordinate dim <= the right subtree's), children `left`, `right`. Leaf: dim = -1 and
/// the storage rows [left, right). Bounds for the search are the per-node boxes.
struct KdNode {
  int32_t dim;
  int32_t left;
  int32_t right;
};

/// Levels built serially before the subtrees are built in parallel (2^5 = 32 subtrees,
/// a fixed number so that the node layout is the same for any thread count).
constexpr int kTopDepth = 5;

/// Relative slack of the pruning test: the box distance, summed in another order and
/// over fewer terms than a point's distance, may exceed it by a few ulp; pruning only
/// beyond this margin keeps the search exact (ties included).
constexpr double kPruneSlack = 1e-9;

/// The k best (squared distance in double, id) of one query, sorted by distance, then id.
class KBest {
 public:
  KBest(int64_t k, double* d, int64_t* ids) : k_(k), d_(d), ids_(ids) {
    for (int64_t j = 0; j < k_; ++j) {
      d_[j] = std::numeric_limits<double>::infinity();
      ids_[j] = -1;
    }
  }
  bool accepts(double d, int64_t id) const {
    return count_ < k_ || d < d_[k_ - 1] || (d == d_[k_ - 1] && id < ids_[k_ - 1]);
  }
  void insert(double d, int64_t id) {
    int64_t j = count_ < k_ ? count_++ : k_ - 1;
    while (j > 0 && (d < d_[j - 1] || (d == d_[j - 1] && id < ids_[j - 1]))) {
      d_[j] = d_[j - 1];
      ids_[j] = ids_[j - 1];
      --j;
    }
    d_[j] = d;
    ids_[j] = id;
  }
  /// Whether a subtree with box distance lower bound `lb` can be skipped.
  bool prunes(double lb) const { return count_ == k_ && lb * (1.0 - kPruneSlack) > d_[k_ - 1]; }
  int64_t count() const { return count_; }
  /// Current k-th distance (+infinity while fewer than k are held).
  double bound() const { return d_[k_ - 1]; }

 private:
  int64_t k_;
  double* d_;
  int64_t* ids_;
  int64_t count_ = 0;
};

/// Squared distance between a double query and a float row, accumulated in double in
/// dimension order (the same operations as the brute-force kernel).
template <int D>
inline double sq_dist(const double* q, const float* p, int d) {
  const int n = D > 0 ? D : d;
  double s = 0.0;
  for (int j = 0; j < n; ++j) {
    const double t = q[j] - static_cast<double>(p[j]);
    s += t * t;
  }
  return s;
}

/// The same sum, abandoned (returning a partial sum above `bound`) once the first half
/// of the dimensions already exceeds `bound`. Adding non-negative terms never lowers a
/// rounded double sum, so an abandoned point could not have entered the k best, and a
/// completed sum is bit-identical to sq_dist.
template <int D>
inline double sq_dist_bounded(const double* q, const float* p, int d, double bound) {
  const int n = D > 0 ? D : d;
  const int half = n / 2;
  double s = 0.0;
  for (int j = 0; j < half; ++j) {
    const double t = q[j] - static_cast<double>(p[j]);
    s += t * t;
  }
  if (s > bound) return s;
  for (int j = half; j < n; ++j) {
    const double t = q[j] - static_cast<double>(p[j]);
    s += t * t;
  }
  return s;
}

/// Row-major float rows with their ids, permuted together.
struct RowSet {
  float* p;
  int32_t* ids;
  int d;
  float key(int64_t i, int dim) const { return p[i * d + dim]; }
  void swap_rows(int64_t i, int64_t j) const {
    std::swap_ranges(p + i * d, p + i * d + d, p + j * d);
    std::swap(ids[i], ids[j]);
  }
};

/// Quickselect on rows [lo, hi) by coordinate `dim`: afterwards row nth holds the value
/// of rank nth, rows before it are <= and rows after it >= that value. Deterministic
/// (median-of-three pivots, Hoare partition, which handles repeated values well).
void select_rows(const RowSet& rs, int64_t lo, int64_t hi, int64_t nth, int dim) {
  int64_t l = lo, h = hi - 1;
  while (h > l) {
    if (h - l < 16) {
      for (int64_t i = l + 1; i <= h; ++i)
        for (int64_t j = i; j > l && rs.key(j, dim) < rs.key(j - 1, dim); --j) rs.swap_rows(j, j - 1);
      return;
    }
    const float a = rs.key(l, dim), b = rs.key(l + (h - l) / 2, dim), c = rs.key(h, dim);
    const float pivot = std::max(std::min(a, b), std::min(std::max(a, b), c));
    int64_t i = l, j = h;
    while (i <= j) {
      while (rs.key(i, dim) < pivot) ++i;
      while (rs.key(j, dim) > pivot) --j;
      if (i <= j) {
        rs.swap_rows(i, j);
        ++i;
        --j;
      }
    }
    if (nth <= j)
      h = j;
    else if (nth >= i)
      l = i;
    else
      return;
  }
}

/// Subtree whose construction is deferred to the parallel phase; the child reference
/// in the top nodes is encoded as -(slot + 2).
struct Deferred {
  int64_t begin;
  int64_t end;
};

class KdTreeIndex final : public ClosestPointIndex {
 public:
  KdTreeIndex(int d, int64_t leaf) : d_(d), leaf_(leaf) {}
  std::string name() const override { return "kdtree:leaf=" + std::to_string(leaf_); }
  int dims() const override { return d_; }
  int64_t size() const override { return n_; }
  bool is_exact() const override { return true; }

  /// Take over validated row-major points and build the tree.
  void adopt(std::vector<float>&& points) {
    n_ = static_cast<int64_t>(points.size()) / d_;
    pts_ = std::move(points);
    ids_.resize(static_cast<size_t>(n_));
    std::iota(ids_.begin(), ids_.end(), 0);
    build_tree();
    fill_positions();
    compute_boxes();
  }

 protected:
  void do_build(const float* points, int64_t n) override {
    adopt(std::vector<float>(points, points + n * d_));
  }

  void do_query(const float* q, int64_t nq, int64_t k, int64_t* ids, float* sqd) const override {
    WarmStats ignored;
    run_queries(q, nq, k, nullptr, ids, sqd, ignored);
  }
  void do_query_exact(const float* q, int64_t nq, int64_t k, int64_t* ids, float* sqd) const override {
    do_query(q, nq, k, ids, sqd);
  }
  void do_query_warm(const float* q, int64_t nq, int64_t k, const int64_t* previous, int64_t* ids, float* sqd,
                     WarmStats& stats) const override {
    run_queries(q, nq, k, previous, ids, sqd, stats);
  }

  int64_t do_scan_admissible(const float* query, int64_t query_row, int64_t k, const AdmissibleFn& admissible,
                             int64_t* ids, float* sqd) const override {
    std::vector<double> qd(query, query + d_), bd(static_cast<size_t>(k));
    KBest best(k, bd.data(), ids);
    Search s{qd.data(), &best, -1, query_row, &admissible, 0, 0};
    dispatch([&](auto D) { visit<decltype(D)::value, true>(s, 0); });
    for (int64_t j = 0; j < k; ++j) sqd[j] = static_cast<float>(bd[static_cast<size_t>(j)]);
    return best.count();
  }

  void do_get_point(int64_t id, float* out) const override {
    const float* p = pts_.data() + static_cast<int64_t>(pos_[static_cast<size_t>(id)]) * d_;
    std::copy_n(p, d_, out);
  }

  void write_payload(std::FILE* file, const std::string& path) const override {
    const int64_t head[4] = {n_, d_, leaf_, static_cast<int64_t>(nodes_.size())};
    detail::write_bytes(file, path, head, sizeof(head));
    detail::write_bytes(file, path, nodes_.data(), nodes_.size() * sizeof(KdNode));
    detail::write_bytes(file, path, pts_.data(), pts_.size() * sizeof(float));
    detail::write_bytes(file, path, ids_.data(), ids_.size() * sizeof(int32_t));
  }

  void read_payload(std::FILE* file, const std::string& path, const SavedIndexInfo& info) override {
    int64_t head[4];
    detail::read_bytes(file, path, head, sizeof(head));
    check(head[0] == info.size && head[1] == info.dims && head[2] == leaf_, "search index file '", path,
          "': k-d tree payload (n=", head[0], ", dims=", head[1], ", leaf=", head[2],
          ") disagrees with the header (size=", info.size, ", dims=", info.dims, ", spec '", info.spec, "')");
    check(head[3] >= 1 && head[3] <= 2 * head[0] + 1, "search index file '", path, "': k-d tree node count ",
          head[3], " is impossible for ", head[0], " points (corrupt payload)");
    n_ = head[0];
    nodes_.resize(static_cast<size_t>(head[3]));
    pts_.resize(static_cast<size_t>(n_ * d_));
    ids_.resize(static_cast<size_t>(n_));
    detail::read_bytes(file, path, nodes_.data(), nodes_.size() * sizeof(KdNode));
    detail::read_bytes(file, path, pts_.data(), pts_.size() * sizeof(float));
    detail::read_bytes(file, path, ids_.data(), ids_.size() * sizeof(int32_t));
    const int32_t nn = static_cast<int32_t>(nodes_.size());
    for (const KdNode& nd : nodes_) {
      const bool ok = nd.dim < 0
                          ? (nd.left >= 0 && nd.left <= nd.right && nd.right <= n_)
                          : (nd.dim < d_ && nd.left > 0 && nd.left < nn && nd.right > 0 && nd.right < nn);
      check(ok, "search index file '", path, "': k-d tree node out of range (corrupt payload)");
    }
    for (const int32_t id : ids_)
      check(id >= 0 && id < n_, "search index file '", path, "': k-d tree id ", id, " outside [0, ", n_,
            ") (corrupt payload)");
    fill_positions();
    for (int64_t i = 0; i < n_; ++i)
      check(ids_[static_cast<size_t>(pos_[static_cast<size_t>(ids_[static_cast<size_t>(i)])])] ==
                ids_[static_cast<size_t>(i)],
            "search index file '", path, "': k-d tree ids are not a permutation (corrupt payload)");
    for (size_t i = 0; i < nodes_.size(); ++i)
      check(nodes_[i].dim < 0 ||
                (nodes_[i].left > static_cast<int32_t>(i) && nodes_[i].right > static_cast<int32_t>(i)),
            "search index file '", path, "': k-d tree node ", i, " precedes its parent (corrupt payload)");
    compute_boxes();
  }

 private:
  /// State of one query's descent.
  struct Search {
    const double* q;
    KBest* best;
    int64_t skip;  // storage row already in `best` (warm start), -1: none
    int64_t row;   // query row (admissibility)
    const AdmissibleFn* admissible;
    int64_t evaluations;
    int64_t nodes;
  };

  template <class F>
  void dispatch(F&& f) const {
    if (d_ == 12)
      f(std::integral_constant<int, 12>{});
    else if (d_ == 6)
      f(std::integral_constant<int, 6>{});
    else if (d_ == 13)
      f(std::integral_constant<int, 13>{});
    else
      f(std::integral_constant<int, 0>{});
  }

  template <int D, bool Restricted>
  void visit(Search& s, int32_t node) const {
    const KdNode& nd = nodes_[static_cast<size_t>(node)];
    ++s.nodes;
    if (nd.dim < 0) {
      const float* p = pts_.data();
      for (int64_t i = nd.left; i < nd.right; ++i) {
        if (i == s.skip) continue;
        const double dist = sq_dist_bounded<D>(s.q, p + i * d_, d_, s.best->bound());
        const int64_t id = ids_[static_cast<size_t>(i)];
        if (s.best->accepts(dist, id) && (!Restricted || (*s.admissible)(s.row, id)))
          s.best->insert(dist, id);
      }
      s.evaluations += nd.right - nd.left;
      return;
    }
    const double lb_l = box_distance<D>(s.q, nd.left), lb_r = box_distance<D>(s.q, nd.right);
    const bool left_first = lb_l <= lb_r;
    const int32_t first = left_first ? nd.left : nd.right, second = left_first ? nd.right : nd.left;
    const double lb_first = left_first ? lb_l : lb_r, lb_second = left_first ? lb_r : lb_l;
    if (!s.best->prunes(lb_first)) visit<D, Restricted>(s, first);
    if (!s.best->prunes(lb_second)) visit<D, Restricted>(s, second);
  }

  /// Squared distance from the query to the bounding box of `node` (0 inside), in double.
  template <int D>
  double box_distance(const double* q, int32_t node) const {
    const int n = D > 0 ? D : d_;
    const float* lo = boxes_.data() + static_cast<size_t>(node) * 2 * static_cast<size_t>(d_);
    const float* hi = lo + d_;
    double s = 0.0;
    for (int j = 0; j < n; ++j) {
      const double below = static_cast<double>(lo[j]) - q[j];
      const double above = q[j] - static_cast<double>(hi[j]);
      const double t = below > 0 ? below : (above > 0 ? above : 0.0);
      s += t * t;
    }
    return s;
  }

  void run_queries(const float* q, int64_t nq, int64_t k, const int64_t* previous, int64_t* ids, float* sqd,
                   WarmStats& stats) const {
    int64_t warm = 0, moved = 0, evals = 0, hops = 0;
#pragma omp parallel reduction(+ : warm, moved, evals, hops)
    {
      std::vector<double> qd(static_cast<size_t>(d_)), bd(static_cast<size_t>(k));
#pragma omp for schedule(dynamic, 64)
      for (int64_t r = 0; r < nq; ++r) {
        for (int j = 0; j < d_; ++j) qd[static_cast<size_t>(j)] = q[r * d_ + j];
        KBest best(k, bd.data(), ids + r * k);
        Search s{qd.data(), &best, -1, r, nullptr, 0, 0};
        const int64_t prev = previous != nullptr ? previous[r] : -1;
        if (prev >= 0) {
          // The previous assignment bounds the search from the start (exact all the same).
          s.skip = pos_[static_cast<size_t>(prev)];
          best.insert(sq_dist<0>(qd.data(), pts_.data() + s.skip * d_, d_), prev);
          ++s.evaluations;
          ++warm;
        }
        dispatch([&](auto D) {
          constexpr int Dim = decltype(D)::value;
          const double lb = box_distance<Dim>(qd.data(), 0);
          if (!best.prunes(lb)) visit<Dim, false>(s, 0);
        });
        for (int64_t j = 0; j < k; ++j) sqd[r * k + j] = static_cast<float>(bd[static_cast<size_t>(j)]);
        if (prev >= 0 && ids[r * k] != prev) ++moved;
        evals += s.evaluations;
        hops += s.nodes;
      }
    }
    stats.warm_started += warm;
    stats.moved += moved;
    stats.distance_evaluations += evals;
    stats.hops += hops;
  }

  /// Builds the node at rows [begin, end) of depth `depth` into `out`; returns its index
  /// (or the encoded deferred slot when `defer` is given and depth reaches kTopDepth).
  int32_t build_node(int64_t begin, int64_t end, int depth, std::vector<KdNode>& out,
                     std::vector<Deferred>* defer) {
    const RowSet rs{pts_.data(), ids_.data(), d_};
    int dim = -1;
    if (end - begin > leaf_) {
      std::vector<float> lo(static_cast<size_t>(d_), std::numeric_limits<float>::infinity());
      std::vector<float> hi(static_cast<size_t>(d_), -std::numeric_limits<float>::infinity());
      for (int64_t i = begin; i < end; ++i)
        for (int j = 0; j < d_; ++j) {
          const float v = rs.key(i, j);
          lo[static_cast<size_t>(j)] = std::min(lo[static_cast<size_t>(j)], v);
          hi[static_cast<size_t>(j)] = std::max(hi[static_cast<size_t>(j)], v);
        }
      float widest = 0.0f;
      for (int j = 0; j < d_; ++j)
        if (hi[static_cast<size_t>(j)] - lo[static_cast<size_t>(j)] > widest) {
          widest = hi[static_cast<size_t>(j)] - lo[static_cast<size_t>(j)];
          dim = j;
        }
    }
    if (dim < 0) {  // small enough, or all rows identical
      out.push_back(KdNode{-1, static_cast<int32_t>(begin), static_cast<int32_t>(end)});
      return static_cast<int32_t>(out.size() - 1);
    }
    if (defer != nullptr && depth == kTopDepth) {
      defer->push_back(Deferred{begin, end});
      return -static_cast<int32_t>(defer->size() + 1);
    }
    const int64_t mid = begin + (end - begin) / 2;
    select_rows(rs, begin, end, mid, dim);
    const size_t self = out.size();
    out.push_back(KdNode{dim, 0, 0});
    const int32_t l = build_node(begin, mid, depth + 1, out, defer);
    const int32_t r = build_node(mid, end, depth + 1, out, defer);
    out[self].left = l;
    out[self].right = r;
    return static_cast<int32_t>(self);
  }

  void build_tree() {
    nodes_.clear();
    std::vector<Deferred> deferred;
    build_node(0, n_, 0, nodes_, &deferred);
    std::vector<std::vector<KdNode>> sub(deferred.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (int64_t i = 0; i < static_cast<int64_t>(deferred.size()); ++i)
      build_node(deferred[static_cast<size_t>(i)].begin, deferred[static_cast<size_t>(i)].end, 0,
                 sub[static_cast<size_t>(i)], nullptr);
    std::vector<int32_t> base(deferred.size());
    for (size_t i = 0; i < sub.size(); ++i) {
      base[i] = static_cast<int32_t>(nodes_.size());
      for (KdNode nd : sub[i]) {
        if (nd.dim >= 0) {
          nd.left += base[i];
          nd.right += base[i];
        }
        nodes_.push_back(nd);
      }
      std::vector<KdNode>().swap(sub[i]);
    }
    for (KdNode& nd : nodes_) {
      if (nd.dim < 0) continue;
      if (nd.left < 0) nd.left = base[static_cast<size_t>(-nd.left - 2)];
      if (nd.right < 0) nd.right = base[static_cast<size_t>(-nd.right - 2)];
    }
    nodes_.shrink_to_fit();
  }

  /// Bounding box of every node: leaves from their rows (in parallel), inner nodes as the
  /// union of their children (children always have higher indices than their parent).
  void compute_boxes() {
    const size_t dd = static_cast<size_t>(d_);
    boxes_.assign(nodes_.size() * 2 * dd, 0.0f);
    const int64_t nn = static_cast<int64_t>(nodes_.size());
#pragma omp parallel for schedule(dynamic, 256)
    for (int64_t i = 0; i < nn; ++i) {
      const KdNode& nd = nodes_[static_cast<size_t>(i)];
      if (nd.dim >= 0) continue;
      float* lo = boxes_.data() + static_cast<size_t>(i) * 2 * dd;
      float* hi = lo + dd;
      std::fill(lo, lo + dd, std::numeric_limits<float>::infinity());
      std::fill(hi, hi + dd, -std::numeric_limits<float>::infinity());
      for (int64_t r = nd.left; r < nd.right; ++r)
        for (size_t j = 0; j < dd; ++j) {
          const float v = pts_[static_cast<size_t>(r) * dd + j];
          lo[j] = std::min(lo[j], v);
          hi[j] = std::max(hi[j], v);
        }
    }
    for (int64_t i = nn - 1; i >= 0; --i) {
      const KdNode& nd = nodes_[static_cast<size_t>(i)];
      if (nd.dim < 0) continue;
      float* lo = boxes_.data() + static_cast<size_t>(i) * 2 * dd;
      const float* a = boxes_.data() + static_cast<size_t>(nd.left) * 2 * dd;
      const float* b = boxes_.data() + static_cast<size_t>(nd.right) * 2 * dd;
      for (size_t j = 0; j < dd; ++j) {
        lo[j] = std::min(a[j], b[j]);
        lo[dd + j] = std::max(a[dd + j], b[dd + j]);
      }
    }
  }

  void fill_positions() {
    pos_.assign(static_cast<size_t>(n_), -1);
    for (int64_t i = 0; i < n_; ++i)
      pos_[static_cast<size_t>(ids_[static_cast<size_t>(i)])] = static_cast<int32_t>(i);
  }

  int d_;
  int64_t leaf_;
  int64_t n_ = 0;
  std::vector<float> pts_;     // n x d, leaf order
  std::vector<int32_t> ids_;   // storage row -> caller's id
  std::vector<int32_t> pos_;   // caller's id -> storage row
  std::vector<KdNode> nodes_;  // root at 0; children after their parent
  std::vector<float> boxes_;   // per node: d lower then d upper bounds of its rows
};

}  // namespace

std::unique_ptr<ClosestPointIndex> build_kdtree_index(std::vector<float>&& points, int dims,
                                                      int64_t leaf_size) {
  check(dims > 0, "search index 'kdtree': dimension must be positive, got ", dims);
  check(leaf_size >= 1 && leaf_size <= (1 << 20), "search index 'kdtree': leaf size ", leaf_size,
        " outside [1, 1048576]");
  auto index = std::make_unique<KdTreeIndex>(dims, leaf_size);
  check(!points.empty() && points.size() % static_cast<size_t>(dims) == 0, "search index '", index->name(),
        "': ", points.size(), " coordinates are not a positive multiple of the dimension ", dims);
  const int64_t n = static_cast<int64_t>(points.size()) / dims;
  check(n <= std::numeric_limits<int32_t>::max(), "search index '", index->name(), "': ", n,
        " data points exceed the 2^31-1 supported");
  detail::check_finite_rows(points.data(), n, dims, index->name(), "data");
  index->adopt(std::move(points));
  return index;
}

namespace detail {
std::unique_ptr<ClosestPointIndex> make_kdtree_index(const IndexSpec& spec, int dims) {
  spec.require_known({"leaf"});
  return std::make_unique<KdTreeIndex>(dims, spec.get_int("leaf", kKdTreeDefaultLeaf, 1, 1 << 20));
}
}  // namespace detail

}  // namespace search
}  // namespace grainlab
