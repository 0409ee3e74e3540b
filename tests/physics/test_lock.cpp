// The compliant worm-drive lock (LiftOptions::worm_lock): a Barrett side grasp that
// creeps in the hand while the motors keep squeezing is held still by the lock, and the
// lock carries the squeeze's preload through the lift (parallel-jaw pinch).
#include <gtest/gtest.h>

#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/geometry/objects.hpp"
#include "tactigrasp/physics/lift_test.hpp"
#include "tactigrasp/physics/pinch.hpp"
#include "tactigrasp/sim/autograsp.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "test_models.hpp"

namespace tg::physics {
namespace {

using ::tg::test::barrett;

// Centred side grasp of the catalog cup (the pipeline's case of a wrap that creeps), the
// full protocol with ODE's exact solver: motors pushing throughout, the lock alone, and
// the ratchet until the lock engages (the pipeline's set).
TEST(WormDriveLock, HoldsStillWhereThePushingMotorCreeps) {
  geometry::ResolveOptions ro;
  ro.catalog_path = std::string(TG_SOURCE_DIR) + "/models/objects/objects.yaml";
  const geometry::ResolvedObject obj = geometry::resolve_object("cup", ro);
  const hand::HandModel& h = barrett();
  collision::World world(h, obj.mesh);
  world.set_table(Vec3::UnitZ(), 0.0);
  const hand::HandState start = h.state_from_dofs(h.default_dofs());
  const Pose T = sim::palm_pose_from_direction(h, start, obj.mesh, obj.mesh.bounding_box().center(), Vec3::UnitX(), 0.0);
  const sim::AutograspResult ag = sim::autograsp(h, world, T, start);
  ASSERT_EQ(ag.status, sim::AutograspStatus::ok) << ag.message;
  const LiftObject cup{obj.mesh, obj.mass, Pose::Identity()};

  LiftOptions o;
  o.mu = obj.info.friction;
  o.exact_solver = true;
  o.non_backdrivable = false;  // explicit: the motors push throughout
  o.worm_lock = false;
  const LiftResult pushing = run_lift_test(h, cup, ag.T_world_palm, ag.state, o);
  o.worm_lock = true;
  const LiftResult locked = run_lift_test(h, cup, ag.T_world_palm, ag.state, o);
  o.non_backdrivable = true;  // ratchet until the lock engages
  const LiftResult ratchet_locked = run_lift_test(h, cup, ag.T_world_palm, ag.state, o);
  ASSERT_EQ(pushing.status, LiftStatus::ok) << pushing.message;
  ASSERT_EQ(locked.status, LiftStatus::ok) << locked.message;
  ASSERT_EQ(ratchet_locked.status, LiftStatus::ok) << ratchet_locked.message;

  // Both hold: the squeeze is far above what the cup's weight needs.
  EXPECT_FALSE(pushing.fell) << pushing.message;
  EXPECT_FALSE(locked.fell) << locked.message;
  // The pushing motors wind the fingertips along the cup and drag it beyond the paper's
  // 2 mm / 2 deg; locked, it stays within them, at under half the slip.
  EXPECT_TRUE(pushing.moved) << pushing.peak_slip_distance * 1e3 << " mm, " << pushing.peak_slip_angle * 180 / M_PI << " deg";
  EXPECT_FALSE(locked.moved) << locked.peak_slip_distance * 1e3 << " mm, " << locked.peak_slip_angle * 180 / M_PI << " deg";
  EXPECT_LT(locked.peak_slip_distance, 0.5 * pushing.peak_slip_distance);
  EXPECT_LT(locked.peak_slip_angle, 0.5 * pushing.peak_slip_angle);
  EXPECT_EQ(ratchet_locked.score, 1.0) << ratchet_locked.peak_slip_distance * 1e3 << " mm, "
                                       << ratchet_locked.peak_slip_angle * 180 / M_PI << " deg";
}

// Parallel jaw, cube in the air between the jaws: the locked jaws carry the squeeze force
// through lift, shake and hold (each jaw presses with F, so the summed normal force is
// 2 F); the shake's inertial loads make it sway about that.
TEST(WormDriveLock, CarriesTheSqueezePreload) {
  const hand::HandModel gripper = hand::HandModel::load(std::string(TG_SOURCE_DIR) + "/models/hands/parallel_jaw");
  const PinchSetup s = make_pinch(gripper, pinch_cube(), kPinchMass);
  LiftOptions o;
  o.mu = 1.0;
  o.squeeze_force = 5.0;  // 2 mu F = 10 N against m g = 2.9 N: holds
  o.non_backdrivable = false;  // the lock alone
  o.worm_lock = true;
  o.record_interval = 0.01;
  const LiftResult r = run_lift_test(gripper, s.object, s.T_world_palm, s.state, o);
  ASSERT_EQ(r.status, LiftStatus::ok) << r.message;
  EXPECT_EQ(r.score, 1.0) << r.message << ", slip " << r.peak_slip_distance * 1e3 << " mm";
  EXPECT_NEAR(r.normal_force_squeeze, 2 * o.squeeze_force, 0.1 * 2 * o.squeeze_force);
  // After lift-off the lock alone holds the jaws: every sample within 25 % of the squeeze's
  // force, their mean within 5 %, the end within 10 %.
  int after = 0;
  double sum = 0;
  for (const TracePoint& p : r.trace) {
    if (p.phase == LiftPhase::settle || p.phase == LiftPhase::squeeze) continue;
    EXPECT_NEAR(p.normal_force, r.normal_force_squeeze, 0.25 * r.normal_force_squeeze) << "t = " << p.time;
    sum += p.normal_force;
    ++after;
  }
  ASSERT_GT(after, 100);
  EXPECT_NEAR(sum / after, r.normal_force_squeeze, 0.05 * r.normal_force_squeeze);
  EXPECT_NEAR(r.normal_force_end, r.normal_force_squeeze, 0.1 * r.normal_force_squeeze);
}

}  // namespace
}  // namespace tg::physics
