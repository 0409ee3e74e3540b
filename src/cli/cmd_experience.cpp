// experience build / info / query (Algorithms 1-3), experiment adjust (Sec. 5.2.3).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/grasp_options.hpp"
#include "tactigrasp/core/data_dir.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/json.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/experiments/adjust.hpp"
#include "tactigrasp/experiments/experience_builder.hpp"
#include "tactigrasp/geometry/surface_fit.hpp"
#include "tactigrasp/sim/tactile.hpp"

namespace tg::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
namespace ex = tg::experience;
namespace xp = tg::experiments;


json summary_json(const xp::BuildSummary& s, const std::string& out) {
  return {{"file", out},
          {"objects", s.objects},
          {"stable_grasps", s.stable_grasps},
          {"perturbed_grasps", s.perturbed},
          {"built_this_run", s.perturbed_built},
          {"statuses_this_run", s.statuses},
          {"seconds", s.seconds},
          {"plan_seconds", s.plan_seconds},
          {"experience_seconds", s.experience_seconds}};
}

// ---- experience build ----------------------------------------------------------------

struct BuildArgs {
  std::string spec, out;
  std::vector<std::string> sets;
  int jobs = 0;
  bool quiet = false;
};

void run_build(const BuildArgs& a) {
  if (a.jobs < 0) throw Error("--jobs: expected >= 0");
  const ex::ExperienceSpec spec = ex::load_experience_spec(a.spec, a.sets);
  const hand::HandModel hand = hand::HandModel::load(hand_of(spec));
  xp::BuildOptions bo;
  bo.threads = a.jobs;
  bo.progress = !a.quiet;
  bo.ranks = Ranks::of_job();
  const xp::BuildSummary s = xp::build_experience(spec, hand, catalog_of(spec), a.out, bo);
  if (!bo.ranks.root()) return;
  std::cout << summary_json(s, a.out).dump(2) << "\n";
}

// ---- experience info -----------------------------------------------------------------

void run_info(const std::string& file) {
  ex::ExperienceStore store(file, false);
  const auto meta = store.metadata();
  json j;
  j["file"] = file;
  j["metadata"] = meta;
  const auto objects = store.objects();
  json objs = json::array();
  for (const auto& o : objects) objs.push_back({{"id", o.id}, {"name", o.name}, {"world_object", pose_json(o.T_world_object)}});
  j["objects"] = objs;
  json st = json::array();
  std::size_t expected = 0;
  const std::size_t space = meta.count("space_size") ? std::stoul(meta.at("space_size")) : 0;
  for (const auto& g : store.stable_grasps()) {
    std::map<std::string, int> statuses;
    int with_contacts = 0;
    const auto rows = store.experience(g.id, false);
    for (const auto& r : rows) ++statuses[r.status], with_contacts += !r.contacts.empty();
    expected += space;
    std::string name = std::to_string(g.object_id);
    for (const auto& o : objects)
      if (o.id == g.object_id) name = o.name;
    st.push_back({{"id", g.id},
                  {"object", name},
                  {"grasp_index", g.grasp_index},
                  {"status", g.status},
                  {"epsilon", g.epsilon},
                  {"volume", g.volume},
                  {"tactile_contacts", g.contacts.size()},
                  {"selected", vector_json(g.selected)},
                  {"palm", pose_json(g.T_object_palm)},
                  {"perturbed_grasps", rows.size()},
                  {"perturbed_with_contacts", with_contacts},
                  {"perturbed_statuses", statuses}});
  }
  j["stable_grasps"] = st;
  j["perturbed_grasps"] = store.count_experience();
  j["complete"] = space > 0 && store.count_experience() == expected;
  std::cout << j.dump(2) << "\n";
}

// ---- experience query ----------------------------------------------------------------

struct QueryArgs {
  std::string db;
  GraspArgs grasp;
  int k = ex::AdjustOptions{}.k;
  int local = ex::AdjustOptions{}.local;
  std::string scope = "all";
  bool brute_force = false;
  bool json_out = false;
};

