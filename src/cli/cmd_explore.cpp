// explore, explore-and-plan, experiment patches (issue 8): tactile exploration of the
// local geometry, quadric patches (Eq. 8) and planning an adjustment on them (Sec. 4.4-4.5).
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
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/geometry/mesh_io.hpp"
#include "tactigrasp/planning/explore.hpp"
#include "tactigrasp/planning/patch_planning.hpp"
#include "tactigrasp/sim/pose_error.hpp"

namespace tg::cli {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

json pose_json(const Pose& T) {
  const Eigen::Quaterniond q(T.linear());
  const Vec3 t = T.translation();
  return {{"position", {t.x(), t.y(), t.z()}}, {"orientation_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

json dofs_json(const hand::HandModel& hand, const Eigen::VectorXd& dofs) {
  json j = json::object();
  for (int d = 0; d < hand.num_dofs(); ++d) j[hand.dofs[d].name] = dofs[d];
  return j;
}

// The simulated scene of one trial: the true object pose (optionally on the table, with a
// pose error the robot does not know) and the initial grasp, executed on it from the palm
// pose planned for the nominal pose.
struct Trial {
  Pose T_world_object = Pose::Identity();
  bool table = false;
  sim::AutograspResult initial;
  planning::ExecutedGrasp initial_quality;
};

Trial run_initial_grasp(const Scene& scene, const sim::GraspSpec& start, bool table, const sim::PoseError& error,
                        bool approach) {
  const auto& obj = scene.object;
  Trial t;
  t.table = table;
  const Pose T_world_nominal = table ? sim::table_top_pose(obj.mesh) : Pose::Identity();
  t.T_world_object = sim::apply_pose_error(T_world_nominal, error, T_world_nominal * obj.mass.center_of_mass);
  collision::World world(scene.hand, obj.mesh);
  world.set_object_pose(t.T_world_object);
  if (table) world.set_table(Vec3::UnitZ(), 0.0);
  sim::AutograspOptions ao;
  ao.approach = approach;
  t.initial = sim::autograsp(scene.hand, world, T_world_nominal * start.T_object_palm,
                             scene.hand.state_from_dofs(start.dofs), ao);
  t.initial_quality = planning::evaluate_on_object(t.initial, obj.mesh, obj.mass.center_of_mass, t.T_world_object,
                                                   obj.info.friction);
  return t;
}

planning::ExploreScene explore_scene(const Scene& scene, const Trial& t) {
  return {&scene.object.mesh, t.T_world_object, t.table, Vec3::UnitZ(), 0.0};
}

// Exploration, fits, planning on the patches and execution of the adjustment on the true
// object, timed.
struct Pipeline {
  planning::ExplorationResult exploration;
  planning::PatchSet set;
  planning::AdjustmentPlan plan;
  planning::ExecutedGrasp executed;  ///< valid when plan.found
  double explore_seconds = 0, fit_seconds = 0, plan_seconds = 0, execute_seconds = 0;
  double total() const { return explore_seconds + fit_seconds + plan_seconds; }
};

Pipeline run_pipeline(const Scene& scene, const Trial& t, const planning::ExploreOptions& eo,
                      const planning::PatchFitOptions& fo, planning::AdjustmentPlanOptions po) {
  const auto& hand = scene.hand;
  const auto& obj = scene.object;
  Pipeline p;
  const planning::ExploreScene es = explore_scene(scene, t);
  auto t0 = Clock::now();
  p.exploration = planning::explore(hand, es, t.initial.T_world_palm, t.initial.state.dofs, eo);
  p.explore_seconds = since(t0);
  t0 = Clock::now();
  p.set = planning::make_patch_set(hand, es, p.exploration, t.initial.state.dofs,
                                   planning::fit_patches(hand, p.exploration, fo), fo);
  p.fit_seconds = since(t0);
  const bool any = std::any_of(p.set.patches.begin(), p.set.patches.end(),
                               [](const planning::Patch& q) { return q.status == planning::PatchStatus::ok; });
  if (!any) {
    p.plan.message = "no patch fitted: " + p.exploration.message;
    return p;
  }
  t0 = Clock::now();
  po.objective.mu = obj.info.friction;
  p.plan = planning::plan_on_patches(hand, p.set, po);
  p.plan_seconds = since(t0);
  if (p.plan.found) {
    t0 = Clock::now();
    collision::World world(hand, obj.mesh);
    world.set_object_pose(t.T_world_object);
    if (t.table) world.set_table(Vec3::UnitZ(), 0.0);
    p.executed = planning::evaluate_on_object(
        sim::execute_adjustment(hand, world, p.set.T_world_frame * p.plan.T_frame_goal, p.plan.goal_dofs), obj.mesh,
        obj.mass.center_of_mass, t.T_world_object, obj.info.friction);
    p.execute_seconds = since(t0);
  }
  return p;
}

// Patch-mesh vertices (and the fitted surface above the explored points) against the true
// surface, in the object frame.
struct PatchError {
  planning::SurfaceError mesh, points;
};

PatchError patch_error(const Scene& scene, const Trial& t, const planning::PatchSet& set) {
  const Pose T_object_frame = t.T_world_object.inverse() * set.T_world_frame;
  std::vector<Vec3> vertices, above;
  for (const auto& v : planning::patches_mesh(set.patches, set.fit).vertices) vertices.push_back(T_object_frame * v);
  for (const auto& p : set.patches) {
    if (p.status != planning::PatchStatus::ok) continue;
    const Pose T_patch_ref = p.T_ref_patch.inverse();
    for (const auto& q : p.points) {
      const Vec3 l = T_patch_ref * q;
      above.push_back(T_object_frame * (p.T_ref_patch * Vec3(l.x(), l.y(), planning::quadric_height(p.coefficients, l.x(), l.y()))));
    }
  }
  return {planning::surface_error(vertices, scene.object.mesh), planning::surface_error(above, scene.object.mesh)};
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
  bool table = false;
  std::vector<double> pose_error;  ///< x, y (m), theta (deg)
  planning::ExploreOptions explore;
  planning::PatchFitOptions fit;
  std::string loss = "huber";
  std::string out, mesh_out;
  planning::AdjustmentPlanOptions plan;
  bool json = false;
};

void add_explore_options(CLI::App& cmd, ExploreArgs& a) {
  add_grasp_options(cmd, a.grasp);
  cmd.add_flag("--table", a.table, "Stand the object on a table (z = 0), which also blocks the hand");
  cmd.add_option("--pose-error", a.pose_error,
                 "x y theta: move the object by (x, y) metres and turn it theta degrees about the vertical through "
                 "its centre of mass after the grasp was placed (the paper's pose error)")
      ->expected(3);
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
  cmd.add_option("--max-evals", p.max_evaluations, "Objective evaluations over all starts")->capture_default_str();
  cmd.add_option("--starts", p.starts, "Planner starts (run in parallel)")->capture_default_str();
  cmd.add_option("--target-epsilon", p.target_epsilon, "A start stops at this epsilon (0: whole budget)")
      ->capture_default_str();
  cmd.add_option("--seed", p.seed, "Planner seed")->capture_default_str();
  cmd.add_option("--backoff", o.backoff, "Search reference: current palm backed off this far, metres")
      ->capture_default_str();
}

struct Prepared {
  Scene scene;
  Trial trial;
};

Prepared prepare(ExploreArgs& a) {
  a.fit.loss = planning::robust_loss_from_string(a.loss);
  a.fit.validate();
  a.explore.validate();
  if (!(a.grasp.scale_to >= 0) || !std::isfinite(a.grasp.scale_to))
    throw Error("--scale-to: expected a length >= 0 in metres");
  Prepared p{load_scene(a.grasp.hand, a.grasp.object, a.grasp.catalog, a.grasp.scale_to), {}};
  sim::PoseError err;
  if (!a.pose_error.empty()) {
    err.x = a.pose_error[0];
    err.y = a.pose_error[1];
    err.theta = deg_to_rad(a.pose_error[2]);
  }
  p.trial = run_initial_grasp(p.scene, start_grasp(a.grasp, p.scene), a.table, err, !a.grasp.no_approach);
  if (p.trial.initial.status == sim::AutograspStatus::in_collision_at_start)
    throw Error("the initial grasp starts in collision: " + p.trial.initial.message);
  return p;
}

json initial_json(const Trial& t) {
  return {{"status", sim::status_name(t.initial.status)},
          {"contacts", t.initial_quality.contacts},
          {"epsilon", t.initial_quality.quality.epsilon}};
}

void run_explore(ExploreArgs a) {
  if (a.out.empty()) throw Error("--out: required (the patch file to write)");
  Prepared p = prepare(a);
  const auto& hand = p.scene.hand;
  const planning::ExploreScene es = explore_scene(p.scene, p.trial);
  const planning::ExplorationResult e = planning::explore(hand, es, p.trial.initial.T_world_palm, p.trial.initial.state.dofs, a.explore);
  const auto t0 = Clock::now();
  const planning::PatchSet set = planning::make_patch_set(hand, es, e, p.trial.initial.state.dofs,
                                                          planning::fit_patches(hand, e, a.fit), a.fit);
  const double fit_seconds = since(t0);
  planning::save_patch_set(a.out, set);
  if (!a.mesh_out.empty()) {
    const geometry::TriMesh m = planning::patches_mesh(set.patches, set.fit);
    if (m.empty()) throw Error("--mesh-out: no patch was fitted; nothing to write");
    geometry::save_mesh(m, a.mesh_out);
  }
  const PatchError err = patch_error(p.scene, p.trial, set);
  json j = {{"object", p.scene.object.info.name},
            {"initial_grasp", initial_json(p.trial)},
            {"exploration", exploration_json(e)},
            {"patches", patches_json(set)},
            {"patch_error_mm", {{"mesh_rms", err.mesh.rms * 1e3}, {"mesh_max", err.mesh.max * 1e3},
                                {"points_rms", err.points.rms * 1e3}}},
            {"fit_seconds", fit_seconds},
            {"out", a.out}};
  if (!a.mesh_out.empty()) j["mesh_out"] = a.mesh_out;
  std::cout << j.dump(2) << '\n';
}

void run_explore_and_plan(ExploreArgs a) {
  Prepared p = prepare(a);
  const Pipeline r = run_pipeline(p.scene, p.trial, a.explore, a.fit, a.plan);
  if (!a.out.empty()) planning::save_patch_set(a.out, r.set);
  const PatchError err = patch_error(p.scene, p.trial, r.set);
  const double eps = r.plan.found ? r.executed.quality.epsilon : 0.0;
  if (!a.json) {
    std::size_t points = 0;
    for (const auto& g : r.exploration.groups) points += g.points.size();
    std::printf("%s: initial epsilon %.4f; %zu points; plan %s, epsilon on patches %.4f, on the object %.4f; "
                "explore %.3f s + fit %.3f s + plan %.3f s\n",
                p.scene.object.info.name.c_str(), p.trial.initial_quality.quality.epsilon, points,
                planning::to_string(r.plan.status), r.plan.epsilon, eps, r.explore_seconds, r.fit_seconds, r.plan_seconds);
    return;
  }
  json j = {{"object", p.scene.object.info.name},
            {"initial_grasp", initial_json(p.trial)},
            {"exploration", exploration_json(r.exploration)},
            {"patches", patches_json(r.set)},
            {"patch_error_mm", {{"mesh_rms", err.mesh.rms * 1e3}, {"mesh_max", err.mesh.max * 1e3},
                                {"points_rms", err.points.rms * 1e3}}},
            {"plan", plan_json(p.scene.hand, r.plan)},
            {"executed", {{"status", r.plan.found ? sim::status_name(r.executed.grasp.status) : "not_run"},
                          {"contacts", r.executed.contacts},
                          {"epsilon", eps}}},
            {"timings", {{"explore", r.explore_seconds}, {"fit", r.fit_seconds}, {"plan", r.plan_seconds},
                         {"explore_fit_plan", r.total()}, {"execute", r.execute_seconds}}}};
  if (!r.plan.message.empty()) j["message"] = r.plan.message;
  std::cout << j.dump(2) << '\n';
}

// ---- experiment patches ----

struct PatchesSpec {
  std::vector<std::string> objects;
  int trials = 10;
  std::uint64_t seed = 1;
  double error_x = 0.03, error_y = 0.03, error_theta = deg_to_rad(20.0);
  struct Approach {
    Vec3 direction = Vec3::UnitX();  ///< object frame, from the centre of mass toward the palm
    double roll = 0, spread = 0;
  };
  Approach approach;                            ///< the initial grasp
  std::map<std::string, Approach> approach_for;  ///< per-object overrides
  planning::ExploreOptions explore;
  planning::PatchFitOptions fit;
  planning::AdjustmentPlanOptions plan;
  double epsilon_threshold = 0.1;
};

PatchesSpec load_patches_spec(const std::string& path) {
  const YamlNode y = load_yaml_file(path);
  y.check_keys({"objects", "trials", "seed", "pose_error", "initial_grasp", "exploration", "fit", "planner",
                "epsilon_threshold"});
  PatchesSpec s;
  const YamlNode objs = y["objects"];
  for (std::size_t i = 0; i < objs.size(); ++i) s.objects.push_back(objs[i].as<std::string>());
  if (s.objects.empty()) y["objects"].fail("expected at least one object");
  s.trials = y.get("trials", s.trials);
  s.seed = y.get("seed", s.seed);
  s.epsilon_threshold = y.get("epsilon_threshold", s.epsilon_threshold);
  if (y.has("pose_error")) {
    const YamlNode e = y["pose_error"];
    e.check_keys({"x", "y", "theta_deg"});
    s.error_x = e.get("x", s.error_x);
    s.error_y = e.get("y", s.error_y);
    s.error_theta = deg_to_rad(e.get("theta_deg", rad_to_deg(s.error_theta)));
    if (!(s.error_x >= 0 && s.error_y >= 0 && s.error_theta >= 0)) e.fail("expected half-widths >= 0");
  }
  auto approach = [](const YamlNode& g, PatchesSpec::Approach a) {
    if (g.has("approach_dir")) {
      const auto d = g["approach_dir"].as_numbers(3);
      a.direction = Vec3(d[0], d[1], d[2]);
      if (!(a.direction.norm() > 0)) g["approach_dir"].fail("expected a non-zero direction");
    }
    a.roll = g.get("roll", a.roll);
    a.spread = g.get("spread", a.spread);
    return a;
  };
  if (y.has("initial_grasp")) {
    const YamlNode g = y["initial_grasp"];
    g.check_keys({"approach_dir", "roll", "spread", "objects"});
    s.approach = approach(g, s.approach);
    if (g.has("objects"))
      for (const auto& name : g["objects"].keys()) {
        const YamlNode o = g["objects"][name];
        o.check_keys({"approach_dir", "roll", "spread"});
        s.approach_for[name] = approach(o, s.approach);
      }
  }
  if (y.has("exploration")) {
    const YamlNode e = y["exploration"];
    e.check_keys({"x_min", "x_max", "z_min", "z_max", "step"});
    auto& o = s.explore;
    o.x_min = e.get("x_min", o.x_min), o.x_max = e.get("x_max", o.x_max);
    o.z_min = e.get("z_min", o.z_min), o.z_max = e.get("z_max", o.z_max);
    o.step = e.get("step", o.step);
  }
  if (y.has("fit")) {
    const YamlNode f = y["fit"];
    f.check_keys({"loss", "loss_scale", "outlier_distance", "mesh_margin"});
    if (f.has("loss")) {
      try {
        s.fit.loss = planning::robust_loss_from_string(f["loss"].as<std::string>());
      } catch (const Error& e) {
        f["loss"].fail(e.what());
      }
    }
    s.fit.loss_scale = f.get("loss_scale", s.fit.loss_scale);
    s.fit.outlier_distance = f.get("outlier_distance", s.fit.outlier_distance);
    s.fit.mesh_margin = f.get("mesh_margin", s.fit.mesh_margin);
  }
  if (y.has("planner")) {
    const YamlNode p = y["planner"];
    p.check_keys({"algorithm", "max_evaluations", "starts", "target_epsilon", "backoff", "position_bound",
                  "angle_bound_deg", "replay_offset", "keep_current"});
    auto& o = s.plan.planner;
    o.algorithm = p.get("algorithm", o.algorithm);
    o.max_evaluations = p.get("max_evaluations", o.max_evaluations);
    o.starts = p.get("starts", o.starts);
    o.target_epsilon = p.get("target_epsilon", o.target_epsilon);
    s.plan.backoff = p.get("backoff", s.plan.backoff);
    s.plan.replay_offset = p.get("replay_offset", s.plan.replay_offset);
    s.plan.keep_current = p.get("keep_current", s.plan.keep_current);
    s.plan.bounds.position = p.get("position_bound", s.plan.bounds.position);
    s.plan.bounds.angle = deg_to_rad(p.get("angle_bound_deg", rad_to_deg(s.plan.bounds.angle)));
  }
  try {
    s.explore.validate();
    s.fit.validate();
    s.plan.validate();
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  if (s.trials < 1) y["trials"].fail("expected at least 1");
  return s;
}

struct PatchesArgs {
  std::string spec;
  std::string hand = kDefaultHand.path();
  std::string catalog = kDefaultCatalog.path();
  std::optional<std::uint64_t> seed;
  std::optional<int> trials;
  std::string out;
  bool json = false;
};

struct TrialRow {
  std::string object;
  int trial = 0;
  sim::PoseError error;
  double eps_initial = 0, eps_patches = 0, eps_patch_plan = 0, eps_true_plan = 0;
  bool patch_found = false, true_found = false;
  int points = 0, patches = 0;
  double mesh_rms = 0, points_rms = 0;
  double explore_s = 0, fit_s = 0, plan_s = 0, true_plan_s = 0;
};

void run_patches_experiment(const PatchesArgs& a) {
  PatchesSpec s = load_patches_spec(a.spec);
  if (a.seed) s.seed = *a.seed;
  if (a.trials) s.trials = *a.trials;
  if (s.trials < 1) throw Error("--trials: expected at least 1");
  if (!a.out.empty()) std::filesystem::create_directories(a.out);
  std::vector<TrialRow> rows;
  Progress progress("experiment patches", static_cast<std::uint64_t>(s.objects.size()) * s.trials);
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    const Scene scene = load_scene(a.hand, s.objects[o], a.catalog, 0.0);
    const auto& hand = scene.hand;
    const auto& obj = scene.object;
    const auto it = s.approach_for.find(s.objects[o]);
    const PatchesSpec::Approach& ap = it == s.approach_for.end() ? s.approach : it->second;
    sim::GraspSpec start;
    start.dofs = hand.default_dofs();
    start.dofs[hand.dof_index("spread")] = ap.spread;
    start.T_object_palm = sim::palm_pose_from_direction(hand, hand.state_from_dofs(start.dofs), obj.mesh,
                                                        obj.mass.center_of_mass, ap.direction, ap.roll);
    for (int k = 0; k < s.trials; ++k) {
      Rng rng = Rng::for_item(s.seed, (static_cast<std::uint64_t>(o) << 32) | static_cast<std::uint64_t>(k));
      TrialRow row;
      row.object = s.objects[o];
      row.trial = k;
      row.error.x = rng.uniform(-s.error_x, s.error_x);
      row.error.y = rng.uniform(-s.error_y, s.error_y);
      row.error.theta = rng.uniform(-s.error_theta, s.error_theta);
      const Trial t = run_initial_grasp(scene, start, true, row.error, true);
      row.eps_initial = t.initial_quality.quality.epsilon;
      planning::AdjustmentPlanOptions po = s.plan;
      po.planner.seed = s.seed + static_cast<std::uint64_t>(k);
      if (t.initial.status != sim::AutograspStatus::in_collision_at_start) {
        const Pipeline p = run_pipeline(scene, t, s.explore, s.fit, po);
        for (const auto& g : p.exploration.groups) row.points += static_cast<int>(g.points.size());
        for (const auto& q : p.set.patches) row.patches += q.status == planning::PatchStatus::ok;
        if (row.patches > 0) {
          const PatchError err = patch_error(scene, t, p.set);
          row.mesh_rms = err.mesh.rms;
          row.points_rms = err.points.rms;
        }
        row.patch_found = p.plan.found;
        row.eps_patches = p.plan.epsilon;
        row.eps_patch_plan = p.plan.found ? p.executed.quality.epsilon : 0.0;
        row.explore_s = p.explore_seconds, row.fit_s = p.fit_seconds, row.plan_s = p.plan_seconds;
        if (!a.out.empty() && k == 0 && row.patches > 0) {
          // The picture's inputs: patches, their mesh and the true object, all in the frame.
          const std::string base = (std::filesystem::path(a.out) / ("patches_" + row.object)).string();
          planning::save_patch_set(base + ".json", p.set);
          geometry::save_mesh(planning::patches_mesh(p.set.patches, p.set.fit), base + "_mesh.obj");
          geometry::TriMesh truth = obj.mesh;
          truth.transform(p.set.T_world_frame.inverse() * t.T_world_object);
          geometry::save_mesh(truth, base + "_object.obj");
        }

        // Upper bound: the same local planner on the true mesh (known pose), same budget.
        const Pose T_object_palm = t.T_world_object.inverse() * t.initial.T_world_palm;
        planning::AdjustmentPlanOptions to = po;
        to.objective.mu = obj.info.friction;
        to.objective.use_table = true;
        to.objective.table_normal = planning::half_space_in_frame(t.T_world_object, Vec3::UnitZ(), 0.0, to.objective.table_offset);
        const auto t0 = Clock::now();
        const planning::AdjustmentPlan tp = planning::plan_adjustment(hand, obj.mesh, obj.mass.center_of_mass,
                                                                      T_object_palm, t.initial.state.dofs, to);
        row.true_plan_s = since(t0);
        row.true_found = tp.found;
        if (tp.found) {
          collision::World world(hand, obj.mesh);
          world.set_object_pose(t.T_world_object);
          world.set_table(Vec3::UnitZ(), 0.0);
          row.eps_true_plan = planning::evaluate_on_object(
                                  sim::execute_adjustment(hand, world, t.T_world_object * tp.T_frame_goal, tp.goal_dofs),
                                  obj.mesh, obj.mass.center_of_mass, t.T_world_object, obj.info.friction)
                                  .quality.epsilon;
        }
      }
      rows.push_back(row);
      progress.advance();
    }
  }
  progress.finish();

  std::string csv_path;
  if (!a.out.empty()) {
    csv_path = (std::filesystem::path(a.out) / "patches.csv").string();
    std::ofstream csv(csv_path);
    if (!csv) throw Error(csv_path + ": cannot open for writing");
    csv << "object,trial,error_x,error_y,error_theta_deg,eps_initial,points,patches,patch_mesh_rms_mm,"
           "patch_points_rms_mm,patch_plan_found,eps_on_patches,eps_patch_plan,true_plan_found,eps_true_plan,"
           "explore_s,fit_s,plan_s,true_plan_s\n";
    for (const auto& r : rows)
      csv << r.object << ',' << r.trial << ',' << r.error.x << ',' << r.error.y << ',' << rad_to_deg(r.error.theta) << ','
          << r.eps_initial << ',' << r.points << ',' << r.patches << ',' << r.mesh_rms * 1e3 << ','
          << r.points_rms * 1e3 << ',' << r.patch_found << ',' << r.eps_patches << ',' << r.eps_patch_plan << ','
          << r.true_found << ',' << r.eps_true_plan << ',' << r.explore_s << ',' << r.fit_s << ',' << r.plan_s << ','
          << r.true_plan_s << '\n';
    if (!csv) throw Error(csv_path + ": write failed");
  }

  auto summary = [&](const std::string& name) {
    int n = 0, init = 0, patch = 0, truth = 0, with_patches = 0;
    double rms = 0, prms = 0, time = 0, tmax = 0, ttrue = 0;
    for (const auto& r : rows) {
      if (name != "all" && r.object != name) continue;
      ++n;
      init += r.eps_initial > s.epsilon_threshold;
      patch += r.eps_patch_plan > s.epsilon_threshold;
      truth += r.eps_true_plan > s.epsilon_threshold;
      if (r.patches > 0) ++with_patches, rms += r.mesh_rms, prms += r.points_rms;
      const double t = r.explore_s + r.fit_s + r.plan_s;
      time += t, tmax = std::max(tmax, t), ttrue += r.true_plan_s;
    }
    return json{{"object", name},
                {"trials", n},
                {"no_adjustment", static_cast<double>(init) / n},
                {"patch_plan", static_cast<double>(patch) / n},
                {"true_mesh_plan", static_cast<double>(truth) / n},
                {"patch_mesh_rms_mm", with_patches ? rms / with_patches * 1e3 : 0.0},
                {"patch_points_rms_mm", with_patches ? prms / with_patches * 1e3 : 0.0},
                {"mean_explore_fit_plan_s", time / n},
                {"max_explore_fit_plan_s", tmax},
                {"mean_true_plan_s", ttrue / n}};
  };
  json per_object = json::array();
  for (const auto& name : s.objects) per_object.push_back(summary(name));
  json out = {{"experiment", "patches"},
              {"spec", a.spec},
              {"seed", s.seed},
              {"trials_per_object", s.trials},
              {"epsilon_threshold", s.epsilon_threshold},
              {"threads", omp_get_max_threads()},
              {"fractions", "of trials with epsilon > threshold on the true object"},
              {"by_object", per_object},
              {"all", summary("all")}};
  if (!csv_path.empty()) {
    out["csv"] = csv_path;
    const std::string jp = (std::filesystem::path(a.out) / "patches.json").string();
    std::ofstream f(jp);
    f << out.dump(2) << '\n';
    if (!f) throw Error(jp + ": write failed");
  }
  if (a.json) {
    std::cout << out.dump(2) << '\n';
  } else {
    const json& all = out["all"];
    std::printf("patches: %d trials; epsilon > %.2f: no adjustment %.2f, patch plan %.2f, true-mesh plan %.2f; "
                "patch RMS %.2f mm; explore+fit+plan %.2f s mean\n",
                all["trials"].get<int>(), s.epsilon_threshold, all["no_adjustment"].get<double>(),
                all["patch_plan"].get<double>(), all["true_mesh_plan"].get<double>(),
                all["patch_mesh_rms_mm"].get<double>(), all["mean_explore_fit_plan_s"].get<double>());
  }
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
  CLI::App* xp = experiment->add_subcommand(
      "patches",
      "Planning on explored patches on the paper's objects with pose errors, against planning on the true mesh "
      "and no adjustment; writes OUT/patches.csv and OUT/patches.json");
  xp->add_option("--spec", xa->spec, "Experiment spec YAML (problems/paper/patches.yaml)")->required();
  xp->add_option_function<std::uint64_t>("--seed", [xa](std::uint64_t v) { xa->seed = v; }, "Override the spec's seed");
  xp->add_option_function<int>("--trials", [xa](int v) { xa->trials = v; }, "Override the trials per object");
  xp->add_option("--out", xa->out, "Output folder (CSV, JSON, the first trial's patches and meshes)");
  xp->add_option("--hand", xa->hand, "Hand directory")->default_str(kDefaultHand.shown());
  xp->add_option("--catalog", xa->catalog, "Object catalog YAML")->default_str(kDefaultCatalog.shown());
  xp->add_flag("--json", xa->json, "JSON summary on stdout");
  xp->callback([xa] { run_patches_experiment(*xa); });
}

}  // namespace tg::cli
