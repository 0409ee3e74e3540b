// run PROBLEM.yaml: the closed loop of the paper's Fig. 2 (experiments/closed_loop.hpp):
// per object, pose errors through the pipeline and through the conventional baseline,
// scored by the ODE lift-and-shake test; REPORT.md, results.json, trials.csv, traces.csv
// and plots in OUT. A checkpoint tied to this build lets an interrupted run resume.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/grasp_options.hpp"
#include "tactigrasp/core/data_dir.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/experiments/closed_loop_run.hpp"

namespace tg::cli {

namespace {

namespace xp = tg::experiments;

struct RunArgs {
  std::string problem, out = "pipeline-results", db, model;
  std::vector<std::string> sets;  ///< --set key=value, in order
  std::uint64_t seed = 0;
  int trials = 0;
  int jobs = 0;
  bool quiet = false, json_out = false, no_plot = false, fresh = false;
};

}  // namespace

// FNV-1a over /proc/self/exe: a rebuilt tactigrasp never mixes its results with an older one's.
std::string build_fingerprint() {
  std::ifstream f("/proc/self/exe", std::ios::binary);
  std::uint64_t h = 1469598103934665603ull;
  char buf[1 << 16];
  while (f) {
    f.read(buf, sizeof buf);
    for (std::streamsize i = 0; i < f.gcount(); ++i) h = (h ^ static_cast<unsigned char>(buf[i])) * 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

xp::ClosedLoopRunRequest closed_loop_run_request(const std::string& problem, const std::vector<std::string>& sets,
                                                 const std::string& out, const std::string& db,
                                                 const std::string& model, int trials, std::uint64_t seed) {
  xp::ClosedLoopRunRequest r;
  r.problem = problem;
  r.sets = sets;
  r.out = out;
  r.db = db;
  r.model = model;
  r.default_hand = kDefaultHand.path();
  r.default_catalog = kDefaultCatalog.path();
  r.default_model = kDefaultStabilityModel.path();
  r.options.trials_override = trials;
  r.options.seed_override = seed;
  return r;
}

namespace {

void run(const RunArgs& a) {
  if (a.jobs < 0) throw Error("--jobs: expected >= 0");
  if (a.trials < 0) throw Error("--trials: expected >= 1");
  xp::ClosedLoopRunRequest request = closed_loop_run_request(a.problem, a.sets, a.out, a.db, a.model, a.trials, a.seed);
  request.options.threads = a.jobs;
  request.options.progress = !a.quiet;
  request.build_id = build_fingerprint();
  request.fresh = a.fresh;
  request.plots = !a.no_plot;
  request.options.ranks = Ranks::of_job();
  const xp::ClosedLoopRun r = xp::run_closed_loop_problem(request);
  if (!request.options.ranks.root()) return;
  if (!a.no_plot && !r.plots) std::fprintf(stderr, "warning: the plots failed (%s)\n", r.plot_command.c_str());
  if (a.json_out) {
    std::cout << r.results.dump(2) << "\n";
    return;
  }
  std::cout << "Stable grasping under pose uncertainty (paper Table 4 / Fig. 18; paper values in parentheses)\n\n"
            << xp::closed_loop_table(r.result) << "\nReport: " << r.report << "\n";
}

}  // namespace

void add_run_commands(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run",
                                 "The closed loop of Fig. 2: pose errors, tactile stability estimate, adjustment from "
                                 "experience or exploration, ODE lift-and-shake; against no adjustment");
  cmd->add_option("problem", a->problem, "Problem YAML (problems/paper/pipeline.yaml)")->required();
  add_set_option(*cmd, a->sets, "closed-loop-problem");
  cmd->add_option("--seed", a->seed, "Override the problem's seed (> 0)");
  cmd->add_option("--trials", a->trials, "Override the pose errors per object");
  cmd->add_option("--out", a->out, "Output folder: REPORT.md, results.json, trials.csv, traces.csv, PNG plots, checkpoint.jsonl")
      ->capture_default_str();
  cmd->add_option("--db", a->db, "Experience database (default OUT/experience.sqlite; built from the problem's "
                                 "experience_spec when missing)");
  cmd->add_option("--model", a->model, "Stability classifier folder (default: the problem's stability_model)");
  cmd->add_option("--jobs", a->jobs, "OpenMP threads (0: all)")->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->add_flag("--no-plot", a->no_plot, "Skip the PNG plots");
  cmd->add_flag("--fresh", a->fresh, "Ignore and replace OUT/checkpoint.jsonl (the finished runs of an earlier call)");
  cmd->add_flag("--json", a->json_out, "JSON on stdout");
  cmd->callback([a] { run(*a); });
}

}  // namespace tg::cli
