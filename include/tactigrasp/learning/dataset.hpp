#pragma once
// The grasp-stability dataset's records and labels (paper Sec. 5.1): a stored grasp, and
// Eq. 9's label from its quality. Generating a dataset is experiments/dataset.hpp; its
// SQLite file is learning/store.hpp.
#include <cstdint>
#include <string>
#include <vector>

#include "tactigrasp/quality/wrench_set.hpp"
#include "tactigrasp/sim/placement.hpp"
#include "tactigrasp/sim/pose_error.hpp"
#include "tactigrasp/sim/tactile.hpp"

namespace tg::learning {

struct QualitySettings {
  double mu = 1.0;                 ///< Sec. 5.1: rubber on wood
  quality::GwsType gws = quality::GwsType::l1;
  double epsilon_threshold = 0.07;  ///< Eq. 9
  double volume_threshold = 0.1;    ///< Eq. 9
  void validate() const;
};

/// Eq. 9: +1 (stable) iff epsilon > epsilon_threshold and volume > volume_threshold.
int stability_label(double epsilon, double volume, const QualitySettings& q = {});

/// Where a dataset grasp came from.
enum class GraspSampler {
  random,   ///< a palm pose and spread drawn around the object
  planned,  ///< a planner-made grasp executed on the object moved by a pose error
};
const char* to_string(GraspSampler s);
/// "random" or "planned"; tg::Error naming `field` otherwise.
GraspSampler grasp_sampler_from_string(const std::string& name, const std::string& field = "sampler");

/// One stored grasp.
struct GraspRecord {
  int object_id = -1;
  std::string object, family;
  int grasp_index = -1;  ///< 0.. among the object's accepted grasps
  int attempt = -1;      ///< index of the sample it came from (counted per sampler)
  GraspSampler sampler = GraspSampler::random;
  int planned_grasp = -1;  ///< planned: which of the object's planned grasps was perturbed; random: -1
  sim::GraspSpec start;    ///< palm start pose (object frame) and pre-shape, before the approach
  sim::PoseError pose_error;  ///< of the object when it was grasped (random: none)
  Pose T_object_palm = Pose::Identity();  ///< final palm pose (after the approach)
  Eigen::VectorXd dofs, joints;
  std::vector<double> frame;                  ///< one force per cell, N
  std::vector<sim::TactileContact> contacts;  ///< Eq. 1, palm frame
  int pads = 0;
  double epsilon = 0, volume = 0;
  int label = -1;
};

}  // namespace tg::learning
