#pragma once
// Planning a hand adjustment on explored patches (paper Sec. 4.5): the eigengrasp planner
// in local mode around the current grasp, with the patch meshes (merged into one open
// TriMesh) standing in for the object, in the patch set's frame (the start palm frame).
//
// Quality on patches: the wrench space's torque centre is the centroid of all explored
// points (they surround the grasped part of the object: palm on one side, fingertips on
// the others) and its torque scale the largest distance from that centre to a patch-mesh
// vertex (the patches' extent standing in for the object's). Both are estimates: the
// object's centre of mass and size are unknown to the robot.
//
// The reference of the search space is the current palm pose backed off by `backoff`
// along the approach with the fingers open (the planner's guarded approach then finds
// the surface again); the result is the goal palm pose where the planned grasp's approach
// stopped on the patches (the frame and the current hand frame) plus the goal DOFs,
// executed on the real object by sim::execute_adjustment (Sec. 4.6). The planner's best
// distinct grasps are each replayed that way on the planning mesh first (the executed hand
// approaches open, not pre-shaped), also with the goal shifted by a few millimetres, and
// the candidate whose worst replay is best is returned.
#include <Eigen/Core>
#include <span>
#include <string>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/geometry/trimesh.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/planning/explore.hpp"
#include "tactigrasp/planning/objective.hpp"
#include "tactigrasp/planning/patches.hpp"
#include "tactigrasp/planning/planner.hpp"
#include "tactigrasp/planning/search_space.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/sim/adjustment.hpp"
#include "tactigrasp/sim/scene.hpp"

