// The closed-loop experiment (Sec. 5.2.4, Table 4): the shipped problem file and its
// errors, and a short end-to-end run that gives the same results at 1 and 2 threads and
// resumes from an interrupted checkpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "experience_fixtures.hpp"
#include "tactigrasp/core/error.hpp"
#include "tactigrasp/experiments/closed_loop.hpp"

namespace tg::experiments {
namespace {

namespace fs = std::filesystem;
using namespace tg::pipeline;

std::string temp_file(const std::string& name) { return test::temp_file("closed_loop", name); }

const experience::ExperienceData& data() { return test::small_box_data("closed_loop"); }

TEST(ClosedLoop, ProblemFileAndErrors) {
  const ClosedLoopSpec s = load_closed_loop_spec(std::string(TG_SOURCE_DIR) + "/problems/paper/pipeline.yaml");
  EXPECT_EQ(s.trials, 10);
  EXPECT_EQ(s.options.mode, Mode::full);
  EXPECT_EQ(s.baseline, Mode::conventional);
  EXPECT_EQ(s.options.max_adjustments, 10);
  EXPECT_TRUE(fs::exists(s.experience_spec));
  // The shipped lift block: worm-drive ratchet and lock, exact solver, 3 contacts per link.
  EXPECT_TRUE(s.options.lift.non_backdrivable && s.options.lift.worm_lock && s.options.lift.exact_solver);
  EXPECT_EQ(s.options.lift.link_contacts, 3);
  EXPECT_EQ(s.options.stall_adjustments, 3);
  // Errors name the file and the offending key.
  const std::string p = temp_file("bad.yaml");
  for (const auto& [text, key] : {std::pair{"lift: {worm_lock: true, squeez_torque: 2}\n", "squeez_torque"},
                                  std::pair{"trials: 3\nmode: sideways\n", "mode"}}) {
    std::ofstream(p) << text;
    try {
      load_closed_loop_spec(p);
      ADD_FAILURE() << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  }
}

TEST(ClosedLoop, ErrorScaleScalesEveryTrialsPoseError) {
  ClosedLoopSpec s;
  s.trials = 3;
  s.options.mode = Mode::ground_truth;
  s.options.lift_test = false;  // the errors are drawn before any lift
  ExperimentOptions ro;
  ro.progress = false;
  ro.threads = 1;
  const ClosedLoopResult one = run_closed_loop(s, data(), test::barrett(), test::catalog(), nullptr, ro);
  s.error_scale = 2;
  const ClosedLoopResult two = run_closed_loop(s, data(), test::barrett(), test::catalog(), nullptr, ro);
  s.error_scale = 0;
  const ClosedLoopResult none = run_closed_loop(s, data(), test::barrett(), test::catalog(), nullptr, ro);
  ASSERT_EQ(one.trials.size(), 3u);
  for (std::size_t i = 0; i < one.trials.size(); ++i) {
    const sim::PoseError &a = one.trials[i].error, &b = two.trials[i].error, &z = none.trials[i].error;
    EXPECT_NE(a.x, 0.0);
    EXPECT_EQ(b.x, 2 * a.x);
    EXPECT_EQ(b.y, 2 * a.y);
    EXPECT_EQ(b.theta, 2 * a.theta);
    EXPECT_EQ(z.x, 0.0);
    EXPECT_EQ(z.y, 0.0);
    EXPECT_EQ(z.theta, 0.0);
    EXPECT_EQ(one.trials[i].lift_seed, two.trials[i].lift_seed);
  }
  s.error_scale = -1;
  EXPECT_THROW(s.validate(), Error);
}

TEST(ClosedLoop, ShortEndToEndIsDeterministicWhateverTheThreadsAndResumes) {
  ClosedLoopSpec s;
  s.trials = 2;
  s.options.mode = Mode::ground_truth;
  ExperimentOptions ro;
  ro.progress = false;
  ro.threads = 1;
  const std::string checkpoint = temp_file("checkpoint.jsonl");
  const ClosedLoopResult a = run_closed_loop(s, data(), test::barrett(), test::catalog(), nullptr, ro, checkpoint);
  // Keep the settings line and the first finished run, plus half a line as an interrupted
  // run leaves it; the second run computes the other three runs at 2 threads.
  std::vector<std::string> lines;
  {
    std::ifstream in(checkpoint);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  ASSERT_EQ(lines.size(), 5u);
  {
    std::ofstream out(checkpoint, std::ios::trunc);
    out << lines[0] << "\n" << lines[1] << "\n" << lines[2].substr(0, lines[2].size() / 2);
  }
  ro.threads = 2;
  const ClosedLoopResult b = run_closed_loop(s, data(), test::barrett(), test::catalog(), nullptr, ro, checkpoint);
  {
    std::ifstream in(checkpoint);
    int n = 0;
    for (std::string l; std::getline(in, l);) n += !l.empty();
    EXPECT_EQ(n, 2 + 3);  // the half line was cut off and its run redone
  }
  const ClosedLoopResult c = run_closed_loop(s, data(), test::barrett(), test::catalog(), nullptr, ro, checkpoint);  // all reused
  EXPECT_EQ(c.overall.score_with_adjustment, a.overall.score_with_adjustment);
  EXPECT_EQ(c.overall.score_without_adjustment, a.overall.score_without_adjustment);
  ExperimentOptions other = ro;
  other.seed_override = 7;  // another seed: the checkpoint is of other settings
  EXPECT_THROW(run_closed_loop(s, data(), test::barrett(), test::catalog(), nullptr, other, checkpoint), Error);
  ClosedLoopSpec lift = s;  // any key of the problem counts, the lift's included
  lift.options.lift.worm_lock = !lift.options.lift.worm_lock;
  EXPECT_THROW(run_closed_loop(lift, data(), test::barrett(), test::catalog(), nullptr, ro, checkpoint), Error);
  ClosedLoopSpec more = s;  // but not the trial count: trials are keyed, the first two reused
  more.trials = 1;
  EXPECT_EQ(run_closed_loop(more, data(), test::barrett(), test::catalog(), nullptr, ro, checkpoint).trials.at(0).with.score,
            a.trials.at(0).with.score);
  ASSERT_EQ(a.trials.size(), 2u);
  ASSERT_EQ(a.objects, std::vector<std::string>{"box"});
  for (std::size_t i = 0; i < a.trials.size(); ++i) {
    EXPECT_EQ(a.trials[i].with.score, b.trials[i].with.score);
    EXPECT_EQ(a.trials[i].without.score, b.trials[i].without.score);
    EXPECT_EQ(a.trials[i].with.adjustments, b.trials[i].with.adjustments);
    EXPECT_EQ(a.trials[i].with.epsilon, b.trials[i].with.epsilon);
    EXPECT_EQ(a.trials[i].error.x, b.trials[i].error.x);
    EXPECT_EQ(a.trials[i].with.trace.size(), b.trials[i].with.trace.size());
    // Both runs of a trial see the same pose error; the baseline's trace ends in the lift.
    EXPECT_EQ(a.trials[i].without.trace.back().state, State::lift);
    for (const TrialResult* t : {&a.trials[i].with, &a.trials[i].without})
      if (t->lifted) {
        EXPECT_TRUE(t->score == 0 || t->score == 0.5 || t->score == 1);
      }
  }
  // The summary agrees with the trials it summarises.
  double with = 0;
  for (const auto& t : a.trials) with += t.with.score;
  EXPECT_DOUBLE_EQ(a.overall.score_with_adjustment, with / 2);
  EXPECT_EQ(a.overall.grasps, 2);
  EXPECT_TRUE(std::isnan(a.overall.ci_with));  // fewer than 30 trials
}

}  // namespace
}  // namespace tg::experiments
