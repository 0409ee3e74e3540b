#include "tactigrasp/experience/distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <string>

#include "tactigrasp/core/error.hpp"

namespace tg::experience {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// (1/N_a) sum over a of the distance to the nearest point of b (both non-empty).
double mean_nearest(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double sum = 0;
  for (const Vec3& p : a) {
    double best = kInf;
    for (const Vec3& q : b) best = std::min(best, (p - q).squaredNorm());
    sum += std::sqrt(best);
  }
  return sum / static_cast<double>(a.size());
}

// Squared distance from p to the box (min xyz, max xyz) at `box`.
double box_distance2(const Vec3& p, const double* box) {
  double s = 0;
  for (int i = 0; i < 3; ++i) {
    const double d = std::max({box[i] - p[i], 0.0, p[i] - box[3 + i]});
    s += d * d;
  }
  return s;
}

bool before(const Neighbour& a, const Neighbour& b) {
  return a.distance < b.distance || (a.distance == b.distance && a.index < b.index);
}

// The k best so far: a max-heap on (distance, index).
class Best {
 public:
  explicit Best(int k) : k_(k) {}
  bool full() const { return static_cast<int>(heap_.size()) == k_; }
  double worst() const { return full() ? heap_.front().distance : kInf; }
  void offer(const Neighbour& n) {
    if (!full()) {
      heap_.push_back(n);
      std::push_heap(heap_.begin(), heap_.end(), before);
    } else if (before(n, heap_.front())) {
      std::pop_heap(heap_.begin(), heap_.end(), before);
      heap_.back() = n;
      std::push_heap(heap_.begin(), heap_.end(), before);
    }
  }
  // Lower bound on the final sum of the k distances when every unseen entry is >= floor.
  double lower_sum(double floor) const {
    double sum = 0;
    int m = 0;
    for (const auto& n : heap_)
      if (n.distance < floor) sum += n.distance, ++m;
    return sum + (k_ - m) * floor;
  }
  std::vector<Neighbour> sorted() {
    std::sort_heap(heap_.begin(), heap_.end(), before);
    return std::move(heap_);
  }

 private:
  int k_;
  std::vector<Neighbour> heap_;
};

// A bound above the k-th distance prunes; the slack covers rounding in the bound's own
// arithmetic (mathematically bound <= distance, numerically within a few ulps).
bool pruned(double bound, double worst) { return bound > worst * (1 + 1e-12); }

}  // namespace

void DistanceOptions::validate() const {
  if (!(alpha >= 0 && std::isfinite(alpha))) throw Error("experience::DistanceOptions.alpha: expected a finite value >= 0");
  if (!(empty_distance > 0 && std::isfinite(empty_distance)))
    throw Error("experience::DistanceOptions.empty_distance: expected a finite value > 0");
}

GraspSignature signature(const std::vector<sim::TactileContact>& contacts, const Eigen::VectorXd& selected) {
  GraspSignature s;
  s.selected = selected;
  for (const auto& c : contacts) {
    s.points.push_back(c.position);
    s.pads.push_back(c.pad);
  }
  return s;
}

double grasp_distance(const GraspSignature& a, const GraspSignature& b, const DistanceOptions& o) {
  if (a.selected.size() != b.selected.size())
    throw Error("experience::grasp_distance: selected DOF vectors of sizes " + std::to_string(a.selected.size()) +
                " and " + std::to_string(b.selected.size()));
  if (a.points.empty() || b.points.empty()) return o.empty_distance;
  // Eq. 6
  return 0.5 * mean_nearest(a.points, b.points) + 0.5 * mean_nearest(b.points, a.points) +
         o.alpha * (a.selected - b.selected).norm();
}

std::vector<Neighbour> brute_force_knn(std::span<const GraspSignature> entries, const GraspSignature& query, int k,
                                       const DistanceOptions& options) {
  if (k < 1) throw Error("experience::brute_force_knn: k must be >= 1");
  Best best(k);
  for (std::size_t i = 0; i < entries.size(); ++i)
    best.offer({static_cast<int>(i), grasp_distance(entries[i], query, options)});
  return best.sorted();
}

