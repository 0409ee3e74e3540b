#pragma once
// Executing a hand adjustment (paper Sec. 4.6), shared by the experience database and
// planning on explored patches:
//   1. open the fingers and back off (the closing DOFs return to their defaults);
//   2. set the non-closing DOFs (Barrett: spread) to the goal's; place the palm `standoff`
//      short of the goal along the approach direction, with the goal orientation;
//   3. guarded move toward the goal: stop at first contact or at the goal; close.
// In simulation the moves of steps 1-2 are teleports: nothing touches the object while
// the hand is open and away from it. When the standoff pose itself overlaps the object
// or the table, the hand backs off further, `standoff` at a time, up to `max_backoff`.
#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/autograsp.hpp"

namespace tg::sim {

struct AdjustmentOptions {
  double standoff = 0.05;     ///< metres short of the goal (Sec. 4.6: 5 cm)
  double max_backoff = 0.25;  ///< metres: the farthest start behind the goal
  /// The closing (approach_distance and approach are set by execute_adjustment).
  AutograspOptions autograsp;
  /// Optional: the closing DOFs of the opened hand take these values (one per hand DOF; the
  /// others are ignored) instead of their defaults. The Barrett's defaults are the flat
  /// hand, whose fingers reach 15 cm in the palm plane: from a side approach on a table
  /// they overlap the table at every backoff, so the experience database opens to the
  /// stable grasp's pre-shape. Empty: the defaults.
  Eigen::VectorXd open_dofs;
  void validate() const;  ///< throws tg::Error naming the field
};

/// The opened hand of step 1: the closing DOFs at their defaults, the others (spread) at
/// `dofs`' values.
hand::HandState opened_state(const hand::HandModel& hand, const Eigen::VectorXd& dofs);

/// Steps 1-3 toward the palm pose T_world_goal with the non-closing DOFs of `goal_dofs`.
/// The result is the closed grasp (status ok, no_contact, failsafe), or in_collision_at_start
/// when no start within max_backoff is free. Throws tg::Error only for invalid options or
/// a DOF vector of the wrong size.
AutograspResult execute_adjustment(const hand::HandModel& hand, collision::World& world, const Pose& T_world_goal,
                                   const Eigen::VectorXd& goal_dofs, const AdjustmentOptions& options = {});

}  // namespace tg::sim
