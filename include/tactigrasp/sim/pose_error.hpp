#pragma once
// The table-top scene and the object pose errors of the paper's uncertainty space
// (Sec. 4.1, 5.2.2): an error <x, y, theta> moves the object in the table plane and turns
// it about the table normal; the 6-D case adds z, roll and pitch.
#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/geometry/trimesh.hpp"

namespace tg::sim {

/// The object standing on the table top z = 0 of the world: its frame's axes are the
/// world's and its lowest vertex is on the table.
Pose table_top_pose(const geometry::TriMesh& object);

/// A pose error. Paper space: x, y in [-30, 30] mm, theta in [-20, 20] degrees.
struct PoseError {
  double x = 0, y = 0, z = 0;               ///< metres, world frame
  double roll = 0, pitch = 0, theta = 0;    ///< radians; theta about the world z (table normal)
};

/// T_world_object moved by `error`: rotated by Rz(theta) Ry(pitch) Rx(roll) about the
/// point `pivot` (world frame; e.g. the object's centre of mass), then translated by
/// (x, y, z).
Pose apply_pose_error(const Pose& T_world_object, const PoseError& error, const Vec3& pivot);

}  // namespace tg::sim
