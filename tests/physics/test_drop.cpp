// The protocol stops at a drop: a pinch too weak to hold (2 mu N well below m g) ends when
// the object has left the hand, says when and why, and does not score the fall as slip; a
// held pinch runs to the end; a state out of the bounds is unstable_simulation.
#include <gtest/gtest.h>

#include "tactigrasp/physics/pinch.hpp"

namespace tg::physics {
namespace {

const hand::HandModel& gripper() {
  static const hand::HandModel h = hand::HandModel::load(std::string(TG_SOURCE_DIR) + "/models/hands/parallel_jaw");
  return h;
}

TEST(Drop, AWeakPinchEndsWhenTheObjectLeavesTheHand) {
  // mu 0.05, 2 N: 2 mu N / m g = 0.07 (kPinchMass 0.3 kg); the object slides out during the lift.
  const PinchCase c = run_pinch_case(gripper(), "cube", 0.05, 2.0);
  const LiftResult& r = c.result;
  ASSERT_EQ(r.status, LiftStatus::ok) << r.message;
  EXPECT_EQ(r.end_reason, LiftEnd::left_hand) << r.message;
  EXPECT_TRUE(r.fell);
  EXPECT_EQ(r.score, 0.0);
  const LiftOptions o;
  const double lift_off = o.settle_time + o.squeeze_time;
  // It stopped drop_contact_time after the last contact, long before the protocol's end.
  EXPECT_GT(r.last_contact_at, lift_off);
  EXPECT_NEAR(r.ended_at, r.last_contact_at + o.drop_contact_time, 2 * o.time_step);
  EXPECT_LT(r.ended_at, o.total_time() - 1.0);
  EXPECT_NE(r.ended_phase, LiftPhase::hold);
  EXPECT_DOUBLE_EQ(r.simulated_time, r.ended_at);
  // The slip is measured while the object touched the jaws (the 70 mm jaws: under their
  // length), not over its fall back to the table after the palm rose.
  EXPECT_LT(r.peak_slip_distance, 0.07);
}

TEST(Drop, WithoutATableTheFallEndsTheTestBelowItsLiftOffHeight) {
  LiftOptions o;
  o.table = false;
  o.settle_time = 0;  // in free space the object would fall before the jaws close
  const PinchCase c = run_pinch_case(gripper(), "cube", 0.05, 2.0, o);
  const LiftResult& r = c.result;
  ASSERT_EQ(r.status, LiftStatus::ok) << r.message;
  EXPECT_TRUE(r.end_reason == LiftEnd::below_height || r.end_reason == LiftEnd::left_hand) << r.message;
  EXPECT_TRUE(r.fell);
  EXPECT_LT(r.ended_at, o.total_time() - 1.0);
}

TEST(Drop, AHeldPinchRunsToTheEnd) {
  const PinchCase c = run_pinch_case(gripper(), "cube", 1.0, 5.0);  // 2 mu N / m g = 3.4
  const LiftResult& r = c.result;
  ASSERT_EQ(r.status, LiftStatus::ok) << r.message;
  EXPECT_EQ(r.end_reason, LiftEnd::completed);
  EXPECT_FALSE(r.fell);
  const LiftOptions o;
  EXPECT_NEAR(r.ended_at, o.total_time(), 1e-9);
  EXPECT_NEAR(r.last_contact_at, o.total_time(), 1e-9);
  EXPECT_EQ(r.ended_phase, LiftPhase::hold);
}

TEST(Drop, AnEnergyGainAboveTheBoundIsAnUnstableSimulation) {
  // Lifting the held cube 0.15 m gives it g * 0.15 = 1.5 J/kg: above a 1 J/kg bound.
  LiftOptions o;
  o.max_specific_energy = 1.0;
  const PinchCase c = run_pinch_case(gripper(), "cube", 1.0, 5.0, o);
  const LiftResult& r = c.result;
  EXPECT_EQ(r.status, LiftStatus::unstable_simulation) << r.message;
  EXPECT_EQ(r.end_reason, LiftEnd::stopped);
  EXPECT_EQ(r.ended_phase, LiftPhase::lift);
  EXPECT_EQ(r.score, 0.0);
  LiftTally t;
  t.add(r);
  t.add(run_pinch_case(gripper(), "cube", 0.05, 2.0).result);
  EXPECT_EQ(t.tests, 2);
  EXPECT_EQ(t.count(LiftStatus::unstable_simulation), 1);
  EXPECT_EQ(t.count(LiftStatus::ok), 1);
  EXPECT_EQ(t.dropped, 1);
}

}  // namespace
}  // namespace tg::physics
