#include "tactigrasp/experience/adjustment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "tactigrasp/core/error.hpp"

namespace tg::experience {

bool Adjustment::is_identity() const {
  return motion.matrix().isIdentity(0.0) && (selected.size() == 0 || selected.isZero(0.0));
}

ExperienceIndex::ExperienceIndex(std::span<const GraspSignature> stable,
                                 const std::function<LocalExperience(std::size_t)>& local_of,
                                 const DistanceOptions& distance, int leaf_size)
    : stable_(stable, distance, leaf_size) {
  selected_size_ = stable.empty() ? 0 : static_cast<int>(stable[0].selected.size());
  local_index_.reserve(stable.size());
  local_adj_.reserve(stable.size());
  for (std::size_t i = 0; i < stable.size(); ++i) {
    const LocalExperience l = local_of(i);
    if (l.adjustments.size() != l.signatures.size())
      throw Error("experience::ExperienceIndex: local experience " + std::to_string(i) +
                  ": one adjustment per signature expected");
    local_index_.emplace_back(l.signatures, distance, leaf_size);
    std::vector<double> adj;
    adj.reserve(l.adjustments.size() * (12 + static_cast<std::size_t>(selected_size_)));
    for (const auto& a : l.adjustments) {
      if (a.selected.size() != selected_size_)
        throw Error("experience::ExperienceIndex: local experience " + std::to_string(i) + ": an adjustment of " +
                    std::to_string(a.selected.size()) + " selected DOFs, the stable grasps have " +
                    std::to_string(selected_size_));
      if (a.motion.matrix().row(3) != Eigen::RowVector4d(0, 0, 0, 1))
        throw Error("experience::ExperienceIndex: local experience " + std::to_string(i) +
                    ": an adjustment that is not a rigid motion");
      const Eigen::Matrix3d rotation = a.motion.linear();  // the 4x4 matrix's block is strided
      const Vec3 translation = a.motion.translation();
      adj.insert(adj.end(), rotation.data(), rotation.data() + 9);
      adj.insert(adj.end(), translation.data(), translation.data() + 3);
      adj.insert(adj.end(), a.selected.data(), a.selected.data() + selected_size_);
    }
    local_adj_.push_back(std::move(adj));
  }
}

Adjustment ExperienceIndex::local_adjustment(int stable, int entry) const {
  const double* v = &local_adj_.at(stable).at(static_cast<std::size_t>(entry) * (12 + selected_size_));
  Adjustment a;
  a.motion = Pose::Identity();
  a.motion.linear() = Eigen::Map<const Eigen::Matrix3d>(v);
  a.motion.translation() = Eigen::Map<const Vec3>(v + 9);
  a.selected = Eigen::Map<const Eigen::VectorXd>(v + 12, selected_size_);
  return a;
}

std::size_t ExperienceIndex::local_size() const {
  std::size_t n = 0;
  for (const auto& l : local_index_) n += l.size();
  return n;
}

std::size_t ExperienceIndex::memory_bytes() const {
  std::size_t n = stable_.memory_bytes();
  for (const auto& l : local_index_) n += l.memory_bytes();
  for (const auto& a : local_adj_) n += a.capacity() * sizeof(double);
  return n;
}

const char* to_string(Decision d) {
  switch (d) {
    case Decision::close_enough: return "close_enough";
    case Decision::adjust: return "adjust";
    case Decision::explore: return "explore";
  }
  return "?";
}

void AdjustOptions::validate() const {
  if (k < 1) throw Error("experience::AdjustOptions.k: expected >= 1");
  if (local < 1) throw Error("experience::AdjustOptions.local: expected >= 1");
  if (!(t1 >= 0 && std::isfinite(t1))) throw Error("experience::AdjustOptions.t1: expected a finite distance >= 0");
  if (!(t2 >= t1 && std::isfinite(t2))) throw Error("experience::AdjustOptions.t2: expected a finite distance >= t1");
}

Adjustment weighted_transformation(const std::vector<double>& distances, const std::vector<Adjustment>& adjustments,
                                   double stable_distance, int* used) {
  if (distances.size() != adjustments.size())
    throw Error("experience::weighted_transformation: one distance per adjustment expected");
  // Algorithm 3 lines 1-7: M = the last index whose entry is at least as close to Gx as its
  // stable grasp (entries are ranked, so with one stable grasp this is a count).
  int M = 0;
  for (std::size_t i = 0; i < distances.size(); ++i)
    if (distances[i] <= stable_distance) M = static_cast<int>(i) + 1;
  if (used) *used = M;
  Adjustment out;
  out.selected = Eigen::VectorXd::Zero(adjustments.empty() ? 0 : adjustments[0].selected.size());
  if (M == 0) return out;  // lines 8-10: <p = 0, o = (1, 0, 0, 0), s = 0>
  // Interpretation: weight = 1 / dist is infinite for an entry at distance 0; the limit of
  // the weighted mean is then that entry (the first such) alone.
  for (int i = 0; i < M; ++i)
    if (distances[i] == 0) {
      out = adjustments[i];
      return out;
    }
  double dist_sum = 0;  // line 11: sum of 1 / dist over the first M
  for (int i = 0; i < M; ++i) dist_sum += 1.0 / distances[i];
  Vec3 p = Vec3::Zero();
  Eigen::Vector4d o = Eigen::Vector4d::Zero();
  const Eigen::Quaterniond q0(adjustments[0].motion.rotation());
  for (int i = 0; i < M; ++i) {
    const double w = (1.0 / distances[i]) / dist_sum;  // line 14, Eq. 7
    p += w * adjustments[i].motion.translation();
    Eigen::Quaterniond q(adjustments[i].motion.rotation());
    // Interpretation: q and -q are the same rotation; the paper sums them as written, so
    // each is taken in the hemisphere of the first before summing.
    if (q.coeffs().dot(q0.coeffs()) < 0) q.coeffs() = -q.coeffs();
    o += w * q.coeffs();
    // Line 15 adds -(w/sum) s(G_i^l), s being the perturbation of the selected DOFs; the
    // stored change is already that negative (stable - perturbed), so it is added.
    out.selected += w * adjustments[i].selected;
  }
  Eigen::Quaterniond q;
  q.coeffs() = o.normalized();  // line 17
  out.motion = Pose::Identity();
  out.motion.linear() = q.toRotationMatrix();
  out.motion.translation() = p;
  return out;
}

namespace {

// Algorithm 1 line 12: Algorithm 3 on a neighbourhood's nearest entries (ranked), against
// the distance of its stable grasp to Gx.
Adjustment neighbourhood_adjustment(const ExperienceIndex& index, const Neighbour& stable,
                                    const std::vector<Neighbour>& ranked, std::vector<LocalMatch>& matches, int& used) {
  std::vector<double> d;
  std::vector<Adjustment> adj;
  for (const auto& n : ranked) {
    matches.push_back({n.index, n.distance});
    d.push_back(n.distance);
    adj.push_back(index.local_adjustment(stable.index, n.index));
  }
  return weighted_transformation(d, adj, stable.distance, &used);
}

}  // namespace

AdjustResult compute_adjustment(const ExperienceIndex& index, const GraspSignature& gx, const AdjustOptions& options) {
  options.validate();
  if (index.stable().size() == 0) throw Error("experience::compute_adjustment: the experience database is empty");
  AdjustResult r;
  // Algorithm 1 line 1: the k nearest stable grasps by Eq. 6.
  r.stable = options.brute_force ? index.stable().brute_force_knn(gx, options.k)
                                 : index.stable().knn(gx, options.k);
  r.nearest_local = std::numeric_limits<double>::infinity();
  r.adjustment.selected = Eigen::VectorXd::Zero(gx.selected.size());
  if (gx.points.empty()) {
    // Interpretation: without tactile contacts every distance is the empty constant and
    // the ranking would be the entries' storage order; nothing locates the grasp.
    r.decision = Decision::explore;
    return r;
  }
  // Lines 4-9: rank each neighbour's local experience, sum its `local` smallest distances.
  // The searches advance together, always the one whose sum may be smallest, and stop once
  // a finished sum is provably the smallest: a neighbourhood left unfinished keeps
  // reference = infinity, and line 10's choice is unchanged.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<Neighbour>> ranked(r.stable.size());
  r.reference.assign(r.stable.size(), inf);
  if (options.brute_force) {
    for (std::size_t i = 0; i < r.stable.size(); ++i) {
      const auto& li = index.local(r.stable[i].index);
      if (li.size() > 0) ranked[i] = li.brute_force_knn(gx, options.local);
    }
  } else {
    std::vector<std::optional<SignatureIndex::Search>> search(r.stable.size());
    for (std::size_t i = 0; i < r.stable.size(); ++i) {
      const auto& li = index.local(r.stable[i].index);
      if (li.size() > 0) search[i].emplace(li, gx, options.local);
    }
    double smallest = inf;  // the smallest finished sum
    for (;;) {
      std::size_t next = search.size();
      double next_bound = inf;
      for (std::size_t i = 0; i < search.size(); ++i) {
        if (!search[i] || search[i]->done()) continue;
        const double bound = search[i]->lower_sum();
        if (bound < next_bound) next = i, next_bound = bound;
      }
      if (next == search.size() || next_bound > smallest * (1 + 1e-12)) break;
      search[next]->step();
      if (search[next]->done()) {
        ranked[next] = search[next]->result();
        smallest = std::min(smallest, search[next]->lower_sum());
      }
    }
    for (const auto& s : search)
      if (s) r.stats += s->stats();
  }
  for (std::size_t i = 0; i < r.stable.size(); ++i) {
    const int want = std::min<int>(options.local, static_cast<int>(index.local(r.stable[i].index).size()));
    // Interpretation: a stable grasp without local experience cannot locate Gx.
    if (ranked[i].empty() || static_cast<int>(ranked[i].size()) < want) continue;
    double sum = 0;
    for (const auto& n : ranked[i]) sum += n.distance;
    r.reference[i] = sum;
  }
  // Line 10: the smallest sum (first on ties).
  const auto best = std::min_element(r.reference.begin(), r.reference.end()) - r.reference.begin();
  if (std::isfinite(r.reference[best])) r.nearest_local = ranked[best].front().distance;
  // The decision: close to a stable grasp, or no similar experience (neither the stable
  // neighbours nor the chosen neighbourhood's nearest entry within t2).
  const double nearest_stable = r.stable.front().distance;
  if (nearest_stable <= options.t1)
    r.decision = Decision::close_enough;
  else if (std::min(nearest_stable, r.nearest_local) > options.t2)
    r.decision = Decision::explore;
  else
    r.decision = Decision::adjust;
  if (!std::isfinite(r.reference[best])) return r;  // no local experience at all: identity
  r.chosen = r.stable[best].index;
  r.adjustment = neighbourhood_adjustment(index, r.stable[best], ranked[best], r.matches, r.used);
  return r;
}

std::vector<NeighbourAdjustment> neighbour_adjustments(const ExperienceIndex& index, const GraspSignature& gx,
                                                       const AdjustOptions& options) {
  options.validate();
  if (index.stable().size() == 0) throw Error("experience::neighbour_adjustments: the experience database is empty");
  std::vector<NeighbourAdjustment> out;
  if (gx.points.empty()) return out;  // as compute_adjustment: nothing locates the grasp
  // Algorithm 1 line 1, then lines 4-8 and 12 on each neighbourhood alone.
  for (const Neighbour& s : options.brute_force ? index.stable().brute_force_knn(gx, options.k)
                                                : index.stable().knn(gx, options.k)) {
    NeighbourAdjustment n;
    n.stable = s;
    n.adjustment.selected = Eigen::VectorXd::Zero(gx.selected.size());
    const SignatureIndex& local = index.local(s.index);
    if (local.size() > 0)
      n.adjustment = neighbourhood_adjustment(
          index, s, options.brute_force ? local.brute_force_knn(gx, options.local) : local.knn(gx, options.local),
          n.matches, n.used);
    out.push_back(std::move(n));
  }
  return out;
}

std::vector<int> selected_dofs(const hand::HandModel& hand) {
  std::vector<int> s;
  for (int d = 0; d < hand.num_dofs(); ++d)
    if (!hand.dofs[d].closes()) s.push_back(d);
  return s;
}

Eigen::VectorXd selected_values(const std::vector<int>& selected, const Eigen::VectorXd& dofs) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(selected.size()));
  for (std::size_t i = 0; i < selected.size(); ++i) v[i] = dofs[selected[i]];
  return v;
}

Eigen::VectorXd adjusted_dofs(const hand::HandModel& hand, const std::vector<int>& selected, const Eigen::VectorXd& dofs,
                              const Adjustment& a) {
  if (a.selected.size() != static_cast<Eigen::Index>(selected.size()))
    throw Error("experience::adjusted_dofs: the adjustment changes " + std::to_string(a.selected.size()) +
                " DOFs, the hand selects " + std::to_string(selected.size()));
  Eigen::VectorXd out = dofs;
  for (std::size_t i = 0; i < selected.size(); ++i) {
    const auto& d = hand.dofs[selected[i]];
    out[selected[i]] = std::clamp(dofs[selected[i]] + a.selected[i], d.lower, d.upper);
  }
  return out;
}

sim::AutograspResult apply_adjustment(const hand::HandModel& hand, collision::World& world,
                                      const std::vector<int>& selected, const Pose& T_world_palm,
                                      const Eigen::VectorXd& dofs, const Adjustment& adjustment,
                                      const sim::AdjustmentOptions& options) {
  return sim::execute_adjustment(hand, world, T_world_palm * adjustment.motion,
                                 adjusted_dofs(hand, selected, dofs, adjustment), options);
}

}  // namespace tg::experience
