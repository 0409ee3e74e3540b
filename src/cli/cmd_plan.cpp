// `tactigrasp plan`: the eigengrasp planner on one object; `tactigrasp bench planners`:
// the convergence benchmark.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli/commands.hpp"
#include "cli/grasp_options.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/experience/database.hpp"
#include "tactigrasp/pipeline/warm_start.hpp"
#include "tactigrasp/planning/patch_planning.hpp"
#include "tactigrasp/planning/planner.hpp"
#include "tactigrasp/planning/scene_plan.hpp"
#include "tactigrasp/quality/measure.hpp"

namespace tg::cli {

void add_bench_planners_command(CLI::App& app);  // bench_planners.cpp

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json vec_json(const Eigen::VectorXd& v) { return json(std::vector<double>(v.data(), v.data() + v.size())); }

json grasp_json(const planning::PlannedGrasp& p, const hand::HandModel& hand) {
  const Eigen::Quaterniond q(p.grasp.T_object_palm.linear());
  const Vec3 t = p.grasp.T_object_palm.translation();
  json dofs = json::object();
  for (int d = 0; d < hand.num_dofs(); ++d) dofs[hand.dofs[d].name] = p.grasp.dofs[d];
  json x = json::object();
  const auto names = planning::dimension_names(hand);
  for (std::size_t i = 0; i < names.size(); ++i) x[names[i]] = p.x[static_cast<int>(i)];
  const auto& e = p.evaluation;
  json j = {{"status", planning::to_string(e.status)},
          {"epsilon", e.epsilon},
          {"volume", e.volume_computed ? json(e.volume) : json(nullptr)},
          {"energy", e.energy},
          {"grasp_status", sim::status_name(e.grasp_status)},
          {"contacts", e.contacts},
          {"start", p.start},
          {"palm", {{"position", {t.x(), t.y(), t.z()}}, {"orientation_xyzw", {q.x(), q.y(), q.z(), q.w()}}}},
          {"dofs", dofs},
          {"x", x}};
  if (e.robust) j["robust"] = *e.robust;  // a robust measure's value over the pose errors
  return j;
}

json trace_json(const std::vector<planning::TracePoint>& trace) {
  json t = json::array();
  for (const auto& p : trace) t.push_back({p.evaluation, p.seconds, p.best_energy, p.best_epsilon});
  return t;
}

struct PlanArgs {
  GraspArgs grasp;
  std::string warm_file;
  std::string experience;  ///< with --from-grasp: also start from the database's neighbours
  std::optional<int> k_starts;
  std::string measure = "epsilon";
  std::vector<std::string> robustness;  ///< key=value on the robust measure's options
  bool local = false, global = false;
  int directions = 12, rolls = 2;
  std::optional<double> position_bound, angle_bound, amplitude_bound;
  std::optional<int> starts;
  planning::PlannerOptions planner;
  std::string out;
  bool json = false;
  std::string patches;  ///< plan on explored patches (Sec. 4.5) instead of the object
  double mu = 1.0;      ///< friction with --patches (the object is unknown)
};

planning::SearchBounds bounds_from(const PlanArgs& a, planning::SearchBounds b) {
  if (a.position_bound) b.position = *a.position_bound;
  if (a.angle_bound) b.angle = deg_to_rad(*a.angle_bound);
  if (a.amplitude_bound) b.amplitude = *a.amplitude_bound;
  b.validate();
  return b;
}

// `plan --patches`: the adjustment planner on a patch file (Sec. 4.5). The adjustment
// planner's defaults apply unless the planner options are given.
void run_plan_patches(const PlanArgs& a, const CLI::App& cmd) {
  for (const char* o : {"--object", "--grasp", "--from-grasp", "--approach-dir", "--global", "--scale-to", "--spread"})
    if (cmd.count(o)) throw Error(std::string(o) + ": not with --patches (the patch file holds the grasp and frame)");
  if (quality::MeasureRegistry::builtin().get(a.measure, "--measure").over_pose_errors)
    throw Error("--measure " + a.measure + ": not with --patches (the patches are the explored surface, not an "
                "object to displace)");
  const hand::HandModel hand = hand::HandModel::load(a.grasp.hand);
  const planning::PatchSet set = planning::load_patch_set(a.patches);
  planning::AdjustmentPlanOptions o;
  o.objective.measure = a.measure;
  o.objective.mu = a.mu;
  o.objective.autograsp.approach = !a.grasp.no_approach;
  o.bounds = bounds_from(a, o.bounds);
  auto& p = o.planner;
  const auto& given = a.planner;
  if (cmd.count("--algorithm")) p.algorithm = given.algorithm;
  if (cmd.count("--local-algorithm")) p.local_algorithm = given.local_algorithm;
  if (cmd.count("--max-evaluations")) p.max_evaluations = given.max_evaluations;
  if (cmd.count("--max-seconds")) p.max_seconds = given.max_seconds;
  if (cmd.count("--target-epsilon")) p.target_epsilon = given.target_epsilon;
  if (cmd.count("--seed")) p.seed = given.seed;
  if (cmd.count("--num-best")) p.num_best = given.num_best;
  if (cmd.count("--threads")) p.threads = given.threads;
  if (a.starts) p.starts = *a.starts;
  const planning::AdjustmentPlan r = planning::plan_on_patches(hand, set, o);
  if (!a.json) {
    std::printf("%s on %s: %s, %ld evaluations in %.3f s, epsilon on the patches %.6g\n", p.algorithm.c_str(),
                a.patches.c_str(), planning::to_string(r.status), r.plan.evaluations, r.seconds, r.epsilon);
    return;
  }
  json j = {{"status", planning::to_string(r.status)},
            {"message", r.message},
            {"patches", a.patches},
            {"hand", hand.name},
            {"algorithm", p.algorithm},
            {"measure", a.measure},
            {"mode", "local (patches)"},
            {"seed", p.seed},
            {"max_evaluations", p.max_evaluations},
            {"evaluations", r.plan.evaluations},
            {"seconds", r.seconds},
            {"torque_centre", {r.torque_centre.x(), r.torque_centre.y(), r.torque_centre.z()}},
            {"torque_scale", r.torque_scale},
            {"found", r.found}};
  if (r.found) {
    const Eigen::Quaterniond q(r.T_palm_goal.linear());
    const Vec3 t = r.T_palm_goal.translation();
    json dofs = json::object();
    for (int d = 0; d < hand.num_dofs(); ++d) dofs[hand.dofs[d].name] = r.goal_dofs[d];
    j["epsilon_on_patches"] = r.epsilon;
    j["planned_epsilon"] = r.planned_epsilon;
    j["adjustment"] = {{"frame", "current palm frame"},
                       {"palm", {{"position", {t.x(), t.y(), t.z()}}, {"orientation_xyzw", {q.x(), q.y(), q.z(), q.w()}}}},
                       {"dofs", dofs}};
  }
  std::cout << j.dump(2) << '\n';
}

void run_plan(PlanArgs a) {
  if (a.grasp.object.empty()) throw Error("--object: required (unless --patches)");
  if (a.local && a.global) throw Error("--local and --global: use one");
  if (!a.warm_file.empty()) {
    if (!a.grasp.grasp_file.empty()) throw Error("--grasp and --from-grasp both give the start; use one");
    a.grasp.grasp_file = a.warm_file;
  }
  if (a.global && (!a.grasp.grasp_file.empty() || !a.grasp.approach_dir.empty()))
    throw Error("--global samples approach directions itself; drop --grasp/--from-grasp/--approach-dir");
  if (!a.experience.empty() && a.warm_file.empty())
    throw Error("--experience: needs --from-grasp (the failed grasp the database's neighbours are found for)");
  if (a.k_starts && a.experience.empty()) throw Error("--k-starts: only with --experience");
  if (a.k_starts && *a.k_starts < 1) throw Error("--k-starts: expected >= 1, got " + std::to_string(*a.k_starts));
  const hand::HandModel hand = hand::HandModel::load(a.grasp.hand);
  sim::Scene scene = grasp_scene(a.grasp, hand);
  const auto& obj = scene.object();

  planning::ScenePlanOptions so;
  so.mode = a.global ? planning::PlanMode::global
            : !a.warm_file.empty() && !a.local ? planning::PlanMode::warm
                                               : planning::PlanMode::local;
  so.measure = a.measure;
  const bool robust = quality::MeasureRegistry::builtin().get(a.measure, "--measure").over_pose_errors;
  if (!robust && !a.robustness.empty())
    throw Error("--robustness: only with a robust measure (--measure robust_epsilon)");
  for (const std::string& kv : a.robustness) {
    try {
      sim::robustness_schema().set(so.robustness, kv);
    } catch (const Error& e) {
      throw Error("--robustness " + kv + ": " + e.what());
    }
  }
  so.approach = !a.grasp.no_approach;
  so.bounds = bounds_from(a, planning::default_bounds(so.mode));
  so.directions = a.directions;
  so.rolls = a.rolls;
  so.starts = a.starts.value_or(0);
  so.planner = a.planner;
  std::optional<pipeline::ExperiencePlan> ep;
  json experience_json;
  if (!a.experience.empty()) {
    const experience::ExperienceData data = experience::load_experience(a.experience);
    std::vector<int> ids;
    const experience::ExperienceIndex index = pipeline::replanning_index(data, a.experience, hand, obj.info.name, &ids);
    pipeline::ExperiencePlanOptions eo;
    if (a.k_starts) eo.k_starts = *a.k_starts;
    eo.plan = so;
    ep = pipeline::plan_from_experience(scene, index, start_grasp(a.grasp, scene), eo);
    json nb = json::array();
    for (const auto& g : ep->goals) {
      const auto& s = data.stable[ids[g.neighbour.stable.index]];
      std::string object = std::to_string(s.object_id);
      for (const auto& o : data.objects)
        if (o.id == s.object_id) object = o.name;
      nb.push_back({{"stable_id", s.id},
                    {"object", object},
                    {"distance", g.neighbour.stable.distance},
                    {"used", g.neighbour.used},
                    {"identity", g.neighbour.adjustment.is_identity()}});
    }
    experience_json = {{"database", a.experience},
                       {"k_starts", eo.k_starts},
                       {"failed_status", sim::status_name(ep->failed.status)},
                       {"tactile_contacts", ep->tactile_contacts},
                       {"pads_in_contact", ep->pads_in_contact},
                       {"neighbours", nb}};
  }
  const planning::ScenePlan sp = ep ? ep->plan : planning::plan_in_scene(scene, start_grasp(a.grasp, scene), so);
  const planning::PlanResult& r = sp.result;
  const std::vector<planning::SearchSpace>& spaces = sp.spaces;
  const planning::PlannerOptions& po = so.planner;

  if (!a.out.empty()) {
    if (r.best.empty()) {
      std::fprintf(stderr, "warning: no force-closure grasp found; %s not written\n", a.out.c_str());
    } else {
      write_file(a.out, r.best[0].yaml);
    }
  }
  if (!a.json) {
    std::printf("%s on %s: %s, %ld evaluations in %.3f s (%.0f/s), best epsilon %.6g\n", po.algorithm.c_str(),
                obj.info.name.c_str(), planning::to_string(r.status), r.evaluations, r.seconds,
                r.evaluations_per_second, r.best.empty() ? 0.0 : r.best[0].evaluation.epsilon);
    return;
  }
  json j;
  j["status"] = planning::to_string(r.status);
  j["message"] = r.message;
  j["object"] = obj.info.name;
  j["hand"] = hand.name;
  j["algorithm"] = po.algorithm;
  if (po.algorithm.rfind("GN_MLSL", 0) == 0) j["local_algorithm"] = po.local_algorithm;
  j["measure"] = a.measure;
  if (robust) j["robustness"] = sim::robustness_schema().to_json(so.robustness);
  j["mode"] = planning::to_string(so.mode);
  j["spaces"] = spaces.size();
  j["starts"] = sp.starts;
  j["seed"] = po.seed;
  j["max_evaluations"] = po.max_evaluations;
  j["evaluations"] = r.evaluations;
  j["seconds"] = r.seconds;
  j["evaluations_per_second"] = r.evaluations_per_second;
  j["dimensions"] = planning::dimension_names(hand);
  j["lower"] = vec_json(spaces[0].lower);
  j["upper"] = vec_json(spaces[0].upper);
  json best = json::array();
  for (const auto& p : r.best) best.push_back(grasp_json(p, hand));
  j["best"] = best;
  j["trace_columns"] = {"evaluation", "seconds", "best_energy", "best_epsilon"};
  j["trace"] = trace_json(r.trace);
  json starts = json::array();
  for (const auto& s : r.starts)
    starts.push_back({{"start", s.start},
                      {"space", s.space},
                      {"evaluations", s.evaluations},
                      {"seconds", s.seconds},
                      {"best_epsilon", s.best_epsilon},
                      {"first_target_evaluation", s.first_target_evaluation},
                      {"stop", s.stop}});
  j["starts_detail"] = starts;
  if (ep) j["experience"] = experience_json;
  if (!a.out.empty() && !r.best.empty()) j["grasp_file"] = a.out;
  j["replay"] = "tactigrasp quality --object " + a.grasp.object + " --grasp " + (a.out.empty() ? "G.yaml" : a.out) +
                (a.grasp.scale_to > 0 ? " --scale-to " + std::to_string(a.grasp.scale_to) : "") +
                (a.grasp.no_approach ? " --no-approach" : "");
  std::cout << j.dump(2) << '\n';
}

}  // namespace

