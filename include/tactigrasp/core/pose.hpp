#pragma once
// Rigid transforms. Convention: T_a_b maps coordinates in frame b to frame a, so
// T_a_c = T_a_b * T_b_c and p_a = T_a_b * p_b.
#include <Eigen/Geometry>
#include <array>

namespace tg {

using Pose = Eigen::Isometry3d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Pose from a translation and a rotation about `axis` (need not be unit) by `angle`.
Pose make_pose(const Vec3& translation, const Vec3& axis = Vec3::UnitZ(), double angle = 0.0);

/// Pose from translation and roll-pitch-yaw (fixed axes x, then y, then z: R = Rz*Ry*Rx).
Pose make_pose_rpy(const Vec3& translation, double roll, double pitch, double yaw);

/// Row-major 4x4 matrix, for JSON output.
std::array<std::array<double, 4>, 4> to_matrix_rows(const Pose& T);

/// Rotation angle of T in radians, in [0, pi].
double rotation_angle(const Pose& T);

}  // namespace tg
