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

// Eq. 6's selected-DOF term.
double spread_term(const double* sa, const double* sb, int ns, double alpha) {
  double ds = 0;
  for (int d = 0; d < ns; ++d) ds += (sa[d] - sb[d]) * (sa[d] - sb[d]);
  return alpha * std::sqrt(ds);
}

// Eq. 6 between two non-empty contact sets, `a` as xyz triples and `b` as coordinate
// arrays, and their selected DOF values. One pass over the pairs gives both directions'
// nearest distances (minima do not depend on order, and the squared distances are those of
// (p - q).squaredNorm()). Every term is >= 0 and every partial sum is rounded the way the
// full one is, so a partial value in the final expression's order never exceeds the final
// value: once one exceeds `limit` the pair is returned as that partial value (> limit).
// `scratch` holds 2 nb doubles; `completed`, if given, counts the evaluations that ran to the end.
double eq6(const double* a, std::size_t na, const double* bx, const double* by, const double* bz, std::size_t nb,
           const double* sa, const double* sb, int ns, double alpha, double limit, double* scratch,
           long* completed = nullptr) {
  const double spread = spread_term(sa, sb, ns, alpha);
  if (spread > limit) return spread;
  using Array = Eigen::Array<double, Eigen::Dynamic, 1>;
  const Eigen::Map<const Array> X(bx, static_cast<Eigen::Index>(nb)), Y(by, X.size()), Z(bz, X.size());
  Eigen::Map<Array> col(scratch, X.size()), d2(scratch + nb, X.size());
  col.setConstant(kInf);
  double sum = 0, h1 = 0;
  for (std::size_t i = 0; i < na; ++i) {
    d2 = (a[3 * i] - X).square() + (a[3 * i + 1] - Y).square() + (a[3 * i + 2] - Z).square();
    col = col.min(d2);
    sum += std::sqrt(d2.minCoeff());
    h1 = 0.5 * (sum / static_cast<double>(na));
    if (h1 + spread > limit) return h1 + spread;
  }
  double sum2 = 0;
  for (std::size_t j = 0; j < nb; ++j) sum2 += std::sqrt(col[static_cast<Eigen::Index>(j)]);
  const double h2 = 0.5 * (sum2 / static_cast<double>(nb));
  if (completed) ++*completed;
  return h1 + h2 + spread;
}

// The single-precision lower bound on Eq. 6 (SignatureIndex's prefilter). Contacts are
// rounded to float, each moving by at most its `rounding` (kUnitRoundoff times its norm);
// their squared distances are computed in float (5 roundings: at most 3.0e-7 relative, so
// 1.5e-7 on a distance; minima are exact), square roots and means in double. So every
// nearest distance m of Eq. 6 satisfies m >= m~ (1 - kBoundMargin) - (entry's rounding +
// query's rounding), and so do their means. kBoundMargin (9.5e-7) also covers double's own
// rounding of Eq. 6 (< 1e-11 relative), and both add the same spread term last (rounding is
// monotone): the bound never exceeds the double evaluation. Coordinates up to kFloatRange
// keep squared differences far inside float's range, where the far points padding the
// query's blocks never win a minimum against a real contact.
constexpr double kUnitRoundoff = 0x1p-24;
constexpr double kBoundMargin = 0x1p-20;
constexpr double kFloatRange = 1e15;
constexpr float kFarPad = 1e18f;
// Float underflow (subnormal squares) moves a distance by less than this (metres).
constexpr double kUnderflowSlack = 1e-20;

// `x` rounded to float down (or up): a box rounded outward contains the original.
float outward_float(double x, bool up) {
  float f = static_cast<float>(x);
  if (up ? static_cast<double>(f) < x : static_cast<double>(f) > x)
    f = std::nextafter(f, up ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity());
  return f;
}

// kUnitRoundoff times the largest contact norm (plus underflow's share), or -1 when a
// coordinate is not finite or beyond kFloatRange.
double float_rounding(const Vec3* points, std::size_t n) {
  double norm = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(points[i].cwiseAbs().maxCoeff() <= kFloatRange)) return -1;
    norm = std::max(norm, points[i].norm());
  }
  return kUnitRoundoff * norm * (1 + 1e-6) + kUnderflowSlack;
}

