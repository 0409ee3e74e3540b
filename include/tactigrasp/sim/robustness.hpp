#pragma once
// A grasp's quality in expectation over pose error (as Dex-Net's robust quality): the grasp,
// planned on the nominal object, is executed again on the object displaced by each of N
// pose errors, and the measure's values are summarised by their mean or a quantile. The N
// errors are drawn once from a fixed seed (common random numbers): every candidate grasp
// meets the same errors, so the planner sees a deterministic function. A measure is robust
// when the registry marks it so (quality::Measure::over_pose_errors, e.g. robust_epsilon);
// these options then apply (planning::ObjectiveOptions::robustness, the experience spec's
// planner block).
#include <cstdint>
#include <vector>

#include "tactigrasp/core/schema.hpp"
#include "tactigrasp/sim/pose_error.hpp"

namespace tg::sim {

enum class RobustStatistic { mean, quantile };
const char* to_string(RobustStatistic s);

struct RobustnessOptions {
  int samples = 16;  ///< pose errors N
  PoseErrorDistribution distribution = PoseErrorDistribution::uniform;
  PoseErrorRange range;  ///< default: the paper's <x, y, theta> space
  RobustStatistic statistic = RobustStatistic::mean;
  double quantile = 0.25;  ///< with statistic quantile: q in [0, 1]
  std::uint64_t seed = 1;  ///< of the pose errors
  void validate() const;   ///< throws tg::Error naming the field
};

/// The keys of a `robustness:` block (docs/reference/robustness.md is generated from it).
const Schema<RobustnessOptions>& robustness_schema();

/// The statistic of `values` (non-empty): their mean, or the q-quantile interpolated
/// linearly between the order statistics (position q (n - 1) in the sorted values, numpy's
/// default).
double robust_statistic(std::vector<double> values, const RobustnessOptions& options);

}  // namespace tg::sim
