// The patches experiment (Sec. 4.4-4.5; patches.hpp).
#include "tactigrasp/experiments/patches.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/geometry/mesh_io.hpp"
#include "tactigrasp/sim/scene.hpp"

namespace tg::experiments {

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

InitialApproach read_approach(const YamlNode& g, InitialApproach a) {
  if (g.has("approach_dir")) {
    const auto d = g["approach_dir"].as_numbers(3);
    a.direction = Vec3(d[0], d[1], d[2]);
    if (!(a.direction.norm() > 0)) g["approach_dir"].fail("expected a non-zero direction");
  }
  a.roll = g.get("roll", a.roll);
  a.spread = g.get("spread", a.spread);
  return a;
}

PatchesSummary summarise(const std::vector<PatchesTrial>& trials, const std::string& name, double threshold) {
  PatchesSummary s;
  s.object = name;
  int init = 0, patch = 0, truth = 0, with_patches = 0;
  double rms = 0, prms = 0, time = 0, tmax = 0, ttrue = 0;
  for (const auto& r : trials) {
    if (name != "all" && r.object != name) continue;
    ++s.trials;
    init += r.eps_initial > threshold;
    patch += r.eps_patch_plan > threshold;
    truth += r.eps_true_plan > threshold;
    if (r.patches > 0) ++with_patches, rms += r.mesh_rms, prms += r.points_rms;
    const double t = r.explore_s + r.fit_s + r.plan_s;
    time += t, tmax = std::max(tmax, t), ttrue += r.true_plan_s;
  }
  const int n = s.trials;
  s.no_adjustment = static_cast<double>(init) / n;
  s.patch_plan = static_cast<double>(patch) / n;
  s.true_mesh_plan = static_cast<double>(truth) / n;
  s.patch_mesh_rms = with_patches ? rms / with_patches : 0.0;
  s.patch_points_rms = with_patches ? prms / with_patches : 0.0;
  s.mean_explore_fit_plan_s = time / n;
  s.max_explore_fit_plan_s = tmax;
  s.mean_true_plan_s = ttrue / n;
  return s;
}

json summary_json(const PatchesSummary& s) {
  return {{"object", s.object},
          {"trials", s.trials},
          {"no_adjustment", s.no_adjustment},
          {"patch_plan", s.patch_plan},
          {"true_mesh_plan", s.true_mesh_plan},
          {"patch_mesh_rms_mm", s.patch_mesh_rms * 1e3},
          {"patch_points_rms_mm", s.patch_points_rms * 1e3},
          {"mean_explore_fit_plan_s", s.mean_explore_fit_plan_s},
          {"max_explore_fit_plan_s", s.max_explore_fit_plan_s},
          {"mean_true_plan_s", s.mean_true_plan_s}};
}

}  // namespace

void PatchesExperimentSpec::validate() const {
  if (objects.empty()) throw Error("experiments::PatchesExperimentSpec.objects: expected at least one object");
  if (trials < 1) throw Error("experiments::PatchesExperimentSpec.trials: expected at least 1");
  if (!(error_x >= 0 && error_y >= 0 && error_theta >= 0))
    throw Error("experiments::PatchesExperimentSpec.pose_error: expected half-widths >= 0");
  explore.validate();
  fit.validate();
  plan.validate();
}

