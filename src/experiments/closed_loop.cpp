// The pipeline experiment (Sec. 5.2.4; experiment.hpp).
#include "tactigrasp/experiments/closed_loop.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <tuple>
#include <nlohmann/json.hpp>

#include "tactigrasp/core/bytes.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"
#include "tactigrasp/core/progress.hpp"
#include "tactigrasp/core/rng.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/core/yaml.hpp"
#include "tactigrasp/physics/lift_yaml.hpp"
#include "tactigrasp/sim/scene.hpp"
#include "experiments/spec_yaml.hpp"

namespace tg::experiments {

using namespace pipeline;

void ClosedLoopSpec::validate() const {
  if (trials < 1) throw Error("experiments::ClosedLoopSpec.trials: expected >= 1");
  if (!(error_scale >= 0 && std::isfinite(error_scale)))
    throw Error("experiments::ClosedLoopSpec.error_scale: expected a finite value >= 0");
  options.validate();
}

const Schema<ClosedLoopSpec>& closed_loop_spec_schema() {
  static const Schema<ClosedLoopSpec> schema = [] {
    using S = ClosedLoopSpec;
    std::vector<std::pair<std::string, Mode>> modes;
    for (Mode m : {Mode::full, Mode::conventional, Mode::ground_truth, Mode::experience_only, Mode::exploration_only})
      modes.emplace_back(to_string(m), m);
    std::vector<std::pair<std::string, GiveUpLift>> give_up_lifts;
    for (GiveUpLift g : {GiveUpLift::none, GiveUpLift::current, GiveUpLift::best})
      give_up_lifts.emplace_back(to_string(g), g);
    Schema<S> s("Closed-loop problem",
                "The problem file of `tactigrasp run` (`experiments::ClosedLoopSpec`, the closed loop of "
                "Fig. 2 against a baseline, Sec. 5.2.4, Table 4): per object, pose errors drawn over the "
                "experience database's uncertainty space, each run through the pipeline and through the "
                "baseline, then scored by the lift test. Every key is optional; `--set KEY=VALUE` overrides "
                "any of them, dotted into blocks (`--set lift.worm_lock=false`).");
    s.path("experience_spec", &S::experience_spec,
           "the experience database's spec (relative to the problem file); empty: the default spec");
    s.path("stability_model", &S::stability_model,
           "the stability classifier's folder (relative to the problem file); empty: the shipped one");
    s.field("seed", &S::seed, "pose errors and ODE seeds are drawn from it per object and trial");
    s.field("trials", &S::trials, "pose errors per object");
    s.field("error_scale", &S::error_scale, unit::none,
            "pose errors are the database space's draws times this (0: none; 2: twice its range)");
    s.field("objects", &S::objects, "subset of the database's objects; empty: all");
    s.choice("mode", [](auto& x) -> auto& { return x.options.mode; }, modes, "the pipeline's mode");
    s.choice("baseline", &S::baseline, modes, "the mode it is compared with (conventional: no adjustment)");
    s.field("max_adjustments", [](auto& x) -> auto& { return x.options.max_adjustments; },
            "adjustments (experience or exploration) per trial");
    s.field("stall_adjustments", [](auto& x) -> auto& { return x.options.stall_adjustments; },
            "explore after this many experience adjustments that get no closer (0: never)");
    s.field("stall_distance", [](auto& x) -> auto& { return x.options.stall_distance; }, unit::m,
            "an adjustment gets closer when Eq. 6 falls by more than this");
    s.field("experience_starts", [](auto& x) -> auto& { return x.options.experience_starts; },
            "exploration's plan on the patches also starts from the adjustments of this many nearest stable "
            "grasps (Eq. 6, Algorithm 1 per neighbour); 0: from the current grasp alone");
    s.choice("give_up_lift", [](auto& x) -> auto& { return x.options.give_up_lift; },
             give_up_lifts,
             "what the loop lifts when it gives up: none (not lifted, score 0), the current grasp, or the "
             "grasp of the trial's best estimate (the hand returns to it)");
    s.block("adjust", [](auto& x) -> auto& { return x.options.adjust; }, adjust_block_schema(),
            "Algorithm 1's settings");
    s.block("execution", [](auto& x) -> auto& { return x.options.execution; }, execution_block_schema(),
            "executing an adjustment (Sec. 4.6)");
    s.block("lift", [](auto& x) -> auto& { return x.options.lift; }, physics::lift_options_schema(),
            "the lift test (its seed is set per trial)");
    return s;
  }();
  return schema;
}

ClosedLoopSpec load_closed_loop_spec(const std::string& path, const std::vector<std::string>& overrides) {
  return load_problem_file(closed_loop_spec_schema(), path, overrides);
}

namespace {

// Mean and 95 % half-width (normal approximation) of xs; NaN half-width below 30 samples.
std::pair<double, double> mean_ci(const std::vector<double>& xs) {
  if (xs.empty()) return {0.0, std::nan("")};
  double m = 0;
  for (double x : xs) m += x;
  m /= static_cast<double>(xs.size());
  if (xs.size() < 30) return {m, std::nan("")};
  double v = 0;
  for (double x : xs) v += (x - m) * (x - m);
  v /= static_cast<double>(xs.size() - 1);
  return {m, 1.96 * std::sqrt(v / static_cast<double>(xs.size()))};
}

using json = nlohmann::json;

json real(double x) { return std::isnan(x) ? json(nullptr) : json(x); }
double real(const json& j) { return j.is_null() ? std::nan("") : j.get<double>(); }

json trial_json(const TrialResult& r) {
  json trace = json::array();
  for (const auto& t : r.trace)
    trace.push_back({to_string(t.state), t.adjustment, real(t.seconds), t.contacts, t.pads, real(t.epsilon),
                     real(t.volume), real(t.estimate), t.stable, real(t.distance), t.decision, t.note, real(t.score)});
  return {{"mode", to_string(r.mode)}, {"adjustments", r.adjustments}, {"explorations", r.explorations},
          {"lifted", r.lifted}, {"gave_up", r.gave_up}, {"score", r.score},
          {"lift_status", physics::status_name(r.lift_status)}, {"epsilon", r.epsilon},
          {"volume", r.volume}, {"seconds", r.seconds}, {"trace", trace}};
}

TrialResult trial_from_json(const json& j) {
  TrialResult r;
  r.mode = parse_mode(j.at("mode").get<std::string>());
  r.adjustments = j.at("adjustments").get<int>();
  r.explorations = j.at("explorations").get<int>();
  r.lifted = j.at("lifted").get<bool>();
  r.gave_up = j.at("gave_up").get<bool>();
  r.score = j.at("score").get<double>();
  r.lift_status = physics::lift_status_from_string(j.at("lift_status").get<std::string>());
  r.epsilon = j.at("epsilon").get<double>();
  r.volume = j.at("volume").get<double>();
  r.seconds = j.at("seconds").get<double>();
  for (const auto& s : j.at("trace")) {
    TraceStep t;
    t.state = parse_state(s.at(0).get<std::string>());
    t.adjustment = s.at(1).get<int>();
    t.seconds = real(s.at(2));
    t.contacts = s.at(3).get<int>();
    t.pads = s.at(4).get<int>();
    t.epsilon = real(s.at(5));
    t.volume = real(s.at(6));
    t.estimate = real(s.at(7));
    t.stable = s.at(8).get<int>();
    t.distance = real(s.at(9));
    t.decision = s.at(10).get<std::string>();
    t.note = s.at(11).get<std::string>();
    t.score = real(s.at(12));
    r.trace.push_back(t);
  }
  return r;
}

// What a checkpoint's runs depend on: every key of the problem but the trial count and the
// objects (trials are keyed by object and index), the files it names (what matters of them
// is checked on load) and the lift's seed (each trial sets it).
json settings_json(const ClosedLoopSpec& s) {
  json j = closed_loop_spec_schema().to_json(s);
  for (const char* key : {"trials", "objects", "experience_spec", "stability_model"}) j.erase(key);
  j["lift"].erase("seed");
  return j;
}

// Runs already in the checkpoint, by (object name, trial, run 0 with / 1 without).
using Done = std::map<std::tuple<std::string, int, int>, TrialResult>;

}  // namespace

ClosedLoopSummary summarise_closed_loop(const std::vector<const ClosedLoopTrial*>& trials, int max_adjustments) {
  ClosedLoopSummary s;
  s.grasps = static_cast<int>(trials.size());
  s.stage_seconds.assign(8, 0.0);
  s.adjustment_histogram.assign(static_cast<std::size_t>(max_adjustments) + 1, 0);
  s.losses.assign(kLossReasons, 0);
  s.baseline_losses.assign(kLossReasons, 0);
  std::vector<double> with, without, diff;
  for (const ClosedLoopTrial* t : trials) {
    s.mean_adjustments += t->with.adjustments;
    s.lift_ups += t->with.lifted;
    s.baseline_lift_ups += t->without.lifted;
    s.explorations += t->with.explorations > 0;
    s.gave_up += t->with.gave_up;
    s.unstable_lifts += t->with.lift_status == physics::LiftStatus::unstable_simulation;
    s.baseline_unstable_lifts += t->without.lift_status == physics::LiftStatus::unstable_simulation;
    s.mean_seconds += t->with.seconds;
    s.baseline_mean_seconds += t->without.seconds;
    const auto st = t->with.stage_seconds();
    for (std::size_t i = 0; i < st.size(); ++i) s.stage_seconds[i] += st[i];
    ++s.adjustment_histogram[std::min(t->with.adjustments, max_adjustments)];
    ++s.losses[static_cast<int>(loss_reason(t->with))];
    ++s.baseline_losses[static_cast<int>(loss_reason(t->without))];
    with.push_back(t->with.score);
    without.push_back(t->without.score);
    diff.push_back(t->with.score - t->without.score);
  }
  if (!trials.empty()) {
    const double n = static_cast<double>(trials.size());
    s.mean_adjustments /= n;
    s.mean_seconds /= n;
    s.baseline_mean_seconds /= n;
    for (double& x : s.stage_seconds) x /= n;
  }
  std::tie(s.score_with_adjustment, s.ci_with) = mean_ci(with);
  std::tie(s.score_without_adjustment, s.ci_without) = mean_ci(without);
  s.ci_difference = mean_ci(diff).second;
  return s;
}

namespace {

// What one object's trials share: its stable grasps as experience, the first of them as
// the planned grasp, the object on the table and the database's quality settings.
struct ObjectTrials {
  experience::ExperienceIndex index;
  const experience::StableGrasp* planned = nullptr;
  sim::Scene scene;
  sim::GraspQuality quality;
  TrialContext context(const learning::StabilityModel* model) const { return {&quality, &index, planned, model}; }
};

ObjectTrials object_trials(const experience::ExperienceData& data, const experience::ObjectRecord& o,
                           const hand::HandModel& hand, const std::string& catalog) {
  std::vector<int> ids;
  experience::ExperienceIndex index = experience::make_index(data, o.id, &ids);
  if (ids.empty()) throw Error("pipeline run: object '" + o.name + "' has no stable grasp in the database");
  geometry::ResolveOptions ro;
  ro.catalog_path = catalog;
  sim::Scene scene = sim::Scene::on_table(hand, sim::load_object(o.name, ro));
  sim::GraspQuality quality = experience::spec_quality(data.spec, scene.object());
  return {std::move(index), &data.stable[ids.front()], std::move(scene), std::move(quality)};
}

// Trial t of the object with database id `object_id`: its pose error and ODE seed. Keyed by
// the database's object id: a subset of objects sees the same errors.
void draw_trial(const ClosedLoopSpec& spec, const experience::ExperienceData& data, int object_id,
                ClosedLoopTrial& tr) {
  const auto item = (static_cast<std::uint64_t>(object_id) << 32) | static_cast<std::uint64_t>(tr.trial);
  Rng rng = Rng::for_item(spec.seed, item);
  sim::PoseError& e = tr.error;
  e = data.spec.space.sample(rng).error;
  for (double* v : {&e.x, &e.y, &e.z, &e.roll, &e.pitch, &e.theta}) *v *= spec.error_scale;
  tr.lift_seed = rng.next_u64();
}

ClosedLoopSpec effective_spec(const ClosedLoopSpec& spec_in, const ExperimentOptions& options) {
  ClosedLoopSpec spec = spec_in;
  if (options.trials_override > 0) spec.trials = options.trials_override;
  if (options.seed_override > 0) spec.seed = options.seed_override;
  spec.validate();
  return spec;
}

}  // namespace

ClosedLoopResult run_closed_loop(const ClosedLoopSpec& spec_in, const experience::ExperienceData& data,
                                 const hand::HandModel& hand, const std::string& catalog,
                                 const learning::StabilityModel* model, const ExperimentOptions& options,
                                 const std::string& checkpoint_path) {
  const ClosedLoopSpec spec = effective_spec(spec_in, options);
  if (options.threads < 0) throw Error("experiments::ExperimentOptions.threads: expected >= 0");
  if (!data.stable.empty() && static_cast<std::size_t>(data.stable[0].dofs.size()) != hand.dofs.size())
    throw Error("pipeline run: the experience database was built for another hand (DOF count differs)");
  if (model) model->check_hand(hand);
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();

  // The objects, their own stable grasps as experience and their first as the planned grasp.
  std::vector<const experience::ObjectRecord*> objects;
  for (const auto& o : data.objects)
    if (spec.objects.empty() || std::find(spec.objects.begin(), spec.objects.end(), o.name) != spec.objects.end())
      objects.push_back(&o);
  for (const auto& name : spec.objects)
    if (std::none_of(objects.begin(), objects.end(), [&](const auto* o) { return o->name == name; }))
      throw Error("pipeline run: object '" + name + "' is not in the experience database");
  ClosedLoopResult res;
  std::vector<ObjectTrials> setups;
  setups.reserve(objects.size());  // the contexts point into it
  std::vector<TrialContext> contexts;
  for (const auto* o : objects) {
    setups.push_back(object_trials(data, *o, hand, catalog));
    contexts.push_back(setups.back().context(model));
    res.objects.push_back(o->name);
  }
  const int n_obj = static_cast<int>(setups.size());
  res.trials.resize(static_cast<std::size_t>(n_obj) * spec.trials);
  PipelineOptions baseline = spec.options;
  baseline.mode = spec.baseline;
  // Each trial draws its error first; the two runs of a trial are separate items.
  for (std::size_t j = 0; j < res.trials.size(); ++j) {
    ClosedLoopTrial& tr = res.trials[j];
    tr.object = static_cast<int>(j / spec.trials);
    tr.trial = static_cast<int>(j % spec.trials);
    draw_trial(spec, data, objects[tr.object]->id, tr);
  }
  const json settings = settings_json(spec);
  const Ranks& ranks = options.ranks;
  Done done;
  LineLog checkpoint;  // rank 0's
  if (!checkpoint_path.empty() && ranks.root())
    checkpoint = open_checkpoint(checkpoint_path, settings, [&](const json& j) {
      done[{j.at("object").get<std::string>(), j.at("trial").get<int>(), j.at("run").get<int>()}] =
          trial_from_json(j.at("result"));
    });
  // Item k: trial k / 2, run k % 2 (0 with, 1 without adjustment).
  auto key_of = [&](std::size_t k) {
    const ClosedLoopTrial& tr = res.trials[k / 2];
    return std::make_tuple(res.objects[tr.object], tr.trial, static_cast<int>(k % 2));
  };
  auto result_of = [&](std::size_t k) -> TrialResult& {
    return k % 2 == 0 ? res.trials[k / 2].with : res.trials[k / 2].without;
  };
  std::vector<std::size_t> pending;  // items not in the checkpoint, shared over the ranks
  for (std::size_t k = 0; k < 2 * res.trials.size(); ++k) {
    const auto it = done.find(key_of(k));
    if (it == done.end()) pending.push_back(k);
    else result_of(k) = it->second;
  }
  {
    ByteWriter w;
    w(pending);
    ByteReader{ranks.broadcast(w.take())}(pending);
  }
  std::vector<std::size_t> mine, others;
  for (std::size_t m = 0; m < pending.size(); ++m) (ranks.owns(m) ? mine : others).push_back(pending[m]);
  Progress progress("run", 2 * res.trials.size(), ranks.root() ? options.progress_options() : ProgressOptions{false});
  progress.advance(2 * res.trials.size() - pending.size());
  // Rank 0: a run's checkpoint line, and for another rank's run its result from that line
  // (as a resumed run reads it). A checkpoint that cannot be written (a full disk) stops
  // the run once the threads are done; what was written resumes.
  auto commit = [&](std::uint64_t, const std::string& line) {
    if (checkpoint.is_open()) checkpoint.append(line);
  };
  ResultCommitter results(ranks, others.size(), commit, [&](std::uint64_t k, const std::string& line) {
    result_of(k) = trial_from_json(json::parse(line).at("result"));
    commit(k, line);
    progress.advance();
  });
#pragma omp parallel num_threads(threads)
  {
    std::vector<std::optional<sim::Scene>> own(setups.size());  // this thread's copies
#pragma omp for schedule(dynamic)
    for (std::size_t m = 0; m < mine.size(); ++m) {
      if (results.stopped()) continue;
      const std::size_t k = mine[m];
      ClosedLoopTrial& tr = res.trials[k / 2];
      const int run = static_cast<int>(k % 2);
      TrialResult& out = result_of(k);
      auto& sc = own[tr.object];
      if (!sc) sc.emplace(setups[tr.object].scene);
      out = run_trial(*sc, contexts[tr.object], tr.error, run == 0 ? spec.options : baseline, tr.lift_seed);
      const bool line_needed = checkpoint.is_open() || !ranks.root();
      results.deliver(k, line_needed ? json{{"object", std::get<0>(key_of(k))}, {"trial", tr.trial}, {"run", run},
                                            {"result", trial_json(out)}}
                                           .dump()
                                     : std::string());
      progress.advance();
    }
  }
  results.finish();
  if (!ranks.root()) return {};
  progress.finish();
  std::vector<const ClosedLoopTrial*> all;
  for (int o = 0; o < n_obj; ++o) {
    std::vector<const ClosedLoopTrial*> ts;
    for (const auto& t : res.trials)
      if (t.object == o) ts.push_back(&t), all.push_back(&t);
    res.per_object.push_back(summarise_closed_loop(ts, spec.options.max_adjustments));
  }
  res.overall = summarise_closed_loop(all, spec.options.max_adjustments);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

ClosedLoopReplay replay_closed_loop_trial(const ClosedLoopSpec& spec_in, const experience::ExperienceData& data,
                                          const hand::HandModel& hand, const std::string& catalog,
                                          const learning::StabilityModel* model, const ReplayRequest& request) {
  const ClosedLoopSpec spec = effective_spec(spec_in, request.options);
  if (request.trial < 0 || request.trial >= spec.trials)
    throw Error("replay: trial " + std::to_string(request.trial) + " is not in 0.." + std::to_string(spec.trials - 1));
  if (request.record_interval < 0) throw Error("replay: record_interval: expected >= 0 (s)");
  if (!spec.objects.empty() && std::find(spec.objects.begin(), spec.objects.end(), request.object) == spec.objects.end())
    throw Error("replay: object '" + request.object + "' is not one of the problem's objects");
  const auto o = std::find_if(data.objects.begin(), data.objects.end(),
                              [&](const auto& r) { return r.name == request.object; });
  if (o == data.objects.end()) throw Error("replay: object '" + request.object + "' is not in the experience database");
  if (model) model->check_hand(hand);
  ObjectTrials setup = object_trials(data, *o, hand, catalog);
  ClosedLoopReplay r{nullptr, request.object, request.trial, request.baseline, {}, 0, setup.scene, {}, {}};
  ClosedLoopTrial tr;
  tr.trial = request.trial;
  draw_trial(spec, data, o->id, tr);
  r.error = tr.error;
  r.lift_seed = tr.lift_seed;
  PipelineOptions options = spec.options;
  if (request.baseline) options.mode = spec.baseline;
  // Sampling the lift's state changes nothing it simulates (physics::LiftOptions::record_interval).
  options.lift.record_interval = request.record_interval;
  r.result = run_trial(r.scene, setup.context(model), tr.error, options, tr.lift_seed, &r.recording);
  return r;
}

}  // namespace tg::experiments
