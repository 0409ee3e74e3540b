#pragma once
// Many ODE lift-and-shake tests from one spec: every run's grasp is executed (serially) in
// the scene its request and its lift options' `table` give, as `tactigrasp grasp` would
// execute it, then the lift tests run in forked children, `threads` at a time. Run i's ODE
// seed is seed + i unless the run gives one, so results do not depend on the thread count.
// Several ranks (ExperimentOptions::ranks) each execute every grasp (cheap) and share the
// lift tests still to run (the m-th with m mod N = rank); each finished lift goes to rank 0,
// which checkpoints it and alone returns the batch.
//
// Spec YAML (example: tests/physics/lift_batch_example.yaml): every key, its unit and
// default in docs/reference/lift-batch-spec.md (lift_batch_spec_schema()).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tactigrasp/core/schema.hpp"
#include "tactigrasp/experiments/options.hpp"
#include "tactigrasp/hand/hand_model.hpp"
#include "tactigrasp/physics/lift_test.hpp"
#include "tactigrasp/sim/grasp_request.hpp"

namespace tg::experiments {

struct LiftBatchRun {
  sim::GraspRequest grasp;   ///< on_table is ignored: options.table decides the scene
  physics::LiftOptions options;
  bool mu_given = false;     ///< false: mu is the object's friction
};

struct LiftBatchSpec {
  std::string hand;     ///< absolute after loading
  std::string catalog;  ///< absolute after loading
  std::uint64_t seed = 1;
  physics::LiftOptions options;  ///< every run's, before its own keys
  bool mu_given = false;         ///< options set mu (false: each object's friction)
  std::vector<LiftBatchRun> runs;
};

/// The spec file's keys (docs/reference/lift-batch-spec.md is generated from it).
const Schema<LiftBatchSpec>& lift_batch_spec_schema();

/// Reads a spec; errors name the file, line and field. `default_catalog` serves a spec
/// without `catalog`.
LiftBatchSpec load_lift_batch_spec(const std::string& path, const std::string& default_catalog,
                                  const std::vector<std::string>& overrides = {});

/// One executed run.
struct LiftBatchItem {
  std::string object, file;  ///< the object's name and mesh file
  double mass = 0, friction = 0;
  std::size_t triangles = 0;
  sim::AutograspResult grasp;
  physics::LiftOptions options;  ///< as run (mu resolved)
  bool executed = false;         ///< the grasp could be executed: a lift test ran
  physics::LiftResult lift;
};

struct LiftBatchResult {
  std::vector<LiftBatchItem> items;
  int lifted = 0;
  double mean_score = 0;  ///< over the executed runs
  physics::LiftTally tally;  ///< the executed runs' statuses and drops
};

/// Runs the batch with `hand` (the spec's). tg::Error names the run that failed to load.
/// Ranks other than 0 return an empty result. With a `checkpoint` path, rank 0 commits
/// each finished lift test to it (open_checkpoint: the settings line is the spec, then one
/// {"index", "lift"} line per lifted run) and a later call with the same spec reuses them,
/// running only the missing tests: a killed batch resumes. The results are the same.
LiftBatchResult run_lift_batch(const LiftBatchSpec& spec, const hand::HandModel& hand, const std::string& spec_path,
                               const ExperimentOptions& options = {}, const std::string& checkpoint = {});

/// Whether an autograsp result can be lifted (not missed, not in collision at the start).
bool liftable(const sim::AutograspResult& grasp);

/// The JSON of a grasp as `lift` and `lift-batch` print it: object and autograsp blocks.
nlohmann::json lift_grasp_json(const LiftBatchItem& item);
/// lift-batch's JSON: hand, spec, jobs, per run grasp, options, lift; lifted, mean_score.
nlohmann::json lift_batch_json(const LiftBatchResult& result, const std::string& hand, const std::string& spec_path,
                               int threads);
/// One CSV line per run.
void write_lift_batch_csv(const std::string& path, const LiftBatchResult& result);

}  // namespace tg::experiments
