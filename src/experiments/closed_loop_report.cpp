// The closed loop's files and report (closed_loop.hpp).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/experiments/closed_loop.hpp"

namespace tg::experiments {

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

const std::map<std::string, PaperRow> kTable4 = {{"snapple_bottle", {5.5, 1.0}},
                                                 {"box", {3.3, 0.95}},
                                                 {"detergent_bottle", {2.1, 0.75}},
                                                 {"cup", {2.4, 0.95}},
                                                 {"rock", {3.0, 0.95}}};

constexpr int kStates = 8;

// Trials by loss reason, held ones left out.
json losses_json(const std::vector<int>& losses) {
  json j = json::object();
  for (int i = 1; i < pipeline::kLossReasons; ++i) j[pipeline::to_string(static_cast<pipeline::LossReason>(i))] = losses[i];
  return j;
}

json summary_json(const ClosedLoopSummary& s) {
  json st = json::object();
  for (int i = 0; i < kStates; ++i) st[pipeline::to_string(static_cast<pipeline::State>(i))] = s.stage_seconds[i];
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
          {"unstable_lifts", s.unstable_lifts},
          {"baseline_unstable_lifts", s.baseline_unstable_lifts},
          {"mean_seconds", s.mean_seconds},
          {"baseline_mean_seconds", s.baseline_mean_seconds},
          {"stage_seconds", st},
          {"adjustment_histogram", s.adjustment_histogram},
          {"lost", s.grasps - s.losses[0]},
          {"baseline_lost", s.grasps - s.baseline_losses[0]},
          {"losses", losses_json(s.losses)},
          {"baseline_losses", losses_json(s.baseline_losses)}};
}

void write_trials_csv(const std::string& path, const ClosedLoopResult& r) {
  std::ostringstream csv;
  csv << "object,trial,x_mm,y_mm,theta_deg,adjustments,explorations,lifted,gave_up,score,epsilon,volume,seconds,"
         "baseline_lifted,baseline_score,baseline_epsilon,baseline_volume,baseline_seconds\n";
  for (const auto& t : r.trials)
    csv << r.objects[t.object] << ',' << t.trial << ',' << t.error.x * 1e3 << ',' << t.error.y * 1e3 << ','
        << t.error.theta * 180 / kPi << ',' << t.with.adjustments << ',' << t.with.explorations << ','
        << t.with.lifted << ',' << t.with.gave_up << ',' << t.with.score << ',' << t.with.epsilon << ','
        << t.with.volume << ',' << t.with.seconds << ',' << t.without.lifted << ',' << t.without.score << ','
        << t.without.epsilon << ',' << t.without.volume << ',' << t.without.seconds << "\n";
  write_file(path, csv.str());
}

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string with_ci(double m, double ci) { return std::isnan(ci) ? fmt("%.2f", m) : fmt("%.2f", m) + fmt(" ± %.2f", ci); }

std::string stage_table(const ClosedLoopResult& r) {
  std::string s = "| object |";
  for (int i = 0; i < kStates; ++i) s += std::string(" ") + pipeline::to_string(static_cast<pipeline::State>(i)) + " |";
  s += " total |\n|---|";
  for (int i = 0; i <= kStates; ++i) s += "---:|";
  s += "\n";
  auto row = [&](const std::string& name, const ClosedLoopSummary& m) {
    s += "| " + name + " |";
    for (int i = 0; i < kStates; ++i) s += fmt(" %.3f |", m.stage_seconds[i]);
    s += fmt(" %.3f |\n", m.mean_seconds);
  };
  for (std::size_t o = 0; o < r.objects.size(); ++o) row(r.objects[o], r.per_object[o]);
  row("overall", r.overall);
  return s;
}

// Per object: both scores and their paired difference, with the 95 % intervals.
std::string difference_table(const ClosedLoopResult& r) {
  std::string s = "| object | trials | with adjustment | without | difference (paired) |\n|---|---:|---:|---:|---:|\n";
  auto row = [&](const std::string& name, const ClosedLoopSummary& m) {
    s += "| " + name + " | " + std::to_string(m.grasps) + " | " + with_ci(m.score_with_adjustment, m.ci_with) + " | " +
         with_ci(m.score_without_adjustment, m.ci_without) + " | " +
         with_ci(m.score_with_adjustment - m.score_without_adjustment, m.ci_difference) + " |\n";
  };
  for (std::size_t o = 0; o < r.objects.size(); ++o) row(r.objects[o], r.per_object[o]);
  row("overall", r.overall);
  return s;
}

// Per object: lost trials by reason, "with / without" adjustment.
std::string loss_table(const ClosedLoopResult& r) {
  std::string s = "| object | lost |";
  for (int i = 1; i < pipeline::kLossReasons; ++i) s += std::string(" ") + pipeline::to_string(static_cast<pipeline::LossReason>(i)) + " |";
  s += "\n|---|---:|";
  for (int i = 1; i < pipeline::kLossReasons; ++i) s += "---:|";
  s += "\n";
  auto pair = [](int a, int b) {
    char buf[48];
    std::snprintf(buf, sizeof buf, " %d / %d |", a, b);
    return std::string(buf);
  };
  auto row = [&](const std::string& name, const ClosedLoopSummary& m) {
    s += "| " + name + " |" + pair(m.grasps - m.losses[0], m.grasps - m.baseline_losses[0]);
    for (int i = 1; i < pipeline::kLossReasons; ++i) s += pair(m.losses[i], m.baseline_losses[i]);
    s += "\n";
  };
  for (std::size_t o = 0; o < r.objects.size(); ++o) row(r.objects[o], r.per_object[o]);
  row("overall", r.overall);
  return s;
}

}  // namespace

