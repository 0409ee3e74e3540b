#pragma once
// Grasp quality measures by name: a scalar, larger is better, computed from an evaluated
// wrench space (QualityResult). The built-in registry holds epsilon, volume, GraspIt!'s
// weighted sum and robust epsilon; callers add their own to a copy and pass it where
// measures are chosen by name (planning::Objective).
#include <functional>
#include <string>

#include "tactigrasp/core/registry.hpp"
#include "tactigrasp/quality/quality.hpp"

namespace tg::quality {

struct Measure {
  std::string doc;            ///< one line: what it measures
  /// Needs the whole hull: evaluate with QualityOptions::epsilon_only = false.
  bool needs_volume = false;
  /// Search energies weigh the measure by this, E = -energy_scale * value, to bring it to
  /// the scale of GraspIt!'s contact energy (millimetres); GraspIt!'s autograsp energy
  /// weighs epsilon by 100 and volume by 30.
  double energy_scale = 1.0;
  std::function<double(const QualityResult&)> value;
  /// A robust measure: the planner executes the grasp again at sampled pose errors of the
  /// object, takes value() of each and scores their mean or a quantile
  /// (sim::RobustnessOptions). The quality module only computes value().
  bool over_pose_errors = false;
};

/// w_epsilon * epsilon + w_volume * volume (needs the volume unless w_volume is 0).
Measure weighted_sum(double w_epsilon, double w_volume, std::string doc);

class MeasureRegistry : public Registry<Measure> {
 public:
  MeasureRegistry() : Registry("quality measure") {}
  /// "epsilon" (Ferrari & Canny's largest ball), "volume" (of the wrench space),
  /// "graspit" (GraspIt!'s autograsp quality, 100 epsilon + 30 volume) and
  /// "robust_epsilon" (epsilon over pose errors, energy scale 100 as epsilon's).
  static MeasureRegistry builtin();
};

}  // namespace tg::quality
