// explore, explore-and-plan, experiment patches: tactile exploration of the local
// geometry, quadric patches (Eq. 8) and planning an adjustment on them (Sec. 4.4-4.5).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli/commands.hpp"
#include "cli/grasp_options.hpp"
#include "tactigrasp/collision/world.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/json.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/geometry/mesh_io.hpp"
#include "tactigrasp/planning/explore.hpp"
#include "tactigrasp/experiments/patches.hpp"
#include "tactigrasp/planning/patch_planning.hpp"
#include "tactigrasp/sim/scene.hpp"

namespace tg::cli {
namespace {

using nlohmann::json;
namespace xp = tg::experiments;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

json dofs_json(const hand::HandModel& hand, const Eigen::VectorXd& dofs) {
  json j = json::object();
  for (int d = 0; d < hand.num_dofs(); ++d) j[hand.dofs[d].name] = dofs[d];
  return j;
}

json exploration_json(const planning::ExplorationResult& e) {
  json groups = json::array();
  for (const auto& g : e.groups) groups.push_back({{"name", g.name}, {"points", g.points.size()}});
  return {{"status", planning::to_string(e.status)},
          {"message", e.message},
          {"waypoints", e.waypoints.size()},
          {"waypoints_with_contact", e.waypoints_with_contact},
          {"groups", groups},
          {"seconds", e.seconds}};
}

json patches_json(const planning::PatchSet& s) {
  json j = json::array();
  for (const auto& p : s.patches)
    j.push_back({{"name", p.name},
                 {"status", planning::to_string(p.status)},
                 {"points", p.points.size()},
                 {"rms_mm", p.rms * 1e3},
                 {"rms_all_mm", p.rms_all * 1e3},
                 {"outliers", p.outliers}});
  return j;
}

json plan_json(const hand::HandModel& hand, const planning::AdjustmentPlan& a) {
  json j = {{"status", planning::to_string(a.status)},
            {"found", a.found},
            {"evaluations", a.plan.evaluations},
            {"seconds", a.seconds},
            {"torque_centre", {a.torque_centre.x(), a.torque_centre.y(), a.torque_centre.z()}},
            {"torque_scale", a.torque_scale}};
  if (a.found) {
    j["epsilon_on_patches"] = a.epsilon;
    j["planned_epsilon"] = a.planned_epsilon;
    j["worst_replay_epsilon"] = a.worst_replay_epsilon;
    j["kept_current"] = a.kept_current;
    j["adjustment"] = {{"frame", "current palm frame"}, {"palm", pose_json(a.T_palm_goal)},
                       {"dofs", dofs_json(hand, a.goal_dofs)},
                       {"translation_mm", a.T_palm_goal.translation().norm() * 1e3},
                       {"rotation_deg", rotation_angle(a.T_palm_goal) * 180.0 / kPi}};
  }
  return j;
}

// ---- the options shared by explore and explore-and-plan ----

struct ExploreArgs {
  GraspArgs grasp;
  planning::ExploreOptions explore;
  planning::PatchFitOptions fit;
  std::string loss = "huber";
  std::string out, mesh_out;
  planning::AdjustmentPlanOptions plan;
  bool json = false;
};

void add_explore_options(CLI::App& cmd, ExploreArgs& a) {
  add_grasp_options(cmd, a.grasp);
  auto& e = a.explore;
  cmd.add_option("--x-min", e.x_min, "Waypoints: palm x offsets from, metres")->capture_default_str();
  cmd.add_option("--x-max", e.x_max, "... to")->capture_default_str();
  cmd.add_option("--z-min", e.z_min, "Waypoints: palm z (approach) offsets from, metres (< 0: backed off)")
      ->capture_default_str();
  cmd.add_option("--z-max", e.z_max, "... to")->capture_default_str();
  cmd.add_option("--step", e.step, "Waypoint spacing, metres")->capture_default_str();
  cmd.add_option("--threads", e.threads, "OpenMP threads for the waypoints (0: default)")->capture_default_str();
  cmd.add_option("--loss", a.loss, "Robust loss of the patch fit")
      ->check(CLI::IsMember({"none", "huber", "cauchy", "soft_l1"}))
      ->capture_default_str();
  cmd.add_option("--loss-scale", a.fit.loss_scale, "Scale of the robust loss, metres")->capture_default_str();
  cmd.add_option("--outlier-distance", a.fit.outlier_distance, "Residuals above this are outliers, metres")
      ->capture_default_str();
  cmd.add_option("--mesh-margin", a.fit.mesh_margin, "Patch meshes extend this far beyond the points, metres")
      ->capture_default_str();
}

void add_adjustment_planner_options(CLI::App& cmd, planning::AdjustmentPlanOptions& o) {
  auto& p = o.planner;
  cmd.add_option("--algorithm", p.algorithm, "Planner algorithm (as `plan`)")->capture_default_str();
  cmd.add_option("--max-evaluations", p.max_evaluations, "Objective evaluations over all starts")->capture_default_str();
  renamed_flag(cmd, "--max-evals", "--max-evaluations");
  cmd.add_option("--starts", p.starts, "Planner starts (run in parallel)")->capture_default_str();
  cmd.add_option("--target-epsilon", p.target_epsilon, "A start stops at this epsilon (0: whole budget)")
      ->capture_default_str();
  cmd.add_option("--seed", p.seed, "Planner seed")->capture_default_str();
  cmd.add_option("--backoff", o.backoff, "Search reference: current palm backed off this far, metres")
      ->capture_default_str();
}

// The scene (on the table if asked) with the object moved by the pose error, and the
// initial grasp, planned for the nominal pose, executed on it.
struct Prepared {
  std::unique_ptr<const hand::HandModel> hand;  ///< the scene points to it
  sim::Scene scene;
  sim::AutograspResult initial;
  planning::ExecutedGrasp initial_quality;
};

Prepared prepare(ExploreArgs& a) {
  a.fit.loss = planning::robust_loss_from_string(a.loss);
  a.fit.validate();
  a.explore.validate();
  auto hand = std::make_unique<const hand::HandModel>(hand::HandModel::load(a.grasp.hand));
  sim::Scene scene = grasp_scene(a.grasp, *hand);
  const sim::GraspSpec start = start_grasp(a.grasp, scene);
  sim::AutograspOptions ao;
  ao.approach = !a.grasp.no_approach;
  sim::AutograspResult initial = sim::execute_grasp(scene, start, ao);
  if (initial.status == sim::AutograspStatus::in_collision_at_start)
    throw Error("the initial grasp starts in collision: " + initial.message);
  const auto& obj = scene.object();
  planning::ExecutedGrasp q =
      planning::evaluate_on_object(initial, obj.mesh, obj.mass.center_of_mass, scene.object_pose(), obj.info.friction);
  return {std::move(hand), std::move(scene), std::move(initial), std::move(q)};
}

json patch_error_json(const planning::PatchSetError& err) {
  return {{"mesh_rms", err.mesh.rms * 1e3}, {"mesh_max", err.mesh.max * 1e3}, {"points_rms", err.points.rms * 1e3}};
}

json initial_json(const Prepared& p) {
  return {{"status", sim::status_name(p.initial.status)},
          {"contacts", p.initial_quality.contacts},
          {"epsilon", p.initial_quality.quality.epsilon}};
}

void run_explore(ExploreArgs a) {
  if (a.out.empty()) throw Error("--out: required (the patch file to write)");
  const Prepared p = prepare(a);
  const auto& hand = p.scene.hand();
  const planning::ExplorationResult e =
      planning::explore(p.scene, p.initial.T_world_palm, p.initial.state.dofs, a.explore);
  const auto t0 = Clock::now();
  const planning::PatchSet set =
      planning::make_patch_set(p.scene, e, p.initial.state.dofs, planning::fit_patches(hand, e, a.fit), a.fit);
  const double fit_seconds = since(t0);
  planning::save_patch_set(a.out, set);
  if (!a.mesh_out.empty()) {
    const geometry::TriMesh m = planning::patches_mesh(set.patches, set.fit);
    if (m.empty()) throw Error("--mesh-out: no patch was fitted; nothing to write");
    geometry::save_mesh(m, a.mesh_out);
  }
  json j = {{"object", p.scene.object().info.name},
            {"initial_grasp", initial_json(p)},
            {"exploration", exploration_json(e)},
            {"patches", patches_json(set)},
            {"patch_error_mm", patch_error_json(planning::patch_set_error(set, p.scene))},
            {"fit_seconds", fit_seconds},
            {"out", a.out}};
  if (!a.mesh_out.empty()) j["mesh_out"] = a.mesh_out;
  std::cout << j.dump(2) << '\n';
}

void run_explore_and_plan(ExploreArgs a) {
  Prepared p = prepare(a);
  const auto& obj = p.scene.object();
  const planning::ExplorePlanResult r =
      planning::explore_and_plan(p.scene, p.initial.T_world_palm, p.initial.state.dofs, a.explore, a.fit, a.plan);
  planning::ExecutedGrasp executed;
  double execute_seconds = 0;
  if (r.plan.found) {
    const auto t0 = Clock::now();
    executed = planning::evaluate_on_object(
        sim::execute_adjustment(p.scene.hand(), p.scene.world(), r.set.T_world_frame * r.plan.T_frame_goal,
                                r.plan.goal_dofs),
        obj.mesh, obj.mass.center_of_mass, p.scene.object_pose(), obj.info.friction);
    execute_seconds = since(t0);
  }
  if (!a.out.empty()) planning::save_patch_set(a.out, r.set);
  const double eps = r.plan.found ? executed.quality.epsilon : 0.0;
  const double explore_fit_plan = r.explore_seconds + r.fit_seconds + r.plan_seconds;
  if (!a.json) {
    std::size_t points = 0;
    for (const auto& g : r.exploration.groups) points += g.points.size();
    std::printf("%s: initial epsilon %.4f; %zu points; plan %s, epsilon on patches %.4f, on the object %.4f; "
                "explore %.3f s + fit %.3f s + plan %.3f s\n",
                obj.info.name.c_str(), p.initial_quality.quality.epsilon, points, planning::to_string(r.plan.status),
                r.plan.epsilon, eps, r.explore_seconds, r.fit_seconds, r.plan_seconds);
    return;
  }
  json j = {{"object", obj.info.name},
            {"initial_grasp", initial_json(p)},
            {"exploration", exploration_json(r.exploration)},
            {"patches", patches_json(r.set)},
            {"patch_error_mm", patch_error_json(planning::patch_set_error(r.set, p.scene))},
            {"plan", plan_json(p.scene.hand(), r.plan)},
            {"executed", {{"status", r.plan.found ? sim::status_name(executed.grasp.status) : "not_run"},
                          {"contacts", executed.contacts},
                          {"epsilon", eps}}},
            {"timings", {{"explore", r.explore_seconds}, {"fit", r.fit_seconds}, {"plan", r.plan_seconds},
                         {"explore_fit_plan", explore_fit_plan}, {"execute", execute_seconds}}}};
  if (!r.plan.message.empty()) j["message"] = r.plan.message;
  std::cout << j.dump(2) << '\n';
}

// ---- experiment patches ----

struct PatchesArgs {
  std::string spec;
  std::vector<std::string> sets;
  std::string hand = kDefaultHand.path();
  std::string catalog = kDefaultCatalog.path();
  std::optional<std::uint64_t> seed;
  std::optional<int> trials;
  std::string out;
  int jobs = 0;
  bool json = false;
};

void run_patches_experiment(const PatchesArgs& a) {
  xp::PatchesExperimentSpec s = xp::load_patches_experiment_spec(a.spec, a.sets);
  if (a.seed) s.seed = *a.seed;
  if (a.trials) s.trials = *a.trials;
  if (s.trials < 1) throw Error("--trials: expected at least 1");
  if (a.jobs < 0) throw Error("--jobs: expected >= 0");
  const hand::HandModel hand = hand::HandModel::load(a.hand);
  xp::ExperimentOptions eo;
  eo.threads = a.jobs;
  eo.ranks = Ranks::of_job();
  const xp::PatchesExperimentResult r = xp::run_patches_experiment(s, hand, a.catalog, eo);
  if (!eo.ranks.root()) return;
  const json out = a.out.empty() ? xp::patches_experiment_json(a.spec, s, r)
                                 : xp::write_patches_experiment_files(a.out, a.spec, s, r);
  if (a.json) {
    std::cout << out.dump(2) << '\n';
    return;
  }
  std::printf("patches: %d trials; epsilon > %.2f: no adjustment %.2f, patch plan %.2f, true-mesh plan %.2f; "
              "patch RMS %.2f mm; explore+fit+plan %.2f s mean\n",
              r.all.trials, s.epsilon_threshold, r.all.no_adjustment, r.all.patch_plan, r.all.true_mesh_plan,
              r.all.patch_mesh_rms * 1e3, r.all.mean_explore_fit_plan_s);
}

}  // namespace

void add_explore_commands(CLI::App& app) {
  auto ea = std::make_shared<ExploreArgs>();
  CLI::App* ex = app.add_subcommand(
      "explore",
      "Execute a grasp, explore the surface around it with the tactile pads (grid of palm x/z waypoints) and fit "
      "quadric patches per sensor link (Sec. 4.4); writes the patch file");
  add_explore_options(*ex, *ea);
  ex->add_option("--out", ea->out, "Patch file to write (JSON)")->required();
  ex->add_option("--mesh-out", ea->mesh_out, "Also write the patch meshes (OFF, OBJ, PLY, STL), start palm frame");
  ex->callback([ea] { run_explore(*ea); });

  auto pa = std::make_shared<ExploreArgs>();
  CLI::App* ep = app.add_subcommand(
      "explore-and-plan",
      "Grasp, explore, fit patches, plan an adjustment on them and execute it on the true object (Sec. 4.4-4.6)");
  add_explore_options(*ep, *pa);
  add_adjustment_planner_options(*ep, pa->plan);
  ep->add_option("--out", pa->out, "Also write the patch file (JSON)");
  ep->add_flag("--json", pa->json, "JSON on stdout: adjustment, epsilons, timings");
  ep->callback([pa] { run_explore_and_plan(*pa); });

  CLI::App* experiment = app.get_subcommand("experiment");
  auto xa = std::make_shared<PatchesArgs>();
  CLI::App* patches_cmd = experiment->add_subcommand(
      "patches",
      "Planning on explored patches on the paper's objects with pose errors, against planning on the true mesh "
      "and no adjustment; writes OUT/patches.csv and OUT/patches.json");
  patches_cmd->add_option("--spec", xa->spec, "Experiment spec YAML (problems/paper/patches.yaml)")->required();
  add_set_option(*patches_cmd, xa->sets, "patches-spec");
  patches_cmd->add_option_function<std::uint64_t>("--seed", [xa](std::uint64_t v) { xa->seed = v; }, "Override the spec's seed");
  patches_cmd->add_option_function<int>("--trials", [xa](int v) { xa->trials = v; }, "Override the trials per object");
  patches_cmd->add_option("--out", xa->out, "Output folder (CSV, JSON, the first trial's patches and meshes)");
  patches_cmd->add_option("--hand", xa->hand, "Hand directory")->default_str(kDefaultHand.shown());
  patches_cmd->add_option("--catalog", xa->catalog, "Object catalog YAML")->default_str(kDefaultCatalog.shown());
  patches_cmd->add_option("--jobs", xa->jobs, "OpenMP threads of the exploration and the planners (0: all)")
      ->capture_default_str();
  patches_cmd->add_flag("--json", xa->json, "JSON summary on stdout");
  patches_cmd->callback([xa] { run_patches_experiment(*xa); });
}

}  // namespace tg::cli