// The bound between the entry contacts `a` (xyz triples) and the query's `nb` contacts in
// float blocks (x, y, z of 4 contacts each), given Eq. 6's spread term and the sum of both
// roundings; any value > limit once a partial bound exceeds it. `col` holds one block of
// column minima per query block.
double eq6_float_bound(const double* a, std::size_t na, const Eigen::Array4f* blocks, std::size_t nblocks,
                       std::size_t nb, Eigen::Array4f* col, double spread, double rounding, double limit) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  constexpr double shrink = 1 - kBoundMargin;
  for (std::size_t b = 0; b < nblocks; ++b) col[b].setConstant(inf);
  double sum = 0, h1 = 0;
  for (std::size_t i = 0; i < na; ++i) {
    const Eigen::Array4f x = Eigen::Array4f::Constant(static_cast<float>(a[3 * i])),
                         y = Eigen::Array4f::Constant(static_cast<float>(a[3 * i + 1])),
                         z = Eigen::Array4f::Constant(static_cast<float>(a[3 * i + 2]));
    Eigen::Array4f row = Eigen::Array4f::Constant(inf);
    for (std::size_t b = 0; b < nblocks; ++b) {
      const Eigen::Array4f d2 =
          (x - blocks[3 * b]).square() + (y - blocks[3 * b + 1]).square() + (z - blocks[3 * b + 2]).square();
      col[b] = col[b].min(d2);
      row = row.min(d2);
    }
    sum += std::sqrt(static_cast<double>(row.minCoeff()));
    h1 = 0.5 * (sum / static_cast<double>(na));
    const double bound = (h1 * shrink - rounding) + spread;
    if (bound > limit) return bound;
  }
  double sum2 = 0;
  for (std::size_t j = 0; j < nb; ++j) sum2 += std::sqrt(static_cast<double>(col[j / 4](static_cast<Eigen::Index>(j % 4))));
  const double h2 = 0.5 * (sum2 / static_cast<double>(nb));
  return ((h1 + h2) * shrink - rounding) + spread;
}

// A contact set as coordinate arrays (x..., y..., z...).
std::vector<double> coordinates(const std::vector<Vec3>& points) {
  const std::size_t n = points.size();
  std::vector<double> c(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) c[k * n + i] = points[i][k];
  return c;
}

bool before(const Neighbour& a, const Neighbour& b) {
  return a.distance < b.distance || (a.distance == b.distance && a.index < b.index);
}

// The k best so far as a max-heap on (distance, index).
void offer(std::vector<Neighbour>& heap, int k, const Neighbour& n) {
  if (static_cast<int>(heap.size()) < k) {
    heap.push_back(n);
    std::push_heap(heap.begin(), heap.end(), before);
  } else if (before(n, heap.front())) {
    std::pop_heap(heap.begin(), heap.end(), before);
    heap.back() = n;
    std::push_heap(heap.begin(), heap.end(), before);
  }
}

std::vector<Neighbour> sorted(std::vector<Neighbour> heap) {
  std::sort(heap.begin(), heap.end(), before);
  return heap;
}

// A bound above the k-th distance prunes; the slack covers rounding in the bound's own
// arithmetic (mathematically bound <= distance, numerically within a few ulps).
bool pruned(double bound, double worst) { return bound > worst * (1 + 1e-12); }

}  // namespace

IndexStats& IndexStats::operator+=(const IndexStats& o) {
  nodes_visited += o.nodes_visited;
  distances_computed += o.distances_computed;
  exact_distances += o.exact_distances;
  completed_distances += o.completed_distances;
  return *this;
}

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
  const std::size_t nb = b.points.size();
  const std::vector<double> c = coordinates(b.points);
  std::vector<double> scratch(2 * nb);
  return eq6(a.points.front().data(), a.points.size(), &c[0], &c[nb], &c[2 * nb], nb, a.selected.data(),
             b.selected.data(), static_cast<int>(a.selected.size()), o.alpha, kInf, scratch.data());
}

std::vector<Neighbour> brute_force_knn(std::span<const GraspSignature> entries, const GraspSignature& query, int k,
                                       const DistanceOptions& options) {
  if (k < 1) throw Error("experience::brute_force_knn: k must be >= 1");
  std::vector<Neighbour> best;
  for (std::size_t i = 0; i < entries.size(); ++i)
    offer(best, k, {static_cast<int>(i), grasp_distance(entries[i], query, options)});
  return sorted(std::move(best));
}