void run_query(const QueryArgs& a) {
  if (a.scope != "all" && a.scope != "object") throw Error("--scope: expected all or object");
  const ex::ExperienceData data = ex::load_experience(a.db);
  const GraspRun run = execute_grasp(a.grasp);
  const auto& hand = run.scene.hand();
  if (!data.stable.empty() && data.stable[0].dofs.size() != static_cast<Eigen::Index>(hand.dofs.size()))
    throw Error(a.db + ": built for another hand (DOF count differs from " + hand.name + ")");
  const sim::TactileSensor sensor(hand);
  const geometry::SurfaceIndex surface(run.scene.object().mesh);
  const sim::TactileReading reading = sim::read_tactile(sensor, surface, run.scene.object_pose(), run.result);
  const auto sel = ex::selected_dofs(hand);
  const ex::GraspSignature gx = ex::signature(reading.contacts, ex::selected_values(sel, run.result.state.dofs));
  int object_id = -1;
  if (a.scope == "object") {
    for (const auto& o : data.objects)
      if (o.name == a.grasp.object) object_id = o.id;
    if (object_id < 0) throw Error("--scope object: '" + a.grasp.object + "' is not in " + a.db);
  }
  std::vector<int> ids;
  const ex::ExperienceIndex index = ex::make_index(data, object_id, &ids);
  ex::AdjustOptions ao;
  ao.k = a.k;
  ao.local = a.local;
  ao.brute_force = a.brute_force;
  const auto t0 = std::chrono::steady_clock::now();
  const ex::AdjustResult r = ex::compute_adjustment(index, gx, ao);
  const double ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto name_of = [&](int object) {
    for (const auto& o : data.objects)
      if (o.id == object) return o.name;
    return std::to_string(object);
  };
  json nb = json::array();
  for (std::size_t i = 0; i < r.stable.size(); ++i) {
    const auto& g = data.stable[ids[r.stable[i].index]];
    // No sum when the query has no tactile contact (reference is empty) or the index
    // proved the neighbourhood worse than the chosen one (infinite).
    const bool has_sum = i < r.reference.size() && std::isfinite(r.reference[i]);
    nb.push_back({{"stable_id", g.id}, {"object", name_of(g.object_id)}, {"distance", r.stable[i].distance},
                  {"local_sum", has_sum ? json(r.reference[i]) : json(nullptr)}});
  }
  json j;
  j["grasp"] = {{"status", sim::status_name(run.result.status)},
                {"tactile_contacts", reading.contacts.size()},
                {"pads_in_contact", reading.pads_in_contact},
                {"palm", pose_json(run.scene.object_pose().inverse() * run.result.T_world_palm)}};
  j["neighbours"] = nb;
  j["decision"] = ex::to_string(r.decision);
  j["nearest_local"] = r.nearest_local;
  j["query_ms"] = ms;
  if (r.chosen >= 0) {
    const auto& g = data.stable[ids[r.chosen]];
    json m = json::array();
    for (const auto& x : r.matches) m.push_back({{"entry", x.entry}, {"distance", x.distance}});
    const Pose goal = run.scene.object_pose().inverse() * run.result.T_world_palm * r.adjustment.motion;
    j["adjustment"] = {{"stable_id", g.id},
                       {"object", name_of(g.object_id)},
                       {"local_matches", m},
                       {"used", r.used},
                       {"identity", r.adjustment.is_identity()},
                       {"motion", pose_json(r.adjustment.motion)},
                       {"selected_change", vector_json(r.adjustment.selected)},
                       {"goal_palm", pose_json(goal)}};
  }
  if (a.json_out) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("decision: %s (nearest stable grasp %.4f m, nearest local entry %.4f m, %zu contacts)\n",
              ex::to_string(r.decision), r.stable.front().distance, r.nearest_local, reading.contacts.size());
  if (r.chosen >= 0) {
    const Vec3 p = r.adjustment.motion.translation();
    std::printf("adjustment: move (%.4f, %.4f, %.4f) m, turn %.4f rad, selected DOFs change %s (%d entries used)\n",
                p.x(), p.y(), p.z(), rotation_angle(r.adjustment.motion), vector_json(r.adjustment.selected).dump().c_str(),
                r.used);
  }
}

// ---- experiment adjust ---------------------------------------------------------------

struct AdjustArgs {
  std::string spec, out = "adjust-results", db;
  std::vector<std::string> sets;
  std::uint64_t seed = 0;
  int trials = 0;
  int jobs = 0;
  bool quiet = false;
  bool json_out = false;
  bool no_plot = false;
};

void run_adjust(const AdjustArgs& a) {
  if (a.jobs < 0) throw Error("--jobs: expected >= 0");
  if (a.trials < 0) throw Error("--trials: expected >= 1");
  const xp::AdjustExperimentSpec spec = xp::load_adjust_experiment_spec(a.spec, a.sets);
  if (spec.experience_spec.empty() && a.db.empty())
    throw Error(a.spec + ": no experience_spec and no --db: nothing says which database to use");
  const ex::ExperienceSpec espec = spec.experience_spec.empty() ? ex::ExperienceSpec{} : ex::load_experience_spec(spec.experience_spec);
  const hand::HandModel hand = hand::HandModel::load(hand_of(espec));
  xp::ExperimentOptions eo;
  eo.threads = a.jobs;
  eo.progress = !a.quiet;
  eo.trials_override = a.trials;
  eo.seed_override = a.seed;
  eo.ranks = Ranks::of_job();
  // A database to build is built by rank 0 alone (`experience build` under mpirun shares it).
  std::string db;
  if (eo.ranks.root()) {
    fs::create_directories(a.out);
    db = xp::ensure_experience_db(
        {"experiment adjust", a.db, a.out, spec.experience_spec, catalog_of(espec), a.jobs, a.quiet}, espec, hand);
  }
  db = eo.ranks.broadcast(db);
  const ex::ExperienceData data = ex::load_experience(db);
  const xp::AdjustExperimentResult r = xp::run_adjust_experiment(spec, data, hand, catalog_of(espec), eo);
  if (!eo.ranks.root()) return;
  const int steps = static_cast<int>(r.overall.fraction_stable.size()) - 1;

  json j = xp::write_adjust_experiment_files(a.out, a.spec, db, data.spec, r);
  if (!a.no_plot) {
    const ScriptRun plot = run_plot_script("plot_adjust.py", {(fs::path(a.out) / "adjust.json").string(), a.out});
    if (!plot.ok) std::fprintf(stderr, "warning: the plots failed (%s)\n", plot.command.c_str());
    else j["plots"] = {(fs::path(a.out) / "adjust_distance.png").string(), (fs::path(a.out) / "adjust_stable.png").string()};
  }
  if (a.json_out) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("Fraction of grasps with epsilon > %.2f after the initial grasp (0) and each adjustment\n",
              spec.stable_epsilon);
  std::printf("%-18s", "object");
  for (int k = 0; k <= steps; ++k) std::printf(" %6d", k);
  std::printf("\n");
  auto row = [&](const std::string& n, const std::vector<double>& v, double scale, const char* fmt) {
    std::printf("%-18s", n.c_str());
    for (double x : v) std::printf(fmt, scale * x);
    std::printf("\n");
  };
  for (std::size_t o = 0; o < r.objects.size(); ++o) row(r.objects[o], r.per_object[o].fraction_stable, 1, " %6.2f");
  row("overall", r.overall.fraction_stable, 1, " %6.2f");
  std::printf("\nMean Eq. 6 distance to the nearest stable grasp (mm)\n");
  for (std::size_t o = 0; o < r.objects.size(); ++o) row(r.objects[o], r.per_object[o].mean_distance, 1e3, " %6.1f");
  row("overall", r.overall.mean_distance, 1e3, " %6.1f");
  std::printf("\n%zu trials in %.1f s; results in %s\n", r.trials.size(), r.seconds, a.out.c_str());
}

}  // namespace