void add_plan_commands(CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan", "Plan a grasp: NLopt / SA / random search over eigengrasp amplitudes and 6 wrist offsets");
  add_grasp_options(*cmd, a->grasp);
  cmd->get_option("--object")->required(false);  // not with --patches
  auto& p = a->planner;
  cmd->add_option("--from-grasp", a->warm_file,
                  "Warm start from a grasp file (a failed or a nearby grasp), with shrunk bounds (±10 mm, ±7°, "
                  "amplitudes ±0.3) unless --local");
  cmd->add_option("--experience", a->experience,
                  "With --from-grasp (a failed grasp): also start from the --k-starts nearest stable grasps of this "
                  "experience database (Eq. 6), each moved by the adjustment its local experience infers "
                  "(Algorithm 1); the object's stable grasps when the database holds it, else all");
  cmd->add_option_function<int>("--k-starts", [a](int v) { a->k_starts = v; },
                                "With --experience: stable neighbours, one start each (default 4)");
  cmd->add_option("--algorithm", p.algorithm,
                  "LN_SBPLX, LN_BOBYQA, LN_COBYLA, LN_NELDERMEAD, GN_CRS2_LM, GN_ISRES, GN_DIRECT_L, GN_ESCH, "
                  "GN_MLSL_LDS, SA (GraspIt! simulated annealing) or RANDOM")
      ->capture_default_str();
  cmd->add_option("--local-algorithm", p.local_algorithm, "Local optimiser of GN_MLSL / GN_MLSL_LDS")
      ->capture_default_str();
  cmd->add_option("--max-evaluations", p.max_evaluations, "Objective evaluations over all starts")->capture_default_str();
  renamed_flag(*cmd, "--max-evals", "--max-evaluations");
  cmd->add_option("--max-seconds", p.max_seconds, "Wall-time limit per start (0: none)")->capture_default_str();
  cmd->add_option("--target-epsilon", p.target_epsilon, "Stop a start at this epsilon (0: use the whole budget)")
      ->capture_default_str();
  cmd->add_option("--seed", p.seed, "Random seed")->capture_default_str();
  cmd->add_option_function<int>("--starts", [a](int v) { a->starts = v; },
                                "Multi-start count (default: 1, or one per reference with --global)");
  cmd->add_option("--num-best", p.num_best, "Distinct grasps to return")->capture_default_str();
  cmd->add_option("--threads", p.threads, "OpenMP threads (0: default)")->capture_default_str();
  const quality::MeasureRegistry measures = quality::MeasureRegistry::builtin();
  std::string measure_help;
  for (const auto& name : measures.names())
    measure_help += (measure_help.empty() ? "Quality to maximise: " : "; ") + name + " (" +
                    measures.get(name, "--measure").doc + ")";
  cmd->add_option("--measure", a->measure, measure_help)
      ->check(CLI::IsMember(measures.names()))
      ->capture_default_str();
  cmd->add_option("--robustness", a->robustness,
                  "A robust measure's option, e.g. --robustness samples=32 --robustness statistic=quantile "
                  "--robustness theta_deg=[-10,10] (repeatable; keys: tactigrasp schema robustness)")
      ->allow_extra_args(false);
  cmd->add_flag("--local", a->local, "Local mode (default): bounds around the start pose");
  cmd->add_flag("--global", a->global, "Global mode: references over the sphere of approach directions");
  cmd->add_option("--directions", a->directions, "Global mode: approach directions")->capture_default_str();
  cmd->add_option("--rolls", a->rolls, "Global mode: rolls per direction")->capture_default_str();
  cmd->add_option_function<double>("--position-bound", [a](double v) { a->position_bound = v; },
                                   "Half-width of x, y, z, metres (default 0.03; warm 0.01)");
  cmd->add_option_function<double>("--angle-bound", [a](double v) { a->angle_bound = v; },
                                   "Half-width of roll, pitch, yaw, degrees (default 20; warm 7)");
  cmd->add_option_function<double>("--amplitude-bound", [a](double v) { a->amplitude_bound = v; },
                                   "Half-width of the amplitudes (default: their whole range; warm 0.3)");
  cmd->add_option("--out", a->out, "Write the best grasp (grasp-file YAML, replayed by grasp/quality --grasp)");
  cmd->add_flag("--json", a->json, "JSON on stdout: best grasps, evaluations, time, convergence trace");
  cmd->add_option("--patches", a->patches,
                  "Plan an adjustment on an explored patch file (tactigrasp explore --out): local mode around its "
                  "grasp; defaults 400 evaluations, 2 starts, target epsilon 0.2");
  cmd->add_option("--mu", a->mu, "Friction coefficient with --patches")->capture_default_str();
  cmd->callback([a, cmd] {
    if (a->patches.empty())
      run_plan(*a);
    else
      run_plan_patches(*a, *cmd);
  });
  add_bench_planners_command(app);
}

}  // namespace tg::cli
