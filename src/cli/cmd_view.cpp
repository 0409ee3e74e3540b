// tactigrasp view grasp | plan | patches | lift | trial: one self-contained HTML page each
// (viz/pages.hpp), opened from disk in any browser with WebGL.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/grasp_options.hpp"
#include "cli/serve.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/experiments/closed_loop_run.hpp"
#include "tactigrasp/planning/patches.hpp"
#include "tactigrasp/viz/pages.hpp"

namespace tg::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ViewArgs {
  std::string out;
  std::size_t max_triangles = viz::ViewOptions{}.max_triangles;
  int serve = 0;      ///< > 0: serve the page on 127.0.0.1:serve and rebuild it on changes
  std::string watch;  ///< the folder watched; empty: the input's
  viz::ViewOptions options() const {
    viz::ViewOptions o;
    o.max_triangles = max_triangles;
    o.validate();
    return o;
  }
};

void add_view_options(CLI::App& cmd, ViewArgs& a) {
  cmd.add_option("--out", a.out, "The HTML page to write (self-contained: opens from disk, no network)")->required();
  cmd.add_option("--max-triangles", a.max_triangles,
                 "Objects with more triangles are decimated for display (the page says so; figures use the full mesh)")
      ->capture_default_str();
  cmd.add_option("--serve", a.serve,
                 "Serve the page on http://127.0.0.1:PORT/ (this machine only) and rebuild it when the watched "
                 "folder's files change; the page reloads itself");
  cmd.add_option("--watch", a.watch, "With --serve: the folder watched (default: the input's folder)");
}

// Writes the page; with --serve, serves it and rebuilds it whenever the watched folder (by
// default that of `input`) changes.
void publish(const ViewArgs& a, const std::function<viz::Page()>& build, const std::string& input) {
  auto write = [&] {
    const viz::Page page = build();
    viz::write_html(a.out, page);
    std::printf("%s: %s, %.1f kB\n", a.out.c_str(), page.title.c_str(), fs::file_size(a.out) / 1024.0);
  };
  write();
  if (a.serve == 0) return;
  const fs::path folder = fs::path(input).parent_path();
  serve_page(a.out, a.serve, !a.watch.empty() ? a.watch : folder.empty() ? std::string(".") : folder.string(), write);
}

// ---- grasp ---------------------------------------------------------------------------------

struct GraspViewArgs {
  GraspArgs grasp;
  ViewArgs view;
};

viz::Page grasp_view(const GraspViewArgs& a) {
  GraspRun e = execute_grasp(a.grasp);
  return viz::grasp_page(e.scene, viz::grasp_state(e.scene, std::move(e.result)), a.view.options());
}

// ---- plan ----------------------------------------------------------------------------------

struct PlanViewArgs {
  std::vector<std::string> files;
  GraspArgs grasp;
  ViewArgs view;
};

json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw Error(path + ": not JSON: " + e.what());
  }
}

// Each file: the JSON of `plan --json` (its best grasps and convergence trace) or a grasp
// file (`plan --out`), executed in the scene the grasp options make, as `grasp --grasp` does.
viz::Page plan_view(const PlanViewArgs& a) {
  if (!a.grasp.grasp_file.empty()) throw Error("view plan: --grasp: give the plan's files as arguments");
  GraspArgs ga = a.grasp;
  const auto hand = std::make_unique<const hand::HandModel>(hand::HandModel::load(ga.hand));
  sim::Scene scene = grasp_scene(ga, *hand);
  print_warnings(scene.object());
  sim::AutograspOptions opt;
  opt.approach = !ga.no_approach;
  std::vector<viz::GraspState> grasps;
  std::vector<planning::TracePoint> trace;
  auto add = [&](const sim::GraspSpec& g, const std::string& label) {
    grasps.push_back(viz::grasp_state(scene, sim::execute_grasp(scene, g, opt), label));
  };
  for (const auto& file : a.files) {
    const bool is_json = fs::path(file).extension() == ".json";
    if (!is_json) {
      add(sim::load_grasp_file(file, *hand), fs::path(file).filename().string());
      continue;
    }
    const json j = read_json(file);
    if (!j.contains("best") || !j["best"].is_array()) throw Error(file + ": field 'best': expected the JSON of plan --json");
    for (std::size_t i = 0; i < j["best"].size(); ++i) {
      const json& b = j["best"][i];
      const std::string where = file + ": best[" + std::to_string(i) + "]";
      if (!b.contains("palm") || !b.contains("dofs")) throw Error(where + ": expected 'palm' and 'dofs'");
      const json g = {{"palm", b["palm"]}, {"dofs", b["dofs"]}};
      add(sim::parse_grasp_yaml(g.dump(), *hand, where), "best " + std::to_string(i + 1) + " of " + fs::path(file).filename().string());
    }
    if (j.contains("trace") && trace.empty())
      for (const auto& p : j["trace"]) {
        if (!p.is_array() || p.size() != 4) throw Error(file + ": field 'trace': expected [evaluation, seconds, best_energy, best_epsilon] rows");
        trace.push_back({p[0].get<long>(), p[1].get<double>(), p[2].get<double>(), p[3].get<double>()});
      }
  }
  return viz::plan_page(scene, grasps, trace, a.view.options());
}

// ---- patches -------------------------------------------------------------------------------

struct PatchViewArgs {
  std::string file;
  GraspArgs grasp;  ///< --object etc.: the true object, placed as the exploration had it
  ViewArgs view;
};

viz::Page patches_view(const PatchViewArgs& a) {
  const planning::PatchSet set = planning::load_patch_set(a.file);
  const hand::HandModel hand = hand::HandModel::load(a.grasp.hand);
  std::optional<sim::Scene> truth;
  if (!a.grasp.object.empty()) {
    truth.emplace(grasp_scene(a.grasp, hand));
    print_warnings(truth->object());
  }
  return viz::patches_page(hand, set, truth ? &*truth : nullptr, a.view.options());
}

