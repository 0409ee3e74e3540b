// The patches experiment (Sec. 4.4-4.5; patches.hpp).
#include "tactigrasp/experiments/patches.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <sstream>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/geometry/mesh_io.hpp"
#include "tactigrasp/sim/scene.hpp"
#include "experiments/wire.hpp"

namespace tg::experiments {

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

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
  auto check = [](const InitialApproach& a, const std::string& where) {
    if (!(a.direction.norm() > 0) || !a.direction.allFinite())
      throw Error("experiments::PatchesExperimentSpec.initial_grasp" + where + ".approach_dir: expected a non-zero direction");
  };
  check(approach, "");
  for (const auto& [name, a] : approach_for) check(a, ".objects." + name);
  explore.validate();
  fit.validate();
  plan.validate();
}

namespace {

using Spec = PatchesExperimentSpec;

const Schema<InitialApproach>& approach_schema() {
  static const Schema<InitialApproach> schema = [] {
    Schema<InitialApproach> d("approach", "One object's initial grasp.");
    d.field("approach_dir", &InitialApproach::direction, "object frame: the palm on the ray from the centre of mass");
    d.field("roll", &InitialApproach::roll, unit::rad, "palm roll about the approach");
    d.field("spread", &InitialApproach::spread, unit::rad, "the DOF of role spread");
    return d;
  }();
  return schema;
}

const Schema<Spec>& initial_grasp_schema() {
  static const Schema<Spec> schema = [] {
    Schema<Spec> d("initial_grasp", "The initial grasp, planned for the nominal pose.");
    d.field("approach_dir", [](auto& s) -> auto& { return s.approach.direction; },
            "object frame: the palm on the ray from the centre of mass");
    d.field("roll", [](auto& s) -> auto& { return s.approach.roll; }, unit::rad, "palm roll about the approach");
    d.field("spread", [](auto& s) -> auto& { return s.approach.spread; }, unit::rad, "the DOF of role spread");
    // After the keys above (fields are read in this order): an override starts from them.
    d.custom(
        "objects", "map of name: {approach_dir, roll, spread}", unit::none,
        [](Spec& s, const YamlNode& n, double) {
          if (!n.is_map()) n.fail("expected a map of object names to approaches");
          s.approach_for.clear();
          for (const std::string& name : n.keys()) {
            InitialApproach a = s.approach;
            if (n.has(name)) approach_schema().read(n[name], a);
            s.approach_for[name] = a;
          }
        },
        [](const Spec& s, double) {
          nlohmann::json j = nlohmann::json::object();
          for (const auto& [name, a] : s.approach_for) j[name] = approach_schema().to_json(a);
          return j;
        },
        "per-object overrides");
    return d;
  }();
  return schema;
}

const Schema<Spec>& pose_error_schema() {
  static const Schema<Spec> schema = [] {
    Schema<Spec> d("pose_error", "Half-widths of the uniform pose errors.");
    d.field("x", &Spec::error_x, unit::m, "along the table's x");
    d.field("y", &Spec::error_y, unit::m, "along the table's y");
    d.field("theta_deg", &Spec::error_theta, unit::deg, "about the table normal");
    return d;
  }();
  return schema;
}

const Schema<planning::ExploreOptions>& exploration_schema() {
  static const Schema<planning::ExploreOptions> schema = [] {
    using E = planning::ExploreOptions;
    Schema<E> d("exploration", "The waypoints of the local exploration (Sec. 4.4), start palm frame.");
    d.field("x_min", &E::x_min, unit::m, "lateral offsets from");
    d.field("x_max", &E::x_max, unit::m, "lateral offsets to");
    d.field("z_min", &E::z_min, unit::m, "approach offsets from (< 0: back)");
    d.field("z_max", &E::z_max, unit::m, "approach offsets to");
    d.field("step", &E::step, unit::m, "between waypoints, both axes");
    return d;
  }();
  return schema;
}

const Schema<planning::PatchFitOptions>& fit_schema() {
  static const Schema<planning::PatchFitOptions> schema = [] {
    using F = planning::PatchFitOptions;
    using planning::RobustLoss;
    std::vector<std::pair<std::string, RobustLoss>> losses;
    for (RobustLoss l : {RobustLoss::none, RobustLoss::huber, RobustLoss::cauchy, RobustLoss::soft_l1})
      losses.emplace_back(planning::to_string(l), l);
    Schema<F> d("fit", "The quadric patch fits (Eq. 8, Ceres).");
    d.choice("loss", &F::loss, losses, "robust loss: residuals beyond loss_scale count less");
    d.field("loss_scale", &F::loss_scale, unit::m, "the robust loss's scale");
    d.field("outlier_distance", &F::outlier_distance, unit::m, "a residual above this is an outlier");
    d.field("mesh_margin", &F::mesh_margin, unit::m, "the patch mesh extends this far beyond the points");
    return d;
  }();
  return schema;
}

const Schema<planning::AdjustmentPlanOptions>& patch_planner_schema() {
  static const Schema<planning::AdjustmentPlanOptions> schema = [] {
    using P = planning::AdjustmentPlanOptions;
    Schema<P> d("planner", "Planning the adjustment on the patches (Sec. 4.5), and on the true mesh.");
    d.field("algorithm", [](auto& p) -> auto& { return p.planner.algorithm; }, "a planner of the registry");
    d.field("max_evaluations", [](auto& p) -> auto& { return p.planner.max_evaluations; }, "over all starts");
    d.field("starts", [](auto& p) -> auto& { return p.planner.starts; }, "planner restarts");
    d.field("target_epsilon", [](auto& p) -> auto& { return p.planner.target_epsilon; }, unit::none,
            "a start ends at this epsilon (0: the budget)");
    d.field("backoff", &P::backoff, unit::m, "the reference start behind the current palm");
    d.field("position_bound", [](auto& p) -> auto& { return p.bounds.position; }, unit::m,
            "local search: +- this on x, y, z");
    d.field("angle_bound_deg", [](auto& p) -> auto& { return p.bounds.angle; }, unit::deg,
            "local search: +- this on roll, pitch, yaw");
    d.field("replay_offset", &P::replay_offset, unit::m, "candidates replayed shifted by this on the palm's x and y");
    d.field("keep_current", &P::keep_current, "the current grasp competes with the candidates");
    return d;
  }();
  return schema;
}

}  // namespace