SignatureIndex::SignatureIndex(std::vector<GraspSignature> entries, const DistanceOptions& options, int leaf_size)
    : entries_(std::move(entries)), options_(options), leaf_size_(leaf_size) {
  options_.validate();
  if (leaf_size_ < 1) throw Error("experience::SignatureIndex: leaf_size must be >= 1");
  if (!entries_.empty()) selected_size_ = static_cast<int>(entries_[0].selected.size());
  for (const auto& e : entries_) {
    if (static_cast<int>(e.selected.size()) != selected_size_)
      throw Error("experience::SignatureIndex: entries with different numbers of selected DOFs");
    if (e.pads.size() != e.points.size()) throw Error("experience::SignatureIndex: one pad per contact point expected");
    for (int p : e.pads) {
      if (p < 0) throw Error("experience::SignatureIndex: negative pad index");
      pads_ = std::max(pads_, p + 1);
    }
  }
  entry_bounds_.reserve(entries_.size());
  for (int i = 0; i < static_cast<int>(entries_.size()); ++i) entry_bounds_.push_back(entry_bounds(i));
  order_.resize(entries_.size());
  std::iota(order_.begin(), order_.end(), 0);
  if (!entries_.empty()) build(0, static_cast<int>(entries_.size()));
}

SignatureIndex::Bounds SignatureIndex::entry_bounds(int i) const {
  const auto& e = entries_[i];
  Bounds b;
  b.boxes.assign(static_cast<std::size_t>(pads_) * 6, 0.0);
  for (int p = 0; p < pads_; ++p)
    for (int c = 0; c < 3; ++c) b.boxes[p * 6 + c] = kInf, b.boxes[p * 6 + 3 + c] = -kInf;
  b.counts.assign(pads_, 0);
  for (std::size_t m = 0; m < e.points.size(); ++m) {
    double* box = &b.boxes[e.pads[m] * 6];
    for (int c = 0; c < 3; ++c) {
      box[c] = std::min(box[c], e.points[m][c]);
      box[3 + c] = std::max(box[3 + c], e.points[m][c]);
    }
    ++b.counts[e.pads[m]];
  }
  b.shares.assign(pads_, 0.0);
  for (int p = 0; p < pads_; ++p)
    if (!e.points.empty()) b.shares[p] = static_cast<double>(b.counts[p]) / static_cast<double>(e.points.size());
  b.sel_lo = b.sel_hi = e.selected;
  b.has_points = !e.points.empty();
  b.has_empty = e.points.empty();
  return b;
}

int SignatureIndex::build(int begin, int end) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({begin, end, -1, -1, entry_bounds_[order_[begin]]});
  {
    Bounds& nb = nodes_[id].bounds;
    for (int j = begin + 1; j < end; ++j) {
      const Bounds& eb = entry_bounds_[order_[j]];
      for (std::size_t c = 0; c < nb.boxes.size(); ++c)
        nb.boxes[c] = (c % 6 < 3) ? std::min(nb.boxes[c], eb.boxes[c]) : std::max(nb.boxes[c], eb.boxes[c]);
      for (int p = 0; p < pads_; ++p) {
        nb.counts[p] = std::max(nb.counts[p], eb.counts[p]);
        if (eb.has_points) nb.shares[p] = nb.has_points ? std::min(nb.shares[p], eb.shares[p]) : eb.shares[p];
      }
      nb.sel_lo = nb.sel_lo.cwiseMin(eb.sel_lo);
      nb.sel_hi = nb.sel_hi.cwiseMax(eb.sel_hi);
      nb.has_empty = nb.has_empty || eb.has_empty;
      nb.has_points = nb.has_points || eb.has_points;
    }
  }
  if (end - begin <= leaf_size_) return id;
  // Split at the median of the widest key: the selected DOFs (times alpha) or a pad-box
  // centre coordinate (entries without that pad take the node box's centre).
  const Bounds nb = nodes_[id].bounds;
  auto key = [&](int entry, int dim) {
    if (dim < selected_size_) return options_.alpha * entries_[entry].selected[dim];
    const int p = (dim - selected_size_) / 3, c = (dim - selected_size_) % 3;
    const Bounds& eb = entry_bounds_[entry];
    const double* box = eb.counts[p] > 0 ? &eb.boxes[p * 6] : &nb.boxes[p * 6];
    return 0.5 * (box[c] + box[3 + c]);
  };
  int best_dim = -1;
  double best_width = -1;
  for (int dim = 0; dim < selected_size_ + 3 * pads_; ++dim) {
    if (dim >= selected_size_ && nb.counts[(dim - selected_size_) / 3] == 0) continue;
    double lo = kInf, hi = -kInf;
    for (int j = begin; j < end; ++j) {
      const double v = key(order_[j], dim);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (hi - lo > best_width) best_width = hi - lo, best_dim = dim;
  }
  const int mid = begin + (end - begin) / 2;
  if (best_dim >= 0)
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](int a, int b) { return key(a, best_dim) < key(b, best_dim); });
  const int left = build(begin, mid);
  const int right = build(mid, end);
  nodes_[id].left = left;
  nodes_[id].right = right;
  return id;
}

