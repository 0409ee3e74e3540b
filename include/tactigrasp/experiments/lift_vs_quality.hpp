#pragma once
// Does static grasp quality predict the dynamic lift test? (The paper's Sec. 5.2.4 scores
// with the lift because epsilon and volume alone mislead.) Grasps on the paper's five
// objects standing on a table: random approach directions over the upper hemisphere (sides
// included), rolls and spreads; each grasp is executed (sim::execute_grasp), scored
// statically (point contacts, mu 1, L1 GWS, 8 cone edges: epsilon and volume) and lifted
// (physics::run_lift_test_isolated, ODE).
#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tactigrasp/experiments/options.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/physics/lift_test.hpp"
#include "tactigrasp/quality/quality.hpp"
#include "tactigrasp/sim/autograsp.hpp"

namespace tg::experiments {

struct LiftVsQualitySpec {
  std::vector<std::string> objects{"snapple_bottle", "box", "detergent_bottle", "cup", "rock"};
  int grasps = 500;               ///< round-robin over the objects
  std::uint64_t seed = 1;         ///< grasp sampling; lift test k uses ODE seed seed + k
  double epsilon_threshold = 0.07;  ///< predicted good: epsilon above this ...
  double volume_threshold = 0.1;    ///< ... and volume above this (Eq. 9)
  void validate() const;          ///< throws tg::Error naming the field
};

struct LiftVsQualitySample {
  int object = 0;                  ///< index into spec.objects
  Vec3 direction = Vec3::UnitZ();  ///< object frame, from the centre of mass toward the palm
  double roll = 0, spread = 0;     ///< rad (spread: 0 for a hand without a spread DOF)
  sim::AutograspResult grasp;
  std::size_t contacts = 0;        ///< on the object
  quality::QualityResult grasp_quality;
  physics::LiftResult lift;
};

struct LiftVsQualityResult {
  std::vector<LiftVsQualitySample> samples;
  std::map<std::string, int> skipped;  ///< candidates not executable, by reason
  /// Static prediction against the lift (score >= 0.5).
  int predicted_and_lifted = 0, predicted_not_lifted = 0, not_predicted_lifted = 0, not_predicted_not_lifted = 0;
  double agreement = 0;
};

/// Runs the experiment with `hand` (a hand with a spread DOF also draws the spread);
/// options.threads lift tests at
/// once in forked processes (0: the cores). Several ranks (options.ranks) each execute every
/// grasp and lift k mod N of them; rank 0 gathers the lifts, the others return an empty
/// result. Results do not depend on the thread or rank count.
LiftVsQualityResult run_lift_vs_quality(const LiftVsQualitySpec& spec, const hand::HandModel& hand,
                                        const std::string& catalog, const ExperimentOptions& options = {});

/// Writes OUT/lift_vs_quality.csv (one row per grasp) and returns the JSON summary
/// (confusion, by score, by object; `threads` as run).
nlohmann::json write_lift_vs_quality_files(const std::string& out, const LiftVsQualitySpec& spec,
                                           const hand::HandModel& hand, const LiftVsQualityResult& result,
                                           int threads);

}  // namespace tg::experiments
