#pragma once
// The planner's search space (paper Sec. 4.5, GraspIt!'s eigengrasp planner): the hand's n
// eigengrasp amplitudes plus 6 wrist offsets <roll, pitch, yaw, x, y, z> about a reference
// palm pose, n + 6 dimensions (8 for the Barrett).
//
// A point x = (a_1..a_n, roll, pitch, yaw, x, y, z) is the grasp
//   dofs          = eigengrasps.dofs_from_amplitudes(a)            (the pre-shape)
//   T_object_palm = T_reference * Trans(x, y, z) * Trans(pivot) * R(roll, pitch, yaw) * Trans(-pivot)
// with R = Rz(yaw) Ry(pitch) Rx(roll) and `pivot` a point on the approach axis, in the
// reference palm frame, level with the object's centre: rotations turn the approach about
// the object rather than about a palm origin 20-30 cm away, so the ±20° default moves
// the approach line across the object without swinging it off.
#include <Eigen/Core>
#include <span>
#include <vector>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/geometry/trimesh.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/sim/placement.hpp"

namespace tg::planning {

/// Half-widths of the box around a reference. Defaults: the local mode.
struct SearchBounds {
  double position = 0.03;    ///< metres, each of x, y, z
  double angle = 0.349066;   ///< radians (20°), each of roll, pitch, yaw
  /// Amplitudes: half-width around the reference amplitudes; 0: each eigengrasp's whole
  /// range (the amplitudes that keep its DOFs within their limits, within the hand's
  /// amplitude_range).
  double amplitude = 0.0;
  void validate() const;  ///< throws tg::Error naming the field
};

/// Bounds of a warm start: shrunk around a seed grasp.
SearchBounds warm_bounds();  ///< ±10 mm, ±7°, amplitudes ±0.3

/// How the 6 pose dimensions of a point place the palm.
enum class SpaceKind {
  /// (roll, pitch, yaw, x, y, z): offsets about a reference palm pose (the file comment).
  offsets,
  /// (azimuth, cos_polar, roll, x, y, z): the whole sphere of approach directions,
  /// uniform in area: in the frame T_object_sphere, the palm faces its origin from the
  /// direction (sqrt(1 - c^2) cos az, sqrt(1 - c^2) sin az, c) at `standoff` + z, rolled by
  /// roll about the approach and moved across it by (x, y) (sim::palm_pose_facing).
  approach_sphere,
};

struct SearchSpace {
  SpaceKind kind = SpaceKind::offsets;
  Pose T_reference = Pose::Identity();  ///< offsets: palm pose in the object frame at zero offsets
  Vec3 pivot = Vec3::Zero();            ///< offsets: rotation centre, reference palm frame
  /// approach_sphere: the sphere's frame in the object frame (origin: the point faced)
  Pose T_object_sphere = Pose::Identity();
  double standoff = 0.0;                ///< approach_sphere: palm distance from centre at z = 0, m
  Vec3 hand_approach = Vec3::UnitZ();   ///< approach_sphere: the hand's approach axis, palm frame
  Eigen::VectorXd lower, upper;         ///< per dimension
  Eigen::VectorXd start;                ///< the initial point (within the bounds)
  int dimension() const { return static_cast<int>(lower.size()); }
  /// The grasp at x (x within the bounds; not checked).
  sim::GraspSpec grasp(const Eigen::VectorXd& x, const hand::Eigengrasps& eigengrasps) const;
  /// x in [lower, upper] from u in [0, 1]^D, and back.
  Eigen::VectorXd from_unit(const Eigen::VectorXd& u) const;
  Eigen::VectorXd to_unit(const Eigen::VectorXd& x) const;
};

/// Names of the dimensions: "a1".."an", then "roll", "pitch", "yaw", "x", "y", "z"
/// (offsets) or "azimuth", "cos_polar", "roll", "x", "y", "z" (approach_sphere).
std::vector<std::string> dimension_names(const hand::HandModel& hand, SpaceKind kind = SpaceKind::offsets);

/// Least-squares amplitudes of the DOF values (exact when the DOFs lie in the span).
Eigen::VectorXd amplitudes_from_dofs(const hand::Eigengrasps& eigengrasps, const Eigen::VectorXd& dofs);

/// The search space around a palm pose and pre-shape in the object frame. The start point
/// is the reference itself (zero offsets, the DOFs' amplitudes clamped into the bounds).
/// Throws tg::Error for invalid bounds or a DOF vector of the wrong size.
SearchSpace make_search_space(const hand::HandModel& hand, const Pose& T_object_palm,
                              const Eigen::VectorXd& dofs, const Vec3& object_centre,
                              const SearchBounds& bounds = {});

/// Warm start: one search space per seed grasp (a failed grasp, experience-database
/// neighbours), starting at the seed, with `bounds` (default warm_bounds()).
std::vector<SearchSpace> warm_start_spaces(const hand::HandModel& hand, std::span<const sim::GraspSpec> seeds,
                                           const Vec3& object_centre, const SearchBounds& bounds = warm_bounds());

/// One space over the whole sphere of approaches (SpaceKind::approach_sphere) facing
/// `object_centre`, its coordinates in the frame `sphere_axes` (object frame; the identity
/// puts the poles on the object's z axis and roll 0 levels the palm's x with it): azimuth
/// in [-pi, pi], cos_polar in [-1, 1], roll in [-pi, pi], x, y, z in +-bounds.position, the
/// amplitudes as make_search_space gives them around `dofs`. The standoff is
/// palm_pose_from_direction's for the hand at `dofs`, so no link touches the object at
/// z <= 0 in any direction. The start point is the palm facing the centre from
/// `start_direction` (object frame) with `start_roll` (in the sphere's frame, wrapped into
/// [-pi, pi]), at zero offsets. Throws tg::Error for invalid bounds, a zero start direction,
/// a `sphere_axes` that is not a rotation or a DOF vector of the wrong size.
SearchSpace approach_sphere_space(const hand::HandModel& hand, const geometry::TriMesh& object,
                                  const Vec3& object_centre, const Eigen::VectorXd& dofs,
                                  const Vec3& start_direction, double start_roll, const SearchBounds& bounds = {},
                                  const Mat3& sphere_axes = Mat3::Identity());

/// Global mode: references over the sphere of approach directions (`directions` points of
/// a Fibonacci sphere, each with `rolls` rolls evenly over [0, pi)), palms placed by
/// sim::palm_pose_from_direction with the pre-shape `dofs` (no table: every direction).
std::vector<SearchSpace> global_search_spaces(const hand::HandModel& hand, const geometry::TriMesh& object,
                                              const Vec3& object_centre, const Eigen::VectorXd& dofs,
                                              int directions, int rolls, const SearchBounds& bounds = {});

}  // namespace tg::planning
