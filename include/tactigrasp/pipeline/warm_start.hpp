#pragma once
// Re-planning warm-started from experience (the design's "the experience database
// warm-starts the searches"). After a failed grasp Gx the planner starts from the k
// nearest stable grasps of an experience database under Eq. 6, each moved into the current
// frame by the adjustment Algorithm 1 infers for it (experience::neighbour_adjustments:
// its local experience's Algorithm 3), and from Gx itself:
//
//   goal_i  = T_frame_palm * Adj_i.motion,  DOFs with the selected ones changed by Adj_i.s
//
// where T_frame_palm is Gx's palm after closing. The loop plans on explored patches around
// these goals (PipelineOptions::experience_starts, planning::plan_adjustment's more goals);
// re-planning on the object model after a failed grasp is plan_from_experience.
#include <string>
#include <vector>

#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/planning/scene_plan.hpp"
#include "tactigrasp/sim/scene.hpp"

namespace tg::pipeline {

/// A start the experience proposes: a stable neighbour, its adjustment, and the goal.
struct ExperienceGoal {
  experience::NeighbourAdjustment neighbour;
  sim::GraspSpec goal;  ///< palm pose in the caller's frame and DOF values
};

/// The goals of the `k` nearest stable grasps to `gx` (nearest first), `local` entries of
/// each neighbourhood in Algorithm 3, from Gx's palm pose T_frame_palm (after closing) and
/// its DOF values. Empty when gx has no tactile contact. tg::Error naming the field for
/// k < 1 or local < 1, and for an empty database.
std::vector<ExperienceGoal> experience_goals(const hand::HandModel& hand, const experience::ExperienceIndex& index,
                                             const experience::GraspSignature& gx, const Pose& T_frame_palm,
                                             const Eigen::VectorXd& dofs, int k, int local);

/// The index re-planning with `hand` on `object` queries: the object's stable grasps when
/// the database holds it, otherwise all of them. tg::Error naming `db` and the field when
/// the database was built for another hand (metadata hand, DOF count). `stable_ids`
/// receives the positions in data.stable of the index's stable grasps.
experience::ExperienceIndex replanning_index(const experience::ExperienceData& data, const std::string& db,
                                             const hand::HandModel& hand, const std::string& object,
                                             std::vector<int>* stable_ids = nullptr);

struct ExperiencePlanOptions {
  int k_starts = 4;  ///< stable neighbours, one start each
  int local = 5;     ///< nearest local entries per neighbour (Algorithm 1 lines 8, 12)
  /// The planning (mode warm: warm bounds around every start); starts 0: one per start.
  planning::ScenePlanOptions plan;
  ExperiencePlanOptions();  ///< plan.mode warm
  void validate() const;    ///< throws tg::Error naming the field
};

struct ExperiencePlan {
  planning::ScenePlan plan;
  sim::AutograspResult failed;         ///< Gx as executed on the scene's object (world frame)
  int tactile_contacts = 0, pads_in_contact = 0;
  std::vector<ExperienceGoal> goals;   ///< object frame (the scene's true object)
  /// As searched, object frame: the goals' starts (goal * the failed grasp's own start
  /// relative to its closed palm, i.e. backed off along the same approach), then Gx's start.
  std::vector<sim::GraspSpec> starts;
};

/// Executes `failed` (palm start in the object's nominal frame, pre-shape) on the scene's
/// true object, reads the pads, and plans on the object (planning::plan_in_scene) from
/// the experience's starts and the failed grasp's. The starts are expressed in the true
/// object's frame, where the hand was. tg::Error for invalid options.
ExperiencePlan plan_from_experience(sim::Scene& scene, const experience::ExperienceIndex& index,
                                    const sim::GraspSpec& failed, const ExperiencePlanOptions& options = {});

}  // namespace tg::pipeline
