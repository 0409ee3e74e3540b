// The parallel-jaw gripper: the same loader and FK on a prismatic, mimic-coupled hand.
#include <gtest/gtest.h>

#include "hand/hand_test_util.hpp"

namespace tg::hand {
namespace {

TEST(ParallelJaw, LoadsWithOneClosingDofAndTwoPads) {
  const HandModel h = HandModel::load(test::model_dir("parallel_jaw"));
  EXPECT_EQ(h.name, "parallel_jaw");
  ASSERT_EQ(h.num_dofs(), 1);
  ASSERT_EQ(h.num_joints(), 2);
  EXPECT_TRUE(h.dofs[0].closes());
  EXPECT_EQ(h.dofs[0].joints.size(), 2u);
  for (const auto& j : h.joints) EXPECT_EQ(j.type, Joint::Type::prismatic);
  EXPECT_EQ(h.pads.size(), 2u);
  EXPECT_EQ(h.cells.size(), 24u);
  EXPECT_EQ(h.virtual_contacts.size(), 5u);
  EXPECT_EQ(h.fingertip_links(), (std::vector<int>{h.link_index("left_jaw"), h.link_index("right_jaw")}));
  // No eigengrasps in the file: one per DOF around the defaults.
  EXPECT_EQ(h.eigengrasps.num_eigengrasps(), 1);
  EXPECT_DOUBLE_EQ(h.eigengrasps.dofs_from_amplitudes(Eigen::VectorXd::Constant(1, 0.02))[0], 0.02);
}

TEST(ParallelJaw, JawsCloseSymmetrically) {
  const HandModel h = HandModel::load(test::model_dir("parallel_jaw"));
  const int left = h.link_index("left_jaw"), right = h.link_index("right_jaw");
  double prev_gap = 1;
  for (double g = 0; g <= 0.055 + 1e-12; g += 0.005) {
    const auto k = h.forward_kinematics(h.joint_values(h.state_from_dofs(Eigen::VectorXd::Constant(1, g))));
    const Vec3 l = k.T_palm_link[left].translation(), r = k.T_palm_link[right].translation();
    EXPECT_TRUE(r.isApprox(Vec3(-l.x(), l.y(), l.z()), 1e-12)) << g;
    EXPECT_NEAR(l.x(), -0.06 + g, 1e-12);
    // The pads face each other and their gap is the jaw opening: 110 mm - 2 g.
    const Pose pl = h.cell_pose(k, h.pads[0].cells[4]), pr = h.cell_pose(k, h.pads[1].cells[4]);
    EXPECT_TRUE(pl.linear().col(2).isApprox(Vec3::UnitX()));
    EXPECT_TRUE(pr.linear().col(2).isApprox(-Vec3::UnitX()));
    const double gap = pr.translation().x() - pl.translation().x();
    EXPECT_NEAR(gap, 0.11 - 2 * g, 1e-12);
    EXPECT_LT(gap, prev_gap);
    prev_gap = gap;
  }
  // Beyond the limit the jaws stop where the faces meet.
  const auto q = h.joint_values(h.state_from_dofs(Eigen::VectorXd::Constant(1, 1.0)));
  EXPECT_DOUBLE_EQ(q[0], 0.055);
  EXPECT_DOUBLE_EQ(q[1], 0.055);
}

TEST(ParallelJaw, CellsLieOnTheJawFaces) {
  const HandModel h = HandModel::load(test::model_dir("parallel_jaw"));
  for (const auto& c : h.cells) {
    const Vec3 p = c.T_link_cell.translation(), n = c.T_link_cell.linear().col(2);
    EXPECT_NEAR(test::link_distance(h.links[c.link], p), 0, 1e-12);
    EXPECT_GT(test::link_distance(h.links[c.link], p + 1e-3 * n), 0);
    EXPECT_LT(test::link_distance(h.links[c.link], p - 1e-3 * n), 0);
  }
}

}  // namespace
}  // namespace tg::hand
