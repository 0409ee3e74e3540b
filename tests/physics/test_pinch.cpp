// The analytic two-finger pinch: hold iff 2 mu N >= m g (Coulomb), with the parallel-jaw
// gripper. A representative subset of the 24 cases runs here (each near a decision
// margin of x0.68 or x1.36); `tactigrasp lift-pinch` runs all 24 and the critical force.
#include <gtest/gtest.h>

#include <cmath>

#include "tactigrasp/physics/pinch.hpp"

namespace tg::physics {
namespace {

const hand::HandModel& gripper() {
  static const hand::HandModel h = hand::HandModel::load(std::string(TG_SOURCE_DIR) + "/models/hands/parallel_jaw");
  return h;
}

struct Case {
  const char* object;
  double mu, force;
};

class Pinch : public ::testing::TestWithParam<Case> {};

TEST_P(Pinch, HoldsIffCoulombAllows) {
  const Case c = GetParam();
  const PinchCase r = run_pinch_case(gripper(), c.object, c.mu, c.force);
  ASSERT_EQ(r.result.status, LiftStatus::ok) << r.result.message;
  EXPECT_TRUE(r.agrees()) << c.object << " mu " << c.mu << " N " << c.force << ": 2 mu N / mg = "
                          << 2 * c.mu * c.force / (kPinchMass * 9.81) << ", score " << r.result.score << " ("
                          << r.result.message << "), slip " << r.result.peak_slip_distance * 1e3 << " mm";
  // The squeeze motor delivers its limit while the jaw is blocked (facts file: to 6 digits).
  EXPECT_NEAR(r.result.delivered[0], c.force, 0.01 * c.force);
  if (r.expected_hold) {
    // In the air both jaws press with N, so the summed normal force is 2 N (on the table
    // its friction takes part of the push); the hold's sway leaves a few per cent.
    EXPECT_NEAR(r.result.normal_force_end, 2 * c.force, 0.1 * 2 * c.force);
  }
}

INSTANTIATE_TEST_SUITE_P(Subset, Pinch,
                         ::testing::Values(Case{"cube", 1.0, 2}, Case{"cube", 0.5, 2}, Case{"cube", 0.2, 10},
                                           Case{"cube", 0.2, 5}, Case{"cylinder", 0.5, 5},
                                           Case{"cylinder", 0.5, 2}, Case{"cylinder", 0.2, 10},
                                           Case{"cylinder", 0.05, 10}));

TEST(Pinch, CriticalForceIsNearCoulomb) {
  // The target: within 25 % of m g / (2 mu); the lift's acceleration alone predicts x1.09,
  // and holding below the static limit would mean friction beyond Coulomb.
  const double mu = 0.5, analytic = kPinchMass * 9.81 / (2 * mu);
  const double n = critical_pinch_force(gripper(), "cube", mu, 0.5 * analytic, 2.0 * analytic, 0.05 * analytic);
  EXPECT_GE(n / analytic, 0.95);
  EXPECT_LE(n / analytic, 1.25);
}

TEST(Pinch, SameSeedSameResult) {
  LiftOptions o;
  o.record_interval = 0.05;
  const PinchCase a = run_pinch_case(gripper(), "cube", 0.5, 3.0, o);
  const PinchCase b = run_pinch_case(gripper(), "cube", 0.5, 3.0, o);
  EXPECT_EQ(a.result.score, b.result.score);
  EXPECT_EQ(a.result.peak_slip_distance, b.result.peak_slip_distance);
  EXPECT_EQ(a.result.peak_slip_angle, b.result.peak_slip_angle);
  ASSERT_EQ(a.result.trace.size(), b.result.trace.size());
  for (std::size_t i = 0; i < a.result.trace.size(); ++i)
    EXPECT_EQ(a.result.trace[i].position, b.result.trace[i].position) << "sample " << i;
}

TEST(Pinch, ObjectRisesWithThePalmWhenHeld) {
  const PinchCase r = run_pinch_case(gripper(), "cube", 1.0, 10.0);
  ASSERT_EQ(r.result.score, 1.0) << r.result.message;
  EXPECT_NEAR(r.result.rise, LiftOptions{}.lift_height, 2e-3);
  EXPECT_LT(r.result.peak_slip_distance, LiftOptions{}.slip_distance);
  EXPECT_EQ(r.result.steps, static_cast<int>(std::lround(LiftOptions{}.total_time() / 1e-3)));
}

}  // namespace
}  // namespace tg::physics
