#include "tactigrasp/sim/autograsp.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "tactigrasp/collision/shape_distance.hpp"
#include "tactigrasp/core/error.hpp"
#include "sim/link_bounds.hpp"

namespace tg::sim {

void AutograspOptions::validate() const {
  auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  if (!positive(approach_distance))
    throw Error("sim::AutograspOptions: approach_distance must be a positive number");
  if (!positive(gap_tolerance))
    throw Error("sim::AutograspOptions: gap_tolerance must be a positive number");
  if (!(max_sweep >= 0) || !std::isfinite(max_sweep))
    throw Error("sim::AutograspOptions: max_sweep must be a finite number >= 0 (0: automatic)");
  if (max_steps < 1) throw Error("sim::AutograspOptions: max_steps must be >= 1");
  reduce.validate();
}

const char* status_name(AutograspStatus s) {
  switch (s) {
    case AutograspStatus::ok: return "ok";
    case AutograspStatus::no_contact: return "no_contact";
    case AutograspStatus::approach_missed: return "approach_missed";
    case AutograspStatus::in_collision_at_start: return "in_collision_at_start";
    case AutograspStatus::failsafe: return "failsafe";
  }
  return "unknown";
}

double default_max_sweep(const hand::HandModel& hand) {
  double thinnest = std::numeric_limits<double>::infinity();
  for (const auto& l : hand.links)
    for (const auto& s : l.collision) thinnest = std::min(thinnest, collision::shape_thickness(s));
  return std::isfinite(thinnest) && thinnest > 0 ? 0.5 * thinnest : 0.005;
}

namespace {

class Closer {
 public:
  Closer(const hand::HandModel& hand, collision::World& world) : hand_(hand), world_(world) {
    for (const auto& l : hand.links) spheres_.push_back(bounding_sphere(l));
    paths_.resize(hand.links.size());
    for (std::size_t l = 0; l < hand.links.size(); ++l)
      for (int j = hand.links[l].parent_joint; j >= 0; j = hand.links[hand.joints[j].parent_link].parent_joint)
        paths_[l].push_back(j);
  }

  void place(const Pose& T_world_palm, const hand::HandState& s) {
    hand_.forward_kinematics(hand_.joint_values(s), kin_);
    world_.set_hand_pose(T_world_palm, kin_);
  }

  // First colliding link among `links` (-1: none); one boolean collide per link shape.
  int first_collision(const std::vector<int>& links, int* checks) const {
    ++*checks;
    for (int l : links)
      if (world_.link_collides(l)) return l;
    return -1;
  }

  std::vector<int> all_collisions(const std::vector<int>& links) const {
    std::vector<int> out;
    for (int l : links)
      if (world_.link_collides(l)) out.push_back(l);
    return out;
  }

  std::vector<int> geometric_links() const {
    std::vector<int> out;
    for (int l = 0; l < world_.num_links(); ++l)
      if (world_.link_has_geometry(l)) out.push_back(l);
    return out;
  }

  // Closing DOFs grouped by shared moved links (connected components), ascending.
  std::vector<std::vector<int>> closing_groups() const {
    const int nd = hand_.num_dofs();
    std::vector<int> group(nd, -1);
    int next = 0;
    for (int d = 0; d < nd; ++d) {
      if (!hand_.dofs[d].closes()) continue;
      if (group[d] < 0) group[d] = next++;
      for (std::size_t l = 0; l < paths_.size(); ++l) {
        const auto moved_by = [&](int e) {
          return std::any_of(paths_[l].begin(), paths_[l].end(), [&](int j) { return hand_.joints[j].dof == e; });
        };
        if (!moved_by(d)) continue;
        for (int e = 0; e < nd; ++e)
          if (e != d && hand_.dofs[e].closes() && moved_by(e)) {
            const int from = group[e], to = group[d];
            if (from < 0) group[e] = to;
            else if (from != to)
              for (int& g : group)
                if (g == from) g = to;
          }
      }
    }
    std::vector<std::vector<int>> out;
    for (int d = 0; d < nd; ++d) {
      if (group[d] < 0) continue;
      auto it = std::find_if(out.begin(), out.end(), [&](const std::vector<int>& g) { return group[g[0]] == group[d]; });
      if (it == out.end()) out.push_back({d});
      else it->push_back(d);
    }
    return out;
  }

  bool joint_moves(const hand::HandState& s, int j, const std::vector<bool>& active) const {
    return active[hand_.joints[j].dof] && std::isnan(s.frozen_joints[j]);
  }

