// Pose errors for robust quality: uniform and Gaussian draws over a range, drawn once per
// item so that sets nest and 6-D keeps the 3-D draws; the statistic against a sort; the
// robustness block's keys.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/sim/pose_error.hpp"
#include "tactigrasp/sim/robustness.hpp"

using namespace tg;

TEST(PoseErrorSamples, UniformStayInRangeAndLargerSetsStartWithSmallerOnes) {
  sim::PoseErrorRange r;  // the paper's <x, y, theta>
  const auto big = sim::sample_pose_errors(r, sim::PoseErrorDistribution::uniform, 200, 7);
  const auto small = sim::sample_pose_errors(r, sim::PoseErrorDistribution::uniform, 20, 7);
  ASSERT_EQ(big.size(), 200u);
  double max_x = 0;
  for (const auto& e : big) {
    EXPECT_TRUE(e.x >= -0.03 && e.x <= 0.03 && e.y >= -0.03 && e.y <= 0.03);
    EXPECT_TRUE(std::abs(e.theta) <= deg_to_rad(20));
    EXPECT_EQ(e.z, 0.0);
    EXPECT_EQ(e.roll, 0.0);
    EXPECT_EQ(e.pitch, 0.0);
    max_x = std::max(max_x, std::abs(e.x));
  }
  EXPECT_GT(max_x, 0.025);  // spread over the range, not stuck near its middle
  for (std::size_t i = 0; i < small.size(); ++i) {
    EXPECT_EQ(small[i].x, big[i].x);
    EXPECT_EQ(small[i].theta, big[i].theta);
  }
  // Opening z, roll and pitch (6-D) keeps the <x, y, theta> draws.
  sim::PoseErrorRange r6 = r;
  r6.lower.z = -0.01, r6.upper.z = 0.01, r6.lower.roll = -0.1, r6.upper.roll = 0.1;
  const auto six = sim::sample_pose_errors(r6, sim::PoseErrorDistribution::uniform, 20, 7);
  for (std::size_t i = 0; i < six.size(); ++i) {
    EXPECT_EQ(six[i].x, small[i].x);
    EXPECT_EQ(six[i].y, small[i].y);
    EXPECT_EQ(six[i].theta, small[i].theta);
    EXPECT_NE(six[i].z, 0.0);
  }
  EXPECT_NE(sim::sample_pose_errors(r, sim::PoseErrorDistribution::uniform, 1, 8)[0].x, big[0].x);
}

TEST(PoseErrorSamples, GaussianHasTheRangesMiddleAndAQuarterOfItsWidth) {
  sim::PoseErrorRange r;
  r.lower.x = 0.0, r.upper.x = 0.04;  // mean 0.02, sigma 0.01
  const int n = 4000;
  const auto s = sim::sample_pose_errors(r, sim::PoseErrorDistribution::gaussian, n, 3);
  double mean = 0, sq = 0;
  for (const auto& e : s) mean += e.x / n;
  for (const auto& e : s) sq += (e.x - mean) * (e.x - mean) / (n - 1);
  // Standard errors: sigma / sqrt(n) = 1.6e-4 for the mean, about 1.1 % for sigma.
  EXPECT_NEAR(mean, 0.02, 6e-4);
  EXPECT_NEAR(std::sqrt(sq), 0.01, 5e-4);
}

TEST(RobustStatistic, MeanAndQuantileMatchASort) {
  Rng rng(11);
  std::vector<double> v(9);
  for (double& x : v) x = rng.uniform();
  sim::RobustnessOptions o;
  EXPECT_DOUBLE_EQ(sim::robust_statistic(v, o), std::accumulate(v.begin(), v.end(), 0.0) / 9);
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  o.statistic = sim::RobustStatistic::quantile;
  o.quantile = 0;
  EXPECT_EQ(sim::robust_statistic(v, o), sorted.front());
  o.quantile = 1;
  EXPECT_EQ(sim::robust_statistic(v, o), sorted.back());
  o.quantile = 0.25;  // position 2 of 0..8: an order statistic
  EXPECT_EQ(sim::robust_statistic(v, o), sorted[2]);
  o.quantile = 0.1;   // position 0.8: between the two smallest
  EXPECT_DOUBLE_EQ(sim::robust_statistic(v, o), 0.2 * sorted[0] + 0.8 * sorted[1]);
}

TEST(RobustnessOptions, TheBlocksKeysReadInTheirUnitsAndBadValuesNameTheField) {
  const auto& schema = sim::robustness_schema();
  sim::RobustnessOptions s;
  schema.set(s, "statistic=quantile");
  schema.set(s, "theta_deg=[-5, 5]");
  schema.set(s, "x_mm=[-10, 20]");
  EXPECT_EQ(s.statistic, sim::RobustStatistic::quantile);
  EXPECT_DOUBLE_EQ(s.range.upper.theta, deg_to_rad(5));
  EXPECT_DOUBLE_EQ(s.range.lower.x, -0.01);
  EXPECT_DOUBLE_EQ(s.range.upper.x, 0.02);
  EXPECT_THROW(schema.set(s, "statistic=median"), Error);
  try {
    schema.set(s, "y_mm=[10, -10]");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("y_mm"), std::string::npos) << e.what();
  }
  sim::RobustnessOptions si;  // the SI spelling of the same key
  schema.set(si, "x=[-0.01, 0.02]");
  EXPECT_EQ(si.range.lower.x, s.range.lower.x);
  EXPECT_EQ(si.range.upper.x, s.range.upper.x);
  schema.set(si, "quantile=1.5");
  try {
    si.validate();
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("robustness.quantile"), std::string::npos) << e.what();
  }
}
