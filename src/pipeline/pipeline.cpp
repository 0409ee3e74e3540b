// The closed loop of Fig. 2 (pipeline.hpp).
#include "tactigrasp/pipeline/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <span>
#include <sstream>

#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/file.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/pipeline/warm_start.hpp"

namespace tg::pipeline {

namespace {

constexpr const char* kModes[] = {"full", "conventional", "ground_truth", "experience_only", "exploration_only"};
constexpr const char* kGiveUpLifts[] = {"none", "current", "best"};
constexpr const char* kStates[] = {"execute", "sense", "estimate", "query", "adjust", "explore", "lift", "give_up"};
constexpr int kNumStates = 8;
constexpr const char* kLossNames[] = {"none",    "unstable_simulation", "moved_in_hand", "pads_blind",  "capped",
                                      "exploration_failed", "gave_up", "false_stable", "false_close", "fell"};

// The give-up notes the failure taxonomy reads back from traces.
constexpr const char* kCapReached = "adjustment cap reached";
constexpr const char* kExplorationFailed = "exploration: ";
constexpr const char* kPlannedStartInCollision = "planned start in collision";

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

const char* to_string(Mode m) { return kModes[static_cast<int>(m)]; }

Mode parse_mode(const std::string& name) {
  for (int i = 0; i < 5; ++i)
    if (name == kModes[i]) return static_cast<Mode>(i);
  throw Error("unknown pipeline mode '" + name +
              "' (full, conventional, ground_truth, experience_only, exploration_only)");
}

const char* to_string(GiveUpLift g) { return kGiveUpLifts[static_cast<int>(g)]; }

const char* to_string(State s) { return kStates[static_cast<int>(s)]; }

const char* to_string(LossReason r) { return kLossNames[static_cast<int>(r)]; }

LossReason loss_reason(const TrialResult& r) {
  if (r.score >= 1) return LossReason::none;
  if (r.lifted && r.lift_status != physics::LiftStatus::ok) return LossReason::unstable_simulation;
  if (r.lifted && r.score > 0) return LossReason::moved_in_hand;
  const TraceStep* estimate = nullptr;
  const TraceStep* query = nullptr;
  const TraceStep* explore = nullptr;
  const TraceStep* give_up = nullptr;
  bool blind = true;
  for (const TraceStep& t : r.trace) {
    if (t.state == State::sense && t.pads > 0) blind = false;
    if (t.state == State::estimate) estimate = &t;
    if (t.state == State::query) query = &t;
    if (t.state == State::explore) explore = &t;
    if (t.state == State::give_up) give_up = &t;
  }
  if (blind) return LossReason::pads_blind;
  if (give_up) {
    if (give_up->note == kCapReached) return LossReason::capped;
    if (give_up->note.rfind(kExplorationFailed, 0) == 0 || give_up->note == kPlannedStartInCollision)
      return LossReason::exploration_failed;
    return LossReason::gave_up;
  }
  if (estimate && estimate->stable == 1) return LossReason::false_stable;
  if ((query && query->decision == "close_enough") || (explore && explore->note == "kept_current"))
    return LossReason::false_close;
  return LossReason::fell;
}

State parse_state(const std::string& name) {
  for (int i = 0; i < kNumStates; ++i)
    if (name == kStates[i]) return static_cast<State>(i);
  throw Error("unknown pipeline state '" + name + "'");
}

PipelineOptions::PipelineOptions() {
  explore.threads = 1;
  plan.planner.threads = 1;
}

void PipelineOptions::validate() const {
  if (max_adjustments < 0) throw Error("pipeline::PipelineOptions.max_adjustments: expected >= 0");
  if (!(stable_epsilon >= 0 && std::isfinite(stable_epsilon)))
    throw Error("pipeline::PipelineOptions.stable_epsilon: expected a finite value >= 0");
  if (!(stable_volume >= 0 && std::isfinite(stable_volume)))
    throw Error("pipeline::PipelineOptions.stable_volume: expected a finite value >= 0");
  if (min_pads < 0) throw Error("pipeline::PipelineOptions.min_pads: expected >= 0");
  if (stall_adjustments < 0) throw Error("pipeline::PipelineOptions.stall_adjustments: expected >= 0");
  if (experience_starts < 0) throw Error("pipeline::PipelineOptions.experience_starts: expected >= 0 (0: off)");
  if (!(stall_distance >= 0 && std::isfinite(stall_distance)))
    throw Error("pipeline::PipelineOptions.stall_distance: expected a finite value >= 0 (m)");
  adjust.validate();
  execution.validate();
  explore.validate();
  fit.validate();
  plan.validate();
  lift.validate();
}

std::vector<double> TrialResult::stage_seconds() const {
  std::vector<double> s(kNumStates, 0.0);
  for (const auto& t : trace) s[static_cast<int>(t.state)] += t.seconds;
  return s;
}

namespace {

// One trial's loop; `trace` grows as states are visited.
class Loop {
 public:
  Loop(sim::Scene& scene, const TrialContext& context, const PipelineOptions& options, std::uint64_t seed,
       TrialRecording* recording)
      : scene_(scene), ctx_(context), hand_(scene.hand()), opt_(options), seed_(seed), rec_(recording),
        sel_(experience::selected_dofs(hand_)), sensor_(hand_) {
    exec_ = opt_.execution;
    // The Barrett's flat default hand overlaps the table from a side approach: open to the
    // planned pre-shape, as the database's perturbed grasps did.
    if (exec_.open_dofs.size() == 0) exec_.open_dofs = context.planned->start_dofs;
    explore_ = opt_.explore;
    explore_.move.open_dofs = exec_.open_dofs;
    plan_ = opt_.plan;
  }