namespace tg::planning {

/// The planner defaults for adjustments: LN_BOBYQA, 2 starts (one per core), 400
/// evaluations in all, target epsilon 0.2 (a start ends there), 5 candidates.
PlannerOptions adjustment_planner_defaults();

struct AdjustmentPlanOptions {
  /// mu: the CLI passes the object's (the robot knows the material, not the pose);
  /// torque_scale 0: as the file comment says (patches) or from the mesh (true object);
  /// use_table/table_*: set from the patch set by plan_on_patches.
  ObjectiveOptions objective;
  PlannerOptions planner = adjustment_planner_defaults();
  SearchBounds bounds;        ///< local mode: ±30 mm, ±20°, amplitudes over their range
  double backoff = 0.05;      ///< metres: reference start behind the current palm
  /// Candidates are replayed at the goal and shifted by this much along the palm's x and
  /// y; the best worst replay wins (0: the goal alone).
  double replay_offset = 0.003;
  /// Score the current grasp the same way: when it is in force closure in every replay and
  /// no candidate beats it, the adjustment is the current grasp (the model says stay).
  bool keep_current = true;
  void validate() const;      ///< throws tg::Error naming the field
};

struct AdjustmentPlan {
  PlanStatus status = PlanStatus::no_force_closure;
  std::string message;
  PlanResult plan;
  bool found = false;                   ///< an adjustment (a planned force-closure grasp or, kept, the current one)
  bool kept_current = false;            ///< the adjustment is the current grasp (keep_current)
  Pose T_frame_goal = Pose::Identity(); ///< goal palm pose, planning frame
  Pose T_palm_goal = Pose::Identity();  ///< the adjustment: goal in the current palm frame
  Eigen::VectorXd goal_dofs;
  double planned_epsilon = 0.0;         ///< of the chosen grasp as the planner evaluated it
  /// Of the chosen grasp replayed as executed (sim::execute_adjustment) on the planning
  /// mesh, torque scale from the mesh: the candidate with the best replay is chosen.
  double epsilon = 0.0;
  double worst_replay_epsilon = 0.0;    ///< the worst of the shifted replays (the score)
  Vec3 torque_centre = Vec3::Zero();
  double torque_scale = 0.0;
  double seconds = 0.0;
};

/// Plans in local mode around the current palm pose T_frame_palm (DOFs `dofs`) on `mesh`
/// (in the frame) with quality torque centre `torque_centre`, and around each of
/// `more_goals` (palm poses in the frame where a grasp would close, with its DOFs, e.g. the
/// goals an experience database proposes), each backed off and opened as the current grasp
/// is: one search space each, after the current grasp's, and at least one start per space
/// (planner.starts or more) within the same planner.max_evaluations. Throws tg::Error for
/// invalid options or DOF vectors of the wrong size.
AdjustmentPlan plan_adjustment(const hand::HandModel& hand, const geometry::TriMesh& mesh, const Vec3& torque_centre,
                               const Pose& T_frame_palm, const Eigen::VectorXd& dofs,
                               const AdjustmentPlanOptions& options = {},
                               std::span<const sim::GraspSpec> more_goals = {});

/// The patches as a planning object: merged mesh, torque centre and scale (file comment).
struct PatchObject {
  geometry::TriMesh mesh;
  Vec3 torque_centre = Vec3::Zero();
  double torque_scale = 0.0;
  int points = 0;
};
/// Throws tg::Error when no patch is ok.
PatchObject patch_object(const PatchSet& set);

/// plan_adjustment on the patch set's patches, grasp and table. Throws tg::Error for a
/// set made with another hand, a DOF vector of the wrong size or no usable patch.
AdjustmentPlan plan_on_patches(const hand::HandModel& hand, const PatchSet& set,
                               const AdjustmentPlanOptions& options = {},
                               std::span<const sim::GraspSpec> more_goals = {});

/// A grasp executed on the real object and its epsilon there.
struct ExecutedGrasp {
  sim::AutograspResult grasp;
  quality::QualityResult quality;  ///< point contacts, mu, object torque centre and scale
  int contacts = 0;                ///< on the object
};

/// Epsilon (L1, point contacts with friction mu) of an executed grasp on the object at
/// T_world_object (mesh and centre of mass in its frame).
ExecutedGrasp evaluate_on_object(sim::AutograspResult grasp, const geometry::TriMesh& mesh, const Vec3& center_of_mass,
                                 const Pose& T_world_object, double mu);

/// Distances of points to a mesh's surface (brute force over its triangles: for
/// evaluation, e.g. patch-mesh vertices against the true object).
struct SurfaceError {
  double rms = 0.0, max = 0.0, mean = 0.0;  ///< metres
  int points = 0;
};
SurfaceError surface_error(std::span<const Vec3> points, const geometry::TriMesh& mesh);

/// Sec. 4.4-4.5 from the current grasp: explore the scene's true object, fit one patch per
/// sensor link, plan an adjustment on the patches (with the object's friction: the robot
/// knows the material, not the pose). Timed; executing the plan is the caller's
/// (sim::execute_adjustment of set.T_world_frame * plan.T_frame_goal, plan.goal_dofs).
struct ExplorePlanResult {
  ExplorationResult exploration;
  PatchSet set;
  bool fitted = false;  ///< some patch fitted; otherwise nothing was planned (plan.message says why)
  AdjustmentPlan plan;
  double explore_seconds = 0, fit_seconds = 0, plan_seconds = 0;
};
/// `more_goals`: plan_on_patches' more goals, in the start palm frame (the patch set's).
ExplorePlanResult explore_and_plan(const sim::Scene& scene, const Pose& T_world_palm, const Eigen::VectorXd& dofs,
                                   const ExploreOptions& explore_options, const PatchFitOptions& fit_options,
                                   AdjustmentPlanOptions plan_options,
                                   std::span<const sim::GraspSpec> more_goals = {});

/// How far a patch set lies from the true surface of the scene's object (at its current
/// pose): the patch meshes' vertices, and the fitted surfaces above the explored points.
struct PatchSetError {
  SurfaceError mesh, points;
};
PatchSetError patch_set_error(const PatchSet& set, const sim::Scene& scene);

}  // namespace tg::planning