std::optional<PaperRow> paper_table4(const std::string& object) {
  const auto p = kTable4.find(object);
  if (p == kTable4.end()) return std::nullopt;
  return p->second;
}

std::string closed_loop_table(const ClosedLoopResult& r) {
  std::string s =
      "| object | grasps | mean adjustments (paper) | lift-ups | score with adjustment (paper) | score without "
      "adjustment | explorations | s / trial |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
  auto row = [&](const std::string& name, const ClosedLoopSummary& m) {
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

json write_closed_loop_files(const std::string& out_dir, const ClosedLoopSpec& spec, const ClosedLoopResult& r,
                             const ClosedLoopProvenance& provenance) {
  const fs::path out = out_dir;
  json j = {{"problem", provenance.problem},
            {"seed", spec.seed},
            {"trials_per_object", spec.trials},
            {"mode", pipeline::to_string(spec.options.mode)},
            {"baseline", pipeline::to_string(spec.baseline)},
            {"max_adjustments", spec.options.max_adjustments},
            {"settings", closed_loop_spec_schema().to_json(spec)},
            {"database", provenance.database},
            {"model", provenance.model},
            {"seconds", r.seconds}};
  j["objects"] = json::array();
  for (std::size_t o = 0; o < r.objects.size(); ++o) {
    json x = summary_json(r.per_object[o]);
    x["name"] = r.objects[o];
    if (const auto p = paper_table4(r.objects[o]))
      x["paper"] = {{"mean_adjustments", p->adjustments}, {"score_with_adjustment", p->score}};
    j["objects"].push_back(x);
  }
  j["overall"] = summary_json(r.overall);
  write_trials_csv((out / "trials.csv").string(), r);
  std::vector<pipeline::LabelledTrace> traces;
  for (const auto& t : r.trials) {
    traces.push_back({r.objects[t.object], t.trial, t.with.mode, t.with.trace});
    traces.push_back({r.objects[t.object], t.trial, t.without.mode, t.without.trace});
  }
  pipeline::write_traces_csv((out / "traces.csv").string(), traces);
  const std::string results = (out / "results.json").string();
  write_file(results, j.dump(2) + "\n");
  j["files"] = {{"report", (out / "REPORT.md").string()}, {"results", results}, {"trials", (out / "trials.csv").string()},
                {"traces", (out / "traces.csv").string()}};
  return j;
}

void write_closed_loop_report(const std::string& path, const ClosedLoopSpec& spec, const ClosedLoopResult& r,
                              const ClosedLoopProvenance& provenance, bool plots) {
  std::ostringstream md;
  md << "# Pipeline run (Fig. 2; paper Sec. 5.2.4, Table 4, Fig. 18)\n\n"
     << "Problem `" << provenance.problem << "`, seed " << spec.seed << ", " << r.overall.grasps << " trials ("
     << (r.objects.empty() ? 0 : r.overall.grasps / static_cast<int>(r.objects.size())) << " per object), mode `"
     << pipeline::to_string(spec.options.mode) << "` against `" << pipeline::to_string(spec.baseline) << "`, at most "
     << spec.options.max_adjustments << " adjustments"
     << (spec.error_scale != 1 ? ", pose errors " + fmt("%g", spec.error_scale) + " times the database's range" : "")
     << ". Experience `" << provenance.database << "`, classifier `"
     << (provenance.model.empty() ? "none" : provenance.model) << "`. Wall time " << fmt("%.1f", r.seconds) << " s.\n\n"
     << "Scores are the ODE lift-and-shake's (0 fell, 0.5 moved in the hand, 1 held); "
     << (spec.options.give_up_lift == pipeline::GiveUpLift::none
             ? "a trial the pipeline never lifted (it gave up) scores 0"
             : std::string("a trial the pipeline gave up on lifts its ") +
                   (spec.options.give_up_lift == pipeline::GiveUpLift::best ? "best-estimated grasp" : "current grasp"))
     << ". Paper values (real robot, Table 4) in parentheses. "
        "± : 95 % interval (normal approximation), shown from 30 trials.\n\n"
     << closed_loop_table(r) << "\n";
  md << "## With against without adjustment, per object\n\n"
     << "Mean scores; the difference is the mean of each trial's score with adjustment minus its score "
        "without (same pose error, same ODE seed), ± its paired 95 % interval (from 30 trials).\n\n"
     << difference_table(r) << "\n";
  md << "## Why trials were lost (with / without adjustment)\n\n"
     << "Every trial that scored below 1, by the first rule that applies to its trace (docs/formats.md, "
        "\"Failure taxonomy\"): unstable_simulation (the lift test stopped), moved_in_hand (score 0.5), "
        "pads_blind (no sense step read a pad), capped (the adjustment cap), exploration_failed, gave_up "
        "(another give-up), false_stable (estimated stable, fell), false_close (lifted on close_enough or "
        "kept_current, fell), fell (lifted without an estimate, fell).\n\n"
     << loss_table(r) << "\n";
  md << "Lift tests out of physical bounds (`unstable_simulation`, scored 0): " << r.overall.unstable_lifts
     << " with adjustment, " << r.overall.baseline_unstable_lifts << " without.\n\n";
  md << "## Time per trial by stage (s, mean over the pipeline's trials)\n\n" << stage_table(r) << "\n";
  if (plots)
    md << "## Plots\n\n![scores](pipeline_scores.png)\n\n![adjustments](pipeline_adjustments.png)\n\n"
          "![timing](pipeline_timing.png)\n\n";
  md << "Files: `results.json` (summaries), `trials.csv` (one row per trial), `traces.csv` (every state of every "
        "trial, both runs), `checkpoint.jsonl` (finished runs; a rerun reuses them).\n";
  write_file(path, md.str());
}

}  // namespace tg::experiments