std::vector<Neighbour> SignatureIndex::brute_force_knn(const GraspSignature& query, int k) const {
  if (k < 1) throw Error("experience::SignatureIndex::brute_force_knn: k must be >= 1");
  std::vector<Neighbour> best;
  Query q(query);
  IndexStats stats;
  for (int slot = 0; slot < static_cast<int>(ids_.size()); ++slot)
    offer(best, k, {ids_[slot], slot_exact(slot, q, kInf, stats)});
  return sorted(std::move(best));
}

SignatureIndex::SignatureIndex(std::span<const GraspSignature> entries, const DistanceOptions& options, int leaf_size)
    : options_(options), leaf_size_(leaf_size) {
  options_.validate();
  if (leaf_size_ < 1) throw Error("experience::SignatureIndex: leaf_size must be >= 1");
  if (!entries.empty()) selected_size_ = static_cast<int>(entries[0].selected.size());
  std::size_t points = 0;
  rounding_ = 0;
  for (const auto& e : entries) {
    const double r = float_rounding(e.points.data(), e.points.size());
    rounding_ = (r < 0 || rounding_ < 0) ? -1 : std::max(rounding_, r);
    if (static_cast<int>(e.selected.size()) != selected_size_)
      throw Error("experience::SignatureIndex: entries with different numbers of selected DOFs");
    if (e.pads.size() != e.points.size()) throw Error("experience::SignatureIndex: one pad per contact point expected");
    for (int p : e.pads) {
      if (p < 0 || p > 255) throw Error("experience::SignatureIndex: pad index " + std::to_string(p) + " outside 0..255");
      pads_ = std::max(pads_, p + 1);
    }
    points += e.points.size();
  }
  if (points > std::numeric_limits<std::uint32_t>::max())
    throw Error("experience::SignatureIndex: more than 2^32 contact points in one index");
  if (entries.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw Error("experience::SignatureIndex: more than 2^31 entries in one index");
  // The entries' own bounds, for splitting and the node bounds; dropped after the build.
  const std::size_t n = entries.size(), P = static_cast<std::size_t>(pads_);
  std::vector<double> boxes(n * P * 6), shares(n * P, 0.0);
  std::vector<std::uint8_t> has(n * P, 0);
  for (std::size_t i = 0; i < n; ++i) {
    double* b = &boxes[i * P * 6];
    for (std::size_t p = 0; p < P; ++p)
      for (int c = 0; c < 3; ++c) b[p * 6 + c] = kInf, b[p * 6 + 3 + c] = -kInf;
    std::vector<int> counts(P, 0);
    const auto& e = entries[i];
    for (std::size_t m = 0; m < e.points.size(); ++m) {
      const std::size_t p = static_cast<std::size_t>(e.pads[m]);
      for (int c = 0; c < 3; ++c) {
        b[p * 6 + c] = std::min(b[p * 6 + c], e.points[m][c]);
        b[p * 6 + 3 + c] = std::max(b[p * 6 + 3 + c], e.points[m][c]);
      }
      ++counts[p];
    }
    for (std::size_t p = 0; p < P; ++p) {
      has[i * P + p] = counts[p] > 0;
      if (!e.points.empty()) shares[i * P + p] = static_cast<double>(counts[p]) / static_cast<double>(e.points.size());
    }
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  if (n > 0) build(0, static_cast<int>(n), order, boxes, has, shares, entries);
  // The slots, in leaf order.
  ids_ = order;
  first_.reserve(n + 1);
  xyz_.reserve(3 * points);
  selected_.reserve(n * static_cast<std::size_t>(selected_size_));
  first_.push_back(0);
  for (int i : order) {
    const auto& e = entries[i];
    for (const Vec3& p : e.points) xyz_.insert(xyz_.end(), p.data(), p.data() + 3);
    first_.push_back(static_cast<std::uint32_t>(xyz_.size() / 3));
    selected_.insert(selected_.end(), e.selected.data(), e.selected.data() + selected_size_);
  }
}

int SignatureIndex::build(int begin, int end, std::vector<int>& order, const std::vector<double>& entry_boxes,
                          const std::vector<std::uint8_t>& entry_has, const std::vector<double>& entry_shares,
                          std::span<const GraspSignature> entries) {
  const std::size_t P = static_cast<std::size_t>(pads_), S = static_cast<std::size_t>(selected_size_);
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({begin, end, -1, -1, false, false});
  node_boxes_.resize(nodes_.size() * P * 6);
  node_has_.resize(nodes_.size() * P);
  node_shares_.resize(nodes_.size() * P);
  node_sel_lo_.resize(nodes_.size() * S);
  node_sel_hi_.resize(nodes_.size() * S);
  std::vector<double> box(P * 6);  // in double for the split, stored rounded outward to float
  {
    std::uint8_t* nh = &node_has_[id * P];
    double* ns = &node_shares_[id * P];
    double* lo = &node_sel_lo_[id * S];
    double* hi = &node_sel_hi_[id * S];
    for (std::size_t p = 0; p < P; ++p)
      for (int c = 0; c < 3; ++c) box[p * 6 + c] = kInf, box[p * 6 + 3 + c] = -kInf;
    std::fill(nh, nh + P, 0);
    std::fill(ns, ns + P, 0.0);
    std::fill(lo, lo + S, kInf);
    std::fill(hi, hi + S, -kInf);
    Node& node = nodes_[id];
    for (int j = begin; j < end; ++j) {
      const std::size_t e = static_cast<std::size_t>(order[j]);
      const double* eb = &entry_boxes[e * P * 6];
      for (std::size_t c = 0; c < P * 6; ++c) box[c] = (c % 6 < 3) ? std::min(box[c], eb[c]) : std::max(box[c], eb[c]);
      const bool points = !entries[e].points.empty();
      for (std::size_t p = 0; p < P; ++p) {
        nh[p] = nh[p] || entry_has[e * P + p];
        if (points) ns[p] = node.has_points ? std::min(ns[p], entry_shares[e * P + p]) : entry_shares[e * P + p];
      }
      for (std::size_t d = 0; d < S; ++d) {
        lo[d] = std::min(lo[d], entries[e].selected[d]);
        hi[d] = std::max(hi[d], entries[e].selected[d]);
      }
      node.has_empty = node.has_empty || !points;
      node.has_points = node.has_points || points;
    }
    for (std::size_t c = 0; c < P * 6; ++c) node_boxes_[id * P * 6 + c] = outward_float(box[c], c % 6 >= 3);
  }
  if (end - begin <= leaf_size_) return id;
  // Split at the median of the widest key: the selected DOFs (times alpha) or a pad-box
  // centre coordinate (entries without that pad take the node box's centre).
  const std::vector<double>& nb = box;
  const std::vector<std::uint8_t> nh(node_has_.begin() + id * P, node_has_.begin() + (id + 1) * P);
  auto key = [&](int entry, int dim) {
    if (dim < selected_size_) return options_.alpha * entries[entry].selected[dim];
    const std::size_t p = static_cast<std::size_t>((dim - selected_size_) / 3), c = (dim - selected_size_) % 3;
    const double* box = entry_has[entry * P + p] ? &entry_boxes[(entry * P + p) * 6] : &nb[p * 6];
    return 0.5 * (box[c] + box[3 + c]);
  };
  int best_dim = -1;
  double best_width = -1;
  for (int dim = 0; dim < selected_size_ + 3 * pads_; ++dim) {
    if (dim >= selected_size_ && !nh[(dim - selected_size_) / 3]) continue;
    double lo = kInf, hi = -kInf;
    for (int j = begin; j < end; ++j) {
      const double v = key(order[j], dim);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (hi - lo > best_width) best_width = hi - lo, best_dim = dim;
  }
  const int mid = begin + (end - begin) / 2;
  if (best_dim >= 0)
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                     [&](int a, int b) { return key(a, best_dim) < key(b, best_dim); });
  const int left = build(begin, mid, order, entry_boxes, entry_has, entry_shares, entries);
  const int right = build(mid, end, order, entry_boxes, entry_has, entry_shares, entries);
  nodes_[id].left = left;
  nodes_[id].right = right;
  return id;
}

std::size_t SignatureIndex::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(ids_) + bytes(first_) + bytes(xyz_) + bytes(selected_) + bytes(nodes_) +
         bytes(node_boxes_) + bytes(node_shares_) + bytes(node_sel_lo_) + bytes(node_sel_hi_) + bytes(node_has_);
}

SignatureIndex::Query::Query(const GraspSignature& q)
    : signature(&q), coordinates(tg::experience::coordinates(q.points)), rounding(float_rounding(q.points.data(), q.points.size())) {
  const std::size_t n = q.points.size(), nblocks = (n + 3) / 4;
  scratch.resize(2 * n);
  blocks.assign(3 * nblocks, Eigen::Array4f::Constant(kFarPad));
  colmin.resize(nblocks);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) blocks[3 * (i / 4) + c](static_cast<Eigen::Index>(i % 4)) = static_cast<float>(q.points[i][c]);
}