const Schema<PatchesExperimentSpec>& patches_experiment_spec_schema() {
  static const Schema<Spec> schema = [] {
    Schema<Spec> d("Patches experiment spec",
                   "The spec of `tactigrasp experiment patches` (`experiments::PatchesExperimentSpec`, Sec. "
                   "4.4-4.5): per object and trial a pose error, the initial grasp, exploration, patch fits and a "
                   "plan on them, against a plan on the true mesh. `objects` is required.");
    d.field("objects", &Spec::objects, "catalog objects");
    d.field("trials", &Spec::trials, "pose errors per object");
    d.field("seed", &Spec::seed, "the pose errors are drawn from it");
    d.block("pose_error", same_struct, pose_error_schema(), "half-widths of the uniform errors");
    d.block("initial_grasp", same_struct, initial_grasp_schema(), "the initial grasp");
    d.block("exploration", &Spec::explore, exploration_schema(), "the local exploration");
    d.block("fit", &Spec::fit, fit_schema(), "the patch fits");
    d.block("planner", &Spec::plan, patch_planner_schema(), "the adjustment planner");
    d.field("epsilon_threshold", &Spec::epsilon_threshold, unit::none, "a trial succeeds above this epsilon");
    return d;
  }();
  return schema;
}

PatchesExperimentSpec load_patches_experiment_spec(const std::string& path, const std::vector<std::string>& overrides) {
  return load_problem_file(patches_experiment_spec_schema(), path, overrides);
}

namespace {

// One object's set-up: its scene on the table and the initial grasp (nominal pose).
struct PatchesObject {
  sim::Scene scene;
  sim::GraspSpec start;
};

PatchesObject patches_object(const PatchesExperimentSpec& s, const hand::HandModel& hand, const std::string& catalog,
                             std::size_t o) {
  geometry::ResolveOptions ro;
  ro.catalog_path = fs::exists(catalog) ? catalog : "";
  PatchesObject po{sim::Scene::on_table(hand, sim::load_object(s.objects[o], ro)), {}};
  const auto& obj = po.scene.object();
  const auto it = s.approach_for.find(s.objects[o]);
  const InitialApproach& ap = it == s.approach_for.end() ? s.approach : it->second;
  const std::optional<int> spread = hand.dof_with_role(hand::DofRole::spread);
  po.start.dofs = hand.default_dofs();
  if (spread)
    po.start.dofs[*spread] = ap.spread;
  else if (ap.spread != 0)
    throw Error("initial_grasp.spread: hand '" + hand.name + "' has no DOF with role 'spread'");
  po.start.T_object_palm = sim::palm_pose_from_direction(hand, hand.state_from_dofs(po.start.dofs), obj.mesh,
                                                         obj.mass.center_of_mass, ap.direction, ap.roll);
  return po;
}

// A trial's row and, for the first trial of an object that found patches, its picture.
struct PatchesOutcome {
  PatchesTrial row;
  std::optional<PatchesPicture> picture;
};

template <class A>
void visit(A& a, PatchesOutcome& t) {
  a(t.row, t.picture);
}

// Trial k of object o: its own pose error and planner seed, so it does not depend on the
// trials run before it.
PatchesOutcome patches_trial(const PatchesExperimentSpec& s, const hand::HandModel& hand, PatchesObject& po,
                             std::size_t o, int k) {
  sim::Scene& scene = po.scene;
  const auto& obj = scene.object();
  Rng rng = Rng::for_item(s.seed, (static_cast<std::uint64_t>(o) << 32) | static_cast<std::uint64_t>(k));
  PatchesOutcome out;
  PatchesTrial& row = out.row;
  row.object = s.objects[o];
  row.trial = k;
  row.error.x = rng.uniform(-s.error_x, s.error_x);
  row.error.y = rng.uniform(-s.error_y, s.error_y);
  row.error.theta = rng.uniform(-s.error_theta, s.error_theta);
  const Pose T_world_object = sim::apply_pose_error(scene.nominal_object_pose(), row.error, scene.nominal_com());
  scene.set_object_pose(T_world_object);
  const sim::AutograspResult initial = sim::execute_grasp(scene, po.start);
  row.eps_initial =
      planning::evaluate_on_object(initial, obj.mesh, obj.mass.center_of_mass, T_world_object, obj.info.friction)
          .quality.epsilon;
  if (initial.status == sim::AutograspStatus::in_collision_at_start) return out;
  planning::AdjustmentPlanOptions plan = s.plan;
  plan.planner.seed = s.seed + static_cast<std::uint64_t>(k);
  const planning::ExplorePlanResult p =
      planning::explore_and_plan(scene, initial.T_world_palm, initial.state.dofs, s.explore, s.fit, plan);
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
    out.picture = PatchesPicture{row.object, p.set, std::move(truth)};
  }

