#include "tactigrasp/quality/measure.hpp"

namespace tg::quality {

namespace {
// GraspIt!'s AutoGraspQualityEnergy: E = -(30 volume) - (100 epsilon).
constexpr double kGraspItEpsilonWeight = 100.0;
constexpr double kGraspItVolumeWeight = 30.0;
}  // namespace

Measure weighted_sum(double w_epsilon, double w_volume, std::string doc) {
  return {std::move(doc), w_volume != 0.0, 1.0,
          [w_epsilon, w_volume](const QualityResult& q) { return w_epsilon * q.epsilon + w_volume * q.volume; }};
}

MeasureRegistry MeasureRegistry::builtin() {
  MeasureRegistry r;
  r.add("epsilon", {"radius of the largest origin-centred ball in the wrench space", false, kGraspItEpsilonWeight,
                    [](const QualityResult& q) { return q.epsilon; }});
  r.add("volume", {"6-volume of the wrench space", true, kGraspItVolumeWeight,
                   [](const QualityResult& q) { return q.volume; }});
  r.add("graspit", weighted_sum(kGraspItEpsilonWeight, kGraspItVolumeWeight,
                                "GraspIt!'s autograsp quality: 100 epsilon + 30 volume"));
  r.add("robust_epsilon", {"epsilon's mean or quantile over sampled object pose errors (the planner's robustness "
                           "options)",
                           false, kGraspItEpsilonWeight, [](const QualityResult& q) { return q.epsilon; }, true});
  return r;
}

}  // namespace tg::quality