double SignatureIndex::slot_bound(int slot, Query& q, double limit) const {
  const std::uint32_t b = first_[slot], e = first_[slot + 1];
  const std::size_t n = q.signature->points.size();
  if (b == e || n == 0) return options_.empty_distance;
  const double spread = spread_term(selected_.data() + static_cast<std::size_t>(slot) * selected_size_,
                                    q.signature->selected.data(), selected_size_, options_.alpha);
  if (spread > limit || rounding_ < 0 || q.rounding < 0) return spread;
  return eq6_float_bound(&xyz_[3 * b], e - b, q.blocks.data(), q.colmin.size(), n, q.colmin.data(), spread,
                         rounding_ + q.rounding, limit);
}

double SignatureIndex::slot_exact(int slot, Query& q, double limit, IndexStats& stats) const {
  const std::uint32_t b = first_[slot], e = first_[slot + 1];
  const std::size_t n = q.signature->points.size();
  if (b == e || n == 0) return options_.empty_distance;
  ++stats.exact_distances;
  return eq6(&xyz_[3 * b], e - b, &q.coordinates[0], &q.coordinates[n], &q.coordinates[2 * n], n,
             selected_.data() + static_cast<std::size_t>(slot) * selected_size_, q.signature->selected.data(),
             selected_size_, options_.alpha, limit, q.scratch.data(), &stats.completed_distances);
}

