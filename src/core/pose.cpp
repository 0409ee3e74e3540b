#include "tactigrasp/core/pose.hpp"

#include <algorithm>
#include <cmath>

namespace tg {

Pose make_pose(const Vec3& translation, const Vec3& axis, double angle) {
  Pose T = Pose::Identity();
  if (angle != 0.0) T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  T.translation() = translation;
  return T;
}

Pose make_pose_rpy(const Vec3& translation, double roll, double pitch, double yaw) {
  Pose T = Pose::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
                Eigen::AngleAxisd(roll, Vec3::UnitX()))
                   .toRotationMatrix();
  T.translation() = translation;
  return T;
}

std::array<std::array<double, 4>, 4> to_matrix_rows(const Pose& T) {
  std::array<std::array<double, 4>, 4> rows{};
  const Eigen::Matrix4d M = T.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) rows[r][c] = M(r, c);
  return rows;
}

double rotation_angle(const Pose& T) {
  const double c = std::clamp((T.linear().trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

}  // namespace tg