  // Bound on how far any point of link l moves per unit change of DOF d (current kinematics).
  double lever(const hand::HandState& s, int l, int d) const {
    double sum = 0;
    const Vec3 c = kin_.T_palm_link[l] * spheres_[l].centre;
    for (int j : paths_[l]) {
      const auto& jt = hand_.joints[j];
      if (jt.dof != d || !std::isnan(s.frozen_joints[j])) continue;
      const double arm = jt.type == hand::Joint::Type::revolute
                             ? (c - kin_.T_palm_joint[j].translation()).norm() + spheres_[l].radius
                             : 1.0;
      sum += std::abs(jt.ratio) * arm;
    }
    return sum;
  }

  const hand::HandModel& hand_;
  collision::World& world_;
  std::vector<Sphere> spheres_;
  std::vector<std::vector<int>> paths_;  // joints from the link up to the palm
  hand::Kinematics kin_;
};

hand::HandState interpolate(const hand::HandState& s, const Eigen::VectorXd& delta, double t) {
  hand::HandState out = s;
  out.dofs += t * delta;
  return out;
}

// Bisects t in [lo, hi] (lo free, hi colliding) until the motion between them, at most
// `sweep` for t = 1, is <= tol. Returns the final lo; hi is updated.
template <typename Place, typename Collides>
double bisect(double lo, double& hi, double sweep, double tol, Place place, Collides collides) {
  while ((hi - lo) * sweep > tol) {
    const double mid = 0.5 * (lo + hi);
    place(mid);
    if (collides())
      hi = mid;
    else
      lo = mid;
  }
  return lo;
}

}  // namespace

AutograspResult autograsp(const hand::HandModel& hand, collision::World& world,
                          const Pose& T_world_palm, const hand::HandState& start,
                          const AutograspOptions& options) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const collision::QueryCounts counts0 = world.counts();
  AutograspResult r;
  r.max_sweep = options.max_sweep > 0 ? options.max_sweep : default_max_sweep(hand);
  r.T_world_palm = T_world_palm;
  r.state = hand.state_from_dofs(start.dofs);
  if (start.frozen_joints.size() == hand.num_joints()) r.state.frozen_joints = start.frozen_joints;

  Closer c(hand, world);
  const std::vector<int> all_links = c.geometric_links();
  const double tol = options.gap_tolerance;

