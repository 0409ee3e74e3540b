#include "tactigrasp/sim/adjustment.hpp"

#include <cmath>

#include "tactigrasp/core/error.hpp"

namespace tg::sim {

void AdjustmentOptions::validate() const {
  if (!(standoff > 0 && std::isfinite(standoff)))
    throw Error("sim::AdjustmentOptions.standoff: expected a finite distance > 0");
  if (!(max_backoff >= standoff && std::isfinite(max_backoff)))
    throw Error("sim::AdjustmentOptions.max_backoff: expected a finite distance >= standoff");
  autograsp.validate();
}

hand::HandState opened_state(const hand::HandModel& hand, const Eigen::VectorXd& dofs) {
  if (dofs.size() != hand.num_dofs())
    throw Error("sim::opened_state: expected " + std::to_string(hand.num_dofs()) + " DOF values, got " +
                std::to_string(dofs.size()));
  Eigen::VectorXd open = dofs;
  for (int d = 0; d < hand.num_dofs(); ++d)
    if (hand.dofs[d].closes()) open[d] = hand.dofs[d].default_value;
  return hand.state_from_dofs(open);
}

AutograspResult execute_adjustment(const hand::HandModel& hand, collision::World& world, const Pose& T_world_goal,
                                   const Eigen::VectorXd& goal_dofs, const AdjustmentOptions& options) {
  options.validate();
  hand::HandState open = opened_state(hand, goal_dofs);
  if (options.open_dofs.size() != 0) {
    if (options.open_dofs.size() != hand.num_dofs())
      throw Error("sim::AdjustmentOptions.open_dofs: expected " + std::to_string(hand.num_dofs()) + " DOF values, got " +
                  std::to_string(options.open_dofs.size()));
    Eigen::VectorXd v = open.dofs;
    for (int d = 0; d < hand.num_dofs(); ++d)
      if (hand.dofs[d].closes()) v[d] = options.open_dofs[d];
    open = hand.state_from_dofs(v);
  }
  const Vec3 approach = (T_world_goal.linear() * hand.approach_direction).normalized();
  AutograspOptions guarded = options.autograsp;
  guarded.approach = true;
  AutograspResult r;
  // Back off in standoff steps until the open hand is free (a long-fingered hand at a
  // concave spot may still overlap 5 cm short of the goal).
  const int tries = static_cast<int>(std::floor(options.max_backoff / options.standoff + 1e-9));
  for (int k = 1; k <= tries; ++k) {
    const double back = k * options.standoff;
    Pose T_start = T_world_goal;
    T_start.translation() -= back * approach;
    guarded.approach_distance = back;
    r = autograsp(hand, world, T_start, open, guarded);
    if (r.status != AutograspStatus::in_collision_at_start) break;
  }
  if (r.status == AutograspStatus::approach_missed) {
    // Reached the goal without touching: close there (step 3 stops at the goal).
    AutograspOptions at_goal = options.autograsp;
    at_goal.approach = false;
    r = autograsp(hand, world, T_world_goal, open, at_goal);
  }
  return r;
}

}  // namespace tg::sim
