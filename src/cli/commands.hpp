#pragma once
// Each module's subcommands register themselves on the CLI11 app here; main.cpp calls
// these in order. Handlers print JSON/text on stdout and throw tg::Error for bad input.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/experiments/closed_loop_run.hpp"

namespace tg::cli {

/// `--set KEY=VALUE` (repeatable): any key of the problem-file format `format` (its
/// reference page: tactigrasp schema FORMAT), applied after the file is read.
inline void add_set_option(CLI::App& cmd, std::vector<std::string>& sets, const std::string& format) {
  cmd.add_option("--set", sets,
                 "Override a key of the problem file, dotted into blocks, e.g. --set seed=2 (repeatable; keys: "
                 "tactigrasp schema " + format + ")")
      ->allow_extra_args(false);
}

/// A flag that was renamed: giving it fails naming the new one (hidden from --help).
inline void renamed_flag(CLI::App& cmd, const std::string& old_flag, const std::string& now) {
  cmd.add_option(old_flag)->group("")->each([old_flag, now](const std::string&) {
    throw Error(old_flag + " is now " + now);
  });
}

/// The whole command line: every command below, the --help-all flag and the footer
/// (main.cpp).
/// The closed-loop run a command line names (`run`, `view trial`): its problem, `--set`s,
/// output folder, database, classifier and trial/seed overrides (0: the problem's), with
/// the shipped hand, catalog and classifier as defaults. Defined in cmd_run.cpp.
experiments::ClosedLoopRunRequest closed_loop_run_request(const std::string& problem,
                                                          const std::vector<std::string>& sets,
                                                          const std::string& out, const std::string& db,
                                                          const std::string& model, int trials, std::uint64_t seed);

/// A fingerprint of this executable: checkpointed work is only reused by the build that
/// computed it (tg::claim_checkpoint). Defined in cmd_run.cpp.
std::string build_fingerprint();

void add_all_commands(CLI::App& app);

void add_hand_commands(CLI::App& app);
void add_objects_commands(CLI::App& app);
void add_grasp_commands(CLI::App& app);     // grasp, demo
void add_quality_commands(CLI::App& app);   // wrench-quality, quality
void add_lift_commands(CLI::App& app);      // lift
void add_experiment_commands(CLI::App& app);  // experiment lift-vs-quality
void add_plan_commands(CLI::App& app);      // plan, bench planners
void add_stability_commands(CLI::App& app); // dataset generate, stability train/eval/predict
void add_experience_commands(CLI::App& app);  // experience build/info/query, experiment adjust
void add_explore_commands(CLI::App& app);     // explore, explore-and-plan, experiment patches
void add_run_commands(CLI::App& app);         // run PROBLEM.yaml (the closed loop)
void add_schema_commands(CLI::App& app);      // schema NAME (reference pages of problem files)
void add_view_commands(CLI::App& app);        // view grasp|plan|patches|lift|trial (HTML pages)

}  // namespace tg::cli