double SignatureIndex::box_bound(int id, Query& query, std::vector<double>& colmin) const {
  const std::size_t P = static_cast<std::size_t>(pads_);
  const float* boxes = &node_boxes_[id * P * 6];
  const std::uint8_t* has = &node_has_[id * P];
  const double* shares = &node_shares_[id * P];
  // Per pad, the squared distances of the query's contacts to its box, in float blocks (the
  // rounding as for the single-precision bound on Eq. 6; the boxes are rounded outward, so
  // only the query's rounding enters; an overflow is clamped, which only lowers a distance);
  // per contact, the nearest box (term 1); per pad, the nearest contact (term 2). The far
  // points padding the last block only lower a pad's nearest distance.
  constexpr float inf = std::numeric_limits<float>::infinity(), largest = std::numeric_limits<float>::max();
  const std::size_t nblocks = query.colmin.size(), m = query.signature->points.size();
  Eigen::Array4f* row = query.colmin.data();
  for (std::size_t b = 0; b < nblocks; ++b) row[b].setConstant(inf);
  colmin.assign(pads_, kInf);
  for (int pad = 0; pad < pads_; ++pad) {
    if (!has[pad]) continue;
    const float* box = &boxes[pad * 6];
    Eigen::Array4f nearest = Eigen::Array4f::Constant(inf);
    for (std::size_t b = 0; b < nblocks; ++b) {
      const Eigen::Array4f &X = query.blocks[3 * b], &Y = query.blocks[3 * b + 1], &Z = query.blocks[3 * b + 2];
      const Eigen::Array4f d2 = ((box[0] - X).max(X - box[3]).max(0.0f).square() +
                                 (box[1] - Y).max(Y - box[4]).max(0.0f).square() +
                                 (box[2] - Z).max(Z - box[5]).max(0.0f).square())
                                    .min(largest);
      row[b] = row[b].min(d2);
      nearest = nearest.min(d2);
    }
    colmin[pad] = std::sqrt(static_cast<double>(nearest.minCoeff()));
  }
  double term1 = 0;
  for (std::size_t j = 0; j < m; ++j) term1 += std::sqrt(static_cast<double>(row[j / 4](static_cast<Eigen::Index>(j % 4))));
  term1 /= static_cast<double>(m);
  // Term 2: at least shares[p] of every entry's contacts are on pad p (entries: exactly).
  double term2 = 0, nearest = kInf, share = 0;
  for (int pad = 0; pad < pads_; ++pad)
    if (has[pad]) {
      term2 += shares[pad] * colmin[pad];
      share += shares[pad];
      nearest = std::min(nearest, colmin[pad]);
    }
  // The rest of the contacts are on some pad: at least the nearest pad box's distance.
  term2 += std::max(0.0, 1.0 - share) * nearest;
  return std::max(0.0, (0.5 * term1 + 0.5 * term2) * (1 - kBoundMargin) - query.rounding);
}

