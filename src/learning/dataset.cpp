// Eq. 9's labels (dataset.hpp).
#include "tactigrasp/learning/dataset.hpp"

#include <cmath>

#include "tactigrasp/core/error.hpp"

namespace tg::learning {

void QualitySettings::validate() const {
  if (!(mu >= 0) || !std::isfinite(mu)) throw Error("quality.mu: expected a friction coefficient >= 0");
  if (!std::isfinite(epsilon_threshold)) throw Error("quality.epsilon_threshold: expected a number");
  if (!std::isfinite(volume_threshold)) throw Error("quality.volume_threshold: expected a number");
}

int stability_label(double epsilon, double volume, const QualitySettings& q) {
  return epsilon > q.epsilon_threshold && volume > q.volume_threshold ? 1 : -1;  // Eq. 9
}

const char* to_string(GraspSampler s) {
  switch (s) {
    case GraspSampler::random: return "random";
    case GraspSampler::planned: return "planned";
  }
  return "?";
}

GraspSampler grasp_sampler_from_string(const std::string& name, const std::string& field) {
  for (GraspSampler s : {GraspSampler::random, GraspSampler::planned})
    if (name == to_string(s)) return s;
  throw Error(field + ": '" + name + "' is not a grasp sampler (expected random or planned)");
}

}  // namespace tg::learning
