#pragma once
// Placing the hand: a palm pose outside the object on a ray from its centre, and grasp
// files (a palm pose plus DOF values in YAML).
#include <Eigen/Core>
#include <string>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/geometry/trimesh.hpp"
#include "tactigrasp/hand/hand_model.hpp"

namespace tg::sim {

/// How far the hand reaches along its approach direction from the palm origin at the
/// given state (max over link bounding spheres), metres.
double hand_reach(const hand::HandModel& hand, const hand::HandState& state);

/// The largest centre-to-vertex distance of the mesh + hand_reach(state) + clearance:
/// a palm this far from `centre` touches the object with no link, whatever the direction.
double palm_standoff(const hand::HandModel& hand, const hand::HandState& state, const geometry::TriMesh& object,
                     const Vec3& centre, double clearance = 0.01);

/// T_object_palm for approaching `centre` along -direction: the palm sits on the ray
/// centre + s * direction, with s = palm_standoff(state, clearance), so no link touches
/// the object; the approach direction points at the centre. The palm's x axis is the object's +z projected on the plane
/// normal to the approach (+y if the approach is within 1e-6 rad of vertical; for the
/// Barrett, whose fingers close along palm y, a side approach then closes horizontally
/// around an upright object), then the palm is rolled by `roll` about the approach.
/// Throws tg::Error for a zero or non-finite direction.
Pose palm_pose_from_direction(const hand::HandModel& hand, const hand::HandState& state,
                              const geometry::TriMesh& object, const Vec3& centre,
                              const Vec3& direction, double roll, double clearance = 0.01);

/// The palm of palm_pose_from_direction for a hand approaching along `hand_approach`
/// (palm frame) at `distance` from `centre` along `direction`, then moved by `offset` in
/// the approach frame (x: the palm's x axis before the roll, y: the right-handed partner,
/// both across the approach; z: towards the centre). Throws tg::Error for a zero or
/// non-finite direction or roll.
Pose palm_pose_facing(const Vec3& hand_approach, const Vec3& centre, const Vec3& direction, double roll,
                      double distance, const Vec3& offset = Vec3::Zero());

/// A grasp: the palm pose in the object frame plus the hand's DOF values.
struct GraspSpec {
  Pose T_object_palm = Pose::Identity();
  Eigen::VectorXd dofs;  ///< one per hand DOF
};

/// Reads a grasp YAML file (format in docs/formats.md, "Grasp files"):
///   palm:
///     position: [x, y, z]              # metres, object frame
///     orientation_xyzw: [x, y, z, w]   # unit quaternion (normalised on load)
///     # or instead of both: matrix: 4 rows of 4 numbers (rigid, last row 0 0 0 1)
///   dofs: [v0, v1, ...]                # one per DOF, or a map {dof_name: value}
/// Missing DOFs (map form) take the hand's defaults. Errors name the file and the field.
GraspSpec load_grasp_file(const std::string& path, const hand::HandModel& hand);

/// The same format from YAML text; `name` stands for the file in error messages. The
/// planner passes its grasps through grasp_to_yaml and this, so a planned grasp is
/// evaluated exactly as `tactigrasp grasp --grasp` will replay it from its file.
GraspSpec parse_grasp_yaml(const std::string& text, const hand::HandModel& hand,
                           const std::string& name = "<grasp>");

/// The YAML text of a grasp in the same format (quaternion form).
std::string grasp_to_yaml(const GraspSpec& grasp, const hand::HandModel& hand);

}  // namespace tg::sim