double SignatureIndex::lower_bound(int id, Query& query, std::vector<double>& colmin) const {
  const Node& n = nodes_[id];
  const GraspSignature& q = *query.signature;
  if (q.points.empty() || !n.has_points) return options_.empty_distance;
  const std::size_t S = static_cast<std::size_t>(selected_size_);
  const double* sel_lo = node_sel_lo_.data() + id * S;
  const double* sel_hi = node_sel_hi_.data() + id * S;
  double spread = 0;
  for (int d = 0; d < selected_size_; ++d) {
    const double g = std::max({sel_lo[d] - q.selected[d], 0.0, q.selected[d] - sel_hi[d]});
    spread += g * g;
  }
  const double geometric = query.rounding < 0 ? 0.0 : box_bound(id, query, colmin);
  const double bound = geometric + options_.alpha * std::sqrt(spread);
  return n.has_empty ? std::min(bound, options_.empty_distance) : bound;
}

SignatureIndex::Search::Search(const SignatureIndex& index, const GraspSignature& query, int k)
    : index_(&index), query_(query), k_(k) {
  if (k < 1) throw Error("experience::SignatureIndex::knn: k must be >= 1");
  if (index.size() == 0) return;
  if (query.selected.size() != index.selected_size_)
    throw Error("experience::SignatureIndex::knn: the query has " + std::to_string(query.selected.size()) +
                " selected DOFs, the entries " + std::to_string(index.selected_size_));
  open_.push_back({index.lower_bound(0, query_, colmin_), 0});
  lower_sum_ = compute_lower_sum();
}

double SignatureIndex::Search::worst() const {
  return static_cast<int>(best_.size()) == k_ ? best_.front().distance : kInf;
}

void SignatureIndex::Search::offer(const Neighbour& n) { tg::experience::offer(best_, k_, n); }

bool SignatureIndex::Search::done() const { return open_.empty() || pruned(open_.front().first, worst()); }

void SignatureIndex::Search::step() {
  if (done()) return;
  std::pop_heap(open_.begin(), open_.end(), std::greater<>());
  const int id = open_.back().second;
  open_.pop_back();
  ++stats_.nodes_visited;
  const Node& n = index_->nodes_[id];
  if (n.left < 0) {
    // Most entries of a visited leaf are proved too far by the single-precision bound, in
    // half the arithmetic of Eq. 6. Until k are found nothing is too far: then every entry
    // of the leaf is bounded first and evaluated nearest bound first, so that most of them
    // meet a finite limit.
    candidates_.clear();
    const bool filling = static_cast<int>(best_.size()) < k_;
    for (int slot = n.begin; slot < n.end; ++slot)
      candidates_.push_back({filling ? index_->slot_bound(slot, query_, kInf) : 0.0, slot});
    if (filling) std::sort(candidates_.begin(), candidates_.end());
    for (const auto& [bound, slot] : candidates_) {
      ++stats_.distances_computed;
      // A distance above the k-th found (with pruned()'s slack) would not enter the list.
      const double limit = worst() * (1 + 1e-12);
      if (bound > limit || (!filling && limit < kInf && index_->slot_bound(slot, query_, limit) > limit)) continue;
      const double d = index_->slot_exact(slot, query_, limit, stats_);
      if (d <= limit) offer({index_->ids_[slot], d});
    }
  } else {
    for (int child : {n.left, n.right}) {
      const double b = index_->lower_bound(child, query_, colmin_);
      if (!pruned(b, worst())) {
        open_.push_back({b, child});
        std::push_heap(open_.begin(), open_.end(), std::greater<>());
      }
    }
  }
  lower_sum_ = compute_lower_sum();
}

double SignatureIndex::Search::compute_lower_sum() const {
  if (done()) {
    double sum = 0;
    for (const auto& n : result()) sum += n.distance;
    return sum;
  }
  // Every entry not yet seen is at least the nearest open bound away: the k-sum is at least
  // the found distances below it plus that bound for each missing one.
  const double floor = open_.front().first;
  double sum = 0;
  int m = 0;
  for (const auto& n : best_)
    if (n.distance < floor) sum += n.distance, ++m;
  const int missing = std::min<int>(k_, static_cast<int>(index_->size())) - m;
  return sum + missing * floor;
}

std::vector<Neighbour> SignatureIndex::Search::result() const {
  if (!done()) throw Error("experience::SignatureIndex::Search::result: the search is not done");
  return sorted(best_);
}

std::vector<Neighbour> SignatureIndex::knn(const GraspSignature& query, int k, IndexStats* stats) const {
  Search search(*this, query, k);
  while (!search.done()) search.step();
  if (stats) *stats += search.stats();
  return search.result();
}

}  // namespace tg::experience
