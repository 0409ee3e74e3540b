#pragma once
// The paper's real-robot experiment (Sec. 5.2.4, Table 4, Fig. 18) in simulation: per
// object, pose errors drawn uniformly over the uncertainty space (the database's; the
// spread error is not drawn) are injected into the object standing on the table; each is
// run twice, through the pipeline (mode `mode`, default full) and through the baseline
// (default conventional: execute, lift), then scored by the ODE lift-and-shake test.
//
// Problem YAML (problems/paper/pipeline.yaml; all optional, defaults shown; every key in
// docs/reference/closed-loop-problem.md):
//   experience_spec: experience.yaml   # the database's spec (relative to this file)
//   stability_model: ../../models/stability   # the classifier folder (relative to this file)
//   seed: 1
//   trials: 10                         # pose errors per object
//   objects: []                        # subset of the database's objects (empty: all)
//   mode: full                         # full | ground_truth | experience_only | exploration_only
//   baseline: conventional             # the same modes; conventional: no adjustment
//   max_adjustments: 10
//   give_up_lift: none
//   adjust: {k: 20, local: 5, t1: 0.010, t2: 0.030}
//   execution: {standoff: 0.05, max_backoff: 0.25}
//   lift: {squeeze_torque: 1.0, shake_deg: 60}
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tactigrasp/core/schema.hpp"
#include "tactigrasp/experiments/options.hpp"
#include "tactigrasp/pipeline/pipeline.hpp"

