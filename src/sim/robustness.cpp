#include "tactigrasp/sim/robustness.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "tactigrasp/core/error.hpp"

namespace tg::sim {

const char* to_string(RobustStatistic s) {
  switch (s) {
    case RobustStatistic::mean: return "mean";
    case RobustStatistic::quantile: return "quantile";
  }
  return "?";
}

void RobustnessOptions::validate() const {
  if (samples < 1) throw Error("robustness.samples: expected at least 1 pose error");
  if (!(quantile >= 0 && quantile <= 1)) throw Error("robustness.quantile: expected a value in [0, 1]");
  try {
    range.validate();
  } catch (const Error& e) {
    throw Error(std::string("robustness: ") + e.what());
  }
}

const Schema<RobustnessOptions>& robustness_schema() {
  static const Schema<RobustnessOptions> schema = [] {
    using O = RobustnessOptions;
    Schema<O> d("Robust quality",
                "A robust measure (robust_epsilon): the grasp executed again at N pose errors of the object, drawn "
                "once from `seed` (the same errors for every candidate), scored by the mean or a quantile of the "
                "measure over them.");
    d.field("samples", &O::samples, "pose errors N");
    pose_error_distribution_key(d, &O::distribution);
    d.choice("statistic", &O::statistic, {{"mean", RobustStatistic::mean}, {"quantile", RobustStatistic::quantile}},
             "how the N values are summarised");
    d.field("quantile", &O::quantile, unit::none, "q of the quantile statistic (linear between order statistics)");
    d.field("seed", &O::seed, "seed of the pose errors");
    pose_error_range_keys(d, &O::range);
    return d;
  }();
  return schema;
}

double robust_statistic(std::vector<double> values, const RobustnessOptions& o) {
  if (values.empty()) throw Error("robust statistic: no values");
  const double n = static_cast<double>(values.size());
  if (o.statistic == RobustStatistic::mean) return std::accumulate(values.begin(), values.end(), 0.0) / n;
  std::sort(values.begin(), values.end());
  const double h = o.quantile * (n - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace tg::sim
