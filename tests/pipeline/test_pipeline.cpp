// The closed loop of Fig. 2: one constructed case per branch on a small real database of
// the box, and the trace CSV round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "experience_fixtures.hpp"
#include "test_files.hpp"
#include "test_models.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/core/units.hpp"
#include "tactigrasp/pipeline/pipeline.hpp"

namespace tg::pipeline {
namespace {

namespace fs = std::filesystem;
namespace ex = tg::experience;

std::string temp_file(const std::string& name) { return test::temp_file("pipeline", name); }

const ex::ExperienceData& data() { return test::small_box_data("pipeline"); }

struct Fixture {
  ex::ExperienceIndex index;
  sim::Scene scene;
  sim::GraspQuality quality;
  TrialContext context;
  Fixture()
      : index(ex::make_index(data(), data().objects.at(0).id)),
        scene(sim::Scene::on_table(test::barrett(), sim::load_object("box", catalog_options()))),
        quality(ex::spec_quality(data().spec, scene.object())),
        context{&quality, &index, &data().stable.at(0), nullptr} {}
  static geometry::ResolveOptions catalog_options() {
    geometry::ResolveOptions ro;
    ro.catalog_path = test::catalog();
    return ro;
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

std::vector<State> states(const TrialResult& r) {
  std::vector<State> s;
  for (const auto& t : r.trace) s.push_back(t.state);
  return s;
}

const TraceStep* first(const TrialResult& r, State s) {
  for (const auto& t : r.trace)
    if (t.state == s) return &t;
  return nullptr;
}

TrialResult run(const PipelineOptions& o, const sim::PoseError& e = {}) {
  sim::Scene scene = fixture().scene;
  return run_trial(scene, fixture().context, e, o, 1);
}

PipelineOptions no_ode(Mode mode) {
  PipelineOptions o;
  o.mode = mode;
  o.lift_test = false;
  return o;
}

TEST(Pipeline, StableAtOnceLiftsWithoutAdjustment) {
  const ex::StableGrasp& g = data().stable.at(0);
  // Eq. 9 truth from the database's own record of the stable grasp.
  ASSERT_GT(g.epsilon, 0.07);
  ASSERT_GT(g.volume, 0.1);
  const TrialResult r = run(no_ode(Mode::ground_truth));
  EXPECT_EQ(states(r), (std::vector<State>{State::execute, State::sense, State::estimate}));
  EXPECT_EQ(r.trace.back().stable, 1);
  EXPECT_TRUE(r.lifted);
  EXPECT_EQ(r.adjustments, 0);
  // Without a pose error the planned grasp is the stable grasp the database recorded.
  EXPECT_NEAR(r.epsilon, g.epsilon, 1e-6);
  // Without ODE a lifted trial scores 0: the taxonomy calls it a false stable estimate.
  EXPECT_EQ(loss_reason(r), LossReason::false_stable);
}

TEST(Pipeline, CloseToExperienceIsTheT1Branch) {
  PipelineOptions o = no_ode(Mode::ground_truth);
  o.stable_epsilon = 10;  // nothing is stable: the experience decides
  const TrialResult r = run(o);
  const TraceStep* q = first(r, State::query);
  ASSERT_NE(q, nullptr);
  EXPECT_EQ(q->decision, "close_enough");
  EXPECT_LE(q->distance, o.adjust.t1);
  EXPECT_TRUE(r.lifted);
  EXPECT_FALSE(r.gave_up);
  EXPECT_EQ(r.adjustments, 0);
  EXPECT_EQ(first(r, State::explore), nullptr);
  EXPECT_EQ(loss_reason(r), LossReason::false_close);
}

TEST(Pipeline, WithinT2AdjustsFromExperienceTowardTheStableGrasp) {
  PipelineOptions o = no_ode(Mode::ground_truth);
  o.stable_epsilon = 10;
  o.adjust.t1 = 0;
  o.adjust.t2 = 1.0;  // everything is "similar experience"
  o.max_adjustments = 1;
  sim::PoseError e;
  e.theta = deg_to_rad(5);  // a perturbation the database holds
  const TrialResult r = run(o, e);
  std::vector<const TraceStep*> queries;
  for (const auto& t : r.trace)
    if (t.state == State::query) queries.push_back(&t);
  // query, adjust, sense, estimate, then the cap of 1 ends the loop before a second query.
  ASSERT_EQ(queries.size(), 1u);
  EXPECT_EQ(queries[0]->decision, "adjust");
  EXPECT_GT(queries[0]->distance, 0.0);
  EXPECT_EQ(r.adjustments, 1);
  EXPECT_EQ(r.explorations, 0);
  EXPECT_TRUE(r.gave_up);
  EXPECT_FALSE(r.lifted);
  EXPECT_EQ(r.trace.back().state, State::give_up);
  EXPECT_EQ(loss_reason(r), LossReason::capped);
  // The adjustment brings the tactile signature closer to the stable grasp's (Eq. 6).
  PipelineOptions o2 = o;
  o2.max_adjustments = 2;
  const TrialResult r2 = run(o2, e);
  std::vector<double> d;
  for (const auto& t : r2.trace)
    if (t.state == State::query) d.push_back(t.distance);
  ASSERT_GE(d.size(), 2u);
  EXPECT_LT(d[1], d[0]);
}

TEST(Pipeline, AGiveUpLiftsTheGraspOfTheBestEstimate) {
  PipelineOptions o = no_ode(Mode::ground_truth);
  o.stable_epsilon = 10;  // nothing is stable: the loop adjusts up to the cap and gives up
  o.adjust.t1 = 0;
  o.adjust.t2 = 1.0;
  o.stall_adjustments = 0;
  o.max_adjustments = 3;
  sim::PoseError e;  // off the database's grid: the third adjustment loses force closure
  e.x = -0.02;
  e.y = -0.015;
  e.theta = deg_to_rad(15);
  const TrialResult none = run(o, e);
  EXPECT_TRUE(none.gave_up);
  EXPECT_FALSE(none.lifted);
  o.give_up_lift = GiveUpLift::current;
  const TrialResult current = run(o, e);
  EXPECT_TRUE(current.lifted);
  EXPECT_EQ(states(current), states(none));
  o.give_up_lift = GiveUpLift::best;
  const TrialResult best = run(o, e);
  EXPECT_TRUE(best.lifted);
  EXPECT_TRUE(best.gave_up);
  // In ground_truth the estimate is epsilon - stable_epsilon: the best is the sense step of
  // the largest true epsilon, the earliest on ties.
  std::vector<double> felt;
  for (const auto& t : none.trace)
    if (t.state == State::sense) felt.push_back(t.epsilon);
  ASSERT_EQ(felt.size(), 4u);
  const auto top = std::max_element(felt.begin(), felt.end());
  ASSERT_NE(top, felt.end() - 1) << "the case must make the last grasp not the best";
  EXPECT_EQ(top, felt.begin());  // here the planned grasp, which the conventional baseline lifts
  EXPECT_EQ(current.epsilon, felt.back());
  EXPECT_EQ(best.epsilon, *top);
  // The same loop up to the give-up, then the return to that grasp.
  ASSERT_EQ(best.trace.size(), none.trace.size() + 1);
  for (std::size_t i = 0; i < none.trace.size(); ++i) EXPECT_EQ(best.trace[i].state, none.trace[i].state);
  EXPECT_EQ(best.trace.back().state, State::adjust);
  EXPECT_EQ(best.trace.back().note.rfind("returned to step ", 0), 0u) << best.trace.back().note;
  EXPECT_EQ(best.adjustments, none.adjustments);
  EXPECT_EQ(loss_reason(best), LossReason::capped);  // lifted without ODE: scores 0, keeps its reason
}

TEST(Pipeline, FarFromExperienceExplores) {
  PipelineOptions o = no_ode(Mode::ground_truth);
  o.stable_epsilon = 10;
  o.adjust.t1 = 0;
  o.adjust.t2 = 0;  // nothing is similar: explore
  o.max_adjustments = 1;
  sim::PoseError e;
  e.y = 0.01;
  const TrialResult r = run(o, e);
  const TraceStep* q = first(r, State::query);
  ASSERT_NE(q, nullptr);
  EXPECT_EQ(q->decision, "explore");
  EXPECT_NE(first(r, State::explore), nullptr);
  EXPECT_EQ(r.explorations, 1);
  EXPECT_EQ(first(r, State::estimate)->stable, 0);
}

TEST(Pipeline, ExperienceThatStopsHelpingGoesToExploration) {
  PipelineOptions o = no_ode(Mode::ground_truth);
  o.stable_epsilon = 10;
  o.adjust.t1 = 0;
  o.adjust.t2 = 1.0;       // everything is "similar experience"
  o.stall_adjustments = 1;
  o.stall_distance = 1.0;  // no adjustment counts as getting closer
  o.max_adjustments = 2;
  sim::PoseError e;  // off the database's grid: adjustments do not land on the stable grasp
  e.x = 0.025;
  e.theta = deg_to_rad(8);
  const TrialResult r = run(o, e);
  std::vector<const TraceStep*> queries;
  for (const auto& t : r.trace)
    if (t.state == State::query) queries.push_back(&t);
  ASSERT_GE(queries.size(), 2u);
  EXPECT_EQ(queries[0]->decision, "adjust");
  EXPECT_EQ(queries[1]->decision, "explore");
  EXPECT_NE(queries[1]->note.find("stalled"), std::string::npos);
  EXPECT_EQ(r.explorations, 1);
  // The same loop without the guard keeps adjusting from experience up to the cap.
  o.stall_adjustments = 0;
  const TrialResult plain = run(o, e);
  EXPECT_EQ(plain.explorations, 0);
  EXPECT_EQ(plain.adjustments, 2);
}

TEST(Pipeline, FailedExplorationFallsBackOnTheExperience) {
  PipelineOptions o = no_ode(Mode::ground_truth);
  o.stable_epsilon = 10;
  o.adjust.t1 = 0;
  o.adjust.t2 = 0;              // nothing is similar: explore
  o.fit.min_points = 1000000;   // and exploration can fit no patch
  o.max_adjustments = 1;
  sim::PoseError e;
  e.y = 0.01;  // off the database's grid (y = 0 only)
  const TrialResult r = run(o, e);
  ASSERT_NE(first(r, State::explore), nullptr);
  EXPECT_EQ(first(r, State::explore)->note, "no patch fitted");
  const TraceStep* adjust = first(r, State::adjust);
  ASSERT_NE(adjust, nullptr);
  EXPECT_EQ(adjust->note.rfind("after failed exploration: ", 0), 0u) << adjust->note;
  EXPECT_EQ(r.adjustments, 1);
  EXPECT_EQ(r.explorations, 1);
}

TEST(Pipeline, ConventionalLiftsWithoutEstimating) {
  const TrialResult r = run(no_ode(Mode::conventional));
  EXPECT_EQ(states(r), (std::vector<State>{State::execute, State::sense}));
  EXPECT_TRUE(r.lifted);
  ASSERT_GT(r.trace[1].pads, 0);
  EXPECT_EQ(loss_reason(r), LossReason::fell);
}

// The taxonomy's rules and their order on constructed traces.
TEST(PipelineLossReason, FirstRuleThatApplies) {
  auto step = [](State s) {
    TraceStep t;
    t.state = s;
    return t;
  };
  auto sense = [&](int pads) {
    TraceStep t = step(State::sense);
    t.pads = pads;
    return t;
  };
  auto give_up = [&](const std::string& note) {
    TraceStep t = step(State::give_up);
    t.note = note;
    return t;
  };
  auto trial = [](std::vector<TraceStep> trace, bool lifted, double score) {
    TrialResult r;
    r.trace = std::move(trace);
    r.lifted = lifted;
    r.gave_up = !r.trace.empty() && r.trace.back().state == State::give_up;
    r.score = score;
    return r;
  };
  TraceStep stable = step(State::estimate);
  stable.stable = 1;
  TraceStep unstable = step(State::estimate);
  unstable.stable = 0;

  EXPECT_EQ(loss_reason(trial({sense(0)}, true, 1.0)), LossReason::none);  // held, even blind
  TrialResult stopped = trial({sense(2), stable}, true, 0.0);
  stopped.lift_status = physics::LiftStatus::unstable_simulation;
  EXPECT_EQ(loss_reason(stopped), LossReason::unstable_simulation);
  stopped.lift_status = physics::LiftStatus::crashed;
  EXPECT_EQ(loss_reason(stopped), LossReason::unstable_simulation);
  EXPECT_EQ(loss_reason(trial({sense(0)}, true, 0.5)), LossReason::moved_in_hand);
  // Blind throughout outranks how the loop ended; one pad seen once is not blind.
  EXPECT_EQ(loss_reason(trial({sense(0), unstable, sense(0), give_up("adjustment cap reached")}, false, 0)),
            LossReason::pads_blind);
  EXPECT_EQ(loss_reason(trial({sense(1), unstable, sense(0), give_up("adjustment cap reached")}, false, 0)),
            LossReason::capped);
  EXPECT_EQ(loss_reason(trial({sense(2), unstable, give_up("exploration: no patch fitted")}, false, 0)),
            LossReason::exploration_failed);
  EXPECT_EQ(loss_reason(trial({sense(2), unstable, give_up("planned start in collision")}, false, 0)),
            LossReason::exploration_failed);
  EXPECT_EQ(loss_reason(trial({sense(2), unstable, give_up("identity adjustment")}, false, 0)), LossReason::gave_up);
  // A give-up lifted anyway (give_up_lift) that fell keeps its give-up reason.
  EXPECT_EQ(loss_reason(trial({sense(2), unstable, give_up("identity adjustment")}, true, 0)), LossReason::gave_up);
  EXPECT_EQ(loss_reason(trial({sense(2), unstable, sense(3), stable}, true, 0)), LossReason::false_stable);
  TraceStep kept = step(State::explore);
  kept.note = "kept_current";
  EXPECT_EQ(loss_reason(trial({sense(2), unstable, kept}, true, 0)), LossReason::false_close);
  EXPECT_EQ(loss_reason(trial({sense(2)}, true, 0)), LossReason::fell);
  for (int i = 0; i < kLossReasons; ++i) EXPECT_STRNE(to_string(static_cast<LossReason>(i)), "");
}

TEST(Pipeline, ModesThatNeedAClassifierSayIt) {
  EXPECT_THROW(run(no_ode(Mode::full)), Error);
  EXPECT_THROW(parse_mode("fancy"), Error);
  PipelineOptions o;
  o.max_adjustments = -1;
  EXPECT_THROW(o.validate(), Error);
}

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

TEST(PipelineTrace, CsvRoundTrip) {
  TrialResult r = run(no_ode(Mode::ground_truth));
  r.trace.back().note = "a note, with \"quotes\"";
  const std::vector<LabelledTrace> in = {{"box", 3, Mode::ground_truth, r.trace}, {"cup", 0, Mode::conventional, r.trace}};
  const std::string p = temp_file("traces.csv");
  write_traces_csv(p, in);
  const auto out = read_traces_csv(p);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].object, in[i].object);
    EXPECT_EQ(out[i].trial, in[i].trial);
    EXPECT_EQ(out[i].mode, in[i].mode);
    ASSERT_EQ(out[i].trace.size(), in[i].trace.size());
    for (std::size_t k = 0; k < in[i].trace.size(); ++k) {
      const TraceStep &a = in[i].trace[k], &b = out[i].trace[k];
      EXPECT_EQ(a.state, b.state);
      EXPECT_EQ(a.adjustment, b.adjustment);
      EXPECT_EQ(a.contacts, b.contacts);
      EXPECT_EQ(a.pads, b.pads);
      EXPECT_EQ(a.stable, b.stable);
      EXPECT_EQ(a.decision, b.decision);
      EXPECT_EQ(a.note, b.note);
      for (auto [x, y] : {std::pair{a.seconds, b.seconds}, {a.epsilon, b.epsilon}, {a.volume, b.volume},
                          {a.estimate, b.estimate}, {a.distance, b.distance}, {a.score, b.score}})
        EXPECT_TRUE(same(x, y)) << x << " vs " << y;
    }
  }
  std::ofstream(p, std::ios::app) << "box,0,full,0,nowhere,0,0,0,0,,,,0,,,,\n";
  try {
    read_traces_csv(p);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(p + ":"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tg::pipeline
