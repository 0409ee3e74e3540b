// Contact reduction against the unreduced set; palm placement; grasp files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/contacts.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "test_models.hpp"

using namespace tg;

namespace {

using ::tg::test::barrett;

sim::Contact at(int link, const Vec3& p, double gap) {
  sim::Contact c;
  c.link = link;
  c.point = p;
  c.gap = gap;
  return c;
}

double extent(const std::vector<sim::Contact>& cs, const Vec3& dir, bool max) {
  double e = max ? -1e9 : 1e9;
  for (const auto& c : cs) e = max ? std::max(e, c.point.dot(dir)) : std::min(e, c.point.dot(dir));
  return e;
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = std::string(TG_BINARY_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(ReduceContacts, RectangularPatchKeepsItsExtremes) {
  // A 20 x 6 mm grid of raw contacts on one link, and a tiny patch on another.
  std::vector<sim::Contact> raw;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 6; ++j) raw.push_back(at(3, Vec3(0.001 * i, 0.001 * j, 0.05), 1e-5 * ((i * 7 + j) % 11)));
  raw.push_back(at(5, Vec3(0.2, 0, 0), 5e-5));
  raw.push_back(at(5, Vec3(0.2003, 0, 0), 2e-5));
  const auto red = sim::reduce_contacts(raw);
  std::vector<sim::Contact> link3, link5;
  for (const auto& c : red) (c.link == 3 ? link3 : link5).push_back(c);
  // The big patch: at most five points, all from the raw set, spanning its full extent.
  ASSERT_GE(link3.size(), 3u);
  EXPECT_LE(link3.size(), 5u);
  std::vector<sim::Contact> raw3(raw.begin(), raw.end() - 2);
  for (const auto& c : link3) {
    const bool member = std::any_of(raw3.begin(), raw3.end(), [&](const sim::Contact& r) { return r.point == c.point; });
    EXPECT_TRUE(member);
  }
  for (const Vec3 d : {Vec3::UnitX(), Vec3::UnitY()})
    for (bool mx : {false, true}) EXPECT_NEAR(extent(link3, d, mx), extent(raw3, d, mx), 1e-12);
  EXPECT_DOUBLE_EQ(link3[0].gap, 0.0);  // the smallest-gap point comes first
  // The tiny patch merges into its smallest-gap point.
  ASSERT_EQ(link5.size(), 1u);
  EXPECT_DOUBLE_EQ(link5[0].gap, 2e-5);
}

TEST(ReduceContacts, BoxOnCylinderAgreesWithUnreduced) {
  // Real contacts: a fingertip-sized box pressed on a tessellated cylinder; the reduced
  // set spans the unreduced set's extent along the axis and across it (to 0.5 mm).
  hand::HandModel h;
  hand::Link palm;
  palm.name = "palm";
  hand::Shape s;
  s.type = hand::Shape::Type::box;
  s.box_size = Vec3(0.02, 0.04, 0.02);
  palm.collision.push_back(s);
  h.links.push_back(palm);
  collision::World w(h, geometry::make_cylinder(0.03, 0.2, 128));
  w.set_link_pose(0, Pose(Eigen::Translation3d(0.03 + 0.01 - 0.0001, 0, 0)));
  std::vector<sim::Contact> raw;
  for (const auto& cp : w.contacts(0, true)) raw.push_back(at(0, cp.point, 0));
  ASSERT_GT(raw.size(), 5u);
  const auto red = sim::reduce_contacts(raw);
  EXPECT_LE(red.size(), 5u);
  EXPECT_GE(red.size(), 2u);
  for (const Vec3 d : {Vec3::UnitY(), Vec3::UnitZ()})
    for (bool mx : {false, true}) EXPECT_NEAR(extent(red, d, mx), extent(raw, d, mx), 5e-4);
}

TEST(Placement, PalmOutsideFacingTheCentre) {
  const auto& h = barrett();
  const auto open = h.state_from_dofs(Eigen::VectorXd::Zero(4));
  const auto obj = geometry::make_sphere(0.05, 3);
  const Vec3 dir = Vec3(1, 2, 0.5).normalized();
  const Pose T = sim::palm_pose_from_direction(h, open, obj, Vec3::Zero(), dir, 0.3);
  const Vec3 approach = T.linear() * h.approach_direction;
  EXPECT_NEAR(approach.dot(-dir), 1.0, 1e-12);  // toward the centre
  EXPECT_NEAR(T.translation().normalized().dot(dir), 1.0, 1e-12);
  EXPECT_NEAR(T.translation().norm(), 0.05 + sim::hand_reach(h, open) + 0.01, 1e-12);
  collision::World w(h, obj);
  w.set_hand_pose(T, h.forward_kinematics(h.joint_values(open)));
  EXPECT_FALSE(w.any_collision());
  // Roll: rotating by 0.3 about the approach axis moves the palm x axis by 0.3 rad.
  const Pose T0 = sim::palm_pose_from_direction(h, open, obj, Vec3::Zero(), dir, 0.0);
  EXPECT_NEAR(std::acos(T.linear().col(0).dot(T0.linear().col(0))), 0.3, 1e-9);
  EXPECT_THROW(sim::palm_pose_from_direction(h, open, obj, Vec3::Zero(), Vec3::Zero(), 0), Error);
}

TEST(GraspFile, RoundTripAndErrors) {
  const auto& h = barrett();
  sim::GraspSpec g;
  g.T_object_palm = make_pose(Vec3(0.1, -0.02, 0.3), Vec3(1, 1, 0), 0.7);
  g.dofs = Eigen::Vector4d(0.5, 0.1, 0.2, 0.3);
  const std::string path = write_file("grasp_roundtrip.yaml", sim::grasp_to_yaml(g, h));
  const auto back = sim::load_grasp_file(path, h);
  EXPECT_LT((back.T_object_palm.matrix() - g.T_object_palm.matrix()).norm(), 1e-7);
  EXPECT_LT((back.dofs - g.dofs).norm(), 1e-9);

  const std::string mat = write_file("grasp_matrix.yaml",
                                     "palm:\n  matrix: [[1,0,0,0.1],[0,1,0,0],[0,0,1,0.2],[0,0,0,1]]\n"
                                     "dofs: {spread: 0.4}\n");
  const auto m = sim::load_grasp_file(mat, h);
  EXPECT_NEAR(m.T_object_palm.translation().z(), 0.2, 1e-15);
  EXPECT_DOUBLE_EQ(m.dofs[0], 0.4);
  EXPECT_DOUBLE_EQ(m.dofs[1], h.dofs[1].default_value);

  auto message = [&](const std::string& text) {
    const std::string p = write_file("grasp_bad.yaml", text);
    try {
      sim::load_grasp_file(p, h);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string e1 = message("palm:\n  position: [0, 0]\n  orientation_xyzw: [0, 0, 0, 1]\n");
  EXPECT_NE(e1.find("grasp_bad.yaml"), std::string::npos) << e1;
  EXPECT_NE(e1.find("palm.position"), std::string::npos) << e1;
  const std::string e2 = message("palm:\n  position: [0, 0, 0]\n  orientation_xyzw: [0, 0, 0, 1]\ndofs: {thumb: 1}\n");
  EXPECT_NE(e2.find("thumb"), std::string::npos) << e2;
  const std::string e3 = message("palm:\n  matrix: [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n");
  EXPECT_NE(e3.find("rotation"), std::string::npos) << e3;
  const std::string e4 = message("palm:\n  position: [0, 0, 0]\n  orientation_xyzw: [0, 0, 0, 1]\ndofs: [0, 9, 0, 0]\n");
  EXPECT_NE(e4.find("outside its limits"), std::string::npos) << e4;
  EXPECT_NE(message("dofs: [0, 0, 0, 0]\n").find("palm"), std::string::npos);
}
