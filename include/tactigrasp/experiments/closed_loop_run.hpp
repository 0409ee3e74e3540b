#pragma once
// `tactigrasp run PROBLEM` as one call: the problem file with its overrides, its experience
// database (ensure_experience_db: OUT/experience.sqlite built when missing), its stability
// classifier, run_closed_loop with a checkpoint in OUT (an interrupted run resumes), the
// result files and REPORT.md (with the plots when asked). The command line and the Python
// bindings both call it.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tactigrasp/experiments/closed_loop.hpp"
#include "tactigrasp/experiments/options.hpp"

namespace tg::experiments {

struct ClosedLoopRunRequest {
  std::string problem;            ///< problem YAML (problems/paper/pipeline.yaml)
  std::vector<std::string> sets;  ///< key=value overrides of the problem, in order
  std::string out;                ///< output folder (created)
  std::string db;                 ///< experience database; empty: OUT/experience.sqlite
  std::string model;              ///< classifier folder; empty: the problem's, else `default_model`
  std::string default_hand, default_catalog, default_model;  ///< the shipped ones, when nothing names others
  std::string command = "run";    ///< in messages
  ExperimentOptions options;      ///< threads, progress, trials and seed overrides
  /// OUT/checkpoint.jsonl is reused only when written by the same build: a fingerprint
  /// of the program (OUT/checkpoint.build); `fresh` ignores it in any case.
  std::string build_id;
  bool fresh = false;
  bool plots = true;              ///< the PNG plots of the report (bench/plot_pipeline.py)
  void validate() const;          ///< throws tg::Error naming the field
};

struct ClosedLoopRun {
  ClosedLoopSpec spec;        ///< as run (overrides applied)
  ClosedLoopResult result;
  nlohmann::json results;     ///< results.json's content and its "files" block
  std::string report;         ///< OUT/REPORT.md
  bool plots = false;         ///< the plots were written
  std::string plot_command;   ///< the plot script's command line (or why it could not run)
};

/// Runs the request; throws tg::Error for bad files or options (naming them).
ClosedLoopRun run_closed_loop_problem(const ClosedLoopRunRequest& request);

/// One trial of the run `request` made (its problem, overrides, database: `db`, else
/// OUT/experience.sqlite, which must exist; its classifier), replayed with the hand
/// recorded (replay_closed_loop_trial). The replay owns the hand its scene points to.
ClosedLoopReplay replay_closed_loop_problem(const ClosedLoopRunRequest& request, const ReplayRequest& trial);

}  // namespace tg::experiments
