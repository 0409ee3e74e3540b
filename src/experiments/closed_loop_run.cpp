#include "tactigrasp/experiments/closed_loop_run.hpp"

#include <filesystem>
#include <memory>

#include "tactigrasp/core/data_dir.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/experiments/experience_builder.hpp"
#include "tactigrasp/learning/stability.hpp"

namespace tg::experiments {

namespace fs = std::filesystem;

void ClosedLoopRunRequest::validate() const {
  if (problem.empty()) throw Error("problem: expected a problem file");
  if (out.empty()) throw Error("out: expected an output folder");
  if (options.threads < 0) throw Error("threads: expected >= 0 (0: the OpenMP default)");
  if (options.trials_override < 0) throw Error("trials: expected >= 1");
}

namespace {

// What a run reads before it runs: the problem (overrides applied), the hand and catalog
// of its experience spec, the classifier when a mode needs it.
struct RunInputs {
  experience::ExperienceSpec espec;
  std::shared_ptr<const hand::HandModel> hand;
  std::string catalog;
  std::string model_dir;
  std::unique_ptr<learning::StabilityModel> model;
};

RunInputs run_inputs(const ClosedLoopRunRequest& r, const ClosedLoopSpec& spec) {
  RunInputs in;
  in.espec = spec.experience_spec.empty() ? experience::ExperienceSpec{} : experience::load_experience_spec(spec.experience_spec);
  in.hand = std::make_shared<const hand::HandModel>(hand::HandModel::load(in.espec.hand.empty() ? r.default_hand : in.espec.hand));
  in.catalog = in.espec.catalog.empty() ? r.default_catalog : in.espec.catalog;
  in.model_dir = !r.model.empty()                 ? r.model
                 : !spec.stability_model.empty() ? spec.stability_model
                                                 : r.default_model;
  auto needs = [](pipeline::Mode m) { return m != pipeline::Mode::conventional && m != pipeline::Mode::ground_truth; };
  if (needs(spec.options.mode) || needs(spec.baseline)) {
    if (!fs::exists(in.model_dir))
      throw Error(in.model_dir + ": no stability classifier (make stability-model builds it; --model DIR uses another)");
    in.model = std::make_unique<learning::StabilityModel>(learning::StabilityModel::load(in.model_dir));
  }
  return in;
}

}  // namespace

ClosedLoopRun run_closed_loop_problem(const ClosedLoopRunRequest& r) {
  r.validate();
  ClosedLoopRun run;
  ClosedLoopSpec& spec = run.spec;
  spec = load_closed_loop_spec(r.problem, r.sets);
  const RunInputs in = run_inputs(r, spec);
  const hand::HandModel& hand = *in.hand;
  const std::string& catalog = in.catalog;
  fs::create_directories(r.out);
  // A database to build is built by rank 0 alone (`experience build` under mpirun shares it).
  const Ranks& ranks = r.options.ranks;
  std::string db;
  if (ranks.root())
    db = ensure_experience_db(
        {r.command, r.db, r.out, spec.experience_spec, catalog, r.options.threads, !r.options.progress}, in.espec, hand,
        r.options.progress_sink);
  db = ranks.broadcast(db);
  const experience::ExperienceData data = experience::load_experience(db);
  const std::string& model_dir = in.model_dir;
  const std::unique_ptr<learning::StabilityModel>& model = in.model;
  if (r.options.trials_override > 0) spec.trials = r.options.trials_override;
  if (r.options.seed_override > 0) spec.seed = r.options.seed_override;
  // Per-run checkpoint: an interrupted run resumes where it stopped, in the same build only.
  // Rank 0's: the other ranks send it their runs.
  const std::string checkpoint = ranks.root() ? (fs::path(r.out) / "checkpoint.jsonl").string() : std::string();
  if (ranks.root()) claim_checkpoint(checkpoint, (fs::path(r.out) / "checkpoint.build").string(), r.build_id, r.fresh);
  run.result = run_closed_loop(spec, data, hand, catalog, model.get(), r.options, checkpoint);
  if (!ranks.root()) return run;

  const ClosedLoopProvenance provenance{r.problem, db, model ? model_dir : std::string()};
  run.results = write_closed_loop_files(r.out, spec, run.result, provenance);
  if (r.plots) {
    const ScriptRun plot = run_plot_script("plot_pipeline.py", {run.results["files"]["results"].get<std::string>(), r.out});
    run.plots = plot.ok;
    run.plot_command = plot.command;
  }
  run.report = run.results["files"]["report"].get<std::string>();
  write_closed_loop_report(run.report, spec, run.result, provenance, run.plots);
  return run;
}

ClosedLoopReplay replay_closed_loop_problem(const ClosedLoopRunRequest& r, const ReplayRequest& request) {
  r.validate();
  const ClosedLoopSpec spec = load_closed_loop_spec(r.problem, r.sets);
  const RunInputs in = run_inputs(r, spec);
  const std::string db = !r.db.empty() ? r.db : (fs::path(r.out) / "experience.sqlite").string();
  if (!fs::exists(db)) throw Error(db + ": no experience database (the run's; --db names another)");
  const experience::ExperienceData data = experience::load_experience(db);
  ReplayRequest q = request;
  q.options.trials_override = r.options.trials_override;
  q.options.seed_override = r.options.seed_override;
  ClosedLoopReplay replay = replay_closed_loop_trial(spec, data, *in.hand, in.catalog, in.model.get(), q);
  replay.hand = in.hand;
  return replay;
}

}  // namespace tg::experiments
