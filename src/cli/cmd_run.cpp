// run PROBLEM.yaml: the closed loop of the paper's Fig. 2 (issue 9): per object, pose
// errors through the pipeline and through the conventional baseline, scored by the ODE
// lift-and-shake test; REPORT.md, results.json, trials.csv, traces.csv and plots in OUT.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/experience_db.hpp"
#include "cli/grasp_options.hpp"
#include "tactigrasp/core/data_dir.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/pipeline/experiment.hpp"

namespace tg::cli {

namespace {

namespace fs = std::filesystem;
namespace ex = tg::experience;
namespace pl = tg::pipeline;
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
  std::uint64_t seed = 0;
  int trials = 0;
  int jobs = 0;
  bool quiet = false, json_out = false, no_plot = false, fresh = false;
};

// Table 4 of the paper (real robot, with adjustment): mean adjustments and mean score.
struct PaperRow {
  double adjustments, score;
};
const std::map<std::string, PaperRow> kTable4 = {{"snapple_bottle", {5.5, 1.0}},
                                                 {"box", {3.3, 0.95}},
                                                 {"detergent_bottle", {2.1, 0.75}},
                                                 {"cup", {2.4, 0.95}},
                                                 {"rock", {3.0, 0.95}}};

constexpr int kStates = 8;

json summary_json(const pl::Summary& s) {
  json st = json::object();
  for (int i = 0; i < kStates; ++i) st[pl::to_string(static_cast<pl::State>(i))] = s.stage_seconds[i];
  auto ci = [](double x) { return std::isnan(x) ? json(nullptr) : json(x); };
  return {{"grasps", s.grasps},
          {"mean_adjustments", s.mean_adjustments},
          {"lift_ups", s.lift_ups},
          {"baseline_lift_ups", s.baseline_lift_ups},
          {"score_with_adjustment", s.score_with_adjustment},
          {"score_without_adjustment", s.score_without_adjustment},
          {"ci95_with", ci(s.ci_with)},
          {"ci95_without", ci(s.ci_without)},
          {"ci95_difference", ci(s.ci_difference)},
          {"explorations", s.explorations},
          {"gave_up", s.gave_up},
          {"mean_seconds", s.mean_seconds},
          {"baseline_mean_seconds", s.baseline_mean_seconds},
          {"stage_seconds", st},
          {"adjustment_histogram", s.adjustment_histogram}};
}

void write_trials_csv(const std::string& path, const pl::RunResult& r) {
  std::ofstream csv(path);
  if (!csv) throw Error(path + ": cannot write");
  csv << "object,trial,x_mm,y_mm,theta_deg,adjustments,explorations,lifted,gave_up,score,epsilon,volume,seconds,"
         "baseline_lifted,baseline_score,baseline_epsilon,baseline_volume,baseline_seconds\n";
  for (const auto& t : r.trials)
    csv << r.objects[t.object] << ',' << t.trial << ',' << t.error.x * 1e3 << ',' << t.error.y * 1e3 << ','
        << t.error.theta * 180 / kPi << ',' << t.with.adjustments << ',' << t.with.explorations << ','
        << t.with.lifted << ',' << t.with.gave_up << ',' << t.with.score << ',' << t.with.epsilon << ','
        << t.with.volume << ',' << t.with.seconds << ',' << t.without.lifted << ',' << t.without.score << ','
        << t.without.epsilon << ',' << t.without.volume << ',' << t.without.seconds << "\n";
}

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string with_ci(double m, double ci) { return std::isnan(ci) ? fmt("%.2f", m) : fmt("%.2f", m) + fmt(" ± %.2f", ci); }

// Table 4's columns next to the paper's, one row per object and the overall row.
std::string table(const pl::RunResult& r) {
  std::string s =
      "| object | grasps | mean adjustments (paper) | lift-ups | score with adjustment (paper) | score without "
      "adjustment | explorations | s / trial |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
  auto row = [&](const std::string& name, const pl::Summary& m) {
    const auto p = kTable4.find(name);
    const std::string pa = p == kTable4.end() ? "" : fmt(" (%.1f)", p->second.adjustments);
    const std::string ps = p == kTable4.end() ? "" : fmt(" (%.2f)", p->second.score);
    s += "| " + name + " | " + std::to_string(m.grasps) + " | " + fmt("%.1f", m.mean_adjustments) + pa + " | " +
         std::to_string(m.lift_ups) + " / " + std::to_string(m.grasps) + " | " + with_ci(m.score_with_adjustment, m.ci_with) +
         ps + " | " + with_ci(m.score_without_adjustment, m.ci_without) + " | " + std::to_string(m.explorations) +
         " | " + fmt("%.2f", m.mean_seconds) + " |\n";
  };
  for (std::size_t o = 0; o < r.objects.size(); ++o) row(r.objects[o], r.per_object[o]);
  row("overall", r.overall);
  return s;
}

std::string stage_table(const pl::RunResult& r) {
  std::string s = "| object |";
  for (int i = 0; i < kStates; ++i) s += std::string(" ") + pl::to_string(static_cast<pl::State>(i)) + " |";
  s += " total |\n|---|";
  for (int i = 0; i <= kStates; ++i) s += "---:|";
  s += "\n";
  auto row = [&](const std::string& name, const pl::Summary& m) {
    s += "| " + name + " |";
    for (int i = 0; i < kStates; ++i) s += " " + fmt("%.3f", m.stage_seconds[i]) + " |";
    s += " " + fmt("%.3f", m.mean_seconds) + " |\n";
  };
  for (std::size_t o = 0; o < r.objects.size(); ++o) row(r.objects[o], r.per_object[o]);
  row("overall", r.overall);
  return s;
}

void write_report(const std::string& path, const RunArgs& a, const pl::RunSpec& spec, const pl::RunResult& r,
                  const std::string& db, const std::string& model, bool plots) {
  std::ofstream md(path);
  if (!md) throw Error(path + ": cannot write");
  md << "# Pipeline run (Fig. 2; paper Sec. 5.2.4, Table 4, Fig. 18)\n\n"
     << "Problem `" << a.problem << "`, seed " << spec.seed << ", " << r.overall.grasps << " trials ("
     << (r.objects.empty() ? 0 : r.overall.grasps / static_cast<int>(r.objects.size())) << " per object), mode `"
     << pl::to_string(spec.options.mode) << "` against `" << pl::to_string(spec.baseline) << "`, at most "
     << spec.options.max_adjustments << " adjustments. Experience `" << db << "`, classifier `" << model
     << "`. Wall time " << fmt("%.1f", r.seconds) << " s.\n\n"
     << "Scores are the ODE lift-and-shake's (0 fell, 0.5 moved in the hand, 1 held); a trial the pipeline "
        "never lifted (it gave up) scores 0. Paper values (real robot, Table 4) in parentheses. "
        "± : 95 % interval (normal approximation), shown from 30 trials.\n\n"
     << table(r) << "\n";
  if (!std::isnan(r.overall.ci_difference))
    md << "Overall difference with − without adjustment: "
       << fmt("%.3f", r.overall.score_with_adjustment - r.overall.score_without_adjustment) << " ± "
       << fmt("%.3f", r.overall.ci_difference) << " (paired 95 % interval).\n\n";
  md << "## Time per trial by stage (s, mean over the pipeline's trials)\n\n" << stage_table(r) << "\n";
  if (plots)
    md << "## Plots\n\n![scores](pipeline_scores.png)\n\n![adjustments](pipeline_adjustments.png)\n\n"
          "![timing](pipeline_timing.png)\n\n";
  md << "Files: `results.json` (summaries), `trials.csv` (one row per trial), `traces.csv` (every state of every "
        "trial, both runs), `checkpoint.jsonl` (finished runs; a rerun reuses them).\n";
}

void run(const RunArgs& a) {
  if (a.jobs < 0) throw Error("--jobs: expected >= 0");
  if (a.trials < 0) throw Error("--trials: expected >= 1");
  const pl::RunSpec spec = pl::load_run_spec(a.problem);
  const ex::ExperienceSpec espec =
      spec.experience_spec.empty() ? ex::ExperienceSpec{} : ex::load_experience_spec(spec.experience_spec);
  const hand::HandModel hand = hand::HandModel::load(hand_of(espec));
  const std::string catalog = catalog_of(espec);
  fs::create_directories(a.out);
  const std::string db = ensure_experience_db({"run", a.db, a.out, spec.experience_spec, a.jobs, a.quiet}, espec, hand);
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
  pl::RunOptions ro;
  ro.threads = a.jobs;
  ro.progress = !a.quiet;
  ro.trials_override = a.trials;
  ro.seed_override = a.seed;
  // Per-run checkpoint: an interrupted run resumes where it stopped.
  ro.checkpoint = (fs::path(a.out) / "checkpoint.jsonl").string();
  const std::string build_file = (fs::path(a.out) / "checkpoint.build").string(), build = build_fingerprint();
  std::string stored_build;
  std::ifstream(build_file) >> stored_build;
  if (!a.fresh && fs::exists(ro.checkpoint) && stored_build != build)
    std::fprintf(stderr, "%s: written by another build of tactigrasp; starting afresh\n", ro.checkpoint.c_str());
  if (a.fresh || stored_build != build) fs::remove(ro.checkpoint);
  fs::create_directories(a.out);
  std::ofstream(build_file) << build << "\n";
  const pl::RunResult r = pl::run_experiment(spec, data, hand, catalog, model.get(), ro);
  pl::RunSpec used = spec;
  if (a.seed > 0) used.seed = a.seed;

  const fs::path out = a.out;
  json j = {{"problem", a.problem},
            {"seed", used.seed},
            {"trials_per_object", a.trials > 0 ? a.trials : spec.trials},
            {"mode", pl::to_string(spec.options.mode)},
            {"baseline", pl::to_string(spec.baseline)},
            {"max_adjustments", spec.options.max_adjustments},
            {"database", db},
            {"model", model ? model_dir : std::string()},
            {"seconds", r.seconds}};
  j["objects"] = json::array();
  for (std::size_t o = 0; o < r.objects.size(); ++o) {
    json x = summary_json(r.per_object[o]);
    x["name"] = r.objects[o];
    if (const auto p = kTable4.find(r.objects[o]); p != kTable4.end())
      x["paper"] = {{"mean_adjustments", p->second.adjustments}, {"score_with_adjustment", p->second.score}};
    j["objects"].push_back(x);
  }
  j["overall"] = summary_json(r.overall);
  write_trials_csv((out / "trials.csv").string(), r);
  std::vector<pl::LabelledTrace> traces;
  for (const auto& t : r.trials) {
    traces.push_back({r.objects[t.object], t.trial, t.with.mode, t.with.trace});
    traces.push_back({r.objects[t.object], t.trial, t.without.mode, t.without.trace});
  }
  pl::write_traces_csv((out / "traces.csv").string(), traces);
  const std::string results = (out / "results.json").string();
  {
    std::ofstream f(results);
    if (!f) throw Error(results + ": cannot write");
    f << j.dump(2) << "\n";
  }
  bool plots = false;
  if (!a.no_plot) {
    const ScriptRun plot = run_plot_script("plot_pipeline.py", {results, a.out});
    plots = plot.ok;
    if (!plots) std::fprintf(stderr, "warning: the plots failed (%s)\n", plot.command.c_str());
  }
  const std::string report = (out / "REPORT.md").string();
  write_report(report, a, used, r, db, model ? model_dir : "none", plots);
  j["files"] = {{"report", report}, {"results", results}, {"trials", (out / "trials.csv").string()},
                {"traces", (out / "traces.csv").string()}};
  if (a.json_out) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "Stable grasping under pose uncertainty (paper Table 4 / Fig. 18; paper values in parentheses)\n\n"
            << table(r) << "\nReport: " << report << "\n";
}

}  // namespace

void add_run_commands(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run",
                                 "The closed loop of Fig. 2: pose errors, tactile stability estimate, adjustment from "
                                 "experience or exploration, ODE lift-and-shake; against no adjustment");
  cmd->add_option("problem", a->problem, "Problem YAML (problems/paper/pipeline.yaml)")->required();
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
