#pragma once
// The grasp distance of the tactile-experience database (paper Sec. 4.2, Eq. 6) and an
// exact k-nearest-neighbour index on it.
//
//   dist(G1, G2) = 1/2 (1/N1) sum_m min_n |c1_m - c2_n| + 1/2 (1/N2) sum_m min_n |c2_m - c1_n|
//                + alpha |js1 - js2|
//
// c: tactile contact locations in the palm frame (Eq. 1), js: the selected DOFs (Barrett:
// spread), alpha = 0.1 m/rad (the paper's 100 mm/rad). When either grasp has no contact
// the distance is `empty_distance` (999999.99, the original code's constant), farther than
// any real pair, whatever the spreads.
//
// The index (SignatureIndex) is a binary tree over the entries; every node keeps, per pad,
// the bounding box of its entries' contacts on that pad (in float, rounded outward) and the
// box of their selected DOF values. From these, for a query Q, a lower bound on Eq. 6 over
// the node:
//   term 1: every q in Q is at least min_pad dist(q, box_pad) from its nearest entry contact;
//   term 2: every entry contact on pad p is at least min_q dist(q, box_p) from Q, and at
//           least the node's smallest share of an entry's contacts lies on pad p;
//   spread: alpha times the distance of the query's DOF values to the node's DOF box.
// The contact terms are computed in single precision from the query's contacts rounded to
// float, so the bound is lowered by a margin covering float's rounding (relative 2^-20) and
// by the largest displacement of a query contact by that rounding.
// Per entry of a visited leaf, a single-precision lower bound on Eq. 6 first: the pair
// distances in float (4 at a time) from contacts rounded to float, square roots and means
// in double, lowered by the same relative margin and by the largest rounding displacement
// of an entry contact plus that of a query contact (distance.cpp derives both margins).
// Only entries it does not prove farther than the k-th found are evaluated in double, and
// in a leaf met before k entries are found, nearest bound first. Best-first search stops
// when the best remaining node bound exceeds the k-th distance found, so the answer is
// exactly brute force's (ties ordered by entry index). Every evaluation stops as soon as
// its partial sum (all terms are >= 0) exceeds the k-th distance found. Coordinates beyond
// 1e15 m, or not finite, switch the single-precision bounds off (the search stays exact).
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/sim/tactile.hpp"

namespace tg::experience {

/// What Eq. 6 sees of a grasp.
struct GraspSignature {
  std::vector<Vec3> points;  ///< contact locations, palm frame (metres)
  std::vector<int> pads;     ///< pad of each point (>= 0); used by the index's bounds only
  Eigen::VectorXd selected;  ///< selected DOF values (rad)
};

/// The signature of tactile contacts (Eq. 1) and selected DOF values.
GraspSignature signature(const std::vector<sim::TactileContact>& contacts, const Eigen::VectorXd& selected);

struct DistanceOptions {
  double alpha = 0.1;                 ///< m/rad on the selected DOFs (paper: 100 mm/rad)
  double empty_distance = 999999.99;  ///< either contact set empty (original code)
  void validate() const;              ///< throws tg::Error naming the field
};

/// Eq. 6. Throws tg::Error if the selected DOF vectors differ in size.
double grasp_distance(const GraspSignature& a, const GraspSignature& b, const DistanceOptions& options = {});

struct Neighbour {
  int index = -1;       ///< into the entries
  double distance = 0;  ///< Eq. 6
};

/// The k nearest entries to `query` by Eq. 6, ascending (distance, index); fewer when
/// there are fewer entries.
std::vector<Neighbour> brute_force_knn(std::span<const GraspSignature> entries, const GraspSignature& query, int k,
                                       const DistanceOptions& options = {});

struct IndexStats {
  long nodes_visited = 0;
  long distances_computed = 0;  ///< entries whose Eq. 6 was considered (bounded in single precision first)
  long exact_distances = 0;     ///< of those, Eq. 6 evaluations started in double (the bound did not reject)
  long completed_distances = 0; ///< of those, evaluations not stopped early (partial sums within the k-th)
  IndexStats& operator+=(const IndexStats& o);
};

class SignatureIndex {
  // A query's contacts as coordinate arrays, and work space for Eq. 6; in single precision,
  // blocks of 4 contacts (x, y, z of each block), padded with far points.
  struct Query {
    explicit Query(const GraspSignature& q);
    const GraspSignature* signature;
    std::vector<double> coordinates, scratch;
    std::vector<Eigen::Array4f> blocks, colmin;
    double rounding = -1;  // the bound's rounding of the query's contacts; < 0: no bound (too large)
  };

