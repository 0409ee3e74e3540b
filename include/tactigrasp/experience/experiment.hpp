#pragma once
// The paper's simulation experiment of hand adjustment (Sec. 5.2.3, Figs. 13 and 14): per
// object, random pose errors drawn uniformly over the uncertainty space are injected into
// the object, the object's stable grasp is executed (the "initial grasp"), then
// consecutive adjustments (Algorithm 1, applied as in Sec. 4.6) follow. After each step:
// the Eq. 6 distance to the nearest stable grasp and the grasp quality.
//
// Spec YAML (problems/paper/simulation.yaml; all optional, defaults shown):
//   experience_spec: experience.yaml   # the database's spec (relative to this file)
//   seed: 1
//   trials: 110                        # pose errors per object
//   steps: 5                           # adjustments after the initial grasp
//   scope: object                      # query the object's own stable grasps, or: all
//   stable_epsilon: 0.1                # Fig. 14: a grasp counts as stable above this
//   stop_when_close: true              # decision close_enough: keep the grasp
//   stop_when_stable: false            # true: an oracle for the pipeline's stability estimator
//                                      # (Fig. 2): a grasp with epsilon > stable_epsilon is kept
//   spread_errors: false               # also draw a spread error (the paper's pose errors
//                                      # are <x, y, theta> only; the database's spread axis)
//   adjust: {k: 20, local: 5, t1: 0.010, t2: 0.030}
//   execution: {standoff: 0.05, max_backoff: 0.25}
#include <cstdint>
#include <string>
#include <vector>

#include "tactigrasp/experience/database.hpp"

namespace tg::experience {

struct SimulationSpec {
  std::string experience_spec;  ///< absolute after loading (empty: none given)
  std::uint64_t seed = 1;
  int trials = 110;
  int steps = 5;
  bool all_objects = false;  ///< scope: all (false: the object's own stable grasps)
  double stable_epsilon = 0.1;
  bool stop_when_close = true;
  bool stop_when_stable = false;
  bool spread_errors = false;
  AdjustOptions adjust;
  sim::AdjustmentOptions execution;
  void validate() const;  ///< throws tg::Error naming the field
};

/// Reads a simulation spec; errors name the file, field and line.
SimulationSpec load_simulation_spec(const std::string& path);

struct TrialStep {
  double epsilon = 0;       ///< point contacts, the database's quality settings
  double distance = 0;      ///< Eq. 6 to the nearest stable grasp (empty_distance: no contact)
  Decision decision = Decision::adjust;  ///< of the query on this grasp
  std::string status;       ///< what happened at this step: initial, adjusted, kept_close, kept_stable,
                            ///< kept_identity (no entry closer than its stable grasp, or no
                            ///< tactile contact), kept_blocked (the adjustment's start overlapped)
  int contacts = 0;         ///< tactile contacts
};

struct Trial {
  int object = 0;           ///< index into ExperimentResult::objects
  int trial = 0;
  Perturbation error;
  std::vector<TrialStep> steps;  ///< steps + 1: index 0 = the initial grasp
};

struct StepSummary {
  std::vector<double> fraction_stable;  ///< per step
  std::vector<double> mean_distance;    ///< per step, over the grasps with contacts
  std::vector<int> no_contact;          ///< per step: grasps without tactile contact
  std::vector<std::map<std::string, int>> decisions;  ///< per step
  std::vector<std::map<std::string, int>> statuses;   ///< per step
};

struct ExperimentResult {
  std::vector<std::string> objects;
  std::vector<Trial> trials;            ///< object-major
  std::vector<StepSummary> per_object;
  StepSummary overall;
  double seconds = 0;
};

struct ExperimentOptions {
  int threads = 0;          ///< OpenMP threads; 0: default
  bool progress = true;
  int trials_override = 0;  ///< > 0: replaces spec.trials (--trials)
  std::uint64_t seed_override = 0;  ///< > 0: replaces spec.seed (--seed)
};

/// Runs the experiment on the database's objects. Trial t of object o draws its pose
/// error from Rng::for_item(seed, o * 2^32 + t): results do not depend on the thread count.
ExperimentResult run_adjust_experiment(const SimulationSpec& spec, const ExperienceData& data,
                                       const hand::HandModel& hand, const std::string& catalog,
                                       const ExperimentOptions& options = {});

/// Per-step summary of trials (fractions over all of them).
StepSummary summarise(const std::vector<const Trial*>& trials, int steps, double stable_epsilon,
                      double empty_distance);

}  // namespace tg::experience
