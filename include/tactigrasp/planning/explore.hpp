#pragma once
// Tactile exploration of the local geometry (paper Sec. 4.4): from the current grasp the
// hand opens, then visits a grid of waypoints offset along the palm's x (lateral) and z
// (approach) axes of the start palm frame. At each waypoint it backs off and moves there
// exactly as an adjustment is executed (sim::execute_adjustment, Sec. 4.6: open, 5 cm
// standoff, guarded move stopping at the waypoint or at first contact, close), so nothing
// is pushed; then the pads are read (Algorithm 4) and every activated cell's sensing-face
// centre (Eq. 1) is recorded with its pad normal.
//
// Points are expressed in the START palm frame (the palm pose of the grasp explored from):
// the robot knows its own motions, not the object frame. They are grouped per link with
// tactile pads (Barrett: palm + 3 fingertips), each group becoming one patch.
//
// The default grid: x in [-25, 25] mm (centred on the grasp), z in [-50, 0] mm (backing
// away from the grasp, whose palm is usually in contact), 5 mm steps: 11 x 11 waypoints.
// Waypoints run in parallel (OpenMP, one World per thread); the result does not depend on
// the thread count.
#include <optional>
#include <string>
#include <vector>

#include "tactigrasp/geometry/trimesh.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/planning/patches.hpp"
#include "tactigrasp/sim/adjustment.hpp"
#include "tactigrasp/sim/scene.hpp"
#include "tactigrasp/sim/tactile.hpp"

namespace tg::planning {

struct ExploreOptions {
  double x_min = -0.025, x_max = 0.025;  ///< metres, palm x offsets (lateral)
  double z_min = -0.05, z_max = 0.0;     ///< metres, palm z offsets (approach; < 0: back)
  double step = 0.005;                   ///< metres between waypoints (both axes)
  sim::AdjustmentOptions move;           ///< how each waypoint is reached and closed on
  sim::TactileOptions tactile;           ///< pad simulation
  int threads = 0;                       ///< OpenMP threads; 0: the OpenMP default
  void validate() const;                 ///< throws tg::Error naming the field
  /// Waypoint offsets (x, 0, z) in the start palm frame, x fastest.
  std::vector<Vec3> waypoints() const;
};

struct ExplorationPoint {
  Vec3 position = Vec3::Zero();  ///< sensing-face centre of the cell, start palm frame
  Vec3 normal = Vec3::UnitZ();   ///< the cell's outward normal (toward the object), same frame
  int cell = -1, pad = -1, link = -1;
  int waypoint = -1;
  double force = 0.0;            ///< newtons
};

struct PointGroup {
  std::string name;  ///< the link's pad names joined with '+' (Barrett: "palm", "f1", ...)
  int link = -1;
  std::vector<ExplorationPoint> points;
};

struct WaypointResult {
  Vec3 offset = Vec3::Zero();  ///< start palm frame
  sim::AutograspStatus status = sim::AutograspStatus::ok;
  int points = 0;              ///< activated cells
};

enum class ExplorationStatus { ok, no_contact };
const char* to_string(ExplorationStatus s);

struct ExplorationResult {
  ExplorationStatus status = ExplorationStatus::no_contact;
  std::string message;
  Pose T_world_frame = Pose::Identity();  ///< the start palm pose: the points' frame
  std::vector<WaypointResult> waypoints;
  std::vector<PointGroup> groups;         ///< one per link with pads, in link order
  int waypoints_with_contact = 0;
  double seconds = 0.0;
};

/// Explores the scene's true object (at its current pose, with its table) from palm pose
/// T_world_start with the DOFs `dofs` (their non-closing DOFs, e.g. spread, are kept).
/// Each thread works on its own copy of the scene. Throws tg::Error for invalid options or
/// a DOF vector of the wrong size.
ExplorationResult explore(const sim::Scene& scene, const Pose& T_world_start, const Eigen::VectorXd& dofs,
                          const ExploreOptions& options = {});

/// One patch per point group (fit_patch), the pad normals giving the outward side.
std::vector<Patch> fit_patches(const hand::HandModel& hand, const ExplorationResult& exploration,
                               const PatchFitOptions& options = {});

/// The half-space {x : normal.x <= offset} (world frame) in the frame T_world_frame places:
/// returns the frame normal (unit) and sets `frame_offset`.
Vec3 half_space_in_frame(const Pose& T_world_frame, const Vec3& normal, double offset, double& frame_offset);

/// The patch set of an exploration of `scene`: the patches, the start grasp (palm at the
/// frame's origin, `dofs`) and the scene's table in the frame.
PatchSet make_patch_set(const sim::Scene& scene, const ExplorationResult& exploration, const Eigen::VectorXd& dofs,
                        std::vector<Patch> patches, const PatchFitOptions& options);

}  // namespace tg::planning
