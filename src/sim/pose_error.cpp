#include "tactigrasp/sim/pose_error.hpp"

namespace tg::sim {

Pose table_top_pose(const geometry::TriMesh& object) {
  return Pose(Eigen::Translation3d(0, 0, -object.bounding_box().min().z()));
}

Pose apply_pose_error(const Pose& T_world_object, const PoseError& e, const Vec3& pivot) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(e.theta, Vec3::UnitZ()) * Eigen::AngleAxisd(e.pitch, Vec3::UnitY()) *
                             Eigen::AngleAxisd(e.roll, Vec3::UnitX()))
                                .toRotationMatrix();
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = pivot - R * pivot + Vec3(e.x, e.y, e.z);
  return T * T_world_object;
}

}  // namespace tg::sim