namespace tg::experiments {

struct ClosedLoopSpec {
  std::string experience_spec;  ///< absolute after loading (empty: none)
  std::string stability_model;  ///< absolute after loading (empty: none)
  std::uint64_t seed = 1;
  int trials = 10;
  /// Pose errors are the database space's draws times this (0: none; 2: twice its range),
  /// for scores against the size of the error.
  double error_scale = 1;
  std::vector<std::string> objects;
  pipeline::Mode baseline = pipeline::Mode::conventional;
  pipeline::PipelineOptions options;      ///< options.mode: the pipeline's mode
  void validate() const;        ///< throws tg::Error naming the field
};

/// The problem file's keys (docs/reference/closed-loop-problem.md is generated from it).
const Schema<ClosedLoopSpec>& closed_loop_spec_schema();
/// Reads a problem, then applies `overrides` ("key=value", Schema::set); errors name the
/// file (or --set), field and line.
ClosedLoopSpec load_closed_loop_spec(const std::string& path, const std::vector<std::string>& overrides = {});

struct ClosedLoopTrial {
  int object = 0;  ///< index into ClosedLoopResult::objects
  int trial = 0;
  sim::PoseError error;
  std::uint64_t lift_seed = 0;  ///< ODE's seed, the same for both runs
  pipeline::TrialResult with;     ///< the pipeline (spec.options.mode)
  pipeline::TrialResult without;  ///< the baseline
};

/// Table 4's columns and Fig. 18's comparison for a set of trials.
struct ClosedLoopSummary {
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
  /// Lift tests stopped out of physical bounds (LiftStatus::unstable_simulation, score 0).
  int unstable_lifts = 0, baseline_unstable_lifts = 0;
  std::vector<double> stage_seconds;  ///< mean per pipeline trial, by State
  double mean_seconds = 0, baseline_mean_seconds = 0;  ///< wall time per trial
  std::vector<int> adjustment_histogram;  ///< trials by adjustments (0 .. max_adjustments)
  /// Trials by pipeline::LossReason (index 0, none: held), with and without adjustment.
  std::vector<int> losses, baseline_losses;
};

struct ClosedLoopResult {
  std::vector<std::string> objects;
  std::vector<ClosedLoopTrial> trials;  ///< object-major
  std::vector<ClosedLoopSummary> per_object;
  ClosedLoopSummary overall;
  double seconds = 0;
};

/// Runs the experiment on `data`'s objects (or spec.objects) with their first stable
/// grasp as the planned grasp and their own stable grasps as the experience. Trial t of
/// the object with database id o draws its pose error and ODE seed from
/// Rng::for_item(seed, o * 2^32 + t), and both of its runs use them: results do not depend
/// on the thread count or on which objects are run.
/// `model` may be null when neither mode needs it.
/// `checkpoint`: a JSON-lines file, a first line with the settings, then one line per
/// finished run (object, trial, which run, the TrialResult). Present: its runs are reused
/// and only the missing ones computed (a checkpoint of other settings: tg::Error). Empty:
/// none. Several ranks (options.ranks): the k-th missing run is computed by rank k mod N, which
/// sends its checkpoint line to rank 0; rank 0 alone reads and writes the checkpoint and
/// reads the other ranks' results from their lines as a resumed run does. The other ranks
/// return an empty result.
ClosedLoopResult run_closed_loop(const ClosedLoopSpec& spec, const experience::ExperienceData& data,
                                 const hand::HandModel& hand, const std::string& catalog,
                                 const learning::StabilityModel* model, const ExperimentOptions& options = {},
                                 const std::string& checkpoint = "");

/// One trial of run_closed_loop run again, with the hand recorded at every state (for the
/// viewer: the trace's numbers do not say where the hand was). The same spec, database and
/// model give the same trace, as every trial's error and seed come from (seed, object, trial).
struct ReplayRequest {
  std::string object;            ///< a catalog name among the run's objects
  int trial = 0;                 ///< 0 .. trials - 1
  bool baseline = false;         ///< the baseline's run of the trial instead of the pipeline's
  double record_interval = 0.02; ///< s between the lift's recorded samples (0: none)
  ExperimentOptions options;     ///< trials and seed overrides, as the run had them
};
struct ClosedLoopReplay {
  std::shared_ptr<const hand::HandModel> hand;  ///< set when the replay owns the hand (replay_closed_loop_problem)
  std::string object;
  int trial = 0;
  bool baseline = false;
  sim::PoseError error;
  std::uint64_t lift_seed = 0;
  sim::Scene scene;                   ///< the object at its true pose in the trial
  pipeline::TrialResult result;
  pipeline::TrialRecording recording;
};
/// Throws tg::Error for an object or trial the run does not have.
ClosedLoopReplay replay_closed_loop_trial(const ClosedLoopSpec& spec, const experience::ExperienceData& data,
                                          const hand::HandModel& hand, const std::string& catalog,
                                          const learning::StabilityModel* model, const ReplayRequest& request);

ClosedLoopSummary summarise_closed_loop(const std::vector<const ClosedLoopTrial*>& trials, int max_adjustments);

// ---- files and report --------------------------------------------------------------

/// Table 4 of the paper (real robot, with adjustment) for one object.
struct PaperRow {
  double adjustments = 0, score = 0;
};
/// The paper's row for a catalog object, if Table 4 has one.
std::optional<PaperRow> paper_table4(const std::string& object);

/// What a run's files say about where its inputs came from.
struct ClosedLoopProvenance {
  std::string problem;   ///< the problem file
  std::string database;  ///< the experience database
  std::string model;     ///< the classifier folder; empty: none
};

/// Table 4's columns next to the paper's, one row per object and the overall row
/// (Markdown; what `tactigrasp run` prints).
std::string closed_loop_table(const ClosedLoopResult& result);

/// Writes OUT/results.json (every key of the spec under "settings", and the summaries),
/// OUT/trials.csv (one row per trial) and OUT/traces.csv (every state of both runs of
/// every trial); returns results.json's content plus a "files" block naming them and
/// OUT/REPORT.md. `spec` is the spec as run (overrides applied).
nlohmann::json write_closed_loop_files(const std::string& out, const ClosedLoopSpec& spec,
                                       const ClosedLoopResult& result, const ClosedLoopProvenance& provenance);

/// Writes the Markdown report (tables, time per stage; the plots if `plots`).
void write_closed_loop_report(const std::string& path, const ClosedLoopSpec& spec, const ClosedLoopResult& result,
                              const ClosedLoopProvenance& provenance, bool plots);

}  // namespace tg::experiments