// ---- lift ----------------------------------------------------------------------------------

struct LiftViewArgs {
  std::string record;
  GraspArgs grasp;
  ViewArgs view;
};

viz::Page lift_view(const LiftViewArgs& a) {
  const std::vector<physics::TracePoint> trace = viz::read_lift_recording(a.record);
  GraspRun e = execute_grasp(a.grasp);
  return viz::lift_page(e.scene, viz::grasp_state(e.scene, std::move(e.result)), trace, a.view.options());
}

// ---- trial ---------------------------------------------------------------------------------

struct TrialViewArgs {
  std::string problem, run = "pipeline-results", db, model, object;
  std::vector<std::string> sets;
  std::uint64_t seed = 0;
  int trials = 0, trial = 0;
  bool baseline = false;
  ViewArgs view;
};

viz::Page trial_view(const TrialViewArgs& a) {
  const experiments::ClosedLoopRunRequest r =
      closed_loop_run_request(a.problem, a.sets, a.run, a.db, a.model, a.trials, a.seed);
  experiments::ReplayRequest q;
  q.object = a.object;
  q.trial = a.trial;
  q.baseline = a.baseline;
  const experiments::ClosedLoopReplay replay = experiments::replay_closed_loop_problem(r, q);
  // The run's own trace of this trial, to compare with the replay.
  std::optional<pipeline::LabelledTrace> recorded;
  const fs::path traces = fs::path(a.run) / "traces.csv";
  if (fs::exists(traces))
    for (auto& t : pipeline::read_traces_csv(traces.string()))
      if (t.object == a.object && t.trial == a.trial && t.mode == replay.result.mode) recorded = std::move(t);
  if (recorded && !viz::same_trace(replay.result.trace, recorded->trace))
    std::fprintf(stderr, "warning: %s: the replayed trial differs from the run's trace (another build or settings?)\n",
                 traces.c_str());
  return viz::trial_page(replay, recorded ? &*recorded : nullptr, a.view.options());
}

}  // namespace

void add_view_commands(CLI::App& app) {
  auto* view = app.add_subcommand("view", "Write a self-contained 3-D HTML page of a grasp, plan, patch file, lift "
                                          "recording or closed-loop trial");
  view->require_subcommand(1);

  auto g = std::make_shared<GraspViewArgs>();
  auto* grasp = view->add_subcommand("grasp", "A grasp (the options of `grasp`): object, hand, contacts, friction "
                                              "cones, tactile cells, epsilon and volume");
  add_grasp_options(*grasp, g->grasp);
  add_view_options(*grasp, g->view);
  grasp->callback([g] { publish(g->view, [g] { return grasp_view(*g); }, g->grasp.grasp_file); });

  auto p = std::make_shared<PlanViewArgs>();
  auto* plan = view->add_subcommand("plan", "A plan's best grasps (plan --json output, or plan --out grasp files), "
                                            "switchable, and its convergence curve");
  plan->add_option("files", p->files, "plan --json output (.json) or grasp files (plan --out)")->required();
  add_grasp_options(*plan, p->grasp);
  add_view_options(*plan, p->view);
  plan->callback([p] { publish(p->view, [p] { return plan_view(*p); }, p->files.front()); });

  auto x = std::make_shared<PatchViewArgs>();
  auto* patches = view->add_subcommand("patches", "An exploration's patch file: points per pad, fitted patches, "
                                                  "the true object as a ghost (with --object), RMS per patch");
  patches->add_option("file", x->file, "Patch file (explore --out)")->required();
  add_grasp_options(*patches, x->grasp);
  patches->get_option("--object")->required(false);  // without it, no ghost
  add_view_options(*patches, x->view);
  patches->callback([x] { publish(x->view, [x] { return patches_view(*x); }, x->file); });

  auto l = std::make_shared<LiftViewArgs>();
  l->grasp.table = true;  // as `lift`
  auto* lift = view->add_subcommand("lift", "A lift recording (lift --record) with the grasp it lifted (the same "
                                            "grasp options as `lift`): the object against the palm over time");
  lift->add_option("record", l->record, "Recording CSV (lift --record)")->required();
  add_grasp_options(*lift, l->grasp);
  add_view_options(*lift, l->view);
  lift->callback([l] { publish(l->view, [l] { return lift_view(*l); }, l->record); });

  auto t = std::make_shared<TrialViewArgs>();
  auto* trial = view->add_subcommand("trial", "A closed-loop trial of `run`, replayed with the hand recorded: each "
                                              "state on a timeline, then the lift's object motion");
  trial->add_option("problem", t->problem, "The run's problem YAML")->required();
  trial->add_option("--run", t->run, "The run's output folder (its experience.sqlite and traces.csv)")->capture_default_str();
  trial->add_option("--object", t->object, "Object of the trial")->required();
  trial->add_option("--trial", t->trial, "Trial index (0-based, as in trials.csv)")->capture_default_str();
  trial->add_flag("--baseline", t->baseline, "The baseline's run of the trial (default: the pipeline's)");
  add_set_option(*trial, t->sets, "closed-loop-problem");
  trial->add_option("--seed", t->seed, "The run's --seed, if it had one");
  trial->add_option("--trials", t->trials, "The run's --trials, if it had one");
  trial->add_option("--db", t->db, "Experience database (default RUN/experience.sqlite)");
  trial->add_option("--model", t->model, "Stability classifier folder (default: the problem's)");
  add_view_options(*trial, t->view);
  trial->callback([t] { publish(t->view, [t] { return trial_view(*t); }, t->run + "/traces.csv"); });
}

}  // namespace tg::cli