void add_experience_commands(CLI::App& app) {
  auto* exp = app.add_subcommand("experience", "Tactile-experience database (paper Sec. 4.1-4.3)");
  exp->require_subcommand(1);

  auto ba = std::make_shared<BuildArgs>();
  auto* build = exp->add_subcommand("build", "Build (or resume) the experience database (Algorithm 2)");
  build->add_option("--spec", ba->spec, "Experience spec YAML (problems/paper/experience.yaml)")->required();
  add_set_option(*build, ba->sets, "experience-spec");
  build->add_option("--out", ba->out, "SQLite file; an existing one of the same spec is resumed")->required();
  build->add_option("--jobs", ba->jobs, "OpenMP threads (0: all)")->capture_default_str();
  build->add_flag("--quiet", ba->quiet, "No progress on stderr");
  build->callback([ba] { run_build(*ba); });

  auto file = std::make_shared<std::string>();
  auto* info = exp->add_subcommand("info", "Summary of an experience database (JSON)");
  info->add_option("file", *file, "Experience database SQLite file")->required();
  info->callback([file] { run_info(*file); });

  auto qa = std::make_shared<QueryArgs>();
  auto* query = exp->add_subcommand(
      "query", "Execute a grasp (on the table by default), read the pads, query the database: neighbours, decision, adjustment");
  query->add_option("--db", qa->db, "Experience database SQLite file")->required();
  qa->grasp.table = true;  // the database's grasps were executed on the table
  add_grasp_options(*query, qa->grasp);
  query->add_option("--k", qa->k, "Stable neighbours (Algorithm 1)")->capture_default_str();
  query->add_option("--local", qa->local, "Nearest local entries per neighbour")->capture_default_str();
  query->add_option("--scope", qa->scope, "all: every stable grasp; object: those of --object")->capture_default_str();
  query->add_flag("--brute-force", qa->brute_force, "Search without the index");
  query->add_flag("--json", qa->json_out, "JSON on stdout");
  query->callback([qa] { run_query(*qa); });

  CLI::App* experiment = app.get_subcommand("experiment");
  auto aa = std::make_shared<AdjustArgs>();
  auto* adj = experiment->add_subcommand(
      "adjust", "Hand adjustment in simulation (Sec. 5.2.3, Figs. 13 and 14): pose errors, then 5 adjustments");
  adj->add_option("--spec", aa->spec, "Simulation spec YAML (problems/paper/simulation.yaml)")->required();
  add_set_option(*adj, aa->sets, "adjust-spec");
  adj->add_option("--seed", aa->seed, "Override the spec's seed (> 0)");
  adj->add_option("--trials", aa->trials, "Override the pose errors per object");
  adj->add_option("--out", aa->out, "Output folder: adjust.json, adjust_summary.csv, adjust_trials.csv, PNG plots")
      ->capture_default_str();
  adj->add_option("--db", aa->db, "Experience database (default OUT/experience.sqlite; built from the spec's "
                                  "experience_spec when missing or incomplete)");
  adj->add_option("--jobs", aa->jobs, "OpenMP threads (0: all)")->capture_default_str();
  adj->add_flag("--quiet", aa->quiet, "No progress on stderr");
  adj->add_flag("--no-plot", aa->no_plot, "Skip the PNG plots");
  adj->add_flag("--json", aa->json_out, "JSON on stdout");
  adj->callback([aa] { run_adjust(*aa); });
}

}  // namespace tg::cli
