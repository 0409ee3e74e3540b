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
// the bounding box of its entries' contacts on that pad and the box of their selected DOF
// values. From these, for a query Q, a lower bound on Eq. 6 over the node:
//   term 1: every q in Q is at least min_pad dist(q, box_pad) from its nearest entry contact;
//   term 2: every entry contact on pad p is at least min_q dist(q, box_p) from Q, and at
//           least the node's smallest share of an entry's contacts lies on pad p;
//   spread: alpha times the distance of the query's DOF values to the node's DOF box.
// Best-first search stops when the best remaining bound exceeds the k-th distance found,
// so the answer is exactly brute force's (ties ordered by entry index).
#include <Eigen/Core>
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
  long bounds_computed = 0;    ///< entry-level bounds
  long distances_computed = 0; ///< exact Eq. 6 evaluations
};

class SignatureIndex {
 public:
  /// Copies the entries. `leaf_size` >= 1. Throws tg::Error for negative pads or selected
  /// DOF vectors of different sizes.
  explicit SignatureIndex(std::vector<GraspSignature> entries, const DistanceOptions& options = {},
                          int leaf_size = 16);
  /// Exactly brute_force_knn(entries, query, k, options). With `abandon_sum` finite, the
  /// search gives up (returns an empty list) as soon as the sum of the k smallest distances
  /// provably exceeds it (Algorithm 1 only needs the neighbourhood of the smallest sum).
  std::vector<Neighbour> knn(const GraspSignature& query, int k, IndexStats* stats = nullptr,
                             double abandon_sum = std::numeric_limits<double>::infinity()) const;
  const std::vector<GraspSignature>& entries() const { return entries_; }
  const DistanceOptions& options() const { return options_; }
  std::size_t size() const { return entries_.size(); }

 private:
  // Per-pad boxes (min xyz, max xyz; empty: min > max) of a node or an entry.
  struct Bounds {
    std::vector<double> boxes;   // pads x 6
    std::vector<int> counts;     // contacts per pad (entries: exact; nodes: > 0 if any)
    std::vector<double> shares;  // smallest share of an entry's contacts on each pad
    Eigen::VectorXd sel_lo, sel_hi;
    bool has_empty = false;      // an entry without contacts
    bool has_points = false;
  };
  struct Node {
    int begin = 0, end = 0;      // into order_
    int left = -1, right = -1;
    Bounds bounds;
  };
  int build(int begin, int end);
  Bounds entry_bounds(int entry) const;
  double lower_bound(const Bounds& b, const GraspSignature& q, std::vector<double>& scratch) const;

  std::vector<GraspSignature> entries_;
  DistanceOptions options_;
  int leaf_size_;
  int pads_ = 0;
  int selected_size_ = 0;
  std::vector<int> order_;
  std::vector<Bounds> entry_bounds_;
  std::vector<Node> nodes_;
};

}  // namespace tg::experience
