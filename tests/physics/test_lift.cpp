// The ODE scene against forward kinematics, Barrett lifts on the catalog objects (no NaN,
// no explosion), isolated runs and option checks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "physics/ode_scene.hpp"
#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/geometry/primitives.hpp"
#include "tactigrasp/physics/lift_test.hpp"
#include "tactigrasp/physics/pinch.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "test_lift_options.hpp"
#include "test_models.hpp"

namespace tg::physics {
namespace {

using ::tg::test::barrett;

const hand::HandModel& gripper() {
  static const hand::HandModel h = hand::HandModel::load(std::string(TG_SOURCE_DIR) + "/models/hands/parallel_jaw");
  return h;
}

using ::tg::test::quick_lift;

// Drives every joint with its motor for a while (no object contact: the hand is far from
// it) and checks ODE's link poses against forward kinematics of ODE's joint readings.
// This pins the frames, the joint axes and the sign of ODE's angles and positions.
void expect_links_follow_kinematics(const hand::HandModel& hand, const Eigen::VectorXd& dofs) {
  detail::ensure_ode_ready();
  LiftOptions o;
  o.gravity = 0;
  o.table = false;
  const LiftObject obj = make_lift_object(geometry::make_box(Vec3(0.01, 0.01, 0.01)), 0.1, 1000.0,
                                          Pose(Eigen::Translation3d(5, 5, 5)));
  const Pose T_world_palm = make_pose_rpy(Vec3(0.1, -0.2, 0.3), 0.3, -0.2, 0.5);
  const Eigen::VectorXd q0 = hand.joint_values(hand.state_from_dofs(dofs));
  detail::OdeScene scene(hand, obj, T_world_palm, q0, o);
  for (int n = 0; n < 200; ++n) {
    for (int j = 0; j < hand.num_joints(); ++j) scene.set_drive(j, 0.3, 50.0, 0.0);  // every joint toward upper
    scene.track_palm(T_world_palm);
    scene.step();
  }
  Eigen::VectorXd q(hand.num_joints());
  for (int j = 0; j < hand.num_joints(); ++j) q[j] = scene.joint_value(j);
  EXPECT_GT((q - q0).cwiseAbs().maxCoeff(), 0.01) << "the joints did not move";
  for (int j = 0; j < hand.num_joints(); ++j)
    EXPECT_GE(q[j], q0[j] - 1e-6) << "joint " << hand.joints[j].name << " moved against its motor";
  const hand::Kinematics k = hand.forward_kinematics(q);
  for (std::size_t l = 0; l < hand.links.size(); ++l) {
    const Pose expected = T_world_palm * k.T_palm_link[l];
    const Pose got = scene.link_pose(static_cast<int>(l));
    EXPECT_LT((expected.translation() - got.translation()).norm(), 1e-4) << hand.links[l].name;
    EXPECT_LT(rotation_angle(expected.inverse() * got), 1e-3) << hand.links[l].name;
  }
}

TEST(OdeScene, BarrettLinksFollowKinematics) {
  Eigen::VectorXd dofs(4);
  dofs << 0.3, 0.2, 0.4, 0.6;
  expect_links_follow_kinematics(barrett(), dofs);
}

TEST(OdeScene, GripperLinksFollowKinematics) {
  expect_links_follow_kinematics(gripper(), Eigen::VectorXd::Constant(1, 0.01));
}

TEST(LiftTest, BarrettOnCatalogObjectsStaysFinite) {
  const std::string catalog = std::string(TG_SOURCE_DIR) + "/models/objects/objects.yaml";
  geometry::ResolveOptions ro;
  ro.catalog_path = catalog;
  const auto cat = geometry::load_object_catalog(catalog);
  ASSERT_FALSE(cat.objects.empty());
  int held = 0;
  for (const auto& info : cat.objects) {
    const geometry::ResolvedObject obj = geometry::resolve_object(info.name, ro);
    collision::World world(barrett(), obj.mesh);
    world.set_table(Vec3::UnitZ(), 0.0);
    const hand::HandState start = barrett().state_from_dofs(barrett().default_dofs());
    const Pose T = sim::palm_pose_from_direction(barrett(), start, obj.mesh, obj.mesh.bounding_box().center(),
                                                 Vec3::UnitX(), 0.0);
    const sim::AutograspResult ag = sim::autograsp(barrett(), world, T, start);
    if (ag.status != sim::AutograspStatus::ok) continue;
    LiftOptions o = quick_lift();
    o.mu = info.friction;
    const LiftResult r = run_lift_test(barrett(), {obj.mesh, obj.mass, Pose::Identity()}, ag.T_world_palm, ag.state, o);
    EXPECT_EQ(r.status, LiftStatus::ok) << info.name << ": " << r.message;
    EXPECT_TRUE(std::isfinite(r.peak_slip_distance) && std::isfinite(r.peak_slip_angle) && std::isfinite(r.rise))
        << info.name;
    EXPECT_TRUE(r.score == 0 || r.score == 0.5 || r.score == 1) << info.name;
    held += r.score > 0;
  }
  // Side grasps of upright objects at their centre: most must hold (not a tautology: a
  // scene with a wrong axis sign or a limp coupling drops them all).
  EXPECT_GE(held, 4);
}

// Barrett side grasps on the catalog cylinder: centred, the hand wraps it (palm and three
// fingers) and it stays; aimed 8 cm to the side, only f3 reaches it and it falls.
TEST(LiftTest, BarrettWrapHoldsSingleFingerFalls) {
  geometry::ResolveOptions ro;
  ro.catalog_path = std::string(TG_SOURCE_DIR) + "/models/objects/objects.yaml";
  const geometry::ResolvedObject obj = geometry::resolve_object("cylinder", ro);
  const hand::HandModel& h = barrett();
  auto lift_from = [&](const Vec3& centre, std::vector<int>& links) {
    collision::World world(h, obj.mesh);
    world.set_table(Vec3::UnitZ(), 0.0);
    const hand::HandState start = h.state_from_dofs(h.default_dofs());
    const Pose T = sim::palm_pose_from_direction(h, start, obj.mesh, centre, Vec3::UnitX(), 0.0);
    const sim::AutograspResult ag = sim::autograsp(h, world, T, start);
    EXPECT_EQ(ag.status, sim::AutograspStatus::ok) << ag.message;
    links = ag.links_in_contact;
    return run_lift_test(h, {obj.mesh, obj.mass, Pose::Identity()}, ag.T_world_palm, ag.state, quick_lift());
  };
  std::vector<int> links;
  const LiftResult wrap = lift_from(Vec3(0, 0, 0.06), links);
  EXPECT_GE(links.size(), 4u);
  EXPECT_EQ(wrap.status, LiftStatus::ok) << wrap.message;
  EXPECT_GE(wrap.score, 0.5) << wrap.message;

  const LiftResult single = lift_from(Vec3(0, 0.08, 0.06), links);
  const int f3p = h.link_index("f3_proximal"), f3d = h.link_index("f3_distal");
  ASSERT_FALSE(links.empty());
  for (int l : links) EXPECT_TRUE(l == f3p || l == f3d) << "link " << h.links[l].name << " touches too";
  EXPECT_EQ(single.status, LiftStatus::ok) << single.message;
  EXPECT_EQ(single.score, 0.0) << single.message;
}

TEST(LiftTest, IsolatedRunMatchesInProcess) {
  const PinchSetup s = make_pinch(gripper(), pinch_cube(), kPinchMass);
  LiftOptions o = quick_lift();
  o.mu = 0.5;
  o.squeeze_force = 3.0;
  o.record_interval = 0.02;
  const LiftResult a = run_lift_test(gripper(), s.object, s.T_world_palm, s.state, o);
  const LiftResult b = run_lift_test_isolated(gripper(), s.object, s.T_world_palm, s.state, o);
  ASSERT_EQ(b.status, LiftStatus::ok) << b.message;
  EXPECT_EQ(a.score, b.score);
  EXPECT_EQ(a.peak_slip_distance, b.peak_slip_distance);
  EXPECT_EQ(a.steps, b.steps);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  ASSERT_FALSE(a.trace.empty());
  EXPECT_EQ(a.trace.back().position, b.trace.back().position);
}

TEST(LiftTest, OdeErrorBecomesAStatus) {
  // A negative box size trips an ODE assertion; the installed handler turns it into a status.
  hand::HandModel broken = gripper();
  broken.links[1].collision.front().box_size.x() = -0.01;
  const PinchSetup s = make_pinch(gripper(), pinch_cube(), kPinchMass);
  const LiftResult r = run_lift_test(broken, s.object, s.T_world_palm, s.state, quick_lift());
  EXPECT_EQ(r.status, LiftStatus::ode_error);
  EXPECT_NE(r.message.find("ODE"), std::string::npos) << r.message;
  EXPECT_EQ(r.score, 0.0);
  // ODE is usable afterwards.
  EXPECT_EQ(run_lift_test(gripper(), s.object, s.T_world_palm, s.state, quick_lift()).status, LiftStatus::ok);
}

TEST(LiftTest, BadInputIsAnError) {
  const PinchSetup s = make_pinch(gripper(), pinch_cube(), kPinchMass);
  LiftOptions o;
  o.time_step = -1;
  EXPECT_THROW(run_lift_test(gripper(), s.object, s.T_world_palm, s.state, o), Error);
  try {
    o.validate();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("time_step"), std::string::npos) << e.what();
  }
  for (auto set : {+[](LiftOptions& x) { x.torsion = -1e-3; }, +[](LiftOptions& x) { x.ratchet_backlash = -0.1; },
                    +[](LiftOptions& x) { x.ratchet_backlash_prismatic = std::nan(""); },
                    +[](LiftOptions& x) { x.lock_stiffness = 0; },
                    +[](LiftOptions& x) { x.lock_damping_prismatic = std::nan(""); }}) {
    LiftOptions bad;
    set(bad);
    EXPECT_THROW(bad.validate(), Error);
  }
  hand::HandState wrong = s.state;
  wrong.dofs.resize(3);
  EXPECT_THROW(run_lift_test(gripper(), s.object, s.T_world_palm, wrong, {}), Error);
  LiftObject massless = s.object;
  massless.mass.mass = 0;
  EXPECT_THROW(run_lift_test(gripper(), massless, s.T_world_palm, s.state, {}), Error);
}

}  // namespace
}  // namespace tg::physics
