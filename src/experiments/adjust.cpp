// The adjustment experiment (Sec. 5.2.3; adjust.hpp).
#include "tactigrasp/experiments/adjust.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

#include "experiments/spec_yaml.hpp"
#include "experiments/wire.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/sim/grasp_quality.hpp"
#include "tactigrasp/sim/pose_error.hpp"
#include "tactigrasp/sim/scene.hpp"

namespace tg::experiments {

using namespace experience;

void AdjustExperimentSpec::validate() const {
  if (trials < 1) throw Error("experiments::AdjustExperimentSpec.trials: expected >= 1");
  if (steps < 0) throw Error("experiments::AdjustExperimentSpec.steps: expected >= 0");
  if (!(stable_epsilon >= 0 && std::isfinite(stable_epsilon)))
    throw Error("experiments::AdjustExperimentSpec.stable_epsilon: expected a finite value >= 0");
  adjust.validate();
  execution.validate();
}

const Schema<AdjustExperimentSpec>& adjust_experiment_spec_schema() {
  static const Schema<AdjustExperimentSpec> schema = [] {
    using S = AdjustExperimentSpec;
    Schema<S> d("Adjustment experiment spec",
                "The spec of `tactigrasp experiment adjust` (`experiments::AdjustExperimentSpec`, Sec. 5.2.3, "
                "Figs. 13 and 14): per object, pose errors over the database's uncertainty space, the stable "
                "grasp executed, then consecutive adjustments (Algorithm 1, executed as in Sec. 4.6). Every key "
                "is optional.");
    d.path("experience_spec", &S::experience_spec, "the experience database's spec (relative to this file)");
    d.field("seed", &S::seed, "pose errors are drawn from it per object and trial");
    d.field("trials", &S::trials, "pose errors per object");
    d.field("steps", &S::steps, "adjustments after the initial grasp");
    d.choice("scope", &S::all_objects, {{"object", false}, {"all", true}},
             "query the object's own stable grasps, or those of all objects");
    d.field("stable_epsilon", &S::stable_epsilon, unit::none, "Fig. 14: a grasp counts as stable above this");
    d.field("stop_when_close", &S::stop_when_close, "decision close_enough: keep the grasp");
    d.field("stop_when_stable", &S::stop_when_stable,
            "an oracle for the stability estimator (Fig. 2): keep a grasp with epsilon > stable_epsilon");
    d.field("spread_errors", &S::spread_errors,
            "also draw a spread error over the database's spread axis (the paper's errors are <x, y, theta>)");
    d.block("adjust", &S::adjust, adjust_block_schema(), "Algorithm 1's settings");
    d.block("execution", &S::execution, execution_block_schema(), "executing an adjustment (Sec. 4.6)");
    return d;
  }();
  return schema;
}

AdjustExperimentSpec load_adjust_experiment_spec(const std::string& path, const std::vector<std::string>& overrides) {
  return load_problem_file(adjust_experiment_spec_schema(), path, overrides);
}

AdjustSummary summarise_adjust(const std::vector<const AdjustTrial*>& trials, int steps, double stable_epsilon,
                      double empty_distance) {
  AdjustSummary s;
  for (int k = 0; k <= steps; ++k) {
    int stable = 0, with = 0, without = 0;
    double dist = 0;
    std::map<std::string, int> dec, st;
    for (const AdjustTrial* t : trials) {
      const AdjustStep& x = t->steps[k];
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

AdjustExperimentResult run_adjust_experiment(const AdjustExperimentSpec& spec_in, const ExperienceData& data,
                                       const hand::HandModel& hand, const std::string& catalog,
                                       const ExperimentOptions& options) {
  AdjustExperimentSpec spec = spec_in;
  if (options.trials_override > 0) spec.trials = options.trials_override;
  if (options.seed_override > 0) spec.seed = options.seed_override;
  spec.validate();
  if (options.threads < 0) throw Error("experiments::ExperimentOptions.threads: expected >= 0");
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  const auto sel = selected_dofs(hand);
  if (!data.stable.empty() && static_cast<std::size_t>(data.stable[0].dofs.size()) != hand.dofs.size())
    throw Error("experience adjust: the database was built for another hand (DOF count differs)");

  AdjustExperimentResult res;
  std::vector<sim::Scene> scenes;
  std::vector<sim::GraspQuality> qualities;
  std::vector<ExperienceIndex> indices;
  std::vector<std::vector<int>> stable_of;  // positions in data.stable per object
  std::unique_ptr<ExperienceIndex> all;
  if (spec.all_objects) all = std::make_unique<ExperienceIndex>(make_index(data));
  for (const auto& o : data.objects) {
    res.objects.push_back(o.name);
    geometry::ResolveOptions ro;
    ro.catalog_path = catalog;
    scenes.push_back(sim::Scene::on_table(hand, sim::load_object(o.name, ro)));
    qualities.push_back(spec_quality(data.spec, scenes.back().object()));
    std::vector<int> ids;
    indices.push_back(make_index(data, o.id, &ids));
    stable_of.push_back(ids);
  }
  const sim::TactileSensor sensor(hand);
  const int n_obj = static_cast<int>(scenes.size());
  res.trials.resize(static_cast<std::size_t>(n_obj) * spec.trials);
  const Ranks& ranks = options.ranks;
  const std::vector<std::size_t> mine = ranks.own_items(res.trials.size());
  ProgressOptions popt;
  popt.enabled = options.progress && ranks.root();
  Progress progress("adjust", mine.size(), popt);
#pragma omp parallel num_threads(threads)
  {
    std::vector<std::optional<sim::Scene>> own(scenes.size());  // this thread's copies
#pragma omp for schedule(dynamic)
    for (std::size_t m = 0; m < mine.size(); ++m) {
      const std::size_t j = mine[m];
      const int o = static_cast<int>(j / spec.trials), t = static_cast<int>(j % spec.trials);
      if (!own[o]) own[o].emplace(scenes[o]);
      sim::Scene& sc = *own[o];
      const sim::GraspQuality& quality = qualities[o];
      const ExperienceIndex& index = spec.all_objects ? *all : indices[o];
      AdjustTrial& tr = res.trials[j];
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
      const Pose T_world_obj = sim::apply_pose_error(sc.nominal_object_pose(), tr.error.error, sc.nominal_com());
      sc.set_object_pose(T_world_obj);
      Eigen::VectorXd dofs = g.start_dofs;
      for (int d : sel) dofs[d] += tr.error.spread;
      sim::AutograspResult r = sim::execute_grasp(sc, {g.T_object_start, dofs});
      std::string status = "initial";
      for (int k = 0; k <= spec.steps; ++k) {
        const sim::TactileReading reading = sim::read_tactile(sensor, sc.surface(), T_world_obj, r);
        const GraspSignature gx = signature(reading.contacts, selected_values(sel, r.state.dofs));
        const AdjustResult a = compute_adjustment(index, gx, spec.adjust);
        AdjustStep s;
        s.epsilon = quality(r.contacts, T_world_obj, true).epsilon;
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
            apply_adjustment(hand, sc.world(), sel, r.T_world_palm, r.state.dofs, a.adjustment, execution);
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
  gather_items(ranks, res.trials);
  if (!ranks.root()) return {};
  for (int o = 0; o < n_obj; ++o) {
    std::vector<const AdjustTrial*> ts;
    for (const auto& t : res.trials)
      if (t.object == o) ts.push_back(&t);
    res.per_object.push_back(summarise_adjust(ts, spec.steps, spec.stable_epsilon, data.spec.distance.empty_distance));
  }
  std::vector<const AdjustTrial*> ts;
  for (const auto& t : res.trials) ts.push_back(&t);
  res.overall = summarise_adjust(ts, spec.steps, spec.stable_epsilon, data.spec.distance.empty_distance);
  res.stable_epsilon = spec.stable_epsilon;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

json series_json(const AdjustSummary& s) {
  json dec = json::array(), st = json::array();
  for (const auto& d : s.decisions) dec.push_back(d);
  for (const auto& d : s.statuses) st.push_back(d);
  json md = json::array();
  for (double d : s.mean_distance) md.push_back(std::isfinite(d) ? json(d) : json(nullptr));
  return {{"fraction_stable", s.fraction_stable}, {"mean_distance", md}, {"no_contact", s.no_contact},
          {"decisions", dec}, {"statuses", st}};
}

}  // namespace

json write_adjust_experiment_files(const std::string& out, const std::string& spec_path, const std::string& database,
                                   const experience::ExperienceSpec& db_spec, const AdjustExperimentResult& r) {
  const int steps = static_cast<int>(r.overall.fraction_stable.size()) - 1;
  json j;
  j["spec"] = spec_path;
  j["database"] = database;
  j["trials_per_object"] = r.trials.size() / std::max<std::size_t>(1, r.objects.size());
  j["steps"] = steps;
  j["stable_epsilon"] = r.stable_epsilon;
  j["quality"] = "point contacts, mu " + std::to_string(db_spec.mu) + ", " + quality::to_string(db_spec.gws) +
                 " GWS, " + std::to_string(db_spec.cone_edges) + " cone edges";
  j["seconds"] = r.seconds;
  json per = json::object();
  for (std::size_t o = 0; o < r.objects.size(); ++o) per[r.objects[o]] = series_json(r.per_object[o]);
  j["objects"] = per;
  j["overall"] = series_json(r.overall);
  write_file((fs::path(out) / "adjust.json").string(), j.dump(2) + "\n");
  {
    std::ostringstream csv;
    csv << "object,step,fraction_stable,mean_distance,no_contact\n";
    auto rows = [&](const std::string& name, const AdjustSummary& s) {
      for (int k = 0; k <= steps; ++k)
        csv << name << "," << k << "," << s.fraction_stable[k] << "," << s.mean_distance[k] << "," << s.no_contact[k]
            << "\n";
    };
    for (std::size_t o = 0; o < r.objects.size(); ++o) rows(r.objects[o], r.per_object[o]);
    rows("overall", r.overall);
    write_file((fs::path(out) / "adjust_summary.csv").string(), csv.str());
  }
  {
    std::ostringstream csv;
    csv << "object,trial,x,y,z,roll,pitch,theta,spread,step,status,decision,epsilon,distance,contacts\n";
    for (const auto& t : r.trials)
      for (std::size_t k = 0; k < t.steps.size(); ++k) {
        const auto& e = t.error.error;
        const auto& s = t.steps[k];
        csv << r.objects[t.object] << "," << t.trial << "," << e.x << "," << e.y << "," << e.z << "," << e.roll << ","
            << e.pitch << "," << e.theta << "," << t.error.spread << "," << k << "," << s.status << ","
            << experience::to_string(s.decision) << "," << s.epsilon << "," << s.distance << "," << s.contacts << "\n";
      }
    write_file((fs::path(out) / "adjust_trials.csv").string(), csv.str());
  }
  return j;
}

}  // namespace tg::experiments