 public:
  /// Copies the entries into the index's own compact storage. `leaf_size` >= 1. Throws
  /// tg::Error for pads outside 0..255 or selected DOF vectors of different sizes.
  explicit SignatureIndex(std::span<const GraspSignature> entries, const DistanceOptions& options = {},
                          int leaf_size = 32);

  /// A best-first k-nearest-neighbour search advanced one tree node at a time, so that a
  /// caller comparing several searches (Algorithm 1's neighbourhoods) can advance only the
  /// one that may still win. The index and the query must outlive it.
  class Search {
   public:
    Search(const SignatureIndex& index, const GraspSignature& query, int k);
    /// The answer is known: exactly brute_force_knn's.
    bool done() const;
    /// Expands the nearest open node (no-op when done()).
    void step();
    /// A lower bound on the sum of the k nearest distances (of all entries when there are
    /// fewer than k); once done(), the sum of result()'s distances in ascending order.
    double lower_sum() const { return lower_sum_; }
    /// The k nearest, ascending (distance, index). Requires done().
    std::vector<Neighbour> result() const;
    const IndexStats& stats() const { return stats_; }

   private:
    void offer(const Neighbour& n);
    double worst() const;
    double compute_lower_sum() const;
    const SignatureIndex* index_;
    Query query_;
    int k_;
    std::vector<Neighbour> best_;                 // max-heap on (distance, index)
    std::vector<std::pair<double, int>> open_;  // min-heap on node bounds
    std::vector<std::pair<double, int>> candidates_;  // a leaf's slots with their bounds
    std::vector<double> colmin_;
    double lower_sum_ = 0;  // lower_sum(), updated by each step
    IndexStats stats_;
  };

  /// Exactly brute_force_knn(entries, query, k, options).
  std::vector<Neighbour> knn(const GraspSignature& query, int k, IndexStats* stats = nullptr) const;
  /// The same answer by computing Eq. 6 to every stored entry (benchmarks' baseline).
  std::vector<Neighbour> brute_force_knn(const GraspSignature& query, int k) const;
  const DistanceOptions& options() const { return options_; }
  std::size_t size() const { return ids_.size(); }
  std::size_t memory_bytes() const;  ///< heap bytes held

 private:
  // Entries are stored in the tree's leaf order ("slots"): the leaves a search visits read
  // contiguous memory. Node bounds: per pad, the box of the node's entries' contacts on it
  // (min xyz, max xyz), whether any entry has a contact on it, and the smallest share of an
  // entry's contacts on it; the box of the selected DOF values.
  struct Node {
    int begin = 0, end = 0;  // slots
    int left = -1, right = -1;
    bool has_empty = false;  // an entry without contacts
    bool has_points = false;
  };
  int build(int begin, int end, std::vector<int>& order, const std::vector<double>& entry_boxes,
            const std::vector<std::uint8_t>& entry_has, const std::vector<double>& entry_shares,
            std::span<const GraspSignature> entries);
  // `colmin`: work space, per pad.
  double lower_bound(int node, Query& q, std::vector<double>& colmin) const;
  // Its contact terms, from the pad boxes in single precision (uses q's float scratch).
  double box_bound(int node, Query& q, std::vector<double>& colmin) const;
  // A lower bound on Eq. 6 between the entry in `slot` and q (single precision, rounding
  // accounted for); any value > limit once it provably exceeds it.
  double slot_bound(int slot, Query& q, double limit) const;
  // Eq. 6 between the entry in `slot` and q; any value > limit once it provably exceeds it.
  double slot_exact(int slot, Query& q, double limit, IndexStats& stats) const;

  DistanceOptions options_;
  int leaf_size_;
  int pads_ = 0;
  int selected_size_ = 0;
  double rounding_ = -1;  // the bound's rounding of the entries' contacts; < 0: no bound (too large)
  // Per slot: the caller's entry index, the first of its points, its selected DOF values.
  std::vector<int> ids_;
  std::vector<std::uint32_t> first_;   // slots + 1
  std::vector<double> xyz_;            // 3 per point
  std::vector<double> selected_;       // selected_size_ per slot
  std::vector<Node> nodes_;
  std::vector<float> node_boxes_;  // rounded outward
  std::vector<double> node_shares_, node_sel_lo_, node_sel_hi_;
  std::vector<std::uint8_t> node_has_;
};

}  // namespace tg::experience