  TrialResult run(const sim::PoseError& error) {
    const auto t_start = Clock::now();
    res_.mode = opt_.mode;
    scene_.set_object_pose(sim::apply_pose_error(scene_.nominal_object_pose(), error, scene_.nominal_com()));
    // execute: the planned grasp, planned for the nominal pose, on the displaced object.
    auto t0 = Clock::now();
    const experience::StableGrasp& g = *ctx_.planned;
    grasp_ = sim::execute_grasp(scene_, {g.T_object_start, g.start_dofs});
    push(State::execute, t0).note = sim::status_name(grasp_.status);
    while (true) {
      sense();
      if (opt_.mode == Mode::conventional) return finish(true, t_start);
      if (estimate()) return finish(true, t_start);
      if (res_.adjustments >= opt_.max_adjustments) return give_up(kCapReached, t_start);
      const std::string why = step();
      if (why == "close_enough" || why == "kept_current") return finish(true, t_start);
      if (!why.empty()) return give_up(why, t_start);
    }
  }

 private:
  TraceStep& push(State s, Clock::time_point t0) {
    TraceStep t;
    t.state = s;
    t.adjustment = res_.adjustments;
    t.seconds = since(t0);
    res_.trace.push_back(t);
    if (rec_) {
      rec_->grasps.push_back(grasp_);
      rec_->tactile.push_back(reading_.frame.forces);
    }
    return res_.trace.back();
  }

  // The grasp the hand holds changed during the step just pushed.
  void moved(sim::AutograspResult next) {
    grasp_ = std::move(next);
    if (rec_) rec_->grasps.back() = grasp_;
  }

  void sense() {
    const auto t0 = Clock::now();
    reading_ = sim::read_tactile(sensor_, scene_.surface(), scene_.object_pose(), grasp_);
    const quality::QualityResult q = (*ctx_.quality)(grasp_.contacts, scene_.object_pose(), false);
    res_.epsilon = q.epsilon;
    res_.volume = q.volume;
    TraceStep& t = push(State::sense, t0);
    t.contacts = static_cast<int>(reading_.contacts.size());
    t.pads = reading_.pads_in_contact;
    t.epsilon = q.epsilon;
    t.volume = q.volume;
  }

  // Stability estimate of the current grasp (Sec. 3.3) or Eq. 9 on the true quality.
  bool estimate() {
    const auto t0 = Clock::now();
    double value = 0;
    bool stable = false;
    std::string note;
    if (opt_.mode == Mode::ground_truth) {
      value = res_.epsilon - opt_.stable_epsilon;
      stable = res_.epsilon > opt_.stable_epsilon && res_.volume > opt_.stable_volume;
      note = "eq9";
    } else if (reading_.pads_in_contact < opt_.min_pads) {
      value = -1;
      note = "too_few_pads";
    } else {
      const learning::StabilityPrediction p = ctx_.model->predict(reading_.contacts, grasp_.joints);
      value = p.decision_value;
      stable = p.stable;
      note = "svm";
    }
    TraceStep& t = push(State::estimate, t0);
    t.estimate = value;
    t.stable = stable ? 1 : 0;
    t.note = note;
    if (value > best_.estimate)
      best_ = {value, static_cast<int>(res_.trace.size()) - 1, res_.adjustments, grasp_, reading_, res_.epsilon,
               res_.volume};
    return stable;
  }