double SignatureIndex::lower_bound(const Bounds& b, const GraspSignature& q, std::vector<double>& colmin) const {
  if (q.points.empty() || !b.has_points) return options_.empty_distance;
  double spread = 0;
  for (int d = 0; d < selected_size_; ++d) {
    const double g = std::max({b.sel_lo[d] - q.selected[d], 0.0, q.selected[d] - b.sel_hi[d]});
    spread += g * g;
  }
  colmin.assign(pads_, kInf);
  double term1 = 0;
  for (const Vec3& p : q.points) {
    double row = kInf;
    for (int pad = 0; pad < pads_; ++pad) {
      if (b.counts[pad] == 0) continue;
      const double d2 = box_distance2(p, &b.boxes[pad * 6]);
      row = std::min(row, d2);
      colmin[pad] = std::min(colmin[pad], d2);
    }
    term1 += std::sqrt(row);
  }
  for (int pad = 0; pad < pads_; ++pad)
    if (b.counts[pad] > 0) colmin[pad] = std::sqrt(colmin[pad]);
  term1 /= static_cast<double>(q.points.size());
  // Term 2: at least shares[p] of every entry's contacts are on pad p (entries: exactly).
  double term2 = 0, nearest = kInf, share = 0;
  for (int pad = 0; pad < pads_; ++pad)
    if (b.counts[pad] > 0) {
      term2 += b.shares[pad] * colmin[pad];
      share += b.shares[pad];
      nearest = std::min(nearest, colmin[pad]);
    }
  // The rest of the contacts are on some pad: at least the nearest pad box's distance.
  term2 += std::max(0.0, 1.0 - share) * nearest;
  const double geometric = 0.5 * term1 + 0.5 * term2 + options_.alpha * std::sqrt(spread);
  return b.has_empty ? std::min(geometric, options_.empty_distance) : geometric;
}

std::vector<Neighbour> SignatureIndex::knn(const GraspSignature& query, int k, IndexStats* stats,
                                           double abandon_sum) const {
  if (k < 1) throw Error("experience::SignatureIndex::knn: k must be >= 1");
  if (!entries_.empty() && query.selected.size() != selected_size_)
    throw Error("experience::SignatureIndex::knn: the query has " + std::to_string(query.selected.size()) +
                " selected DOFs, the entries " + std::to_string(selected_size_));
  Best best(k);
  if (entries_.empty()) return best.sorted();
  IndexStats local;
  std::vector<double> scratch;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  open.push({lower_bound(nodes_[0].bounds, query, scratch), 0});
  while (!open.empty()) {
    const auto [bound, id] = open.top();
    open.pop();
    if (pruned(bound, best.worst())) break;
    // Every entry not yet seen is at least `bound` away: the k-sum is at least the found
    // distances below it plus `bound` for each missing one.
    if (abandon_sum < kInf && best.lower_sum(bound) > abandon_sum * (1 + 1e-12)) return {};
    ++local.nodes_visited;
    const Node& n = nodes_[id];
    if (n.left < 0) {
      for (int j = n.begin; j < n.end; ++j) {
        const int e = order_[j];
        ++local.bounds_computed;
        if (pruned(lower_bound(entry_bounds_[e], query, scratch), best.worst())) continue;
        ++local.distances_computed;
        best.offer({e, grasp_distance(entries_[e], query, options_)});
      }
      continue;
    }
    for (int child : {n.left, n.right}) {
      const double b = lower_bound(nodes_[child].bounds, query, scratch);
      if (!pruned(b, best.worst())) open.push({b, child});
    }
  }
  if (stats) {
    stats->nodes_visited += local.nodes_visited;
    stats->bounds_computed += local.bounds_computed;
    stats->distances_computed += local.distances_computed;
  }
  return best.sorted();
}

}  // namespace tg::experience
