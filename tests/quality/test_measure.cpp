// Quality measures by name against closed forms on cross-polytopes: the 12 wrenches
// ±a_i e_i span the polytope sum |x_i| / a_i <= 1, whose facets lie at distance
// 1 / sqrt(sum 1/a_i^2) from the origin and whose volume is 2^6 prod(a_i) / 6!.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/quality/measure.hpp"

using namespace tg::quality;

namespace {

WrenchSet cross_polytope(const Eigen::Matrix<double, 6, 1>& a) {
  WrenchSet w = WrenchSet::Zero(6, 12);
  for (int i = 0; i < 6; ++i) {
    w(i, 2 * i) = a[i];
    w(i, 2 * i + 1) = -a[i];
  }
  return w;
}

constexpr double kFactorial6 = 720.0;

}  // namespace

TEST(Measure, BuiltinMeasuresOnTheUnitCrossPolytope) {
  const QualityResult q = evaluate(cross_polytope(Eigen::Matrix<double, 6, 1>::Ones()));
  ASSERT_EQ(q.status, QualityStatus::ok) << q.message;
  const double eps = 1.0 / std::sqrt(6.0), vol = 64.0 / kFactorial6;
  const MeasureRegistry r = MeasureRegistry::builtin();
  EXPECT_NEAR(r.get("epsilon", "test").value(q), eps, 1e-12);
  EXPECT_NEAR(r.get("volume", "test").value(q), vol, 1e-12);
  EXPECT_NEAR(r.get("graspit", "test").value(q), 100.0 * eps + 30.0 * vol, 1e-10);
}

TEST(Measure, BuiltinMeasuresOnAStretchedCrossPolytope) {
  Eigen::Matrix<double, 6, 1> a;
  a << 1, 2, 3, 0.5, 1.5, 4;
  const QualityResult q = evaluate(cross_polytope(a));
  ASSERT_EQ(q.status, QualityStatus::ok) << q.message;
  const double eps = 1.0 / std::sqrt(a.cwiseInverse().squaredNorm()), vol = 64.0 * a.prod() / kFactorial6;
  const MeasureRegistry r = MeasureRegistry::builtin();
  EXPECT_NEAR(r.get("epsilon", "test").value(q), eps, 1e-12);
  EXPECT_NEAR(r.get("volume", "test").value(q), vol, 1e-10);
  EXPECT_NEAR(r.get("graspit", "test").value(q), 100.0 * eps + 30.0 * vol, 1e-9);
  EXPECT_NEAR(weighted_sum(2.0, -0.5, "").value(q), 2.0 * eps - 0.5 * vol, 1e-10);
}

TEST(Measure, WhatEachNeedsAndItsEnergyScale) {
  const MeasureRegistry r = MeasureRegistry::builtin();
  EXPECT_EQ(r.names(), (std::vector<std::string>{"epsilon", "graspit", "robust_epsilon", "volume"}));
  EXPECT_FALSE(r.get("epsilon", "test").needs_volume);
  EXPECT_TRUE(r.get("volume", "test").needs_volume);
  EXPECT_TRUE(r.get("graspit", "test").needs_volume);
  EXPECT_FALSE(weighted_sum(1.0, 0.0, "").needs_volume);
  // GraspIt!'s autograsp energy -(30 v + 100 eps): each term keeps its weight alone.
  EXPECT_EQ(r.get("epsilon", "test").energy_scale, 100.0);
  EXPECT_EQ(r.get("volume", "test").energy_scale, 30.0);
  EXPECT_EQ(r.get("graspit", "test").energy_scale, 1.0);
  // Robust epsilon is epsilon taken over pose errors, on epsilon's scale.
  EXPECT_TRUE(r.get("robust_epsilon", "test").over_pose_errors);
  EXPECT_FALSE(r.get("epsilon", "test").over_pose_errors);
  EXPECT_FALSE(r.get("robust_epsilon", "test").needs_volume);
  EXPECT_EQ(r.get("robust_epsilon", "test").energy_scale, 100.0);
  // Epsilon needs no volume: the epsilon-only evaluation gives the same value.
  QualityOptions fast;
  fast.epsilon_only = true;
  const WrenchSet w = cross_polytope(Eigen::Matrix<double, 6, 1>::Ones());
  EXPECT_EQ(r.get("epsilon", "test").value(evaluate(w, fast)), r.get("epsilon", "test").value(evaluate(w)));
}

TEST(Measure, UnknownNamesListTheRegisteredOnesAndCallersAddTheirOwn) {
  MeasureRegistry r = MeasureRegistry::builtin();
  try {
    r.get("ferrari", "ObjectiveOptions.measure");
    ADD_FAILURE() << "an unknown measure was accepted";
  } catch (const tg::Error& e) {
    EXPECT_STREQ(e.what(),
                 "ObjectiveOptions.measure: unknown quality measure 'ferrari' (registered: epsilon, graspit, robust_epsilon, volume)");
  }
  r.add("ferrari", {"epsilon squared", false, 1.0, [](const QualityResult& q) { return q.epsilon * q.epsilon; }});
  const QualityResult q = evaluate(cross_polytope(Eigen::Matrix<double, 6, 1>::Ones()));
  EXPECT_NEAR(r.get("ferrari", "test").value(q), 1.0 / 6.0, 1e-12);
  EXPECT_THROW(r.add("epsilon", weighted_sum(1.0, 0.0, "")), tg::Error);
}