  // Query, then adjust or explore. Returns "" when an adjustment was applied, otherwise
  // why the loop ends: close_enough / kept_current (lift) or a reason to give up.
  std::string step() {
    bool explore = opt_.mode == Mode::exploration_only;
    experience::AdjustResult a;
    experience::GraspSignature gx;
    if (!explore) {
      const auto t0 = Clock::now();
      gx = experience::signature(reading_.contacts, experience::selected_values(sel_, grasp_.state.dofs));
      a = experience::compute_adjustment(*ctx_.experience, gx, opt_.adjust);
      TraceStep& t = push(State::query, t0);
      t.distance = a.stable.empty() ? std::numeric_limits<double>::quiet_NaN() : a.stable.front().distance;
      t.decision = experience::to_string(a.decision);
      if (a.decision == experience::Decision::close_enough) return "close_enough";
      // Full mode explores beyond t2, when the experience has nothing to offer, and when
      // its adjustments have stopped bringing the grasp closer.
      explore = opt_.mode != Mode::experience_only &&
                (a.decision == experience::Decision::explore || a.adjustment.is_identity() || stalled(t.distance));
      if (explore && a.decision == experience::Decision::adjust) {
        t.decision = experience::to_string(experience::Decision::explore);
        t.note = "stalled: " + std::to_string(opt_.stall_adjustments) + " adjustments without getting closer";
      }
    }
    if (!explore) return apply_experience(a.adjustment);
    best_distance_ = std::numeric_limits<double>::infinity();
    stalled_ = 0;
    // The plan on the patches also starts from the experience's goals, in the start palm
    // frame (the patch set's), when asked and when there is experience to ask.
    std::vector<sim::GraspSpec> goals;
    if (opt_.experience_starts > 0 && opt_.mode != Mode::exploration_only)
      for (const ExperienceGoal& g : experience_goals(hand_, *ctx_.experience, gx, Pose::Identity(), grasp_.state.dofs,
                                                      opt_.experience_starts, opt_.adjust.local))
        goals.push_back(g.goal);
    return explore_and_apply(a.adjustment, goals);
  }

  // Counts the experience adjustments in a row that did not improve on the best distance.
  bool stalled(double distance) {
    if (opt_.mode == Mode::experience_only || opt_.stall_adjustments == 0) return false;
    if (distance < best_distance_ - opt_.stall_distance) {
      best_distance_ = distance;
      stalled_ = 0;
      return false;
    }
    return ++stalled_ >= opt_.stall_adjustments;
  }

  std::string apply_experience(const experience::Adjustment& adj, const std::string& why = "") {
    if (adj.is_identity()) return "identity adjustment";
    const auto t0 = Clock::now();
    sim::AutograspResult next =
        experience::apply_adjustment(hand_, scene_.world(), sel_, grasp_.T_world_palm, grasp_.state.dofs, adj, exec_);
    TraceStep& t = push(State::adjust, t0);
    t.note = why + sim::status_name(next.status);
    if (next.status == sim::AutograspStatus::in_collision_at_start) return "adjustment start in collision";
    moved(std::move(next));
    ++res_.adjustments;
    res_.trace.back().adjustment = res_.adjustments;
    return "";
  }