  auto finish = [&](AutograspStatus status, std::string message) {
    r.status = status;
    r.message = std::move(message);
    r.joints = hand.joint_values(r.state);
    c.place(r.T_world_palm, r.state);
    const auto t_contacts = std::chrono::steady_clock::now();
    const double margin = world.options().contact_margin;
    std::vector<Contact> raw;
    for (int l : all_links)
      for (const auto& cp : world.contacts(l, true)) {
        Contact k;
        k.link = l;
        k.body = cp.body;
        k.triangle = cp.triangle;
        k.point = cp.point;
        k.object_normal = cp.normal;
        k.gap = world.link_signed_distance(l, cp.point, &k.link_normal);
        // The grown link also overlaps triangles whose nearest point is farther than the
        // margin (FCL's point is anywhere in the overlap); keep the touching ones.
        if (k.gap <= margin) raw.push_back(k);
      }
    r.contacts = reduce_contacts(raw, options.reduce);
    r.contact_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_contacts).count();
    for (const auto& k : r.contacts) r.links_in_contact.push_back(k.link);
    std::sort(r.links_in_contact.begin(), r.links_in_contact.end());
    r.links_in_contact.erase(std::unique(r.links_in_contact.begin(), r.links_in_contact.end()),
                             r.links_in_contact.end());
    if (r.status == AutograspStatus::ok && r.contacts.empty()) {
      r.status = AutograspStatus::no_contact;
      r.message = "the hand closed to its limits without touching anything";
    }
    const collision::QueryCounts& now = world.counts();
    r.queries = {now.collide - counts0.collide, now.contacts - counts0.contacts,
                 now.distance - counts0.distance, now.certified - counts0.certified,
                 now.bounds - counts0.bounds};
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };

  c.place(r.T_world_palm, r.state);
  if (const auto hits = c.all_collisions(all_links); !hits.empty()) {
    std::string names;
    for (int l : hits) names += (names.empty() ? "" : ", ") + hand.links[l].name;
    return finish(AutograspStatus::in_collision_at_start, "links in collision before moving: " + names);
  }

  // Guarded approach: a translation moves every point by the same amount.
  if (options.approach) {
    const Vec3 dir = (T_world_palm.linear() * hand.approach_direction).normalized();
    auto palm_at = [&](double s) {
      Pose T = T_world_palm;
      T.translation() += s * dir;
      return T;
    };
    double lo = 0.0, hi = -1.0;
    while (lo < options.approach_distance) {
      const double next = std::min(lo + r.max_sweep, options.approach_distance);
      c.place(palm_at(next), r.state);
      if (c.first_collision(all_links, &r.collision_checks) >= 0) {
        hi = next;
        break;
      }
      lo = next;
    }
    if (hi < 0) {
      r.T_world_palm = T_world_palm;
      return finish(AutograspStatus::approach_missed,
                    "no contact within approach_distance along the approach direction");
    }
    lo = bisect(lo, hi, 1.0, tol, [&](double s) { c.place(palm_at(s), r.state); },
                [&] { return c.first_collision(all_links, &r.collision_checks) >= 0; });
    r.approach_travel = lo;
    r.T_world_palm = palm_at(lo);
  }

  // Closing, one group of DOFs at a time: DOFs that move a common link close together,
  // others independently (links are tested against the object and table only, so
  // separate chains cannot interact), which keeps each bisection to its own links.
  // A DOF is active while it closes, is below its limit and is not stopped.
  const int nd = hand.num_dofs();
  for (const std::vector<int>& group : c.closing_groups()) {
    std::vector<bool> active(nd, false);
    for (int d : group) active[d] = r.state.dofs[d] < hand.dofs[d].upper;
    auto any_active = [&] { return std::any_of(active.begin(), active.end(), [](bool a) { return a; }); };

    c.place(r.T_world_palm, r.state);
    int group_steps = 0;
    while (any_active()) {
      if (group_steps >= options.max_steps)
        return finish(AutograspStatus::failsafe, "stopped after max_steps closing steps");
      ++group_steps;
      ++r.steps;

      // Step per DOF from the lever bound; links that move this step.
      Eigen::VectorXd delta = Eigen::VectorXd::Zero(nd);
      std::vector<double> link_rate(hand.links.size(), 0.0);
      for (int d = 0; d < nd; ++d) {
        if (!active[d]) continue;
        double rate = 0;
        for (int l : all_links) rate = std::max(rate, c.lever(r.state, l, d));
        const double room = hand.dofs[d].upper - r.state.dofs[d];
        delta[d] = rate > 0 ? std::min(r.max_sweep / rate, room) : room;
        for (int l : all_links) link_rate[l] += c.lever(r.state, l, d) * delta[d];
      }
      std::vector<int> moving;
      double sweep = 0;
      for (int l : all_links)
        if (link_rate[l] > 0) {
          moving.push_back(l);
          sweep = std::max(sweep, link_rate[l]);
        }

      c.place(r.T_world_palm, interpolate(r.state, delta, 1.0));
      if (c.first_collision(moving, &r.collision_checks) < 0) {
        r.state = interpolate(r.state, delta, 1.0);
        for (int d = 0; d < nd; ++d)
          if (active[d] && r.state.dofs[d] >= hand.dofs[d].upper) active[d] = false;
        continue;
      }

      double hi = 1.0;
      const double lo = bisect(
          0.0, hi, sweep, tol, [&](double t) { c.place(r.T_world_palm, interpolate(r.state, delta, t)); },
          [&] { return c.first_collision(moving, &r.collision_checks) >= 0; });
      c.place(r.T_world_palm, interpolate(r.state, delta, hi));
      const std::vector<int> touching = c.all_collisions(moving);
      r.state = interpolate(r.state, delta, lo);
      const Eigen::VectorXd q = hand.joint_values(r.state);

      // Links stop at contact: freeze their chain's joints driven by an active DOF.
      for (int l : touching)
        for (int j : c.paths_[l]) {
          const int d = hand.joints[j].dof;
          if (!c.joint_moves(r.state, j, active)) continue;
          if (hand.dofs[d].breakaway_torque > 0)
            r.state.frozen_joints[j] = q[j];
          else
            active[d] = false;  // a rigid coupling blocks the whole DOF
        }
      for (int d = 0; d < nd; ++d) {
        if (!active[d]) continue;
        const auto& js = hand.dofs[d].joints;
        const bool all_frozen =
            std::all_of(js.begin(), js.end(), [&](int j) { return !std::isnan(r.state.frozen_joints[j]); });
        if (all_frozen) {
          active[d] = false;
        } else if (std::any_of(js.begin(), js.end(), [&](int j) { return !std::isnan(r.state.frozen_joints[j]); })) {
          for (int j : js)
            if (std::isnan(r.state.frozen_joints[j]) &&
                std::find(r.breakaway_joints.begin(), r.breakaway_joints.end(), j) == r.breakaway_joints.end())
              r.breakaway_joints.push_back(j);
        }
      }
      c.place(r.T_world_palm, r.state);
    }
  }
  std::sort(r.breakaway_joints.begin(), r.breakaway_joints.end());
  return finish(AutograspStatus::ok, "closed");
}

}  // namespace tg::sim
