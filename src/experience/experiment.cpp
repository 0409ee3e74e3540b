// The adjustment experiment (Sec. 5.2.3; experiment.hpp).
#include "tactigrasp/experience/experiment.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>

#include "tactigrasp/experience/table_scene.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/yaml.hpp"

namespace tg::experience {

void SimulationSpec::validate() const {
  if (trials < 1) throw Error("experience::SimulationSpec.trials: expected >= 1");
  if (steps < 0) throw Error("experience::SimulationSpec.steps: expected >= 0");
  if (!(stable_epsilon >= 0 && std::isfinite(stable_epsilon)))
    throw Error("experience::SimulationSpec.stable_epsilon: expected a finite value >= 0");
  adjust.validate();
  execution.validate();
}

SimulationSpec load_simulation_spec(const std::string& path) {
  const YamlNode root = load_yaml_file(path);
  if (!root.is_map()) root.fail("expected a map of settings");
  root.check_keys({"experience_spec", "seed", "trials", "steps", "scope", "stable_epsilon", "stop_when_close",
                   "stop_when_stable", "spread_errors", "adjust", "execution"});
  SimulationSpec s;
  if (root.has("experience_spec")) {
    const std::filesystem::path p = root["experience_spec"].as<std::string>();
    s.experience_spec =
        p.is_absolute() ? p.string() : (std::filesystem::path(path).parent_path() / p).lexically_normal().string();
  }
  s.seed = root.get<std::uint64_t>("seed", s.seed);
  s.trials = root.get<int>("trials", s.trials);
  s.steps = root.get<int>("steps", s.steps);
  if (root.has("scope")) {
    const std::string scope = root["scope"].as<std::string>();
    if (scope != "object" && scope != "all") root["scope"].fail("expected object or all");
    s.all_objects = scope == "all";
  }
  if (root.has("stable_epsilon")) s.stable_epsilon = root["stable_epsilon"].as_finite();
  s.stop_when_close = root.get<bool>("stop_when_close", s.stop_when_close);
  s.spread_errors = root.get<bool>("spread_errors", s.spread_errors);
  s.stop_when_stable = root.get<bool>("stop_when_stable", s.stop_when_stable);
  if (root.has("adjust")) {
    const YamlNode a = root["adjust"];
    a.check_keys({"k", "local", "t1", "t2"});
    s.adjust.k = a.get<int>("k", s.adjust.k);
    s.adjust.local = a.get<int>("local", s.adjust.local);
    if (a.has("t1")) s.adjust.t1 = a["t1"].as_finite();
    if (a.has("t2")) s.adjust.t2 = a["t2"].as_finite();
  }
  if (root.has("execution")) {
    const YamlNode e = root["execution"];
    e.check_keys({"standoff", "max_backoff"});
    if (e.has("standoff")) s.execution.standoff = e["standoff"].as_finite();
    if (e.has("max_backoff")) s.execution.max_backoff = e["max_backoff"].as_finite();
  }
  try {
    s.validate();
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  return s;
}

StepSummary summarise(const std::vector<const Trial*>& trials, int steps, double stable_epsilon,
                      double empty_distance) {
  StepSummary s;
  for (int k = 0; k <= steps; ++k) {
    int stable = 0, with = 0, without = 0;
    double dist = 0;
    std::map<std::string, int> dec, st;
    for (const Trial* t : trials) {
      const TrialStep& x = t->steps[k];
      stable += x.epsilon > stable_epsilon;
      if (x.distance < empty_distance) dist += x.distance, ++with;
      else ++without;
      ++dec[to_string(x.decision)];
      ++st[x.status];
    }
    s.fraction_stable.push_back(trials.empty() ? 0.0 : static_cast<double>(stable) / trials.size());
    s.mean_distance.push_back(with ? dist / with : std::nan(""));
    s.no_contact.push_back(without);
    s.decisions.push_back(dec);
    s.statuses.push_back(st);
  }
  return s;
}

ExperimentResult run_adjust_experiment(const SimulationSpec& spec_in, const ExperienceData& data,
                                       const hand::HandModel& hand, const std::string& catalog,
                                       const ExperimentOptions& options) {
  SimulationSpec spec = spec_in;
  if (options.trials_override > 0) spec.trials = options.trials_override;
  if (options.seed_override > 0) spec.seed = options.seed_override;
  spec.validate();
  if (options.threads < 0) throw Error("experience::ExperimentOptions.threads: expected >= 0");
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  const auto sel = selected_dofs(hand);
  if (!data.stable.empty() && static_cast<std::size_t>(data.stable[0].dofs.size()) != hand.dofs.size())
    throw Error("experience adjust: the database was built for another hand (DOF count differs)");

  ExperimentResult res;
  std::vector<std::unique_ptr<TableScene>> scenes;
  std::vector<ExperienceIndex> indices;
  std::vector<std::vector<int>> stable_of;  // positions in data.stable per object
  std::unique_ptr<ExperienceIndex> all;
  if (spec.all_objects) all = std::make_unique<ExperienceIndex>(make_index(data));
  for (const auto& o : data.objects) {
    res.objects.push_back(o.name);
    scenes.push_back(std::make_unique<TableScene>(o.name, catalog, data.spec));
    std::vector<int> ids;
    indices.push_back(make_index(data, o.id, &ids));
    stable_of.push_back(ids);
  }
  const sim::TactileSensor sensor(hand);
  const int n_obj = static_cast<int>(scenes.size());
  res.trials.resize(static_cast<std::size_t>(n_obj) * spec.trials);
  ProgressOptions popt;
  popt.enabled = options.progress;
  Progress progress("adjust", res.trials.size(), popt);
#pragma omp parallel num_threads(threads)
  {
    std::vector<std::unique_ptr<collision::World>> worlds(scenes.size());
#pragma omp for schedule(dynamic)
    for (std::size_t j = 0; j < res.trials.size(); ++j) {
      const int o = static_cast<int>(j / spec.trials), t = static_cast<int>(j % spec.trials);
      const TableScene& sc = *scenes[o];
      const ExperienceIndex& index = spec.all_objects ? *all : indices[o];
      auto& w = worlds[o];
      if (!w) w = std::make_unique<collision::World>(sc.make_world(hand));
      Trial& tr = res.trials[j];
      tr.object = o;
      tr.trial = t;
      Rng rng = Rng::for_item(spec.seed, (static_cast<std::uint64_t>(o) << 32) | static_cast<std::uint64_t>(t));
      tr.error = data.spec.space.sample(rng);
      if (!spec.spread_errors) tr.error.spread = 0;
      // The planned grasp: the object's stable grasps in turn.
      const StableGrasp& g = data.stable[stable_of[o][t % stable_of[o].size()]];
      // The hand opens to the planned pre-shape (the Barrett's flat default hits the table).
      sim::AdjustmentOptions execution = spec.execution;
      execution.open_dofs = g.start_dofs;
      const Pose T_world_obj = sim::apply_pose_error(sc.T_world_object, tr.error.error, sc.world_com());
      w->set_object_pose(T_world_obj);
      Eigen::VectorXd dofs = g.start_dofs;
      for (int d : sel) dofs[d] += tr.error.spread;
      sim::AutograspResult r =
          sim::autograsp(hand, *w, sc.T_world_object * g.T_object_start, hand.state_from_dofs(dofs));
      std::string status = "initial";
      for (int k = 0; k <= spec.steps; ++k) {
        const sim::TactileReading reading = sim::read_tactile(sensor, *sc.surface, T_world_obj, r);
        const GraspSignature gx = signature(reading.contacts, selected_values(sel, r.state.dofs));
        const AdjustResult a = compute_adjustment(index, gx, spec.adjust);
        TrialStep s;
        s.epsilon = sc.quality(r, T_world_obj, true).epsilon;
        s.distance = a.stable.front().distance;
        s.decision = a.decision;
        s.status = status;
        s.contacts = static_cast<int>(reading.contacts.size());
        tr.steps.push_back(s);
        if (k == spec.steps) break;
        if (spec.stop_when_stable && s.epsilon > spec.stable_epsilon) {
          status = "kept_stable";
          continue;
        }
        if (spec.stop_when_close && a.decision == Decision::close_enough) {
          status = "kept_close";
          continue;
        }
        if (a.adjustment.is_identity()) {
          status = "kept_identity";
          continue;
        }
        sim::AutograspResult next =
            apply_adjustment(hand, *w, sel, r.T_world_palm, r.state.dofs, a.adjustment, execution);
        if (next.status == sim::AutograspStatus::in_collision_at_start) {
          status = "kept_blocked";
          continue;
        }
        r = std::move(next);
        status = "adjusted";
      }
      progress.advance();
    }
  }
  progress.finish();
  for (int o = 0; o < n_obj; ++o) {
    std::vector<const Trial*> ts;
    for (const auto& t : res.trials)
      if (t.object == o) ts.push_back(&t);
    res.per_object.push_back(summarise(ts, spec.steps, spec.stable_epsilon, data.spec.distance.empty_distance));
  }
  std::vector<const Trial*> ts;
  for (const auto& t : res.trials) ts.push_back(&t);
  res.overall = summarise(ts, spec.steps, spec.stable_epsilon, data.spec.distance.empty_distance);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace tg::experience