  // Sec. 4.4-4.5: explore from the current grasp, fit patches, plan on them, apply.
  // Exploration that finds no patch or no plan falls back on `fallback`, the experience's
  // own adjustment, which Algorithm 1 proposes beyond t2 too (on the box, whose pose errors
  // put the tactile contacts beyond t2, it recovers most grasps in the adjustment experiment),
  // rather than giving up; the identity (no experience, as in exploration_only) gives up.
  std::string explore_and_apply(const experience::Adjustment& fallback, std::span<const sim::GraspSpec> goals) {
    auto failed = [&](const std::string& why) {
      return fallback.is_identity() ? kExplorationFailed + why : apply_experience(fallback, "after failed exploration: ");
    };
    const auto t0 = Clock::now();
    const planning::ExplorePlanResult r =
        planning::explore_and_plan(scene_, grasp_.T_world_palm, grasp_.state.dofs, explore_, opt_.fit, plan_, goals);
    ++res_.explorations;
    if (!r.fitted) {
      push(State::explore, t0).note = "no patch fitted";
      return failed("no patch fitted");
    }
    const planning::AdjustmentPlan& plan = r.plan;
    const planning::PatchSet& set = r.set;
    // The planned grasp's epsilon on the patches stands in the estimate column.
    TraceStep& t = push(State::explore, t0);
    t.estimate = plan.worst_replay_epsilon;
    t.note = plan.found ? (plan.kept_current ? "kept_current" : "planned") : "no_plan";
    if (!plan.found) return failed("no force-closure plan");
    if (plan.kept_current) return "kept_current";
    const auto t1 = Clock::now();
    sim::AutograspResult next =
        sim::execute_adjustment(hand_, scene_.world(), set.T_world_frame * plan.T_frame_goal, plan.goal_dofs, exec_);
    TraceStep& m = push(State::adjust, t1);
    m.note = std::string("planned:") + sim::status_name(next.status);
    if (next.status == sim::AutograspStatus::in_collision_at_start) return kPlannedStartInCollision;
    moved(std::move(next));
    ++res_.adjustments;
    res_.trace.back().adjustment = res_.adjustments;
    return "";
  }

  TrialResult give_up(const std::string& why, Clock::time_point t_start) {
    push(State::give_up, Clock::now()).note = why;
    res_.gave_up = true;
    if (opt_.give_up_lift == GiveUpLift::best && best_.step >= 0 && best_.adjustments != res_.adjustments)
      return_to_best();
    return finish(opt_.give_up_lift != GiveUpLift::none, t_start);
  }

  // The hand goes back to the grasp of the best estimate (see GiveUpLift::best).
  void return_to_best() {
    const auto t0 = Clock::now();
    reading_ = best_.reading;
    res_.epsilon = best_.epsilon;
    res_.volume = best_.volume;
    push(State::adjust, t0).note = "returned to step " + std::to_string(best_.step) + " (best estimate)";
    moved(best_.grasp);
  }

  TrialResult finish(bool lift, Clock::time_point t_start) {
    res_.lifted = lift;
    if (lift && opt_.lift_test) {
      const auto t0 = Clock::now();
      physics::LiftOptions lo = opt_.lift;
      lo.seed = seed_;
      const auto& obj = scene_.object();
      const physics::LiftObject lobj{obj.mesh, obj.mass, scene_.object_pose()};
      const physics::LiftResult r = opt_.isolate_lift
                                        ? physics::run_lift_test_isolated(hand_, lobj, grasp_.T_world_palm, grasp_.state, lo)
                                        : physics::run_lift_test(hand_, lobj, grasp_.T_world_palm, grasp_.state, lo);
      res_.score = r.score;
      res_.lift_status = r.status;
      TraceStep& t = push(State::lift, t0);
      t.score = r.score;
      // The peak slip after lift-off tells a 0.5 ("moved") near the threshold from a slide.
      char slip[96];
      std::snprintf(slip, sizeof slip, " slip %.1f mm %.1f deg", r.peak_slip_distance * 1e3,
                    r.peak_slip_angle * 180.0 / kPi);
      t.note = physics::status_name(r.status) + std::string(slip);
      if (rec_) rec_->lift = r;
    }
    res_.seconds = since(t_start);
    return std::move(res_);
  }

