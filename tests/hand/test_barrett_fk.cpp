// Forward kinematics of the Barrett BH8-280 model against the published geometry
// (knuckle 50 mm, proximal 70 mm, spread axes at (+-25, 0) mm, thumb at (0, -50) mm,
// distal = DOF / 3 + 42.46 deg), computed here independently of the URDF numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hand/hand_test_util.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"
#include "test_models.hpp"

namespace tg::hand {
namespace {

using ::tg::test::barrett;

Kinematics fk(double spread, double f1, double f2, double f3) {
  const auto& h = barrett();
  return h.forward_kinematics(h.joint_values(h.state_from_dofs(Eigen::Vector4d(spread, f1, f2, f3))));
}

/// A joint's axis point and direction in the palm frame.
Vec3 axis_point(const Kinematics& k, const std::string& joint) {
  return k.T_palm_joint[barrett().joint_index(joint)].translation();
}
Vec3 axis_dir(const Kinematics& k, const std::string& joint) {
  const int j = barrett().joint_index(joint);
  return k.T_palm_joint[j].linear() * barrett().joints[j].axis;
}
const Pose& link_pose(const Kinematics& k, const std::string& link) {
  return k.T_palm_link[barrett().link_index(link)];
}

Vec3 mirror(const Vec3& p) { return Vec3(-p.x(), p.y(), p.z()); }

constexpr double kTol = 1e-9;
const Vec3 kFingertip(mm(59.0), 0, 0);  // distal link frame: the tip, 59 mm beyond the distal axis

TEST(BarrettFk, StructureMatchesTheBh8280) {
  const auto& h = barrett();
  ASSERT_EQ(h.links.size(), 9u);  // palm, 2 knuckles, 3 proximal, 3 distal
  ASSERT_EQ(h.num_joints(), 8);   // 2 spread (one coupled pair), 3 proximal, 3 distal
  ASSERT_EQ(h.num_dofs(), 4);
  EXPECT_EQ(h.links[0].name, "palm");
  for (int j = 0; j < h.num_joints(); ++j) {
    EXPECT_EQ(h.joints[j].child_link, j + 1);
    EXPECT_LT(h.joints[j].parent_link, h.joints[j].child_link);
    EXPECT_EQ(h.links[j + 1].parent_joint, j);
  }
  EXPECT_EQ(h.dofs[0].joints, (std::vector<int>{h.joint_index("f1_spread_joint"), h.joint_index("f2_spread_joint")}));
  EXPECT_EQ(h.dofs[3].joints, (std::vector<int>{h.joint_index("f3_proximal_joint"), h.joint_index("f3_distal_joint")}));
  EXPECT_FALSE(h.dofs[0].closes());
  for (int d = 1; d < 4; ++d) {
    EXPECT_TRUE(h.dofs[d].closes());
    EXPECT_DOUBLE_EQ(h.dofs[d].breakaway_torque, 0.5);
    EXPECT_NEAR(h.dofs[d].upper, deg_to_rad(140), 1e-3);
  }
  EXPECT_NEAR(h.dofs[0].upper, kPi, 1e-6);
  double mass = 0;
  for (const auto& l : h.links) mass += l.mass;
  EXPECT_NEAR(mass, 0.506 + 2 * 0.141 + 3 * 0.0621 + 3 * 0.0414, 1e-9);
  EXPECT_EQ(h.fingertip_links(), (std::vector<int>{h.link_index("f1_distal"), h.link_index("f2_distal"),
                                                   h.link_index("f3_distal")}));
}

TEST(BarrettFk, SpreadAxesAndThumbBaseArePlaced) {
  for (double s : {0.0, 1.0, 2.5}) {
    const auto k = fk(s, 0.4, 0.8, 1.2);
    EXPECT_NEAR(axis_point(k, "f1_spread_joint").head<2>().x(), mm(25), kTol);
    EXPECT_NEAR(axis_point(k, "f2_spread_joint").head<2>().x(), -mm(25), kTol);
    EXPECT_NEAR(axis_point(k, "f1_spread_joint").y(), 0, kTol);
    EXPECT_TRUE(axis_dir(k, "f1_spread_joint").cross(Vec3::UnitZ()).norm() < kTol);  // normal to the palm
    EXPECT_TRUE(axis_point(k, "f3_proximal_joint").head<2>().isApprox(Eigen::Vector2d(0, -mm(50)), kTol));
  }
}

TEST(BarrettFk, KnuckleIs50mmAndProximalIs70mm) {
  for (double s : {0.0, 0.7, kPi / 2, kPi}) {
    for (double f : {0.0, 1.0, 2.4}) {
      const auto k = fk(s, f, f, f);
      for (const std::string fg : {"f1", "f2"})
        EXPECT_NEAR((axis_point(k, fg + "_proximal_joint") - axis_point(k, fg + "_spread_joint")).norm(), mm(50),
                    kTol);
      for (const std::string fg : {"f1", "f2", "f3"}) {
        const Vec3 flex = axis_point(k, fg + "_proximal_joint"), distal = axis_point(k, fg + "_distal_joint");
        EXPECT_NEAR((distal - flex).norm(), mm(70), kTol);
        // Flexion and distal axes stay parallel, and the link is perpendicular to them.
        EXPECT_LT(axis_dir(k, fg + "_proximal_joint").cross(axis_dir(k, fg + "_distal_joint")).norm(), kTol);
        EXPECT_NEAR((distal - flex).dot(axis_dir(k, fg + "_proximal_joint")), 0.0, kTol);
      }
    }
  }
}

TEST(BarrettFk, FlexionAxesSitAt25And50mmAtSpreadZero) {
  const auto k = fk(0, 0, 0, 0);
  EXPECT_TRUE(axis_point(k, "f1_proximal_joint").head<2>().isApprox(Eigen::Vector2d(mm(25), mm(50)), kTol));
  EXPECT_TRUE(axis_point(k, "f2_proximal_joint").head<2>().isApprox(Eigen::Vector2d(-mm(25), mm(50)), kTol));
  // At DOF 0 the proximal links extend flat, away from the palm centre.
  for (const std::string fg : {"f1", "f2", "f3"}) {
    const Vec3 along = axis_point(k, fg + "_distal_joint") - axis_point(k, fg + "_proximal_joint");
    EXPECT_NEAR(along.z(), 0, kTol);
    EXPECT_GT(along.dot(axis_point(k, fg + "_proximal_joint")), 0);
  }
}

TEST(BarrettFk, F1F2AxisDistanceFollowsTheSpread) {
  // Independent geometry: F1's flexion axis at (25 + 50 sin s, 50 cos s), F2's mirrored,
  // so their distance is 50 + 100 sin s mm: 50 at 0 deg, 150 at 90 deg, 50 at 180 deg.
  for (double deg : {0.0, 30.0, 90.0, 135.0, 180.0}) {
    const double s = deg_to_rad(deg);
    const auto k = fk(s, 0.3, 0.3, 0.3);
    const double d = (axis_point(k, "f1_proximal_joint") - axis_point(k, "f2_proximal_joint")).norm();
    EXPECT_NEAR(d, mm(50 + 100 * std::sin(s)), 1e-9) << deg << " deg";
    EXPECT_TRUE(axis_point(k, "f1_proximal_joint")
                    .head<2>()
                    .isApprox(Eigen::Vector2d(mm(25 + 50 * std::sin(s)), mm(50 * std::cos(s))), 1e-9));
  }
  EXPECT_NEAR((axis_point(fk(0, 0, 0, 0), "f1_proximal_joint") - axis_point(fk(0, 0, 0, 0), "f2_proximal_joint")).norm(),
              mm(50), 1e-12);
}

TEST(BarrettFk, AtSpread180F1AndF2AreBesideTheThumb) {
  const auto k = fk(kPi, 0, 0, 0);
  const Vec3 thumb = axis_point(k, "f3_proximal_joint");
  for (const std::string fg : {"f1", "f2"}) {
    const Vec3 a = axis_point(k, fg + "_proximal_joint");
    EXPECT_NEAR(a.y(), thumb.y(), 1e-9);
    EXPECT_NEAR(std::abs(a.x() - thumb.x()), mm(25), 1e-9);
    // ...and point the same way as the thumb.
    const Vec3 dir = (axis_point(k, fg + "_distal_joint") - a).normalized();
    const Vec3 thumb_dir = (axis_point(k, "f3_distal_joint") - thumb).normalized();
    EXPECT_GT(dir.dot(thumb_dir), 1 - 1e-9);
  }
}

TEST(BarrettFk, F1AndF2AreMirrorImages) {
  for (double s : {0.0, 0.6, 1.9, kPi}) {
    for (double f : {0.0, 0.9, 2.2}) {
      const auto k = fk(s, f, f, 0.5);
      for (const std::string part : {"knuckle", "proximal", "distal"}) {
        const Pose& a = link_pose(k, "f1_" + part);
        const Pose& b = link_pose(k, "f2_" + part);
        EXPECT_TRUE(b.translation().isApprox(mirror(a.translation()), 1e-9)) << part;
        // x along the finger and y palmar mirror; z (the axis) mirrors to its opposite.
        EXPECT_TRUE(b.linear().col(0).isApprox(mirror(a.linear().col(0)), 1e-9)) << part;
        EXPECT_TRUE(b.linear().col(1).isApprox(mirror(a.linear().col(1)), 1e-9)) << part;
        EXPECT_TRUE(b.linear().col(2).isApprox(-mirror(a.linear().col(2)), 1e-9)) << part;
        // A point fixed in the link (the fingertip) mirrors too.
        const Vec3 tip_a = a * kFingertip, tip_b = b * kFingertip;
        EXPECT_TRUE(tip_b.isApprox(mirror(tip_a), 1e-9));
      }
    }
  }
}

TEST(BarrettFk, DistalFollowsAThirdOfTheDofPlus4246Degrees) {
  const auto& h = barrett();
  const double offset = deg_to_rad(42.46);
  for (const std::string fg : {"f1", "f2", "f3"}) {
    const int d = h.dof_index(fg);
    const int prox = h.joint_index(fg + "_proximal_joint"), dist = h.joint_index(fg + "_distal_joint");
    for (double v : {0.0, 0.3, 1.2, 2.4}) {
      Eigen::Vector4d dofs(0.5, 0.1, 0.1, 0.1);
      dofs[d] = v;
      const auto q = h.joint_values(h.state_from_dofs(dofs));
      EXPECT_NEAR(q[prox], v, 1e-12);
      EXPECT_NEAR(q[dist], v / 3 + offset, 1e-6);
      // The relative rotation distal/proximal is the distal joint angle.
      const auto k = h.forward_kinematics(q);
      const Pose rel = link_pose(k, fg + "_proximal").inverse() * link_pose(k, fg + "_distal");
      EXPECT_NEAR(rotation_angle(rel), v / 3 + offset, 1e-6);
    }
    // A third: opening the DOF by 0.9 rad moves the distal by 0.3 rad.
    Eigen::Vector4d a(0.5, 1.5, 1.5, 1.5), b(0.5, 0.6, 0.6, 0.6);
    const double dq = h.joint_values(h.state_from_dofs(a))[dist] - h.joint_values(h.state_from_dofs(b))[dist];
    EXPECT_NEAR(dq, 0.3, 1e-6);
  }
}

TEST(BarrettFk, ClosingMovesFingertipsTowardTheApproachDirection) {
  const auto& h = barrett();
  for (const std::string fg : {"f1", "f2", "f3"}) {
    double prev_z = -1, prev_r = 1;
    for (double v = 0; v <= 0.8; v += 0.1) {
      const auto k = fk(0, v, v, v);
      const Vec3 tip = link_pose(k, fg + "_distal") * kFingertip;
      EXPECT_GT(tip.z(), prev_z) << fg << " at " << v;
      prev_z = tip.z();
      // ...and toward the palm's axis (x-y distance from the centre of its finger base).
      const Vec3 base = axis_point(k, fg + "_proximal_joint");
      const Vec3 out = base.normalized();
      const double r = (tip - base).dot(Vec3(out.x(), out.y(), 0).normalized());
      EXPECT_LT(r, prev_r) << fg << " at " << v;
      prev_r = r;
    }
  }
  EXPECT_TRUE(h.approach_direction.isApprox(Vec3::UnitZ()));
}

TEST(BarrettFk, ChildPoseIsParentTimesOriginTimesMotion) {
  const auto& h = barrett();
  const Eigen::VectorXd q = h.joint_values(h.state_from_dofs(Eigen::Vector4d(0.7, 0.4, 1.1, 2.0)));
  const auto k = h.forward_kinematics(q);
  EXPECT_TRUE(k.T_palm_link[0].isApprox(Pose::Identity()));
  for (int j = 0; j < h.num_joints(); ++j) {
    const Joint& jt = h.joints[j];
    const Pose expected = k.T_palm_link[jt.parent_link] * jt.T_parent_joint *
                          Eigen::AngleAxisd(q[j], jt.axis);
    EXPECT_TRUE(k.T_palm_link[jt.child_link].isApprox(expected, 1e-12)) << jt.name;
    // Moving only joint j leaves its axis fixed and moves its child about it by the change.
    Eigen::VectorXd q2 = q;
    q2[j] += 0.1;
    const auto k2 = h.forward_kinematics(q2);
    EXPECT_TRUE(k2.T_palm_joint[j].translation().isApprox(k.T_palm_joint[j].translation(), 1e-12));
    EXPECT_NEAR(rotation_angle(k.T_palm_link[jt.child_link].inverse() * k2.T_palm_link[jt.child_link]), 0.1, 1e-9);
    EXPECT_TRUE(k2.T_palm_link[jt.parent_link].isApprox(k.T_palm_link[jt.parent_link], 1e-12));
  }
  // The URDF's origins as published: F1 spread axis at (25, 0, -3.32) mm.
  EXPECT_TRUE(h.joints[h.joint_index("f1_spread_joint")].T_parent_joint.translation().isApprox(
      Vec3(mm(25), 0, -mm(3.32)), 1e-12));
}

TEST(BarrettFk, FrozenJointsHoldTheirValueAndOthersFollow) {
  const auto& h = barrett();
  HandState s = h.state_from_dofs(Eigen::Vector4d(0.2, 1.5, 1.5, 1.5));
  ASSERT_EQ(s.frozen_joints.size(), h.num_joints());
  EXPECT_TRUE(s.frozen_joints.array().isNaN().all());
  const int prox = h.joint_index("f1_proximal_joint"), dist = h.joint_index("f1_distal_joint");
  s.frozen_joints[prox] = 0.6;  // breakaway: the proximal is stopped, the distal keeps closing
  const auto q = h.joint_values(s);
  EXPECT_DOUBLE_EQ(q[prox], 0.6);
  EXPECT_NEAR(q[dist], 1.5 / 3 + deg_to_rad(42.46), 1e-6);
  EXPECT_NEAR(q[h.joint_index("f2_proximal_joint")], 1.5, 1e-12);
  s.frozen_joints[dist] = 5.0;  // a frozen value beyond the limit is clamped
  EXPECT_DOUBLE_EQ(h.joint_values(s)[dist], h.joints[dist].upper);
  // Empty frozen_joints: nothing frozen.
  HandState free_state{s.dofs, Eigen::VectorXd()};
  EXPECT_NEAR(h.joint_values(free_state)[prox], 1.5, 1e-12);
  HandState bad{s.dofs, Eigen::VectorXd::Zero(3)};
  EXPECT_THROW(h.joint_values(bad), Error);
}

TEST(BarrettFk, DofsAreClampedToTheirLimits) {
  const auto& h = barrett();
  const auto s = h.state_from_dofs(Eigen::Vector4d(-1, 3, 0.5, -0.2));
  EXPECT_DOUBLE_EQ(s.dofs[0], 0.0);
  EXPECT_DOUBLE_EQ(s.dofs[1], h.dofs[1].upper);
  EXPECT_DOUBLE_EQ(s.dofs[2], 0.5);
  EXPECT_DOUBLE_EQ(s.dofs[3], 0.0);
  const auto q = h.joint_values(s);
  for (int j = 0; j < h.num_joints(); ++j) {
    EXPECT_GE(q[j], h.joints[j].lower);
    EXPECT_LE(q[j], h.joints[j].upper);
  }
  EXPECT_THROW(h.state_from_dofs(Eigen::Vector3d(0, 0, 0)), Error);
  EXPECT_THROW(h.state_from_dofs(Eigen::Vector4d(0, std::nan(""), 0, 0)), Error);
}

TEST(BarrettFk, EigengraspsAreGraspItsBarrettEigen) {
  const auto& e = barrett().eigengrasps;
  ASSERT_EQ(e.num_eigengrasps(), 2);
  EXPECT_TRUE(e.origin.isApprox(Eigen::Vector4d(1.13, 0.79, 0.79, 0.79)));
  EXPECT_TRUE(e.directions.row(0).transpose().isApprox(Eigen::Vector4d(1, 0, 0, 0)));
  EXPECT_TRUE(e.directions.row(1).transpose().isApprox(Eigen::Vector4d(0, 1, 1, 1) / std::sqrt(3.0)));
  EXPECT_DOUBLE_EQ(e.amplitude_min, -4);
  EXPECT_DOUBLE_EQ(e.amplitude_max, 4);
  EXPECT_TRUE(e.dofs_from_amplitudes(Eigen::Vector2d(0, 0)).isApprox(e.origin));
  const auto d = e.dofs_from_amplitudes(Eigen::Vector2d(0.5, std::sqrt(3.0) * 0.2));
  EXPECT_TRUE(d.isApprox(Eigen::Vector4d(1.63, 0.99, 0.99, 0.99)));
  const auto clamped = e.dofs_from_amplitudes(Eigen::Vector2d(4, -4));
  EXPECT_NEAR(clamped[0], kPi, 1e-6);
  EXPECT_DOUBLE_EQ(clamped[1], 0.0);
}

}  // namespace
}  // namespace tg::hand