PatchesExperimentSpec load_patches_experiment_spec(const std::string& path) {
  const YamlNode y = load_yaml_file(path);
  y.check_keys({"objects", "trials", "seed", "pose_error", "initial_grasp", "exploration", "fit", "planner",
                "epsilon_threshold"});
  PatchesExperimentSpec s;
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
  if (y.has("initial_grasp")) {
    const YamlNode g = y["initial_grasp"];
    g.check_keys({"approach_dir", "roll", "spread", "objects"});
    s.approach = read_approach(g, s.approach);
    if (g.has("objects"))
      for (const auto& name : g["objects"].keys()) {
        const YamlNode o = g["objects"][name];
        o.check_keys({"approach_dir", "roll", "spread"});
        s.approach_for[name] = read_approach(o, s.approach);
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
  if (s.trials < 1) y["trials"].fail("expected at least 1");
  try {
    s.validate();
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  return s;
}

PatchesExperimentResult run_patches_experiment(const PatchesExperimentSpec& spec, const hand::HandModel& hand,
                                               const std::string& catalog, const ExperimentOptions& options) {
  PatchesExperimentSpec s = spec;
  if (options.trials_override > 0) s.trials = options.trials_override;
  if (options.seed_override > 0) s.seed = options.seed_override;
  s.validate();
  if (options.threads < 0) throw Error("experiments::ExperimentOptions.threads: expected >= 0");
  s.explore.threads = options.threads;
  s.plan.planner.threads = options.threads;
  const std::optional<int> spread = hand.dof_with_role(hand::DofRole::spread);
  const auto t_start = Clock::now();
  PatchesExperimentResult res;
  ProgressOptions popt;
  popt.enabled = options.progress;
  Progress progress("experiment patches", static_cast<std::uint64_t>(s.objects.size()) * s.trials, popt);
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    geometry::ResolveOptions ro;
    ro.catalog_path = fs::exists(catalog) ? catalog : "";
    sim::Scene scene = sim::Scene::on_table(hand, sim::load_object(s.objects[o], ro));
    const auto& obj = scene.object();
    const auto it = s.approach_for.find(s.objects[o]);
    const InitialApproach& ap = it == s.approach_for.end() ? s.approach : it->second;
    sim::GraspSpec start;
    start.dofs = hand.default_dofs();
    if (spread)
      start.dofs[*spread] = ap.spread;
    else if (ap.spread != 0)
      throw Error("initial_grasp.spread: hand '" + hand.name + "' has no DOF with role 'spread'");
    start.T_object_palm = sim::palm_pose_from_direction(hand, hand.state_from_dofs(start.dofs), obj.mesh,
                                                        obj.mass.center_of_mass, ap.direction, ap.roll);
    for (int k = 0; k < s.trials; ++k) {
      Rng rng = Rng::for_item(s.seed, (static_cast<std::uint64_t>(o) << 32) | static_cast<std::uint64_t>(k));
      PatchesTrial row;
      row.object = s.objects[o];
      row.trial = k;
      row.error.x = rng.uniform(-s.error_x, s.error_x);
      row.error.y = rng.uniform(-s.error_y, s.error_y);
      row.error.theta = rng.uniform(-s.error_theta, s.error_theta);
      const Pose T_world_object =
          sim::apply_pose_error(scene.nominal_object_pose(), row.error, scene.nominal_com());
      scene.set_object_pose(T_world_object);
      const sim::AutograspResult initial = sim::execute_grasp(scene, start);
      row.eps_initial =
          planning::evaluate_on_object(initial, obj.mesh, obj.mass.center_of_mass, T_world_object, obj.info.friction)
              .quality.epsilon;
      planning::AdjustmentPlanOptions po = s.plan;
      po.planner.seed = s.seed + static_cast<std::uint64_t>(k);
      if (initial.status != sim::AutograspStatus::in_collision_at_start) {
        const planning::ExplorePlanResult p =
            planning::explore_and_plan(scene, initial.T_world_palm, initial.state.dofs, s.explore, s.fit, po);
        for (const auto& g : p.exploration.groups) row.points += static_cast<int>(g.points.size());
        for (const auto& q : p.set.patches) row.patches += q.status == planning::PatchStatus::ok;
        if (row.patches > 0) {
          const planning::PatchSetError err = planning::patch_set_error(p.set, scene);
          row.mesh_rms = err.mesh.rms;
          row.points_rms = err.points.rms;
        }
        row.patch_found = p.plan.found;
        row.eps_patches = p.plan.epsilon;
        if (p.plan.found)
          row.eps_patch_plan =
              planning::evaluate_on_object(sim::execute_adjustment(hand, scene.world(),
                                                                   p.set.T_world_frame * p.plan.T_frame_goal,
                                                                   p.plan.goal_dofs),
                                           obj.mesh, obj.mass.center_of_mass, T_world_object, obj.info.friction)
                  .quality.epsilon;
        row.explore_s = p.explore_seconds, row.fit_s = p.fit_seconds, row.plan_s = p.plan_seconds;
        if (k == 0 && row.patches > 0) {
          geometry::TriMesh truth = obj.mesh;
          truth.transform(p.set.T_world_frame.inverse() * T_world_object);
          res.pictures.push_back({row.object, p.set, std::move(truth)});
        }

        // Upper bound: the same local planner on the true mesh (known pose), same budget.
        const Pose T_object_palm = T_world_object.inverse() * initial.T_world_palm;
        planning::AdjustmentPlanOptions to = po;
        to.objective.mu = obj.info.friction;
        to.objective.use_table = true;
        to.objective.table_normal =
            planning::half_space_in_frame(T_world_object, Vec3::UnitZ(), 0.0, to.objective.table_offset);
        const auto t0 = Clock::now();
        const planning::AdjustmentPlan tp = planning::plan_adjustment(hand, obj.mesh, obj.mass.center_of_mass,
                                                                      T_object_palm, initial.state.dofs, to);
        row.true_plan_s = since(t0);
        row.true_found = tp.found;
        if (tp.found) {
          sim::Scene fresh = scene;  // a new world, as the true-mesh replay always had
          row.eps_true_plan = planning::evaluate_on_object(
                                  sim::execute_adjustment(hand, fresh.world(), T_world_object * tp.T_frame_goal,
                                                          tp.goal_dofs),
                                  obj.mesh, obj.mass.center_of_mass, T_world_object, obj.info.friction)
                                  .quality.epsilon;
        }
      }
      res.trials.push_back(row);
      progress.advance();
    }
  }
  progress.finish();
  for (const auto& name : s.objects) res.per_object.push_back(summarise(res.trials, name, s.epsilon_threshold));
  res.all = summarise(res.trials, "all", s.epsilon_threshold);
  res.seconds = since(t_start);
  return res;
}

json patches_experiment_json(const std::string& spec_path, const PatchesExperimentSpec& spec,
                             const PatchesExperimentResult& result) {
  json per_object = json::array();
  for (const auto& s : result.per_object) per_object.push_back(summary_json(s));
  return {{"experiment", "patches"},
          {"spec", spec_path},
          {"seed", spec.seed},
          {"trials_per_object", spec.trials},
          {"epsilon_threshold", spec.epsilon_threshold},
          {"threads", omp_get_max_threads()},
          {"fractions", "of trials with epsilon > threshold on the true object"},
          {"by_object", per_object},
          {"all", summary_json(result.all)}};
}

json write_patches_experiment_files(const std::string& out, const std::string& spec_path,
                                    const PatchesExperimentSpec& spec, const PatchesExperimentResult& result) {
  fs::create_directories(out);
  for (const auto& p : result.pictures) {
    const std::string base = (fs::path(out) / ("patches_" + p.object)).string();
    planning::save_patch_set(base + ".json", p.set);
    geometry::save_mesh(planning::patches_mesh(p.set.patches, p.set.fit), base + "_mesh.obj");
    geometry::save_mesh(p.truth, base + "_object.obj");
  }
  const std::string csv_path = (fs::path(out) / "patches.csv").string();
  std::ofstream csv(csv_path);
  if (!csv) throw Error(csv_path + ": cannot open for writing");
  csv << "object,trial,error_x,error_y,error_theta_deg,eps_initial,points,patches,patch_mesh_rms_mm,"
         "patch_points_rms_mm,patch_plan_found,eps_on_patches,eps_patch_plan,true_plan_found,eps_true_plan,"
         "explore_s,fit_s,plan_s,true_plan_s\n";
  for (const auto& r : result.trials)
    csv << r.object << ',' << r.trial << ',' << r.error.x << ',' << r.error.y << ',' << rad_to_deg(r.error.theta)
        << ',' << r.eps_initial << ',' << r.points << ',' << r.patches << ',' << r.mesh_rms * 1e3 << ','
        << r.points_rms * 1e3 << ',' << r.patch_found << ',' << r.eps_patches << ',' << r.eps_patch_plan << ','
        << r.true_found << ',' << r.eps_true_plan << ',' << r.explore_s << ',' << r.fit_s << ',' << r.plan_s << ','
        << r.true_plan_s << '\n';
  if (!csv) throw Error(csv_path + ": write failed");
  json j = patches_experiment_json(spec_path, spec, result);
  j["csv"] = csv_path;
  const std::string jp = (fs::path(out) / "patches.json").string();
  std::ofstream f(jp);
  f << j.dump(2) << '\n';
  if (!f) throw Error(jp + ": write failed");
  return j;
}

}  // namespace tg::experiments