  sim::Scene& scene_;
  const TrialContext& ctx_;
  const hand::HandModel& hand_;
  const PipelineOptions& opt_;
  std::uint64_t seed_;
  TrialRecording* rec_;
  std::vector<int> sel_;
  sim::TactileSensor sensor_;
  sim::AdjustmentOptions exec_;
  planning::ExploreOptions explore_;
  planning::AdjustmentPlanOptions plan_;
  sim::AutograspResult grasp_;
  sim::TactileReading reading_;
  TrialResult res_;
  double best_distance_ = std::numeric_limits<double>::infinity();
  int stalled_ = 0;
  // The grasp of the best estimate so far, with what was sensed of it.
  struct Felt {
    double estimate = -std::numeric_limits<double>::infinity();
    int step = -1;  ///< its estimate's index in the trace
    int adjustments = 0;  ///< adjustments made before it (the hand holds it while no other is made)
    sim::AutograspResult grasp;
    sim::TactileReading reading;
    double epsilon = 0, volume = 0;
  } best_;
};

}  // namespace

TrialResult run_trial(sim::Scene& scene, const TrialContext& context, const sim::PoseError& error,
                      const PipelineOptions& options, std::uint64_t seed, TrialRecording* recording) {
  options.validate();
  if (!context.planned) throw Error("pipeline::run_trial: the context has no planned grasp");
  if (!context.quality) throw Error("pipeline::run_trial: the context has no grasp quality");
  const bool needs_model = options.mode != Mode::conventional && options.mode != Mode::ground_truth;
  if (needs_model && !context.model) throw Error(std::string("pipeline mode ") + to_string(options.mode) +
                                               ": needs a stability model");
  const bool needs_experience = options.mode != Mode::conventional && options.mode != Mode::exploration_only;
  if (needs_experience && !context.experience)
    throw Error(std::string("pipeline mode ") + to_string(options.mode) + ": needs an experience database");
  return Loop(scene, context, options, seed, recording).run(error);
}

// ---- traces CSV -----------------------------------------------------------------------

namespace {

constexpr const char* kHeader =
    "object,trial,mode,step,state,adjustment,seconds,contacts,pads,epsilon,volume,estimate,stable,distance,decision,"
    "note,score";

// Notes may hold commas: quote them (doubling quotes).
std::string quote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string num(double x) {
  if (std::isnan(x)) return "";
  std::ostringstream o;
  o.precision(17);
  o << x;
  return o.str();
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f(1);
  bool in_quotes = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') f.back() += '"', ++i;
      else if (c == '"') in_quotes = false;
      else f.back() += c;
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == ',') {
      f.emplace_back();
    } else {
      f.back() += c;
    }
  }
  return f;
}

}  // namespace

void write_traces_csv(const std::string& path, const std::vector<LabelledTrace>& traces) {
  std::ostringstream out;
  out << kHeader << "\n";
  for (const auto& lt : traces)
    for (std::size_t i = 0; i < lt.trace.size(); ++i) {
      const TraceStep& t = lt.trace[i];
      out << quote(lt.object) << ',' << lt.trial << ',' << to_string(lt.mode) << ',' << i << ',' << to_string(t.state)
          << ',' << t.adjustment << ',' << num(t.seconds) << ',' << t.contacts << ',' << t.pads << ',' << num(t.epsilon)
          << ',' << num(t.volume) << ',' << num(t.estimate) << ',' << t.stable << ',' << num(t.distance) << ','
          << quote(t.decision) << ',' << quote(t.note) << ',' << num(t.score) << "\n";
    }
  write_file(path, out.str());
}

std::vector<LabelledTrace> read_traces_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read");
  std::string line;
  if (!std::getline(in, line) || line != kHeader) throw Error(path + ":1: not a pipeline traces CSV (header)");
  std::vector<LabelledTrace> traces;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    const auto f = split_csv(line);
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    if (f.size() != 17) throw Error(where + "expected 17 fields, got " + std::to_string(f.size()));
    try {
      auto real = [](const std::string& s) { return s.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(s); };
      const int trial = std::stoi(f[1]), step = std::stoi(f[3]);
      const Mode mode = parse_mode(f[2]);
      if (step == 0 || traces.empty() || traces.back().object != f[0] || traces.back().trial != trial ||
          traces.back().mode != mode)
        traces.push_back({f[0], trial, mode, {}});
      if (step != static_cast<int>(traces.back().trace.size())) throw Error("step out of order");
      TraceStep t;
      t.state = parse_state(f[4]);
      t.adjustment = std::stoi(f[5]);
      t.seconds = real(f[6]);
      t.contacts = std::stoi(f[7]);
      t.pads = std::stoi(f[8]);
      t.epsilon = real(f[9]);
      t.volume = real(f[10]);
      t.estimate = real(f[11]);
      t.stable = std::stoi(f[12]);
      t.distance = real(f[13]);
      t.decision = f[14];
      t.note = f[15];
      t.score = real(f[16]);
      traces.back().trace.push_back(t);
    } catch (const Error& e) {
      throw Error(where + e.what());
    } catch (const std::exception&) {
      throw Error(where + "bad number");
    }
  }
  return traces;
}

}  // namespace tg::pipeline
