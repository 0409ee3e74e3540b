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

namespace {

// `[min, max]` of one pose-error axis in the key's unit.
template <double PoseError::*axis>
void range_field(Schema<RobustnessOptions>& d, const char* key, Unit u, const char* doc) {
  d.custom(
      key, "[min, max]", u,
      [](RobustnessOptions& o, const YamlNode& n, double k) {
        const auto v = n.as_numbers(2);
        if (!(v[0] <= v[1])) n.fail("expected [min, max] with min <= max");
        o.range.lower.*axis = v[0] * k;
        o.range.upper.*axis = v[1] * k;
      },
      [](const RobustnessOptions& o, double k) {
        return std::vector<nlohmann::json>{schema_detail::person_unit_json(o.range.lower.*axis / k),
                                           schema_detail::person_unit_json(o.range.upper.*axis / k)};
      },
      doc);
}

}  // namespace

const Schema<RobustnessOptions>& robustness_schema() {
  static const Schema<RobustnessOptions> schema = [] {
    using O = RobustnessOptions;
    Schema<O> d("Robust quality",
                "A robust measure (robust_epsilon): the grasp executed again at N pose errors of the object, drawn "
                "once from `seed` (the same errors for every candidate), scored by the mean or a quantile of the "
                "measure over them.");
    d.field("samples", &O::samples, "pose errors N");
    d.choice("distribution", &O::distribution,
             {{"uniform", PoseErrorDistribution::uniform}, {"gaussian", PoseErrorDistribution::gaussian}},
             "uniform over the ranges, or per axis a normal centred on its range with sigma a quarter of its width");
    d.choice("statistic", &O::statistic, {{"mean", RobustStatistic::mean}, {"quantile", RobustStatistic::quantile}},
             "how the N values are summarised");
    d.field("quantile", &O::quantile, unit::none, "q of the quantile statistic (linear between order statistics)");
    d.field("seed", &O::seed, "seed of the pose errors");
    range_field<&PoseError::x>(d, "x_mm", unit::mm, "object displacement along the world's x");
    range_field<&PoseError::y>(d, "y_mm", unit::mm, "object displacement along the world's y");
    range_field<&PoseError::z>(d, "z_mm", unit::mm, "object displacement along the world's z (table normal)");
    range_field<&PoseError::roll>(d, "roll_deg", unit::deg, "object rotation about the world's x");
    range_field<&PoseError::pitch>(d, "pitch_deg", unit::deg, "object rotation about the world's y");
    range_field<&PoseError::theta>(d, "theta_deg", unit::deg, "object rotation about the world's z");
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
