// The format beyond the shipped hands: chains of <mimic>, mimic cycles, spheres, a planar
// two-link finger checked against its closed-form kinematics.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "hand/hand_test_util.hpp"
#include "tactigrasp/core/error.hpp"

namespace tg::hand {
namespace {

namespace fs = std::filesystem;

/// A palm and a finger of three revolute joints about z, 0.05 and 0.03 m apart along x.
std::string finger_urdf(const std::string& mimic_b, const std::string& mimic_c) {
  const auto link = [](const std::string& n) {
    return "<link name='" + n + "'><collision><geometry><sphere radius='0.01'/></geometry></collision></link>";
  };
  const auto joint = [](const std::string& n, const std::string& parent, const std::string& child, double x,
                        const std::string& mimic) {
    return "<joint name='" + n + "' type='revolute'><parent link='" + parent + "'/><child link='" + child +
           "'/><origin xyz='" + std::to_string(x) + " 0 0'/><axis xyz='0 0 1'/>" +
           "<limit lower='-3' upper='3' effort='1' velocity='1'/>" + mimic + "</joint>";
  };
  return "<robot name='finger'>" + link("base") + link("a") + link("b") + link("c") +
         joint("ja", "base", "a", 0.0, "") + joint("jb", "a", "b", 0.05, mimic_b) + joint("jc", "b", "c", 0.03, mimic_c) +
         "</robot>";
}

fs::path write_hand(const std::string& name, const std::string& urdf, const std::string& dofs) {
  const fs::path dir = fs::path(TG_BINARY_DIR) / "hand_fixtures" / name;
  fs::create_directories(dir);
  std::ofstream(dir / "finger.urdf") << urdf;
  std::ofstream(dir / "hand.yaml") << "urdf: finger.urdf\npalm_link: base\napproach_direction: [1, 0, 0]\ndofs:\n" << dofs;
  return dir;
}

TEST(GeneralFormat, MimicChainsCompose) {
  // jc follows jb follows ja: q_b = 2 q + 0.1, q_c = 0.5 q_b + 0.2 = q + 0.25.
  const auto dir = write_hand("mimic_chain",
                              finger_urdf("<mimic joint='ja' multiplier='2' offset='0.1'/>",
                                          "<mimic joint='jb' multiplier='0.5' offset='0.2'/>"),
                              "  - {name: curl, joint: ja, closes: true}\n");
  const HandModel h = HandModel::load(dir.string());
  ASSERT_EQ(h.num_dofs(), 1);
  EXPECT_EQ(h.dofs[0].joints, (std::vector<int>{0, 1, 2}));
  EXPECT_NEAR(h.joints[2].ratio, 1.0, 1e-15);
  EXPECT_NEAR(h.joints[2].offset, 0.25, 1e-15);
  EXPECT_EQ(h.links[1].collision[0].type, Shape::Type::sphere);
  EXPECT_TRUE(h.approach_direction.isApprox(Vec3::UnitX()));
  // Planar closed form: the tip of link c (origin of c) at angle sums.
  const double t = 0.4;
  const auto q = h.joint_values(h.state_from_dofs(Eigen::VectorXd::Constant(1, t)));
  const double a = q[0], b = a + q[1];
  const Vec3 expected(0.05 * std::cos(a) + 0.03 * std::cos(b), 0.05 * std::sin(a) + 0.03 * std::sin(b), 0);
  const auto k = h.forward_kinematics(q);
  EXPECT_TRUE(k.T_palm_link[3].translation().isApprox(expected, 1e-12));
  EXPECT_NEAR(rotation_angle(k.T_palm_link[3]), a + q[1] + q[2], 1e-12);
  EXPECT_NEAR(q[2], t + 0.25, 1e-12);
}

TEST(GeneralFormat, IndependentJointsMakeSeparateDofs) {
  const auto dir = write_hand("three_dofs", finger_urdf("", ""),
                              "  - {name: a, joint: ja}\n  - {name: b, joint: jb}\n  - {name: c, joint: jc, default: 0.5}\n");
  const HandModel h = HandModel::load(dir.string());
  EXPECT_EQ(h.num_dofs(), 3);
  EXPECT_DOUBLE_EQ(h.default_dofs()[2], 0.5);
  EXPECT_FALSE(h.dofs[0].closes());
  EXPECT_EQ(h.eigengrasps.num_eigengrasps(), 3);
  EXPECT_TRUE(h.pads.empty());
  EXPECT_TRUE(h.fingertip_links().empty());
}

TEST(GeneralFormat, MimicCycleIsRejected) {
  const auto dir = write_hand("mimic_cycle",
                              finger_urdf("<mimic joint='jc' multiplier='1'/>", "<mimic joint='jb' multiplier='1'/>"),
                              "  - {name: a, joint: ja}\n");
  try {
    HandModel::load(dir.string());
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cycle"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("finger.urdf"), std::string::npos) << e.what();
  }
}

TEST(GeneralFormat, TwoDofsOnOneJointAreRejected) {
  const auto dir = write_hand("same_leader", finger_urdf("", ""),
                              "  - {name: a, joint: ja}\n  - {name: b, joint: ja}\n  - {name: c, joint: jc}\n");
  try {
    HandModel::load(dir.string());
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("dofs[1].joint"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tg::hand
