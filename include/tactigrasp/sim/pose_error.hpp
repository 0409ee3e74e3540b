#pragma once
// The table-top scene and the object pose errors of the paper's uncertainty space
// (Sec. 4.1, 5.2.2): an error <x, y, theta> moves the object in the table plane and turns
// it about the table normal; the 6-D case adds z, roll and pitch.
#include <cstdint>
#include <vector>

#include "tactigrasp/core/pose.hpp"
#include "tactigrasp/core/units.hpp"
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

/// Where pose errors are drawn: every axis in [lower, upper] (lower == upper: that value).
/// Default: the paper's space, x, y in [-30, 30] mm, theta in [-20, 20] degrees, no z,
/// roll or pitch error.
struct PoseErrorRange {
  PoseError lower{-0.03, -0.03, 0, 0, 0, -deg_to_rad(20)};
  PoseError upper{0.03, 0.03, 0, 0, 0, deg_to_rad(20)};
  void validate() const;  ///< throws tg::Error naming the axis
};

enum class PoseErrorDistribution {
  uniform,   ///< uniform over the range
  gaussian,  ///< per axis a normal centred on the range, sigma a quarter of its width (the range holds +-2 sigma)
};
const char* to_string(PoseErrorDistribution d);

/// `count` pose errors of `distribution` over `range`; error i comes from Rng::for_item(seed,
/// i), so a larger set starts with the smaller one and no error depends on the thread that
/// draws it. Throws tg::Error for an invalid range or a negative count.
std::vector<PoseError> sample_pose_errors(const PoseErrorRange& range, PoseErrorDistribution distribution, int count,
                                          std::uint64_t seed);

}  // namespace tg::sim
