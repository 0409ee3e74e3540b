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

/// The `distribution` key of a block that draws pose errors.
template <class S>
void pose_error_distribution_key(Schema<S>& schema, PoseErrorDistribution S::*distribution) {
  schema.choice("distribution", distribution,
                {{"uniform", PoseErrorDistribution::uniform}, {"gaussian", PoseErrorDistribution::gaussian}},
                "uniform over the ranges, or per axis a normal centred on its range with sigma a quarter of its width");
}

namespace detail {
// `[min, max]` of one pose-error axis in the key's unit.
template <double PoseError::*axis, class S>
void pose_error_axis_key(Schema<S>& schema, PoseErrorRange S::*range, const char* key, Unit u, const char* doc) {
  schema.custom(
      key, "[min, max]", u,
      [range](S& s, const YamlNode& n, double k) {
        const auto v = n.as_numbers(2);
        if (!(v[0] <= v[1])) n.fail("expected [min, max] with min <= max");
        (s.*range).lower.*axis = v[0] * k;
        (s.*range).upper.*axis = v[1] * k;
      },
      [range](const S& s, double k) {
        return std::vector<nlohmann::json>{schema_detail::person_unit_json((s.*range).lower.*axis / k),
                                           schema_detail::person_unit_json((s.*range).upper.*axis / k)};
      },
      doc);
}
}  // namespace detail

/// The six `[min, max]` keys of a pose-error range (x_mm, y_mm, z_mm, roll_deg, pitch_deg,
/// theta_deg; or in metres and radians) of a block that draws pose errors.
template <class S>
void pose_error_range_keys(Schema<S>& schema, PoseErrorRange S::*range) {
  detail::pose_error_axis_key<&PoseError::x>(schema, range, "x_mm", unit::mm,
                                             "object displacement along the world's x");
  detail::pose_error_axis_key<&PoseError::y>(schema, range, "y_mm", unit::mm,
                                             "object displacement along the world's y");
  detail::pose_error_axis_key<&PoseError::z>(schema, range, "z_mm", unit::mm,
                                             "object displacement along the world's z (table normal)");
  detail::pose_error_axis_key<&PoseError::roll>(schema, range, "roll_deg", unit::deg,
                                                "object rotation about the world's x");
  detail::pose_error_axis_key<&PoseError::pitch>(schema, range, "pitch_deg", unit::deg,
                                                 "object rotation about the world's y");
  detail::pose_error_axis_key<&PoseError::theta>(schema, range, "theta_deg", unit::deg,
                                                 "object rotation about the world's z");
}

/// The keys of a `robustness:` block (docs/reference/robustness.md is generated from it).
const Schema<RobustnessOptions>& robustness_schema();

/// The statistic of `values` (non-empty): their mean, or the q-quantile interpolated
/// linearly between the order statistics (position q (n - 1) in the sorted values, numpy's
/// default).
double robust_statistic(std::vector<double> values, const RobustnessOptions& options);

}  // namespace tg::sim