  // Upper bound: the same local planner on the true mesh (known pose), same budget.
  const Pose T_object_palm = T_world_object.inverse() * initial.T_world_palm;
  planning::AdjustmentPlanOptions to = plan;
  to.objective.mu = obj.info.friction;
  to.objective.use_table = true;
  to.objective.table_normal =
      planning::half_space_in_frame(T_world_object, Vec3::UnitZ(), 0.0, to.objective.table_offset);
  const auto t0 = Clock::now();
  const planning::AdjustmentPlan tp =
      planning::plan_adjustment(hand, obj.mesh, obj.mass.center_of_mass, T_object_palm, initial.state.dofs, to);
  row.true_plan_s = since(t0);
  row.true_found = tp.found;
  if (tp.found) {
    sim::Scene fresh = scene;  // a new world, as the true-mesh replay always had
    row.eps_true_plan =
        planning::evaluate_on_object(
            sim::execute_adjustment(hand, fresh.world(), T_world_object * tp.T_frame_goal, tp.goal_dofs), obj.mesh,
            obj.mass.center_of_mass, T_world_object, obj.info.friction)
            .quality.epsilon;
  }
  return out;
}

}  // namespace

PatchesExperimentResult run_patches_experiment(const PatchesExperimentSpec& spec, const hand::HandModel& hand,
                                               const std::string& catalog, const ExperimentOptions& options) {
  PatchesExperimentSpec s = spec;
  if (options.trials_override > 0) s.trials = options.trials_override;
  if (options.seed_override > 0) s.seed = options.seed_override;
  s.validate();
  if (options.threads < 0) throw Error("experiments::ExperimentOptions.threads: expected >= 0");
  s.explore.threads = options.threads;
  s.plan.planner.threads = options.threads;
  const auto t_start = Clock::now();
  const Ranks& ranks = options.ranks;
  PatchesExperimentResult res;
  res.threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  // Trial k of object o is item o * trials + k; this rank runs those it owns, in order.
  const auto trials = static_cast<std::size_t>(s.trials);
  std::vector<PatchesOutcome> outcomes(s.objects.size() * trials);
  ProgressOptions popt;
  popt.enabled = options.progress && ranks.root();
  Progress progress("experiment patches", ranks.own_items(outcomes.size()).size(), popt);
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    std::optional<PatchesObject> po;  // loaded when this rank has one of its trials
    for (std::size_t k = 0; k < trials; ++k) {
      if (!ranks.owns(o * trials + k)) continue;
      if (!po) po.emplace(patches_object(s, hand, catalog, o));
      outcomes[o * trials + k] = patches_trial(s, hand, *po, o, static_cast<int>(k));
      progress.advance();
    }
  }
  progress.finish();
  gather_items(ranks, outcomes);
  if (!ranks.root()) return {};
  for (auto& t : outcomes) {
    res.trials.push_back(t.row);
    if (t.picture) res.pictures.push_back(std::move(*t.picture));
  }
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
          {"settings", patches_experiment_spec_schema().to_json(spec)},
          {"seed", spec.seed},
          {"trials_per_object", spec.trials},
          {"epsilon_threshold", spec.epsilon_threshold},
          {"threads", result.threads},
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
  std::ostringstream csv;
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
  write_file(jp, j.dump(2) + "\n");
  write_file(csv_path, csv.str());
  return j;
}

}  // namespace tg::experiments
