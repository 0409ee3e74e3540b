#pragma once
// The paper's real-robot experiment (Sec. 5.2.4, Table 4, Fig. 18) in simulation: per
// object, pose errors drawn uniformly over the uncertainty space (the database's; the
// spread error is not drawn) are injected into the object standing on the table; each is
// run twice, through the pipeline (mode `mode`, default full) and through the baseline
// (default conventional: execute, lift), then scored by the ODE lift-and-shake test.
//
// Problem YAML (problems/paper/pipeline.yaml; all optional, defaults shown):
//   experience_spec: experience.yaml   # the database's spec (relative to this file)
//   stability_model: ../../models/stability   # the classifier folder (relative to this file)
//   seed: 1
//   trials: 10                         # pose errors per object
//   objects: []                        # subset of the database's objects (empty: all)
//   mode: full                         # full | ground_truth | experience_only | exploration_only
//   baseline: conventional             # the same modes; conventional: no adjustment
//   max_adjustments: 10
//   lift_on_give_up: false
//   adjust: {k: 20, local: 5, t1: 0.010, t2: 0.030}
//   execution: {standoff: 0.05, max_backoff: 0.25}
//   lift: {squeeze_torque: 1.0, shake_deg: 60}
#include <cstdint>
#include <string>
#include <vector>

#include "tactigrasp/pipeline/pipeline.hpp"

namespace tg::pipeline {

struct RunSpec {
  std::string experience_spec;  ///< absolute after loading (empty: none)
  std::string stability_model;  ///< absolute after loading (empty: none)
  std::uint64_t seed = 1;
  int trials = 10;
  std::vector<std::string> objects;
  Mode baseline = Mode::conventional;
  PipelineOptions options;      ///< options.mode: the pipeline's mode
  void validate() const;        ///< throws tg::Error naming the field
};

/// Reads a problem; errors name the file, field and line.
RunSpec load_run_spec(const std::string& path);

struct RunTrial {
  int object = 0;  ///< index into RunResult::objects
  int trial = 0;
  sim::PoseError error;
  std::uint64_t lift_seed = 0;  ///< ODE's seed, the same for both runs
  TrialResult with;     ///< the pipeline (spec.options.mode)
  TrialResult without;  ///< the baseline
};

/// Table 4's columns and Fig. 18's comparison for a set of trials.
struct Summary {
  int grasps = 0;
  double mean_adjustments = 0;
  int lift_ups = 0;                   ///< pipeline trials that lifted
  int baseline_lift_ups = 0;
  double score_with_adjustment = 0;   ///< mean score, 0 for trials not lifted
  double score_without_adjustment = 0;
  /// 95 % half-widths (normal approximation, 1.96 s / sqrt(n)); NaN when grasps < 30.
  double ci_with = 0, ci_without = 0, ci_difference = 0;
  int explorations = 0;               ///< trials with at least one exploration
  int gave_up = 0;
  std::vector<double> stage_seconds;  ///< mean per pipeline trial, by State
  double mean_seconds = 0, baseline_mean_seconds = 0;  ///< wall time per trial
  std::vector<int> adjustment_histogram;  ///< trials by adjustments (0 .. max_adjustments)
};

struct RunResult {
  std::vector<std::string> objects;
  std::vector<RunTrial> trials;  ///< object-major
  std::vector<Summary> per_object;
  Summary overall;
  double seconds = 0;
};

struct RunOptions {
  int threads = 0;                  ///< OpenMP threads; 0: the default
  bool progress = true;             ///< tg::Progress on stderr
  int trials_override = 0;          ///< > 0 replaces spec.trials
  std::uint64_t seed_override = 0;  ///< > 0 replaces spec.seed
  /// JSON lines: a first line with the settings, then one line per finished run (object,
  /// trial, which run, the TrialResult). Present: its runs are reused and only the missing
  /// ones computed (a checkpoint of other settings: tg::Error). Empty: none.
  std::string checkpoint;
};

/// Runs the experiment on `data`'s objects (or spec.objects) with their first stable
/// grasp as the planned grasp and their own stable grasps as the experience. Trial t of
/// the object with database id o draws its pose error and ODE seed from
/// Rng::for_item(seed, o * 2^32 + t), and both of its runs use them: results do not depend
/// on the thread count or on which objects are run.
/// `model` may be null when neither mode needs it.
RunResult run_experiment(const RunSpec& spec, const experience::ExperienceData& data, const hand::HandModel& hand,
                         const std::string& catalog, const learning::StabilityModel* model,
                         const RunOptions& options = {});

Summary summarise(const std::vector<const RunTrial*>& trials, int max_adjustments);

}  // namespace tg::pipeline
