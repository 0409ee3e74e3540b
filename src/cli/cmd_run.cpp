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
#include "tactigrasp/experiments/closed_loop.hpp"
#include "tactigrasp/experiments/experience_builder.hpp"

namespace tg::cli {

namespace {

namespace fs = std::filesystem;
namespace ex = tg::experience;
namespace pl = tg::pipeline;
namespace xp = tg::experiments;
using json = nlohmann::json;

// A fingerprint of this executable (FNV-1a over /proc/self/exe): checkpointed runs are
// only reused by the build that computed them, so a rebuilt tactigrasp never mixes its
// results with an older one's.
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

struct RunArgs {
  std::string problem, out = "pipeline-results", db, model;
  std::vector<std::string> sets;  ///< --set key=value, in order
  std::uint64_t seed = 0;
  int trials = 0;
  int jobs = 0;
  bool quiet = false, json_out = false, no_plot = false, fresh = false;
};

void run(const RunArgs& a) {
  if (a.jobs < 0) throw Error("--jobs: expected >= 0");
  if (a.trials < 0) throw Error("--trials: expected >= 1");
  xp::ClosedLoopSpec spec = xp::load_closed_loop_spec(a.problem, a.sets);
  const ex::ExperienceSpec espec =
      spec.experience_spec.empty() ? ex::ExperienceSpec{} : ex::load_experience_spec(spec.experience_spec);
  const hand::HandModel hand = hand::HandModel::load(hand_of(espec));
  const std::string catalog = catalog_of(espec);
  fs::create_directories(a.out);
  const std::string db =
      xp::ensure_experience_db({"run", a.db, a.out, spec.experience_spec, catalog, a.jobs, a.quiet}, espec, hand);
  const ex::ExperienceData data = ex::load_experience(db);

  const std::string model_dir =
      !a.model.empty() ? a.model : !spec.stability_model.empty() ? spec.stability_model : kDefaultStabilityModel.path();
  auto needs = [](pl::Mode m) { return m != pl::Mode::conventional && m != pl::Mode::ground_truth; };
  std::unique_ptr<learning::StabilityModel> model;
  if (needs(spec.options.mode) || needs(spec.baseline)) {
    if (!fs::exists(model_dir))
      throw Error(model_dir + ": no stability classifier (make stability-model builds it; --model DIR uses another)");
    model = std::make_unique<learning::StabilityModel>(learning::StabilityModel::load(model_dir));
  }
  if (a.trials > 0) spec.trials = a.trials;
  if (a.seed > 0) spec.seed = a.seed;
  xp::ExperimentOptions eo;
  eo.threads = a.jobs;
  eo.progress = !a.quiet;
  // Per-run checkpoint: an interrupted run resumes where it stopped.
  const std::string checkpoint = (fs::path(a.out) / "checkpoint.jsonl").string();
  const std::string build_file = (fs::path(a.out) / "checkpoint.build").string(), build = build_fingerprint();
  std::string stored_build;
  std::ifstream(build_file) >> stored_build;
  if (!a.fresh && fs::exists(checkpoint) && stored_build != build)
    std::fprintf(stderr, "%s: written by another build of tactigrasp; starting afresh\n", checkpoint.c_str());
  if (a.fresh || stored_build != build) fs::remove(checkpoint);
  std::ofstream(build_file) << build << "\n";
  const xp::ClosedLoopResult r = xp::run_closed_loop(spec, data, hand, catalog, model.get(), eo, checkpoint);

  const xp::ClosedLoopProvenance provenance{a.problem, db, model ? model_dir : std::string()};
  json j = xp::write_closed_loop_files(a.out, spec, r, provenance);
  bool plots = false;
  if (!a.no_plot) {
    const ScriptRun plot = run_plot_script("plot_pipeline.py", {j["files"]["results"].get<std::string>(), a.out});
    plots = plot.ok;
    if (!plots) std::fprintf(stderr, "warning: the plots failed (%s)\n", plot.command.c_str());
  }
  const std::string report = j["files"]["report"].get<std::string>();
  xp::write_closed_loop_report(report, spec, r, provenance, plots);
  if (a.json_out) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "Stable grasping under pose uncertainty (paper Table 4 / Fig. 18; paper values in parentheses)\n\n"
            << xp::closed_loop_table(r) << "\nReport: " << report << "\n";
}

}  // namespace

void add_run_commands(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run",
                                 "The closed loop of Fig. 2: pose errors, tactile stability estimate, adjustment from "
                                 "experience or exploration, ODE lift-and-shake; against no adjustment");
  cmd->add_option("problem", a->problem, "Problem YAML (problems/paper/pipeline.yaml)")->required();
  cmd->add_option("--set", a->sets,
                  "Override a problem key, e.g. --set trials=3 --set lift.worm_lock=false (repeatable; "
                  "keys: tactigrasp schema closed-loop-problem)")
      ->allow_extra_args(false);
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
