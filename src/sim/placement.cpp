#include "tactigrasp/sim/placement.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "sim/link_bounds.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/yaml.hpp"

namespace tg::sim {

double hand_reach(const hand::HandModel& hand, const hand::HandState& state) {
  const auto k = hand.forward_kinematics(hand.joint_values(state));
  const Vec3 a = hand.approach_direction.normalized();
  double reach = 0;
  for (std::size_t l = 0; l < hand.links.size(); ++l) {
    if (hand.links[l].collision.empty()) continue;
    const Sphere s = bounding_sphere(hand.links[l]);
    reach = std::max(reach, a.dot(k.T_palm_link[l] * s.centre) + s.radius);
  }
  return reach;
}

double palm_standoff(const hand::HandModel& hand, const hand::HandState& state, const geometry::TriMesh& object,
                     const Vec3& centre, double clearance) {
  double radius = 0;
  for (const Vec3& v : object.vertices) radius = std::max(radius, (v - centre).norm());
  return radius + hand_reach(hand, state) + clearance;
}

Pose palm_pose_from_direction(const hand::HandModel& hand, const hand::HandState& state,
                              const geometry::TriMesh& object, const Vec3& centre,
                              const Vec3& direction, double roll, double clearance) {
  return palm_pose_facing(hand.approach_direction, centre, direction, roll,
                          palm_standoff(hand, state, object, centre, clearance));
}

Pose palm_pose_facing(const Vec3& hand_approach, const Vec3& centre, const Vec3& direction, double roll,
                      double distance, const Vec3& offset) {
  if (!direction.allFinite() || direction.norm() < 1e-12)
    throw Error("approach direction must be a non-zero finite vector");
  if (!std::isfinite(roll)) throw Error("roll must be a finite number");
  const Vec3 d = direction.normalized();

  // World approach = -d. Build R_object_palm mapping the hand's approach axis onto it.
  const Vec3 z = -d;
  Vec3 up = Vec3::UnitZ() - Vec3::UnitZ().dot(z) * z;
  if (up.norm() < 1e-6) up = Vec3::UnitY() - Vec3::UnitY().dot(z) * z;
  const Vec3 x = up.normalized();
  Mat3 R_frame;
  R_frame << x, z.cross(x), z;  // columns: the frame's x, y, z
  const Mat3 R_roll = Eigen::AngleAxisd(roll, Vec3::UnitZ()).toRotationMatrix();
  // The hand's approach direction need not be its z axis: rotate it onto z first.
  const Mat3 R_hand =
      Eigen::Quaterniond::FromTwoVectors(hand_approach.normalized(), Vec3::UnitZ()).toRotationMatrix();
  Pose T = Pose::Identity();
  T.linear() = R_frame * R_roll * R_hand;
  T.translation() = centre + d * distance + R_frame * offset;
  return T;
}

namespace {

Eigen::VectorXd read_dofs(const YamlNode& node, const hand::HandModel& hand) {
  Eigen::VectorXd dofs = hand.default_dofs();
  if (node.is_sequence()) {
    const auto v = node.as_numbers();
    if (static_cast<int>(v.size()) != hand.num_dofs())
      node.fail("expected " + std::to_string(hand.num_dofs()) + " DOF values for hand '" + hand.name +
                "', got " + std::to_string(v.size()));
    for (int d = 0; d < hand.num_dofs(); ++d) dofs[d] = v[d];
  } else if (node.is_map()) {
    for (const auto& key : node.keys()) {
      int d = -1;
      for (int i = 0; i < hand.num_dofs(); ++i)
        if (hand.dofs[i].name == key) d = i;
      if (d < 0) node[key].fail("hand '" + hand.name + "' has no DOF named '" + key + "'");
      dofs[d] = node[key].as_finite();
    }
  } else {
    node.fail("expected a list of DOF values or a map {dof_name: value}");
  }
  if (const std::string problem = hand.dof_values_problem(dofs); !problem.empty()) node.fail(problem);
  return dofs;
}

Pose read_palm(const YamlNode& palm) {
  Pose T = Pose::Identity();
  if (palm.has("matrix")) {
    if (palm.has("position") || palm.has("orientation_xyzw"))
      palm.fail("give either 'matrix' or 'position' and 'orientation_xyzw', not both");
    const YamlNode m = palm["matrix"];
    if (!m.is_sequence() || m.size() != 4) m.fail("expected 4 rows of 4 numbers");
    Eigen::Matrix4d M;
    for (std::size_t i = 0; i < 4; ++i) {
      const auto row = m[i].as_numbers(4);
      for (int j = 0; j < 4; ++j) M(static_cast<int>(i), j) = row[j];
    }
    const Mat3 R = M.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Mat3::Identity()).norm() > 1e-6 || R.determinant() < 0)
      m.fail("the upper-left 3x3 block is not a rotation (orthonormal, determinant +1)");
    if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) m.fail("the last row must be 0 0 0 1");
    T.linear() = R;
    T.translation() = M.topRightCorner<3, 1>();
    return T;
  }
  const auto p = palm["position"].as_numbers(3);
  const auto q = palm["orientation_xyzw"].as_numbers(4);
  const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (quat.norm() < 1e-9) palm["orientation_xyzw"].fail("the quaternion must not be zero");
  T.linear() = quat.normalized().toRotationMatrix();
  T.translation() = Vec3(p[0], p[1], p[2]);
  return T;
}

}  // namespace

namespace {

GraspSpec read_grasp(const YamlNode& root, const hand::HandModel& hand) {
  if (!root.is_map()) root.fail("expected a map with 'palm' and 'dofs'");
  if (root.has("hand") && root["hand"].as<std::string>() != hand.name)
    root["hand"].fail("the grasp is for hand '" + root["hand"].as<std::string>() + "', not '" + hand.name + "'");
  GraspSpec g;
  g.T_object_palm = read_palm(root["palm"]);
  g.dofs = root.has("dofs") ? read_dofs(root["dofs"], hand) : hand.default_dofs();
  return g;
}

}  // namespace

GraspSpec load_grasp_file(const std::string& path, const hand::HandModel& hand) {
  return read_grasp(load_yaml_file(path), hand);
}

GraspSpec parse_grasp_yaml(const std::string& text, const hand::HandModel& hand, const std::string& name) {
  return read_grasp(load_yaml_string(text, name), hand);
}

std::string grasp_to_yaml(const GraspSpec& grasp, const hand::HandModel& hand) {
  std::ostringstream out;
  out << std::setprecision(17);  // round-trips doubles: a planned grasp replays exactly
  const Eigen::Quaterniond q(grasp.T_object_palm.linear());
  const Vec3 p = grasp.T_object_palm.translation();
  out << "# tactigrasp grasp: palm pose in the object frame (metres), DOF values (rad or m)\n"
      << "hand: " << hand.name << "\n"
      << "palm:\n"
      << "  position: [" << p.x() << ", " << p.y() << ", " << p.z() << "]\n"
      << "  orientation_xyzw: [" << q.x() << ", " << q.y() << ", " << q.z() << ", " << q.w() << "]\n"
      << "dofs:\n";
  for (int d = 0; d < hand.num_dofs() && d < grasp.dofs.size(); ++d)
    out << "  " << hand.dofs[d].name << ": " << grasp.dofs[d] << "\n";
  return out.str();
}

}  // namespace tg::sim
